//! Manipulator dynamics (Craig ch. 6): τ = M(q) q̈ + V(q, q̇) + G(q) + F(q̇).
//!
//! | what | function | file |
//! |---|---|---|
//! | τ by recursive Newton–Euler, per-link accelerations and forces | [`inverse_dynamics`], [`rnea`], [`link_dynamics`] | `rnea.rs` |
//! | τ holding a tool wrench against gravity | [`static_torques`] | `rnea.rs` |
//! | M(q) by the composite-rigid-body algorithm | [`mass_matrix`] | `crba.rs` |
//! | q̈ by the articulated-body algorithm or Cholesky of M | [`forward_dynamics`] | `aba.rs` |
//! | V(q, q̇), G(q), Coriolis matrix C(q, q̇), the M-B-C-G form | [`velocity_torques`], [`gravity`], [`coriolis_matrix`], [`mbcg`] | `coriolis.rs` |
//! | energies and τ by Euler–Lagrange | [`kinetic_energy`], [`potential_energy`], [`lagrange_torques`] | `lagrange.rs` |
//! | Mₓ, Vₓ, Gₓ in Cartesian space | [`cartesian_dynamics`] | `cartesian.rs` |
//! | friction F(q̇) and rotor inertia of the drives | [`friction`] | `friction.rs` |
//! | the buffers all of these work in | [`DynamicsWorkspace`] | `workspace.rs` |
//!
//! Every function takes the model, a [`DynamicsWorkspace`] made for it and the inputs, and
//! returns what it computed (borrowed from the workspace, valid until the next call); nothing
//! allocates per call and no call depends on an earlier one.
//!
//! # Frames
//!
//! The family works in **joint frames**: joint frame i is the frame joint i moves about (its
//! local z is the axis; [`crate::Data::joint_local`] holds ᵖXᵢ(q)), every per-link quantity is
//! expressed in joint frame i's axes about its origin, and [`crate::Model::inertials`] are
//! stored there. Recursions pass quantities between neighbours with the spatial transforms of
//! [`crate::spatial::Act`] (motion outward by ⁱXₚ, force inward by ᵖXᵢ*).
//!
//! One exception, kept for a measured reason: the articulated-body algorithm ([`aba`]) runs in
//! the world frame (every spatial quantity about the world origin, world axes), as Pinocchio
//! does. There an articulated inertia passes to its parent by a plain sum instead of the
//! 6×6 congruence ᵖXᵢ* Iᵃᵢ ⁱXₚ, which costs more than the forward kinematics the world frame
//! needs. Measured (2026-12, the same ABA in joint frames with Iᵃ moved by `Act`, interleaved
//! A/B, minimum of 500 rounds): 1.78 µs against 1.14 µs on the Puma 560 and 2.11 µs against
//! 1.33 µs on a 7-DoF arm, i.e. the joint-frame version is 56–58 % slower. Its result (q̈)
//! carries no frame.

pub mod aba;
pub mod cartesian;
pub mod coriolis;
pub mod crba;
pub mod friction;
pub mod lagrange;
pub mod rnea;
pub mod workspace;

pub use aba::{ForwardMethod, forward_dynamics};
pub use cartesian::{CartesianDynamics, cartesian_dynamics, cartesian_dynamics_masked};
pub use coriolis::{MbcgTerms, coriolis_matrix, gravity, mbcg, pair_index, velocity_torques};
pub use crba::mass_matrix;
pub use friction::friction;
pub use lagrange::{kinetic_energy, lagrange_torques, potential_energy};
pub use rnea::{NewtonEulerLinks, inverse_dynamics, link_dynamics, rnea, static_torques};
pub use workspace::DynamicsWorkspace;

use nalgebra::{Vector3, Vector6};

use crate::model::{JointKind, Model};
use crate::spatial::Force;

/// What a dynamics call includes besides the rigid bodies.
///
/// The default is the model's gravity, no tool wrench, no friction and no rotor inertia
/// (what Pinocchio computes); RTB's `rne` on a model with motor parameters corresponds to
/// `friction: true, armature: true`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DynamicsOptions {
    /// Gravitational acceleration in the world frame, m/s²; `None` takes [`Model::gravity`].
    /// The base pose rotates it into the base frame.
    pub gravity: Option<Vector3<f64>>,
    /// Wrench [f; n] (N, N·m) the tool exerts on the environment, about the tool origin in
    /// tool-frame axes (Craig's f_{n+1}, n_{n+1}); `None` for none.
    pub wrench: Option<Vector6<f64>>,
    /// Adds the drives' friction F(q̇) (viscous and Coulomb, see [`friction()`]).
    pub friction: bool,
    /// Adds the rotor inertia η² I_m of each drive to M's diagonal.
    pub armature: bool,
}

impl DynamicsOptions {
    /// Options with gravity `g` (world frame, m/s²) and everything else default.
    pub fn with_gravity(g: Vector3<f64>) -> Self {
        DynamicsOptions {
            gravity: Some(g),
            ..DynamicsOptions::default()
        }
    }

    /// Gravity in the base frame {0}: ⁰g = ʷR₀ᵀ ʷg.
    pub(crate) fn base_gravity(&self, model: &Model) -> Vector3<f64> {
        model.base().rotation.inverse() * self.gravity.unwrap_or(*model.gravity())
    }

    /// The tool wrench as a [`Force`] (tool frame).
    pub(crate) fn tool_wrench(&self) -> Option<Force> {
        self.wrench.as_ref().map(Force::from_vector)
    }

    /// Checks the optional gravity and wrench for finiteness.
    pub(crate) fn check(&self) -> crate::error::Result<()> {
        if let Some(g) = &self.gravity {
            crate::error::check_finite("gravity", g.as_slice())?;
        }
        if let Some(w) = &self.wrench {
            crate::error::check_finite("wrench", w.as_slice())?;
        }
        Ok(())
    }
}

/// Sᵢᵀ f: the component of a joint-frame force along joint i's motion subspace, S = [0; ẑ]
/// (revolute: the moment about the axis) or S = [ẑ; 0] (prismatic: the force along it).
#[inline]
pub(crate) fn along_axis(kind: JointKind, f: &Force) -> f64 {
    match kind {
        JointKind::Revolute => f.angular.z,
        JointKind::Prismatic => f.linear.z,
    }
}

/// "joint 3 'elbow'": joint index `i` (0-based) as messages name it, 1-based with its name.
pub(crate) fn joint_label(model: &Model, i: usize) -> String {
    match model.joints().get(i) {
        Some(joint) => format!("joint {} '{}'", i + 1, joint.name),
        None => format!("joint {}", i + 1),
    }
}
