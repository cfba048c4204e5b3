//! The work buffers of one model for one thread: one in every `_core.Model`, and one in every
//! worker of a batched call. Each algorithm family's workspace is a field; none holds results
//! between calls.

use jointspace::analysis::RequirementsWorkspace;
use jointspace::dynamics::DynamicsWorkspace;
use jointspace::ik::IkWorkspace;
use jointspace::kinematics::{FramePoses, LinkVelocities};
use jointspace::nalgebra::Matrix6xX;
use jointspace::statics::LinkWrenches;
use jointspace::{Data, Model};

/// The workspaces of every algorithm family, sized for one model.
pub struct Workspace {
    /// Kinematic buffers (frames, tool pose).
    pub data: Data,
    /// Dynamics buffers (Newton–Euler, CRBA, ABA, M, C, G, …).
    pub dynamics: DynamicsWorkspace,
    /// Link frame poses (`fk_all`, `link_transforms`).
    pub frames: FramePoses,
    /// A 6×n Jacobian (the `jacobian*` methods, `joint_torques`).
    pub jacobian: Matrix6xX<f64>,
    /// Link twists of velocity propagation (`link_velocities`, `jacobian_propagated`).
    pub velocities: LinkVelocities,
    /// Link wrenches and torques of static force propagation (`force_propagation`).
    pub wrenches: LinkWrenches,
    /// Inverse-kinematics scratch space (the solver's facts live once in the `PyModel`).
    pub ik: IkWorkspace,
    /// Statics scratch of the task requirements (payload, tool speed, resolution).
    pub requirements: RequirementsWorkspace,
}

impl Workspace {
    /// Buffers for `model`.
    pub fn new(model: &Model) -> Workspace {
        Workspace {
            data: Data::new(model),
            dynamics: DynamicsWorkspace::new(model),
            frames: FramePoses::new(model),
            jacobian: Matrix6xX::zeros(model.dof()),
            velocities: LinkVelocities::new(model),
            wrenches: LinkWrenches::new(model),
            ik: IkWorkspace::new(model),
            requirements: RequirementsWorkspace::new(model),
        }
    }
}
