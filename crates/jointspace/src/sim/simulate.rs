//! The closed loop of a plant, its drives and sensors, and a controller (Craig ch. 9–10,
//! Fig. 9.1 and 10.5), integrated with a fixed step.
//!
//! # The loop
//!
//! State x = [q, q̇, z, i, y]: joint positions and velocities, the controller's state z
//! ([`Controller::state_len`]), the motor currents (one slot per joint, used by joints
//! whose [`crate::model::Drive::motor`] has an inductance) and, with continuous control and a
//! filtered wrench sensor, the filter's output y (6).
//!
//! 0. **Contacts.** At every evaluation of ẋ (and at each control instant) each contact point
//!    ([`SimOptions::contact_points`]) is placed by forward kinematics and pressed on by every
//!    surface it is behind ([`crate::sim::Plane::force`]); the forces enter the plant as
//!    τ_c = Σ Jₚᵀ f, and the tool point's forces give the wrench u the tool exerts on the
//!    environment.
//! 1. **Sensing.** Each joint's [`crate::drives::Sensor`] (none: the exact state) gives q, and a
//!    tachometer q̇; a position-only joint's velocity is the backward difference of its sensed q
//!    over the control period (digital) or exact (continuous). The
//!    [`crate::drives::WrenchSensor`] reads u minus the tool-wrench disturbance, plus noise,
//!    through its low-pass filter (starting at rest, y = 0): digital, y(t_k) is the filter's
//!    exact step from t_k − T with the input sampled then held; continuous,
//!    ẏ = 2π f_c (u + noise − y) integrated with the plant (noise drawn at every stage, like
//!    the joint sensors'), or u + noise without a filter.
//! 2. **Control.** `control_dt = None` (continuous): the controller runs at every integrator
//!    stage on the sensed state (no hold), and ż is integrated with the plant — the
//!    course's analysis. `control_dt = Some(T)` (digital): at t = kT the sensors are sampled,
//!    delayed by `sensor_delay` (a [`SampleHold`]), the controller runs once, z advances by
//!    T ż (a forward-Euler discrete integrator) and τ is held over the period (zero-order hold).
//! 3. **Drives.** τ is clamped to the effort limits (`limit_torque`). A joint without a motor
//!    applies it directly; a motor-driven joint asks its current loop for
//!    i_des = τ / (η k_m) (±i_max) and applies η k_m i, the current the circuit carries under
//!    v = r i_des + k_e θ̇_m + K (i_des − i) (±v_max): with L_a = 0 the current is algebraic at
//!    every stage; with L_a > 0 it is advanced once per plant step by the exact solution of the
//!    circuit with v and θ̇_m held (stable when L_a / r_a ≪ dt), and that new current drives the
//!    mechanics over the step (a first-order splitting of the electrical and mechanical parts).
//! 4. **Plant.** q̈ = [`forward_dynamics`](crate::dynamics::forward_dynamics) (ABA) with friction and armature on (the drives' own
//!    when the model came from [`Model::with_drives`]), τ + the joint disturbances + τ_c, and a
//!    tool wrench disturbance converted to [`DynamicsOptions::wrench`]'s convention.
//! 5. **Integration.** RK4 or semi-implicit Euler; disturbances are drawn at the start of each
//!    plant step and held over it; |q̇| is clamped to the velocity limits after each step
//!    (`limit_velocity`).
//!
//! The log's q̈, τ, currents and voltages at a sample come from one more evaluation of ẋ at
//! that state (continuous control with inductive motors evaluates it at every step's start,
//! to set the currents' loop). A non-finite q, q̇, τ or q̈ stops the run with an error that gives the time and advises a
//! smaller dt or lower gains. Nothing allocates per step: every buffer, the log included, is
//! sized when the run starts.

use std::sync::Arc;

use nalgebra::Vector6;
use rayon::prelude::*;

use super::contact::ArmContacts;
use super::integrator::Rk4;
use super::log::SimLog;
use super::options::{Disturbance, DisturbanceKind, Integrator, ReferenceSource, SimOptions};
use super::reference::ReferenceEval;
use crate::control::{Controller, Sensed};
use crate::data::Data;
use crate::drives::{Gaussian, SampleHold};
use crate::dynamics::aba::forward_dynamics_checked_state;
use crate::dynamics::{DynamicsOptions, DynamicsWorkspace, ForwardMethod, kinetic_energy, potential_energy};
use crate::error::{Error, Result, check_vector, joint_label};
use crate::kinematics::forward_kinematics;
use crate::model::Model;

/// Largest number of logged values (all fields, all rows) a run may ask for; a longer run
/// must log less often (`log_every`).
const MAX_LOG_VALUES: usize = 400_000_000;

/// One run of a batch: a plant, a controller of its own, a reference and options.
pub struct SimCase {
    /// The plant (shared between cases without copying).
    pub plant: Arc<Model>,
    /// The controller (each case owns one; [`Controller::boxed_clone`] makes more).
    pub controller: Box<dyn Controller>,
    /// What the controller follows.
    pub reference: ReferenceSource,
    /// Rates, start, sensors, disturbances, limits.
    pub options: SimOptions,
}

