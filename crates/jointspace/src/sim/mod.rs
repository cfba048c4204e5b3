//! Simulation: numerical integration of the equations of motion (Craig §6.13) and the closed
//! loop of a plant, its drives and sensors, and a controller (Craig ch. 9–10).
//!
//! | what | item | file |
//! |---|---|---|
//! | fixed-step RK4 and Euler | [`integrator::Rk4`], [`integrator::euler_step`] | `integrator.rs` |
//! | what a run is asked: steps, rates, start, sensors, disturbances, limits, contacts, force command | [`SimOptions`], [`ReferenceSource`], [`Disturbance`], [`WrenchProfile`] | `options.rs` |
//! | one closed-loop run; many in parallel | [`simulate`], [`simulate_batch`] | `simulate.rs` |
//! | planes the arm presses on: unilateral spring-damper, friction | [`Plane`], [`ContactPoint`] | `contact.rs` |
//! | what a run returns | [`SimLog`] | `log.rs` |

pub mod contact;
pub mod integrator;
pub mod log;
pub mod options;
pub(crate) mod reference;
pub mod simulate;

pub use contact::{ContactPoint, Plane};
pub use log::SimLog;
pub use options::{Disturbance, DisturbanceKind, Integrator, ReferenceSource, SimOptions, WrenchProfile};
pub use simulate::{SimCase, simulate, simulate_batch};
