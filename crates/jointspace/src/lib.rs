//! # jointspace
//!
//! Serial robot manipulators after Craig, *Introduction to Robotics: Mechanics and Control*.
//! A [`Model`] is constant; every algorithm family writes into a workspace made from it and
//! returns what it computed: `forward_kinematics(&model, &mut data, q)` with a [`Data`] (the
//! kinematic buffers), `inverse_dynamics(&model, &mut ws, q, qd, qdd, &options)` with a
//! [`dynamics::DynamicsWorkspace`], `solver.solve(&model, &mut work, …)` with an
//! [`ik::IkSolver`] (the model's IK facts, built once) and an [`ik::IkWorkspace`].
//!
//! | topic | module | course |
//! |---|---|---|
//! | rotations, angle sets, axis-angle, quaternions, transforms, inertia | [`spatial`] | ch. 2, 6 |
//! | joints, links, DH tables, the zoo | [`model`] | ch. 3 |
//! | forward kinematics, Jacobians, velocity propagation | [`kinematics`] | ch. 3, 5 |
//! | inverse kinematics: closed forms, numeric solvers, limits, paths | [`ik`] | ch. 4 |
//! | static forces | [`statics`] | ch. 5 |
//! | dynamics: Newton–Euler, M, V, G, C, forward and Cartesian dynamics, energies | [`dynamics`] | ch. 6 |
//! | control laws: PD, PID, computed torque, Cartesian schemes | [`control`] | ch. 9, 10 |
//! | DC motors, gears, sensors | [`drives`] | ch. 9, 10 |
//! | numerical integration, closed-loop simulation | [`sim`] | ch. 6, 9, 10 |
//! | manipulability, singularities | [`analysis`] | ch. 5, 8 |
//! | trajectories: cubic, quintic, via points, LSPB, Cartesian paths | [`trajectory`] | ch. 7 |
//! | batches over many configurations | [`batch`] | — |
//!
//! ```
//! use jointspace::{model::zoo, Data, kinematics::forward_kinematics};
//! let puma = zoo::puma560().unwrap();
//! let mut data = Data::new(&puma);
//! forward_kinematics(&puma, &mut data, &[0.0; 6]).unwrap();
//! println!("{}", data.tool_pose.to_homogeneous());
//! ```

pub mod analysis;
pub mod batch;
pub mod control;
pub mod data;
pub mod drives;
pub mod dynamics;
pub mod error;
pub mod ik;
pub mod kinematics;
pub mod model;
pub mod sim;
pub mod spatial;
pub mod statics;
pub mod trajectory;

pub use data::Data;
pub use error::{Error, Result};
pub use model::Model;
pub use nalgebra;