/// Simulates `plant` under `controller` following `reference` with `options`, and returns
/// the log (rows at t = 0, every `log_every`-th step and the last).
///
/// Errors: options out of range (dt, tf, control_dt not a multiple of dt, sensor delay not
/// a multiple of the control period, sizes of q0, qd0, sensors and disturbances), a
/// controller that does not fit the plant ([`Controller::check`]), a motor with bad
/// parameters, a Cartesian path the IK does not reach, and divergence (a non-finite state,
/// torque or q̈, with its time).
///
/// ```
/// use jointspace::control::{Controller, Reference, Sensed};
/// use jointspace::sim::{simulate, ReferenceSource, SimOptions};
/// use jointspace::{Model, Result, model::zoo};
/// // A PD law τ = kp e − kv q̇ on a planar arm in the horizontal plane (no gravity torque).
/// #[derive(Clone)]
/// struct Pd;
/// impl Controller for Pd {
///     fn name(&self) -> &'static str { "pd" }
///     fn check(&self, _: &Model) -> Result<()> { Ok(()) }
///     fn torque(&mut self, _t: f64, sensed: &Sensed<'_>, r: &Reference, _z: &[f64],
///               tau: &mut [f64], _zdot: &mut [f64]) -> Result<()> {
///         let (q, qd) = (sensed.q, sensed.qd);
///         for j in 0..q.len() { tau[j] = 100.0 * (r.q[j] - q[j]) - 20.0 * qd[j]; }
///         Ok(())
///     }
///     fn boxed_clone(&self) -> Box<dyn Controller> { Box::new(self.clone()) }
/// }
/// let arm = zoo::planar_2r(1.0, 1.0).unwrap();
/// let goal = nalgebra::DVector::from_vec(vec![0.5, -0.5]);
/// let options = SimOptions { tf: 5.0, q0: Some(nalgebra::DVector::zeros(2)), ..SimOptions::default() };
/// let log = simulate(&arm, &mut Pd, &ReferenceSource::Setpoint(goal), &options).unwrap();
/// let last = log.row(&log.error, log.len() - 1);
/// assert!(last.iter().all(|e| e.abs() < 1e-3));
/// ```
pub fn simulate(
    plant: &Model,
    controller: &mut dyn Controller,
    reference: &ReferenceSource,
    options: &SimOptions,
) -> Result<SimLog> {
    let plan = Plan::new(plant, controller, options)?;
    let mut run = Loop::new(plant, controller, reference, options, plan)?;
    run.execute()
}

/// Runs every case, in parallel over rayon's threads (like `mujoco.rollout`); result k is
/// case k's log or error, exactly what [`simulate`] gives for it alone.
pub fn simulate_batch(cases: Vec<SimCase>) -> Vec<Result<SimLog>> {
    cases
        .into_par_iter()
        .map(|mut case| {
            simulate(
                &case.plant,
                case.controller.as_mut(),
                &case.reference,
                &case.options,
            )
        })
        .collect()
}

/// The checked sizes and rates of a run.
#[derive(Debug, Clone, Copy)]
struct Plan {
    n: usize,
    nz: usize,
    steps: usize,
    dt: f64,
    /// Plant steps per control period (digital), `None` for continuous control.
    control_every: Option<usize>,
    /// Sensor delay in control periods.
    delay: usize,
    log_every: usize,
    rows: usize,
    /// Whether sensors are read at every evaluation (continuous control with joint or wrench
    /// sensors), so that two evaluations at one state differ by their noise.
    continuous_sensors: bool,
    /// Whether the wrench sensor's filter output y is part of the state (continuous control
    /// with a filtered sensor): its 6 slots follow the currents.
    wrench_filter: bool,
}

impl Plan {
    /// Length of the state x = [q, q̇, z, i, y].
    fn state_len(&self) -> usize {
        3 * self.n + self.nz + if self.wrench_filter { 6 } else { 0 }
    }

    /// Where the wrench filter's y lies in x (empty without it).
    fn filter_slots(&self) -> std::ops::Range<usize> {
        let start = 3 * self.n + self.nz;
        start..self.state_len()
    }

