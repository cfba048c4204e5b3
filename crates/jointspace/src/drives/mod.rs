//! Actuators and sensors (Craig §9.9 torque control and effective inertia, §10.x sensors):
//! the DC motor's armature circuit and current loop, gearing, and the sensors a controller
//! reads through (encoder, potentiometer, tachometer, a wrench sensor), sampled and held.
//!
//! | what | item | file |
//! |---|---|---|
//! | L di/dt + r i = v − k_e θ̇_m, τ_m = k_m i; current loop; saturation | [`crate::model::DcMotor`] | `motor.rs` |
//! | τ = η τ_m, θ̇ = θ̇_m / η; effective inertia and damping | [`Gear`] | `gear.rs` |
//! | encoder, potentiometer, tachometer; zero-order hold with delay; seeded noise | [`Sensor`], [`SampleHold`], [`Gaussian`] | `sensor.rs` |
//! | six-axis force/torque sensor: noise and a first-order filter | [`WrenchSensor`] | `wrench_sensor.rs` |

pub mod gear;
pub mod motor;
pub mod sensor;
pub mod wrench_sensor;

pub use gear::Gear;
pub use sensor::{EncoderSide, Gaussian, SampleHold, Sensor};
pub use wrench_sensor::WrenchSensor;
