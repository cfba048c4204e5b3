//! Trajectory generation (Craig ch. 7).
//!
//! | method | function | continuity at knots |
//! |---|---|---|
//! | cubic, rest-to-rest or given end velocities (eq. 7.3–7.11) | [`cubic`] | — |
//! | quintic with end velocities and accelerations (eq. 7.18–7.19) | [`quintic`] | — |
//! | cubics through via points: given / heuristic velocities, spline | [`via`], [`cubic_via`] | q, q̇ (q̈ for the spline) |
//! | LSPB, one segment: acceleration, velocity or limits (eq. 7.20–7.23) | [`lspb`], [`lspb_velocity`], [`lspb_min_time`] | q, q̇ |
//! | LSPB through via points (eq. 7.24–7.32), near or through (pseudo) the vias | [`lspb_via`], [`lspb_via_pseudo`] | q, q̇ |
//! | limit checks: which joint, when | [`check_limits`] | |
//! | Cartesian straight lines, via poses (§7.5–7.7) and circles | [`CartesianPath`], [`cartesian_to_joint`] | |
//!
//! Joint-space methods return a [`JointTrajectory`] (every joint synchronised to one
//! duration) that samples at any times to a [`Samples`] of q, q̇, q̈ and jerk.

pub mod cartesian;
pub mod limits;
pub mod lspb;
pub mod piecewise;
pub mod polynomial;
pub mod sample;
pub mod via;

pub use cartesian::{
    CartesianPath, CartesianPathOptions, CartesianState, JointPath, Orientation, PathProblem, ProblemKind,
    TimeScaling, cartesian_to_joint,
};
pub use limits::{LimitViolation, Quantity, check_limits};
pub use lspb::{BlendSync, lspb, lspb_blend_time, lspb_min_time, lspb_velocity, lspb_via, lspb_via_pseudo};
pub use piecewise::{JointTrajectory, Method, Piecewise};
pub use polynomial::{cubic, cubic_coefficients, quintic, quintic_coefficients};
pub use sample::Samples;
pub use via::{ViaMethod, cubic_via, heuristic_velocities, spline_velocities, via};