    fn new(plant: &Model, controller: &dyn Controller, options: &SimOptions) -> Result<Plan> {
        let n = plant.dof();
        controller.check(plant)?;
        let nz = controller.state_len();
        let (tf, dt) = (options.tf, options.dt);
        if !(dt.is_finite() && dt > 0.0) {
            return Err(Error::invalid_argument(
                "dt",
                format!("plant step {dt} s must be finite and > 0"),
            ));
        }
        if !(tf.is_finite() && tf > 0.0) {
            return Err(Error::invalid_argument(
                "tf",
                format!("final time {tf} s must be finite and > 0"),
            ));
        }
        let ratio = tf / dt;
        if ratio > 1e12 {
            return Err(Error::invalid_argument(
                "dt",
                format!("tf / dt = {ratio:.3e} steps is too many; raise dt or shorten tf"),
            ));
        }
        let steps = ((ratio - 1e-9).ceil() as usize).max(1);
        let control_every = match options.control_dt {
            None => None,
            Some(period) => Some(whole_multiple("control_dt", period, dt, "the plant step dt")?),
        };
        let delay_s = options.sensor_delay;
        if !(delay_s.is_finite() && delay_s >= 0.0) {
            return Err(Error::invalid_argument(
                "sensor_delay",
                format!("{delay_s} s must be finite and ≥ 0"),
            ));
        }
        let delay = match (options.control_dt, delay_s > 0.0) {
            (_, false) => 0,
            (None, true) => {
                return Err(Error::invalid_argument(
                    "sensor_delay",
                    "a sensor delay needs a digital controller: set control_dt (the delay is a whole number of its periods)",
                ));
            }
            (Some(period), true) => {
                whole_multiple("sensor_delay", delay_s, period, "the control period control_dt")?
            }
        };
        if options.log_every == 0 {
            return Err(Error::invalid_argument(
                "log_every",
                "must be ≥ 1 (1 logs every step)",
            ));
        }
        let rows = steps / options.log_every + 2;
        let points = options.contact_points.len();
        let width = 1 + 10 * n + 16 + 1 + nz + 4 * points + 12;
        if rows.saturating_mul(width) > MAX_LOG_VALUES {
            return Err(Error::invalid_argument(
                "log_every",
                format!(
                    "the log would hold {rows} rows of {width} values; raise log_every to at least {}",
                    steps.saturating_mul(width) / MAX_LOG_VALUES + 1
                ),
            ));
        }
        if let Some(q0) = &options.q0 {
            check_vector("q0", q0.as_slice(), n)?;
        }
        if let Some(qd0) = &options.qd0 {
            check_vector("qd0", qd0.as_slice(), n)?;
        }
        check_sensors(plant, options)?;
        check_contacts(plant, controller, options)?;
        check_disturbances(n, options)?;
        for (i, joint) in plant.joints().iter().enumerate() {
            if let Some(motor) = &joint.drive.motor {
                motor.check(&format!("{} motor", joint_label(i, &joint.name)))?;
                if !(joint.drive.gear_ratio.is_finite() && joint.drive.gear_ratio != 0.0) {
                    return Err(Error::invalid_model(format!(
                        "{}: a motor-driven joint needs a finite, non-zero gear ratio (got {})",
                        joint_label(i, &joint.name),
                        joint.drive.gear_ratio
                    )));
                }
            }
        }
        Ok(Plan {
            n,
            nz,
            steps,
            dt,
            control_every,
            delay,
            log_every: options.log_every,
            rows,
            continuous_sensors: control_every.is_none()
                && (options.sensors.iter().any(Option::is_some) || options.wrench_sensor.is_some()),
            wrench_filter: control_every.is_none()
                && options.wrench_sensor.is_some_and(|s| s.cutoff_hz.is_some()),
        })
    }
}

/// `value / unit` as a whole number ≥ 1 (or ≥ 0 for a delay), or an error naming both.
fn whole_multiple(name: &str, value: f64, unit: f64, unit_name: &str) -> Result<usize> {
    let ratio = value / unit;
    let k = ratio.round();
    let minimum = if name == "sensor_delay" { 0.0 } else { 1.0 };
    if !(value.is_finite() && value > 0.0 && k >= minimum && (ratio - k).abs() <= 1e-6 * ratio.max(1.0)) {
        return Err(Error::invalid_argument(
            name,
            format!(
                "{value} s must be a positive whole multiple of {unit_name} ({unit} s); it is {ratio} times it"
            ),
        ));
    }
    Ok(k as usize)
}

fn check_sensors(plant: &Model, options: &SimOptions) -> Result<()> {
    let n = plant.dof();
    if !options.sensors.is_empty() && options.sensors.len() != n {
        return Err(Error::invalid_argument(
            "sensors",
            format!(
                "has {} entries; give one per joint ({n}, None for the exact state) or none",
                options.sensors.len()
            ),
        ));
    }
    for (i, sensor) in options.sensors.iter().enumerate() {
        if let Some(s) = sensor {
            s.check(&joint_label(i, &plant.joints()[i].name))?;
        }
    }
    Ok(())
}

fn check_contacts(plant: &Model, controller: &dyn Controller, options: &SimOptions) -> Result<()> {
    for (k, surface) in options.surfaces.iter().enumerate() {
        surface.check(&format!("surfaces[{k}]"))?;
    }
    for point in &options.contact_points {
        point.check(plant)?;
    }
    if let Some(sensor) = &options.wrench_sensor {
        sensor.check()?;
    }
    if controller.reads_wrench() && options.wrench_sensor.is_none() {
        return Err(Error::invalid_argument(
            "wrench_sensor",
            format!(
                "the {} controller reads the tool wrench; give the run a wrench sensor",
                controller.name()
            ),
        ));
    }
    Ok(())
}

fn check_disturbances(n: usize, options: &SimOptions) -> Result<()> {
    for (k, d) in options.disturbances.iter().enumerate() {
        let name = format!("disturbances[{k}]");
        let (values, kind): (&[f64], _) = match d {
            Disturbance::JointTorque { value, kind } => {
                check_vector(&name, value.as_slice(), n)?;
                (value.as_slice(), kind)
            }
            Disturbance::ToolWrench { value, kind } => {
                check_vector(&name, value.as_slice(), 6)?;
                (value.as_slice(), kind)
            }
        };
        match kind {
            DisturbanceKind::Step { start } if !start.is_finite() => {
                return Err(Error::invalid_argument(
                    &name,
                    format!("step start {start} s must be finite"),
                ));
            }
            DisturbanceKind::Noise if values.iter().any(|&v| v < 0.0) => {
                return Err(Error::invalid_argument(
                    &name,
                    "a noise disturbance's values are standard deviations and must be ≥ 0",
                ));
            }
            _ => {}
        }
    }
    Ok(())
}

