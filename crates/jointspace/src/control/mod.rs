//! Closed-loop control laws (Craig ch. 9–11): joint-space PD, PID, PD + gravity and computed
//! torque; the Cartesian schemes of Figs. 10.12–10.15; force, hybrid position/force,
//! impedance and admittance control (ch. 11).
//!
//! | law | type | file |
//! |---|---|---|
//! | τ = Kp e + Kv ė (+ Ki ∫e, anti-windup), + Ĝ(q) | [`Pd`], [`Pid`], [`PdGravity`] | `joint.rs` |
//! | τ = M̂ (q̈_d + Kv ė + Kp e + Ki ∫e) + V̂ + Ĝ + F̂ | [`ComputedTorque`] | `joint.rs` |
//! | δθ = J⁻¹ δx into joint servos; τ = Jᵀ F; Mₓ, Vₓ, Gₓ decoupling | [`InverseJacobian`], [`TransposeJacobian`], [`CartesianComputedTorque`] | `cartesian.rs` |
//! | f = m k_e⁻¹ [k_vf ė_f + k_pf e_f] + f_e (or + f_d); f = m [k_pf k_e⁻¹ e_f − k_vf ẋ] + f_d | [`MassSpringForce`], [`ForceLaw`] | `force.rs` |
//! | constraint frame {C}, selection S / S' = I − S | [`ConstraintFrame`], [`TaskConstraints`] | `constraints.rs` |
//! | F = Mₓ R (a_p + a_f + a_c) + R (f_f + f_m) + Vₓ + Gₓ (Raibert–Craig, Fig. 11.12; a_c, f_m decouple the contact) | [`HybridPositionForce`], [`HybridGains`] | `hybrid.rs` |
//! | M_d ë + B_d ė + K_d e = F_ext: F = Λ a + μ + p − F_ext; x_c = x_d ⊕ δ into an inner loop | [`Impedance`], [`Admittance`] | `impedance.rs` |
//!
//! A controller reads the sensed joint state, the [`Reference`] at time t and its own
//! continuous state z (the PID integrals; the simulator integrates ż with the plant, or by a
//! zero-order hold when the controller is digital) and writes τ. Controllers keep no state
//! between calls besides scratch space, so one can be cloned per worker of a batch.

pub mod cartesian;
pub mod constraints;
pub mod force;
pub mod hybrid;
pub mod impedance;
pub mod joint;

pub use cartesian::{
    CartesianComputedTorque, CartesianGains, InverseJacobian, SingularityReport, TransposeJacobian,
    pose_error,
};
pub use constraints::{ConstraintFrame, DIRECTION_NAMES, TaskConstraints, check_constraint_frame};
pub use force::{ForceLaw, MassSpringForce};
pub use hybrid::{HybridGains, HybridPositionForce};
pub use impedance::{Admittance, Impedance};
pub use joint::{ComputedTorque, JointGains, Pd, PdGravity, Pid};

use nalgebra::{DVector, Vector6};

use crate::error::Result;
use crate::model::Model;
use crate::spatial::Pose;

/// What the controller is asked to follow at one instant; the simulator fills every field.
///
/// The joint and the tool reference describe the same motion: for a joint trajectory the
/// tool fields come from forward kinematics of `q`, for a Cartesian path the joint fields
/// from inverse kinematics of `pose`.
#[derive(Debug, Clone, PartialEq)]
pub struct Reference {
    /// q_d, rad or m, length n.
    pub q: DVector<f64>,
    /// q̇_d, rad/s or m/s, length n.
    pub qd: DVector<f64>,
    /// q̈_d, rad/s² or m/s², length n.
    pub qdd: DVector<f64>,
    /// ⁰T_tool,d: the tool pose in the world frame.
    pub pose: Pose,
    /// [v; ω]_d: the tool's velocity, world axes at the tool origin, m/s and rad/s.
    pub twist: Vector6<f64>,
    /// [a; α]_d: the tool's classical acceleration, world axes at the tool origin.
    pub acceleration: Vector6<f64>,
    /// F_d = [f; n]_d: the wrench the tool is to exert on the environment (the course's f_d),
    /// N and N·m, world axes, moment about the tool origin; zero for pure motion.
    pub wrench: Vector6<f64>,
    /// Ḟ_d: its rate of change, N/s and N·m/s (zero where the command is constant).
    pub wrench_rate: Vector6<f64>,
}

impl Reference {
    /// A resting reference at `q` with the tool at `pose`.
    pub fn at_rest(q: &[f64], pose: Pose) -> Reference {
        let n = q.len();
        Reference {
            q: DVector::from_column_slice(q),
            qd: DVector::zeros(n),
            qdd: DVector::zeros(n),
            pose,
            twist: Vector6::zeros(),
            acceleration: Vector6::zeros(),
            wrench: Vector6::zeros(),
            wrench_rate: Vector6::zeros(),
        }
    }
}

/// What the controller senses at one instant: the joint state through the joint sensors and,
/// with a wrench sensor, the tool wrench.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sensed<'a> {
    /// Sensed q, rad or m, length n.
    pub q: &'a [f64],
    /// Sensed q̇, rad/s or m/s, length n.
    pub qd: &'a [f64],
    /// The wrench sensor's reading (noisy and filtered, as [`crate::drives::WrenchSensor`]
    /// makes it): the wrench the tool exerts on the environment, [f; n] in N and N·m, world
    /// axes, moment about the tool origin; `None` without a sensor.
    pub wrench: Option<Vector6<f64>>,
}

impl<'a> Sensed<'a> {
    /// The joint state alone (no wrench sensor).
    pub fn joints(q: &'a [f64], qd: &'a [f64]) -> Sensed<'a> {
        Sensed { q, qd, wrench: None }
    }
}

/// A control law τ = f(t, q, q̇, reference, z).
pub trait Controller: Send {
    /// A short name for messages and logs, e.g. `"computed-torque"`.
    fn name(&self) -> &'static str;

    /// Length of the controller's continuous state z (the PID integrals: n), 0 by default.
    fn state_len(&self) -> usize {
        0
    }

    /// Errors unless the controller fits a plant `model` (same number of joints; a
    /// model-based controller's own model may differ from the plant in its parameters only).
    fn check(&self, model: &Model) -> Result<()>;

    /// Writes the joint torques `tau` (N·m or N, length n) and the derivative `zdot` of the
    /// controller state (length [`Controller::state_len`]) at time `t` (s), from what is
    /// `sensed` (q, q̇ of length n; the wrench if [`Controller::reads_wrench`]), the
    /// `reference` and the state `z`.
    #[allow(clippy::too_many_arguments)]
    fn torque(
        &mut self,
        t: f64,
        sensed: &Sensed<'_>,
        reference: &Reference,
        z: &[f64],
        tau: &mut [f64],
        zdot: &mut [f64],
    ) -> Result<()>;

    /// A copy with its own scratch space, for another worker of a batch.
    fn boxed_clone(&self) -> Box<dyn Controller>;

    /// A sentence a user can act on about how the last run went, for laws that watch
    /// something (the Cartesian schemes: how close to a singularity they came, when, and how
    /// often they damped); `None` for laws with nothing to report.
    fn report(&self) -> Option<String> {
        None
    }

    /// Whether the law reads the tool fields of [`Reference`] (pose, twist, acceleration);
    /// a joint-space law says no, and the simulator then skips their forward kinematics.
    fn reads_tool_reference(&self) -> bool {
        true
    }

    /// Whether the law reads [`Sensed::wrench`]; the simulator then requires a wrench sensor.
    fn reads_wrench(&self) -> bool {
        false
    }
}
