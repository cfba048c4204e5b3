//! Design and dexterity analysis (Craig §8.5, course §10): manipulability, the reachable and
//! dexterous workspaces, dexterity maps, the length sum and structural length index,
//! isotropic and singular configurations, task requirements.
//!
//! | what | items | file |
//! |---|---|---|
//! | singular values, rank, w, κ at one q | [`dexterity`], [`Dexterity`], [`TaskAxes`] | `manipulability.rs` |
//! | voxel grid, slices | [`VoxelGrid`], [`Slice`] | `grid.rs` |
//! | reachable workspace WS₁ by joint sampling: volume, standard error, convergence, boundary | [`reachable_workspace`], [`Workspace`] | `workspace.rs` |
//! | w, κ, σ_min per voxel; GCI; well-conditioned fraction | [`dexterity_map`], [`DexterityMap`] | `maps.rs` |
//! | dexterous workspace WS₂: orientation fractions by IK | [`orientation_fractions`], [`uniform_rotations`], [`dexterous_volume`] | `dexterous.rs` |
//! | length sum L, structural length index Q_L | [`length_sum`], [`structural_length_index`] | `indices.rs` |
//! | isotropic configurations | [`isotropic_configuration`] | `isotropy.rs` |
//! | boundary or interior singularities | [`classify_singularity`] | `singularity.rs` |
//! | task fit, payload, tool speed, resolution | [`task_fit`], [`payload_capacity`], [`max_tool_speed`], [`positioning_resolution`] | `requirements.rs` |

pub mod dexterous;
pub mod grid;
pub mod indices;
pub mod isotropy;
pub mod manipulability;
pub mod maps;
pub mod requirements;
mod sampling;
pub mod singularity;
pub mod workspace;

pub use dexterous::{dexterous_volume, in_plane_rotations, orientation_fractions, uniform_rotations};
pub use grid::{Slice, VoxelGrid};
pub use indices::{LengthSum, length_sum, structural_length_index, structural_length_index_planar};
pub use isotropy::{Isotropic, IsotropyOptions, isotropic_configuration};
pub use manipulability::{Dexterity, TaskAxes, dexterity};
pub use maps::{
    DexterityMap, DexterityScratch, MapQuantity, MapRows, SampleDexterity, Statistic, dexterity_map,
    sample_dexterity,
};
pub use requirements::{
    Payload, RequirementsWorkspace, Resolution, TaskFit, ToolSpeed, max_tool_speed, payload_capacity,
    payload_map, positioning_resolution, task_fit,
};
pub use singularity::{SingularityClass, SingularityKind, SingularityOptions, classify_singularity};
pub use workspace::{Workspace, WorkspaceOptions, reachable_workspace};