/// The first time each saturation happened, for the log's notes.
#[derive(Debug, Clone)]
struct Saturations {
    torque: Vec<Option<f64>>,
    current: Vec<Option<f64>>,
    voltage: Vec<Option<f64>>,
    velocity: Vec<Option<f64>>,
}

impl Saturations {
    fn new(n: usize) -> Self {
        Saturations {
            torque: vec![None; n],
            current: vec![None; n],
            voltage: vec![None; n],
            velocity: vec![None; n],
        }
    }

    fn notes(&self, plant: &Model) -> Vec<String> {
        let mut notes = Vec::new();
        let kinds = [
            (&self.torque, "torque clamped to its effort limit"),
            (&self.current, "motor current command clamped at i_max"),
            (&self.voltage, "motor voltage saturated at v_max"),
            (&self.velocity, "velocity clamped to its limit"),
        ];
        for (firsts, what) in kinds {
            for (i, first) in firsts.iter().enumerate() {
                if let Some(t) = first {
                    notes.push(format!(
                        "{}: {what}, first at t = {t:.6} s",
                        joint_label(i, &plant.joints()[i].name)
                    ));
                }
            }
        }
        notes
    }
}

/// Marks `slot` with time `t` if it has none yet.
#[inline]
fn mark(slot: &mut Option<f64>, t: f64) {
    if slot.is_none() {
        *slot = Some(t);
    }
}

/// Everything one run works in, sized once.
struct Loop<'a> {
    plant: &'a Model,
    controller: &'a mut dyn Controller,
    source: &'a ReferenceSource,
    options: &'a SimOptions,
    plan: Plan,
    reference: ReferenceEval,
    ws: DynamicsWorkspace,
    data: Data,
    /// Sensed q and q̇ the controller reads, length n each.
    q_s: Vec<f64>,
    qd_s: Vec<f64>,
    /// The controller's torque (held between control instants when digital) and ż.
    tau_cmd: Vec<f64>,
    zdot: Vec<f64>,
    /// What the drives apply, the total with disturbances, and q̈, length n.
    tau_applied: Vec<f64>,
    tau_total: Vec<f64>,
    qdd: Vec<f64>,
    /// Motor currents and voltages at the last evaluation, length n.
    current: Vec<f64>,
    voltage: Vec<f64>,
    /// Joint disturbance torques and the tool wrench (world axes, on the tool) of this step.
    joint_disturbance: Vec<f64>,
    tool_wrench: Option<Vector6<f64>>,
    /// The contacts at the last evaluation, and their joint torques Jₚᵀ f (length n).
    contacts: ArmContacts,
    contact_tau: Vec<f64>,
    /// The wrench sensor's reading the controller sees (`None` without a sensor), and its
    /// true input at the last digital control instant (zero before the run).
    wrench_s: Option<Vector6<f64>>,
    wrench_input: Vector6<f64>,
    /// Digital sensing: the hold with delay over [q_s, q̇_s] (2n), the sample being pushed and
    /// the previous sensed q for backward differences.
    hold: SampleHold,
    sample: Vec<f64>,
    previous_q: Vec<f64>,
    sampled_once: bool,
    /// Noise of the sensors and of the disturbances, separate streams of one seed.
    sensor_noise: Gaussian,
    disturbance_noise: Gaussian,
    /// Any joint with an inductive motor (its current advanced per step).
    inductive: bool,
    saturations: Saturations,
}

