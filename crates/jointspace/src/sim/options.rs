//! What a closed-loop run is asked to do: its reference, rates, start, sensors, disturbances
//! and limits.

use nalgebra::{DVector, Vector6};

use crate::drives::Sensor;
use crate::ik::IkOptions;
use crate::trajectory::{CartesianPath, JointTrajectory};

/// What the controller follows.
// A run holds one reference, so the Cartesian variant's size costs nothing; boxing it would
// make every caller write `Box::new(path)`.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone)]
pub enum ReferenceSource {
    /// A constant joint setpoint q_d (rad or m, length n), at rest.
    Setpoint(DVector<f64>),
    /// A joint trajectory, held at its end value after its end.
    Joint(JointTrajectory),
    /// A Cartesian path of the tool; the joint reference comes from inverse kinematics,
    /// warm-started from the previous sample (the first from `SimOptions::q0`).
    Cartesian(CartesianPath),
}

/// The integration scheme of the plant.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Integrator {
    /// Classical fourth-order Runge–Kutta (the default).
    #[default]
    Rk4,
    /// q̇ ← q̇ + h q̈, then q ← q + h q̇ (symplectic Euler).
    SemiImplicitEuler,
}

/// How a disturbance varies in time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DisturbanceKind {
    /// Always on.
    Constant,
    /// Off before `start` (s), on after.
    Step {
        /// Switch-on time, s.
        start: f64,
    },
    /// Gaussian white noise with the given standard deviation per component, held over each
    /// plant step (seeded by `SimOptions::seed`).
    Noise,
}

/// An external load on the plant: joint torques (length n) or a tool wrench [f; n] (N, N·m,
/// world axes at the tool origin, exerted by the environment on the tool). The simulator hands
/// the wrench to the dynamics as −[ᵀRᵀ f; ᵀRᵀ n], the wrench the tool exerts on the environment
/// in tool axes (ᵀR = ⁰R_tool), as [`crate::dynamics::DynamicsOptions::wrench`] defines it.
#[derive(Debug, Clone, PartialEq)]
pub enum Disturbance {
    /// Torques added to the joints, N·m or N, length n (the course's f_dist).
    JointTorque {
        /// Magnitude (for noise: standard deviation) per joint.
        value: DVector<f64>,
        /// How it varies in time.
        kind: DisturbanceKind,
    },
    /// A wrench on the tool.
    ToolWrench {
        /// Magnitude (for noise: standard deviation) per component.
        value: Vector6<f64>,
        /// How it varies in time.
        kind: DisturbanceKind,
    },
}

/// Everything about a run besides the plant, the controller and the reference.
#[derive(Debug, Clone, PartialEq)]
pub struct SimOptions {
    /// Final time, s (> 0); the run ends at the first multiple of `dt` at or after it.
    pub tf: f64,
    /// Plant step, s (> 0).
    pub dt: f64,
    /// `None`: the controller is continuous, evaluated at every integrator stage. `Some(T)`:
    /// digital, run every T seconds (a multiple of `dt`), its torque held in between
    /// (zero-order hold) and the sensors sampled then.
    pub control_dt: Option<f64>,
    /// The plant's integration scheme.
    pub integrator: Integrator,
    /// Initial joint positions, length n; `None`: the reference's start.
    pub q0: Option<DVector<f64>>,
    /// Initial joint velocities, length n; `None`: zero.
    pub qd0: Option<DVector<f64>>,
    /// One sensor per joint (`None`: the exact state); empty means exact everywhere.
    pub sensors: Vec<Option<Sensor>>,
    /// Sensor delay, s (a whole number of control periods; 0 for none; digital control only).
    pub sensor_delay: f64,
    /// External loads.
    pub disturbances: Vec<Disturbance>,
    /// Clamp |τ| to each joint's effort limit.
    pub limit_torque: bool,
    /// Clamp |q̇| to each joint's velocity limit after every step.
    pub limit_velocity: bool,
    /// Log every k-th plant step (1: every step); the last step is always logged.
    pub log_every: usize,
    /// Seed of every random source (noise, sensor noise): the same seed gives the same run.
    pub seed: u64,
    /// The inverse kinematics of a Cartesian reference: its solver options (default: the
    /// closed form when the model has one, else damped least squares; no random restarts, so
    /// the branch of the previous sample is kept) and, in `mask`, the task rows that q̇_d and
    /// q̈_d are solved on (set `[true, true, false, false, false, false]` for a planar arm's
    /// x, y).
    pub ik: IkOptions,
}

impl Default for SimOptions {
    fn default() -> Self {
        SimOptions {
            tf: 1.0,
            dt: 1e-3,
            control_dt: None,
            integrator: Integrator::Rk4,
            q0: None,
            qd0: None,
            sensors: Vec::new(),
            sensor_delay: 0.0,
            disturbances: Vec::new(),
            limit_torque: false,
            limit_velocity: false,
            log_every: 1,
            seed: 0,
            ik: IkOptions {
                max_restarts: 0,
                ..IkOptions::default()
            },
        }
    }
}
