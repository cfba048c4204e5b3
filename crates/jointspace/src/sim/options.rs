//! What a closed-loop run is asked to do: its reference, rates, start, sensors, disturbances
//! and limits.

use nalgebra::{DVector, Vector6};

use super::contact::{ContactPoint, Plane};
use crate::drives::{Sensor, WrenchSensor};
use crate::error::{Error, Result};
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

/// The commanded wrench F_d(t) the tool is to exert on the environment (N, N·m, world axes,
/// moment about the tool origin): linear between knots, held before the first and after the
/// last; the default is zero (pure motion).
///
/// ```
/// use jointspace::sim::WrenchProfile;
/// use nalgebra::Vector6;
/// let press = Vector6::new(0.0, 0.0, -10.0, 0.0, 0.0, 0.0);
/// let ramp = WrenchProfile::piecewise_linear(vec![0.0, 0.5], vec![Vector6::zeros(), press]).unwrap();
/// let (f, rate) = ramp.at(0.25);
/// assert!((f.z + 5.0).abs() < 1e-12 && (rate.z + 20.0).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, PartialEq, Default)]
pub struct WrenchProfile {
    times: Vec<f64>,
    values: Vec<Vector6<f64>>,
}

impl WrenchProfile {
    /// The same wrench at all times.
    pub fn constant(value: Vector6<f64>) -> WrenchProfile {
        WrenchProfile {
            times: vec![0.0],
            values: vec![value],
        }
    }

    /// Knots (tᵢ, Fᵢ): times strictly increasing and finite, as many wrenches as times (≥ 1).
    pub fn piecewise_linear(times: Vec<f64>, values: Vec<Vector6<f64>>) -> Result<WrenchProfile> {
        if times.is_empty() || times.len() != values.len() {
            return Err(Error::invalid_argument(
                "wrench_reference",
                format!(
                    "needs as many wrenches as times, at least one; got {} times and {} wrenches",
                    times.len(),
                    values.len()
                ),
            ));
        }
        crate::error::check_finite("wrench_reference times", &times)?;
        for v in &values {
            crate::error::check_finite("wrench_reference wrenches", v.as_slice())?;
        }
        if let Some(k) = times.windows(2).position(|w| w[1] <= w[0]) {
            return Err(Error::invalid_argument(
                "wrench_reference",
                format!(
                    "times must increase strictly; time {} ({} s) is not after time {} ({} s)",
                    k + 2,
                    times[k + 1],
                    k + 1,
                    times[k]
                ),
            ));
        }
        Ok(WrenchProfile { times, values })
    }

    /// (F_d, Ḟ_d) at time `t` (s).
    pub fn at(&self, t: f64) -> (Vector6<f64>, Vector6<f64>) {
        let (times, values) = (&self.times, &self.values);
        match times.len() {
            0 => (Vector6::zeros(), Vector6::zeros()),
            _ if t <= times[0] => (values[0], Vector6::zeros()),
            len if t >= times[len - 1] => (values[len - 1], Vector6::zeros()),
            _ => {
                let k = times.partition_point(|&ti| ti <= t) - 1;
                let span = times[k + 1] - times[k];
                let rate = (values[k + 1] - values[k]) / span;
                (values[k] + rate * (t - times[k]), rate)
            }
        }
    }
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
    /// The surfaces the arm can touch (none: free space).
    pub surfaces: Vec<Plane>,
    /// The points on the arm checked against every surface (default: the tool point).
    pub contact_points: Vec<ContactPoint>,
    /// The tool's force/torque sensor, which controllers that read a wrench need.
    pub wrench_sensor: Option<WrenchSensor>,
    /// The commanded wrench F_d(t), handed to the controller in [`crate::control::Reference`].
    pub wrench_reference: WrenchProfile,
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
            surfaces: Vec::new(),
            contact_points: vec![ContactPoint::Tool],
            wrench_sensor: None,
            wrench_reference: WrenchProfile::default(),
        }
    }
}