impl<'a> Loop<'a> {
    fn new(
        plant: &'a Model,
        controller: &'a mut dyn Controller,
        source: &'a ReferenceSource,
        options: &'a SimOptions,
        plan: Plan,
    ) -> Result<Loop<'a>> {
        let n = plan.n;
        let seed_q: Vec<f64> = options
            .q0
            .as_ref()
            .map_or_else(|| vec![0.0; n], |q| q.as_slice().to_vec());
        let reference =
            ReferenceEval::new(plant, source, &seed_q, options, controller.reads_tool_reference())?;
        let inductive = plant
            .joints()
            .iter()
            .any(|j| j.drive.motor.is_some_and(|m| m.la > 0.0));
        Ok(Loop {
            plant,
            controller,
            source,
            options,
            plan,
            reference,
            ws: DynamicsWorkspace::new(plant),
            data: Data::new(plant),
            q_s: vec![0.0; n],
            qd_s: vec![0.0; n],
            tau_cmd: vec![0.0; n],
            zdot: vec![0.0; plan.nz],
            tau_applied: vec![0.0; n],
            tau_total: vec![0.0; n],
            qdd: vec![0.0; n],
            current: vec![0.0; n],
            voltage: vec![0.0; n],
            joint_disturbance: vec![0.0; n],
            tool_wrench: None,
            contacts: ArmContacts::new(options.contact_points.len()),
            contact_tau: vec![0.0; n],
            wrench_s: options.wrench_sensor.map(|_| Vector6::zeros()),
            wrench_input: Vector6::zeros(),
            hold: SampleHold::new(2 * n, plan.delay),
            sample: vec![0.0; 2 * n],
            previous_q: vec![0.0; n],
            sampled_once: false,
            sensor_noise: Gaussian::new(options.seed),
            disturbance_noise: Gaussian::new(options.seed ^ 0xD1B5_4A32_D192_ED03),
            inductive,
            saturations: Saturations::new(n),
        })
    }

    /// The initial state [q0, q̇0, 0, 0, 0].
    fn initial_state(&mut self) -> Result<Vec<f64>> {
        let n = self.plan.n;
        let mut x = vec![0.0; self.plan.state_len()];
        match &self.options.q0 {
            Some(q0) => x[..n].copy_from_slice(q0.as_slice()),
            None => {
                let r = self.reference.at(self.plant, self.source, 0.0)?;
                x[..n].copy_from_slice(r.q.as_slice());
            }
        }
        if let Some(qd0) = &self.options.qd0 {
            x[n..2 * n].copy_from_slice(qd0.as_slice());
        }
        Ok(x)
    }

    fn execute(&mut self) -> Result<SimLog> {
        let Plan {
            n,
            nz,
            steps,
            dt,
            log_every,
            rows,
            ..
        } = self.plan;
        let mut log = SimLog::with_capacity(n, nz, self.options.contact_points.len(), rows);
        let mut x = self.initial_state()?;
        let mut rk4 = Rk4::new(x.len());
        let mut dx = vec![0.0; x.len()];
        for k in 0..steps {
            let t = k as f64 * dt;
            self.draw_disturbances(t);
            if let Some(every) = self.plan.control_every
                && k % every == 0
            {
                self.control_instant(t, &mut x, every as f64 * dt)?;
            }
            let log_now = k % log_every == 0;
            if log_now || (self.inductive && self.plan.control_every.is_none()) {
                self.derivative(t, &x, &mut dx)?;
            }
            if log_now {
                self.log_row(&mut log, t, &x)?;
            }
            if self.inductive {
                self.advance_currents(t, &mut x);
            }
            // The logged ẋ is RK4's first stage when nothing moved x since and a second
            // evaluation would not draw new sensor noise.
            let slope_known = log_now && !self.inductive && !self.plan.continuous_sensors;
            match self.options.integrator {
                Integrator::Rk4 if slope_known => {
                    rk4.step_with_slope(|t, x, dx| self.derivative(t, x, dx), t, &mut x, dt, &dx)?
                }
                Integrator::Rk4 => rk4.step(|t, x, dx| self.derivative(t, x, dx), t, &mut x, dt)?,
                Integrator::SemiImplicitEuler => self.semi_implicit_euler(t, &mut x, &mut dx, dt)?,
            }
            self.clamp_velocity((k + 1) as f64 * dt, &mut x);
        }
        let t_end = steps as f64 * dt;
        self.draw_disturbances(t_end);
        if let Some(every) = self.plan.control_every
            && steps % every == 0
        {
            self.control_instant(t_end, &mut x, every as f64 * dt)?;
        }
        self.derivative(t_end, &x, &mut dx)?;
        self.log_row(&mut log, t_end, &x)?;
        log.notes = self.saturations.notes(self.plant);
        log.notes.extend(self.controller.report());
        Ok(log)
    }

    /// q̇ ← q̇ + h q̈, then q ← q + h q̇ (the new q̇), z ← z + h ż, y ← y + h ẏ.
    fn semi_implicit_euler(&mut self, t: f64, x: &mut [f64], dx: &mut [f64], h: f64) -> Result<()> {
        let Plan { n, nz, .. } = self.plan;
        self.derivative(t, x, dx)?;
        for j in 0..n {
            x[n + j] += h * dx[n + j];
            x[j] += h * x[n + j];
        }
        for k in (2 * n..2 * n + nz).chain(self.plan.filter_slots()) {
            x[k] += h * dx[k];
        }
        Ok(())
    }

    /// This step's disturbances: constant, switched on at their start, or a fresh noise draw.
    fn draw_disturbances(&mut self, t: f64) {
        self.joint_disturbance.fill(0.0);
        self.tool_wrench = None;
        for d in &self.options.disturbances {
            let (values, kind): (&[f64], &DisturbanceKind) = match d {
                Disturbance::JointTorque { value, kind } => (value.as_slice(), kind),
                Disturbance::ToolWrench { value, kind } => (value.as_slice(), kind),
            };
            let scale = match kind {
                DisturbanceKind::Constant => 1.0,
                DisturbanceKind::Step { start } => {
                    if t >= *start {
                        1.0
                    } else {
                        0.0
                    }
                }
                DisturbanceKind::Noise => f64::NAN, // a draw per component below
            };
            let mut value = |v: f64| {
                if scale.is_nan() {
                    v * self.disturbance_noise.sample()
                } else {
                    v * scale
                }
            };
            match d {
                Disturbance::JointTorque { .. } => {
                    for (out, &v) in self.joint_disturbance.iter_mut().zip(values) {
                        *out += value(v);
                    }
                }
                Disturbance::ToolWrench { .. } => {
                    let mut w = self.tool_wrench.unwrap_or_else(Vector6::zeros);
                    for (out, &v) in w.iter_mut().zip(values) {
                        *out += value(v);
                    }
                    self.tool_wrench = Some(w);
                }
            }
        }
    }

    /// A digital control instant at `t`: sample (with the hold's delay), run the controller,
    /// advance z by `period` ż, hold τ.
    fn control_instant(&mut self, t: f64, x: &mut [f64], period: f64) -> Result<()> {
        let Plan { n, nz, .. } = self.plan;
        self.sample_sensors(x, period);
        let held = self.hold.push(&self.sample);
        self.q_s.copy_from_slice(&held[..n]);
        self.qd_s.copy_from_slice(&held[n..]);
        self.evaluate_contacts(&x[..n], &x[n..2 * n])?;
        if let (Some(sensor), Some(y)) = (&self.options.wrench_sensor, self.wrench_s.as_mut()) {
            let u = self.contacts.tool_wrench - self.tool_wrench.unwrap_or_else(Vector6::zeros);
            match sensor.cutoff_hz {
                // y(t_k): the filter's exact step from t_k − T under the input held since then.
                Some(_) => sensor.sample(y, &self.wrench_input, period, &mut self.sensor_noise),
                None => *y = sensor.noisy(&u, &mut self.sensor_noise),
            }
            self.wrench_input = u;
        }
        let r = self.reference.at(self.plant, self.source, t)?;
        let z = &x[2 * n..2 * n + nz];
        let sensed = Sensed {
            q: &self.q_s,
            qd: &self.qd_s,
            wrench: self.wrench_s,
        };
        self.controller
            .torque(t, &sensed, r, z, &mut self.tau_cmd, &mut self.zdot)?;
        check_command(self.plant, t, &self.tau_cmd, &self.zdot)?;
        for (zk, dz) in x[2 * n..2 * n + nz].iter_mut().zip(&self.zdot) {
            *zk += period * dz; // z(k+1) = z(k) + T ż(k)
        }
        Ok(())
    }

    /// The digital sample [q_s, q̇_s] of the true state in `x`: each sensor's q (exact without
    /// one), its q̇ if a tachometer, else the backward difference over `period` of the sensed q
    /// (the true q̇ at the first sample) for a position sensor, exact without a sensor.
    fn sample_sensors(&mut self, x: &[f64], period: f64) {
        let n = self.plan.n;
        let (q, qd) = (&x[..n], &x[n..2 * n]);
        for (j, joint) in self.plant.joints().iter().enumerate() {
            let sensor = self.options.sensors.get(j).and_then(|s| s.as_ref());
            let eta = joint.drive.gear_ratio;
            let qs = sensor
                .and_then(|s| s.sense_position(q[j], qd[j], eta, &mut self.sensor_noise))
                .unwrap_or(q[j]);
            let qds = match sensor {
                None => qd[j],
                Some(s) => match s.sense_velocity(qd[j], &mut self.sensor_noise) {
                    Some(v) => v,
                    None if self.sampled_once => (qs - self.previous_q[j]) / period,
                    None => qd[j],
                },
            };
            self.previous_q[j] = qs;
            self.sample[j] = qs;
            self.sample[n + j] = qds;
        }
        self.sampled_once = true;
    }

    /// Continuous sensing of `q`, `qd` into q_s, q̇_s: each sensor's reading, the exact value
    /// where it measures nothing.
    fn sense_continuous(&mut self, q: &[f64], qd: &[f64]) {
        for (j, joint) in self.plant.joints().iter().enumerate() {
            let sensor = self.options.sensors.get(j).and_then(|s| s.as_ref());
            let eta = joint.drive.gear_ratio;
            self.q_s[j] = sensor
                .and_then(|s| s.sense_position(q[j], qd[j], eta, &mut self.sensor_noise))
                .unwrap_or(q[j]);
            self.qd_s[j] = sensor
                .and_then(|s| s.sense_velocity(qd[j], &mut self.sensor_noise))
                .unwrap_or(qd[j]);
        }
    }

    /// ẋ = f(t, x): sensing and control (continuous), drives, disturbances, forward dynamics.
    fn derivative(&mut self, t: f64, x: &[f64], dx: &mut [f64]) -> Result<()> {
        let Plan { n, nz, .. } = self.plan;
        let (q, qd) = (&x[..n], &x[n..2 * n]);
        check_state(self.plant, t, q, qd)?;
        self.evaluate_contacts(q, qd)?;
        if self.plan.control_every.is_none() {
            self.sense_continuous(q, qd);
            self.sense_wrench_continuous(x, dx);
            let r = self.reference.at(self.plant, self.source, t)?;
            let z = &x[2 * n..2 * n + nz];
            let sensed = Sensed {
                q: &self.q_s,
                qd: &self.qd_s,
                wrench: self.wrench_s,
            };
            self.controller
                .torque(t, &sensed, r, z, &mut self.tau_cmd, &mut self.zdot)?;
            check_command(self.plant, t, &self.tau_cmd, &self.zdot)?;
        }
        self.apply_drives(t, qd, &x[2 * n + nz..3 * n + nz]);
        for (((total, &applied), &disturbance), &contact) in self
            .tau_total
            .iter_mut()
            .zip(&self.tau_applied)
            .zip(&self.joint_disturbance)
            .zip(&self.contact_tau)
        {
            *total = applied + disturbance + contact;
        }
        let wrench = match self.tool_wrench {
            Some(w) => Some(self.wrench_on_environment(q, &w)?),
            None => None,
        };
        let options = DynamicsOptions {
            gravity: None,
            wrench,
            friction: true,
            armature: true,
        };
        // q and q̇ passed check_state above: the entry point that does not check them again
        let qdd = forward_dynamics_checked_state(
            self.plant,
            &mut self.ws,
            q,
            qd,
            &self.tau_total,
            ForwardMethod::Aba,
            &options,
        )?;
        let qdd = qdd.as_slice();
        if let Some(j) = qdd.iter().position(|v| !v.is_finite()) {
            return Err(diverged(self.plant, t, "q̈", j, qdd[j]));
        }
        self.qdd.copy_from_slice(qdd);
        dx[..n].copy_from_slice(qd);
        dx[n..2 * n].copy_from_slice(&self.qdd);
        if self.plan.control_every.is_none() {
            dx[2 * n..2 * n + nz].copy_from_slice(&self.zdot);
        } else {
            dx[2 * n..2 * n + nz].fill(0.0);
        }
        dx[2 * n + nz..3 * n + nz].fill(0.0); // currents advance by their exact step, not here
        Ok(())
    }

    /// Continuous wrench sensing at the state `x`, with the contacts already evaluated there:
    /// u = the tool's wrench on the environment (contacts minus the tool-wrench disturbance on
    /// the tool), ũ = u + noise (drawn anew at each evaluation); with a filter the reading is
    /// the state's y and ẏ = 2π f_c (ũ − y) goes into `dx`, without one the reading is ũ.
    fn sense_wrench_continuous(&mut self, x: &[f64], dx: &mut [f64]) {
        let Some(sensor) = &self.options.wrench_sensor else {
            return;
        };
        let u = self.contacts.tool_wrench - self.tool_wrench.unwrap_or_else(Vector6::zeros);
        let noisy = sensor.noisy(&u, &mut self.sensor_noise);
        if !self.plan.wrench_filter {
            self.wrench_s = Some(noisy);
            return;
        }
        let slots = self.plan.filter_slots();
        let y = Vector6::from_column_slice(&x[slots.clone()]);
        if let Some(rate) = sensor.rate(&y, &noisy) {
            dx[slots].copy_from_slice(rate.as_slice()); // ẏ = 2π f_c (u + noise − y)
        }
        self.wrench_s = Some(y);
    }

    /// The surfaces' forces on the contact points at (`q`, `qd`) and their joint torques.
    fn evaluate_contacts(&mut self, q: &[f64], qd: &[f64]) -> Result<()> {
        self.contact_tau.fill(0.0);
        if self.options.surfaces.is_empty() {
            return Ok(());
        }
        forward_kinematics(self.plant, &mut self.data, q)?;
        self.contacts.evaluate(
            self.plant,
            &self.data,
            qd,
            &self.options.contact_points,
            &self.options.surfaces,
            &mut self.contact_tau,
        );
        Ok(())
    }

    /// The wrench the tool exerts on the environment, tool axes (what the dynamics take), for
    /// the environment's wrench `w` on the tool in world axes: −[Rᵀ f; Rᵀ n], R = ⁰R_tool(q).
    fn wrench_on_environment(&mut self, q: &[f64], w: &Vector6<f64>) -> Result<Vector6<f64>> {
        forward_kinematics(self.plant, &mut self.data, q)?;
        let rt = self.data.tool_pose.rotation.inverse();
        let f = rt * w.fixed_rows::<3>(0).into_owned();
        let m = rt * w.fixed_rows::<3>(3).into_owned();
        Ok(-Vector6::new(f.x, f.y, f.z, m.x, m.y, m.z))
    }

    /// τ_applied from τ_cmd through the limits and the drives at joint speeds `qd`, with the
    /// inductive motors' currents `currents` (the state's i).
    fn apply_drives(&mut self, t: f64, qd: &[f64], currents: &[f64]) {
        for (j, joint) in self.plant.joints().iter().enumerate() {
            let tau = self.limited_command(t, j);
            let d = &joint.drive;
            match &d.motor {
                None => {
                    self.tau_applied[j] = tau;
                    self.current[j] = 0.0;
                    self.voltage[j] = 0.0;
                }
                Some(m) => {
                    let omega_m = d.gear_ratio * qd[j]; // θ̇_m = η θ̇
                    let i_des = m.desired_current(tau, d.gear_ratio);
                    if (tau / (d.gear_ratio * m.km)).abs() > m.i_max {
                        mark(&mut self.saturations.current[j], t);
                    }
                    let (i, v) = if m.la == 0.0 {
                        m.resistive_loop(i_des, omega_m)
                    } else {
                        (currents[j], m.voltage_command(i_des, currents[j], omega_m))
                    };
                    if v.abs() >= m.v_max {
                        mark(&mut self.saturations.voltage[j], t);
                    }
                    self.current[j] = i;
                    self.voltage[j] = v;
                    self.tau_applied[j] = d.gear_ratio * m.torque(i); // τ = η k_m i
                }
            }
        }
    }

    /// Joint j's command clamped to its effort limit when `limit_torque` is on.
    #[inline(always)]
    fn limited_command(&mut self, t: f64, j: usize) -> f64 {
        let tau = self.tau_cmd[j];
        if !self.options.limit_torque {
            return tau;
        }
        let effort = self.plant.joints()[j].limits.effort;
        if tau.abs() > effort {
            mark(&mut self.saturations.torque[j], t);
            return tau.clamp(-effort, effort);
        }
        tau
    }

    /// The inductive motors' currents over the next step: the exact circuit solution with the
    /// loop's voltage and the motor speed held at their values at the step's start `t`.
    fn advance_currents(&mut self, t: f64, x: &mut [f64]) {
        let Plan { n, nz, dt, .. } = self.plan;
        for (j, joint) in self.plant.joints().iter().enumerate() {
            let d = &joint.drive;
            let Some(m) = d.motor.filter(|m| m.la > 0.0) else {
                continue;
            };
            let tau = self.limited_command(t, j);
            let omega_m = d.gear_ratio * x[n + j];
            let i = x[2 * n + nz + j];
            let v = m.voltage_command(m.desired_current(tau, d.gear_ratio), i, omega_m);
            x[2 * n + nz + j] = m.step_current(i, v, omega_m, dt);
        }
    }

    /// Clamps |q̇| to the velocity limits when `limit_velocity` is on.
    fn clamp_velocity(&mut self, t: f64, x: &mut [f64]) {
        if !self.options.limit_velocity {
            return;
        }
        let n = self.plan.n;
        for (j, joint) in self.plant.joints().iter().enumerate() {
            let limit = joint.limits.velocity;
            if x[n + j].abs() > limit {
                x[n + j] = x[n + j].clamp(-limit, limit);
                mark(&mut self.saturations.velocity[j], t);
            }
        }
    }

    /// One log row at `t` for the state `x`; the last [`Loop::derivative`] must have been at
    /// (t, x).
    fn log_row(&mut self, log: &mut SimLog, t: f64, x: &[f64]) -> Result<()> {
        let Plan { n, nz, .. } = self.plan;
        let (q, qd) = (&x[..n], &x[n..2 * n]);
        log.t.push(t);
        log.q.extend_from_slice(q);
        log.qd.extend_from_slice(qd);
        log.qdd.extend_from_slice(&self.qdd);
        log.tau.extend_from_slice(&self.tau_applied);
        log.tau_command.extend_from_slice(&self.tau_cmd);
        log.current.extend_from_slice(&self.current);
        log.voltage.extend_from_slice(&self.voltage);
        log.z.extend_from_slice(&x[2 * n..2 * n + nz]);
        let r = self.reference.at(self.plant, self.source, t)?;
        log.q_ref.extend_from_slice(r.q.as_slice());
        log.qd_ref.extend_from_slice(r.qd.as_slice());
        log.qdd_ref.extend_from_slice(r.qdd.as_slice());
        log.error.extend(r.q.iter().zip(q).map(|(d, a)| d - a));
        let r_wrench = r.wrench;
        forward_kinematics(self.plant, &mut self.data, q)?;
        let h = self.data.tool_pose.to_homogeneous();
        for row in 0..4 {
            for col in 0..4 {
                log.pose.push(h[(row, col)]);
            }
        }
        for (force, &touching) in self.contacts.on_surfaces.iter().zip(&self.contacts.touching) {
            log.contact_force.extend_from_slice(force.as_slice());
            log.in_contact.push(if touching { 1.0 } else { 0.0 });
        }
        log.wrench
            .extend_from_slice(self.wrench_s.unwrap_or_else(Vector6::zeros).as_slice());
        log.wrench_ref.extend_from_slice(r_wrench.as_slice());
        log.energy.push(self.energy(q, qd)?);
        Ok(())
    }

    /// Kinetic (links and rotors) plus potential energy of the plant, J.
    fn energy(&mut self, q: &[f64], qd: &[f64]) -> Result<f64> {
        let links = kinetic_energy(self.plant, &mut self.ws, q, qd)?;
        let potential = potential_energy(self.plant, &mut self.ws, q, None)?;
        let rotors: f64 = self
            .plant
            .joints()
            .iter()
            .zip(qd)
            .map(|(j, v)| 0.5 * j.drive.reflected_inertia() * v * v)
            .sum();
        Ok(links + rotors + potential)
    }
}

