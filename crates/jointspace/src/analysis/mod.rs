//! Design and dexterity analysis: manipulability, singularities, workspace.

pub mod dexterous;
pub mod indices;
pub mod isotropy;
pub mod manipulability;
pub mod requirements;
pub mod singularity;

pub use dexterous::{dexterous_volume, orientation_fractions, uniform_rotations};
pub use indices::{LengthSum, length_sum, structural_length_index, structural_length_index_planar};
pub use isotropy::{Isotropic, IsotropyOptions, isotropic_configuration};
pub use manipulability::{Dexterity, TaskAxes, dexterity};
pub use requirements::{
    Payload, RequirementsWorkspace, Resolution, TaskFit, ToolSpeed, max_tool_speed, payload_capacity,
    payload_map, positioning_resolution, task_fit,
};
pub use singularity::{SingularityClass, SingularityKind, SingularityOptions, classify_singularity};
