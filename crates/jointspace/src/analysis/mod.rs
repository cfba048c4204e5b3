//! Design and dexterity analysis: manipulability, singularities, workspace.

pub mod manipulability;

pub use manipulability::{Dexterity, TaskAxes, dexterity};
pub mod grid;
pub mod maps;
mod sampling;
pub mod workspace;

pub use grid::{Slice, VoxelGrid};
pub use maps::{
    DexterityMap, DexterityScratch, MapQuantity, MapRows, SampleDexterity, Statistic, dexterity_map,
    sample_dexterity,
};
pub use workspace::{Workspace, WorkspaceOptions, reachable_workspace};