/// An error unless q and q̇ are finite (the run diverged).
fn check_state(plant: &Model, t: f64, q: &[f64], qd: &[f64]) -> Result<()> {
    if let Some(j) = q.iter().position(|v| !v.is_finite()) {
        return Err(diverged(plant, t, "q", j, q[j]));
    }
    if let Some(j) = qd.iter().position(|v| !v.is_finite()) {
        return Err(diverged(plant, t, "q̇", j, qd[j]));
    }
    Ok(())
}

/// An error unless the controller's τ and ż are finite.
fn check_command(plant: &Model, t: f64, tau: &[f64], zdot: &[f64]) -> Result<()> {
    if let Some(j) = tau.iter().position(|v| !v.is_finite()) {
        return Err(diverged(plant, t, "the controller's τ", j, tau[j]));
    }
    if let Some(k) = zdot.iter().position(|v| !v.is_finite()) {
        return Err(Error::invalid_argument(
            "dt",
            format!(
                "the closed loop diverged at t = {t:.6} s: the controller's ż[{k}] is {}; try a smaller dt or lower gains",
                zdot[k]
            ),
        ));
    }
    Ok(())
}

fn diverged(plant: &Model, t: f64, what: &str, j: usize, value: f64) -> Error {
    Error::invalid_argument(
        "dt",
        format!(
            "the closed loop diverged at t = {t:.6} s: {what} of {} is {value}; try a smaller dt or lower gains",
            joint_label(j, &plant.joints()[j].name)
        ),
    )
}
