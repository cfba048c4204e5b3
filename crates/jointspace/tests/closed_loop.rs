//! The closed-loop simulator against the course's closed forms (Craig ch. 9–10): the error
//! dynamics of computed torque, e_ss = f_dist / kp, exact tracking, first-order error of a
//! digital controller, energy conservation at RK4's order, tool wrenches against statics,
//! Cartesian references against finite differences, batches against single runs.
//!
//! The control laws live elsewhere; the controllers here are test-local and minimal.

mod common;

use std::sync::{Arc, Mutex};

use common::{Constant, Rng, random_dh_arm, random_q};
use jointspace::control::{Controller, Reference, Sensed};
use jointspace::dynamics::{DynamicsOptions, DynamicsWorkspace, gravity, inverse_dynamics, static_torques};
use jointspace::kinematics::{ReferenceFrame, forward_kinematics, jacobian};
use jointspace::model::{DhConvention, DhTable, Drive, Joint, JointKind, Limits, ModelBuilder, zoo};
use jointspace::sim::{
    Disturbance, DisturbanceKind, Integrator, ReferenceSource, SimCase, SimLog, SimOptions, simulate,
    simulate_batch,
};
use jointspace::spatial::{Inertial, Pose};
use jointspace::trajectory::{CartesianPath, Orientation, TimeScaling, quintic};
use jointspace::{Data, Model, Result};
use nalgebra::{DVector, Matrix6xX, Vector3, Vector6};

// ---------------------------------------------------------------- test-local controllers

/// τ = kp e + kv ė (+ ki ∫e with the integral as the controller state when `ki` > 0).
#[derive(Clone)]
struct Pid {
    kp: f64,
    kv: f64,
    ki: f64,
    n: usize,
}

impl Controller for Pid {
    fn name(&self) -> &'static str {
        "test-pid"
    }
    fn state_len(&self) -> usize {
        if self.ki > 0.0 { self.n } else { 0 }
    }
    fn check(&self, model: &Model) -> Result<()> {
        assert_eq!(model.dof(), self.n);
        Ok(())
    }
    fn torque(
        &mut self,
        _t: f64,
        sensed: &Sensed<'_>,
        r: &Reference,
        z: &[f64],
        tau: &mut [f64],
        zdot: &mut [f64],
    ) -> Result<()> {
        let (q, qd) = (sensed.q, sensed.qd);
        for j in 0..q.len() {
            let e = r.q[j] - q[j];
            tau[j] = self.kp * e + self.kv * (r.qd[j] - qd[j]);
            if self.ki > 0.0 {
                tau[j] += self.ki * z[j];
                zdot[j] = e;
            }
        }
        Ok(())
    }
    fn boxed_clone(&self) -> Box<dyn Controller> {
        Box::new(self.clone())
    }
}

/// Computed torque with the exact model: τ = M(q)(q̈_d + kv ė + kp e) + V + G + F + armature,
/// by inverse dynamics with friction and armature on (Craig Fig. 10.5).
struct ComputedTorque {
    model: Model,
    ws: DynamicsWorkspace,
    kp: f64,
    kv: f64,
    qdd: Vec<f64>,
}

impl ComputedTorque {
    fn new(model: &Model, kp: f64, kv: f64) -> Self {
        ComputedTorque {
            model: model.clone(),
            ws: DynamicsWorkspace::new(model),
            kp,
            kv,
            qdd: vec![0.0; model.dof()],
        }
    }
}

impl Controller for ComputedTorque {
    fn name(&self) -> &'static str {
        "test-computed-torque"
    }
    fn check(&self, model: &Model) -> Result<()> {
        assert_eq!(model.dof(), self.model.dof());
        Ok(())
    }
    fn torque(
        &mut self,
        _t: f64,
        sensed: &Sensed<'_>,
        r: &Reference,
        _z: &[f64],
        tau: &mut [f64],
        _zdot: &mut [f64],
    ) -> Result<()> {
        let (q, qd) = (sensed.q, sensed.qd);
        for j in 0..q.len() {
            self.qdd[j] = r.qdd[j] + self.kv * (r.qd[j] - qd[j]) + self.kp * (r.q[j] - q[j]);
        }
        let options = DynamicsOptions {
            friction: true,
            armature: true,
            ..DynamicsOptions::default()
        };
        let t = inverse_dynamics(&self.model, &mut self.ws, q, qd, &self.qdd, &options)?;
        tau.copy_from_slice(t.as_slice());
        Ok(())
    }
    fn boxed_clone(&self) -> Box<dyn Controller> {
        Box::new(ComputedTorque::new(&self.model, self.kp, self.kv))
    }
}

/// One controller call: its time, the sensed q and the reference.
type Call = (f64, Vec<f64>, Reference);

/// Records every call's time, sensed q and reference, and applies zero torque.
#[derive(Clone, Default)]
struct Recorder {
    calls: Arc<Mutex<Vec<Call>>>,
}

impl Controller for Recorder {
    fn name(&self) -> &'static str {
        "test-recorder"
    }
    fn check(&self, _: &Model) -> Result<()> {
        Ok(())
    }
    fn torque(
        &mut self,
        t: f64,
        sensed: &Sensed<'_>,
        r: &Reference,
        _: &[f64],
        tau: &mut [f64],
        _: &mut [f64],
    ) -> Result<()> {
        self.calls.lock().unwrap().push((t, sensed.q.to_vec(), r.clone()));
        tau.fill(0.0);
        Ok(())
    }
    fn boxed_clone(&self) -> Box<dyn Controller> {
        Box::new(self.clone())
    }
}

// ---------------------------------------------------------------- helpers

fn dv(v: &[f64]) -> DVector<f64> {
    DVector::from_column_slice(v)
}

/// Largest |error| over the log.
fn max_error(log: &SimLog) -> f64 {
    log.error.iter().fold(0.0, |m, e| m.max(e.abs()))
}

/// A 1-DoF prismatic joint along z carrying `mass` kg, no gravity.
fn prismatic_mass(mass: f64) -> Model {
    let joint = Joint {
        name: "slide".into(),
        kind: JointKind::Prismatic,
        parent: None,
        placement: Pose::identity(),
        link_frame: Pose::identity(),
        limits: Limits::default(),
        drive: Drive::default(),
    };
    ModelBuilder::new("mass")
        .joint(joint, Inertial::point_mass(mass, Vector3::zeros()))
        .gravity(Vector3::zeros())
        .build()
        .unwrap()
}

/// The random arm of `table` with every drive ideal (no friction, no rotor).
fn frictionless(table: &DhTable) -> Model {
    let mut table = table.clone();
    for row in &mut table.rows {
        row.drive = Drive::default();
    }
    table.to_model("passive").unwrap()
}

// ---------------------------------------------------------------- tests

/// Craig §10.3: under computed torque with the exact model the error of every joint obeys
/// ë + kv ė + kp e = 0. The fit of ë against (e, ė) over the log recovers kp and kv, hence
/// ωn = √kp and ζ = kv / (2√kp), within 1 % (here to ~1e-6).
#[test]
fn computed_torque_error_dynamics_have_the_designed_damping_and_frequency() {
    let mut rng = Rng::new(11);
    let (_, random) = random_dh_arm(&mut rng, 4, DhConvention::Modified);
    for plant in [zoo::puma560().unwrap(), random] {
        let n = plant.dof();
        let (zeta, wn) = (0.7, 12.0);
        let (kp, kv) = (wn * wn, 2.0 * zeta * wn);
        let q_start = random_q(&mut rng, &plant);
        let q_goal = random_q(&mut rng, &plant);
        let traj = quintic(&q_start, &q_goal, 1.0, None, None, None, None).unwrap();
        let q0: Vec<f64> = q_start.iter().map(|q| q + 0.1).collect();
        let options = SimOptions {
            tf: 1.5,
            dt: 1e-3,
            q0: Some(dv(&q0)),
            qd0: Some(dv(&vec![0.3; n])),
            ..SimOptions::default()
        };
        let mut ct = ComputedTorque::new(&plant, kp, kv);
        let log = simulate(&plant, &mut ct, &ReferenceSource::Joint(traj), &options).unwrap();
        for j in 0..n {
            // least squares of ë = −kp e − kv ė over the samples
            let (mut see, mut sed, mut sdd, mut sea, mut sda) = (0.0, 0.0, 0.0, 0.0, 0.0);
            for k in 0..log.len() {
                let i = k * n + j;
                let e = log.q_ref[i] - log.q[i];
                let ed = log.qd_ref[i] - log.qd[i];
                let edd = log.qdd_ref[i] - log.qdd[i];
                see += e * e;
                sed += e * ed;
                sdd += ed * ed;
                sea += e * edd;
                sda += ed * edd;
            }
            let det = see * sdd - sed * sed;
            let kp_fit = -(sea * sdd - sda * sed) / det;
            let kv_fit = -(sda * see - sea * sed) / det;
            let (wn_fit, zeta_fit) = (kp_fit.sqrt(), kv_fit / (2.0 * kp_fit.sqrt()));
            assert!(
                (wn_fit / wn - 1.0).abs() < 1e-2,
                "{} joint {j}: ωn {wn_fit} vs {wn}",
                plant.name()
            );
            assert!(
                (zeta_fit / zeta - 1.0).abs() < 1e-2,
                "{} joint {j}: ζ {zeta_fit} vs {zeta}",
                plant.name()
            );
            // and e(t) itself follows the closed form of the underdamped response
            let wd = wn * (1.0 - zeta * zeta).sqrt();
            let (e0, ed0) = (log.error[j], log.qd_ref[j] - log.qd[j]);
            for k in (0..log.len()).step_by(50) {
                let t = log.t[k];
                let closed = (-zeta * wn * t).exp()
                    * (e0 * (wd * t).cos() + (ed0 + zeta * wn * e0) / wd * (wd * t).sin());
                assert!(
                    (log.error[k * n + j] - closed).abs() < 1e-6,
                    "t = {t}: {} vs {closed}",
                    log.error[k * n + j]
                );
            }
        }
    }
}

/// Craig §9.7: a unit... here an m = 2 kg mass under PD with a constant disturbance force
/// settles at e_ss = f_dist / kp (the error equation at rest: kp e = f_dist).
#[test]
fn pd_steady_state_error_is_the_disturbance_over_kp() {
    let (m, kp, f): (f64, f64, f64) = (2.0, 400.0, 5.0);
    let kv = 2.0 * (kp * m).sqrt(); // critically damped
    let plant = prismatic_mass(m);
    let options = SimOptions {
        tf: 4.0,
        dt: 1e-3,
        disturbances: vec![Disturbance::JointTorque {
            value: dv(&[f]),
            kind: DisturbanceKind::Constant,
        }],
        ..SimOptions::default()
    };
    let mut pd = Pid {
        kp,
        kv,
        ki: 0.0,
        n: 1,
    };
    let log = simulate(&plant, &mut pd, &ReferenceSource::Setpoint(dv(&[0.0])), &options).unwrap();
    let q_ss = *log.q.last().unwrap();
    // the disturbance pushes the mass forward: q_ss = f/kp, e_ss = q_d − q = −f/kp
    assert!(
        (q_ss / (f / kp) - 1.0).abs() < 1e-2,
        "q_ss = {q_ss}, f/kp = {}",
        f / kp
    );
    // a step disturbance after t = 1 s, and the integral action of a PID removes the error
    let options = SimOptions {
        tf: 8.0,
        disturbances: vec![Disturbance::JointTorque {
            value: dv(&[f]),
            kind: DisturbanceKind::Step { start: 1.0 },
        }],
        ..options
    };
    let mut pid = Pid {
        kp,
        kv,
        ki: 800.0,
        n: 1,
    };
    let log = simulate(&plant, &mut pid, &ReferenceSource::Setpoint(dv(&[0.0])), &options).unwrap();
    assert_eq!(log.row(&log.q, 900)[0], 0.0); // before the step nothing moves
    assert!(
        log.q.last().unwrap().abs() < 1e-4 * f / kp,
        "PID e_ss = {}",
        log.q.last().unwrap()
    );
    let z_end = log.row(&log.z, log.len() - 1)[0];
    assert!(
        (z_end * 800.0 + f).abs() < 1e-3 * f,
        "the integral holds the disturbance: ki z = {}",
        800.0 * z_end
    );
}

/// The exact model under continuous computed torque from the reference's start tracks a
/// quintic to 1e-6 rad with RK4 at dt = 1 ms (the error stays at the integrator's level).
#[test]
fn continuous_computed_torque_tracks_a_quintic_exactly() {
    let plant = zoo::puma560().unwrap();
    let q0 = [0.0, -0.5, 0.3, 0.1, 0.4, 0.0];
    let qf = [1.0, 0.3, -0.6, 0.8, -0.5, 1.2];
    let traj = quintic(&q0, &qf, 1.0, None, None, None, None).unwrap();
    let options = SimOptions {
        tf: 1.2,
        dt: 1e-3,
        ..SimOptions::default()
    };
    let mut ct = ComputedTorque::new(&plant, 100.0, 20.0);
    let log = simulate(&plant, &mut ct, &ReferenceSource::Joint(traj), &options).unwrap();
    let e = max_error(&log);
    assert!(e < 1e-6, "max tracking error {e:.3e} rad");
    // after its end the reference is held at rest at qf
    let last = log.len() - 1;
    assert!(
        log.row(&log.q_ref, last)
            .iter()
            .zip(&qf)
            .all(|(a, b)| (a - b).abs() < 1e-12)
    );
    assert!(log.row(&log.qd_ref, last).iter().all(|&v| v == 0.0));
}

/// A digital computed-torque controller (sample and zero-order hold every T) tracks with an
/// error proportional to T: halving T halves the error (first order).
#[test]
fn digital_tracking_error_is_first_order_in_the_control_period() {
    // frictionless: Coulomb friction compensated from sampled velocities chatters about
    // q̇ = 0 with an amplitude set by the friction, not by T
    let plant = frictionless(zoo::puma560().unwrap().dh().unwrap());
    let q0 = [0.0, -0.5, 0.3, 0.1, 0.4, 0.0];
    let qf = [1.0, 0.3, -0.6, 0.8, -0.5, 1.2];
    let traj = ReferenceSource::Joint(quintic(&q0, &qf, 1.0, None, None, None, None).unwrap());
    let periods = [8e-3, 4e-3, 2e-3, 1e-3];
    let mut errors = Vec::new();
    for &period in &periods {
        let options = SimOptions {
            tf: 1.0,
            dt: 2.5e-4,
            control_dt: Some(period),
            ..SimOptions::default()
        };
        let mut ct = ComputedTorque::new(&plant, 100.0, 20.0);
        let log = simulate(&plant, &mut ct, &traj, &options).unwrap();
        errors.push(max_error(&log));
    }
    eprintln!("| control_dt (ms) | max |e| (rad) | ratio to the next |");
    for (k, (&p, &e)) in periods.iter().zip(&errors).enumerate() {
        let ratio = errors
            .get(k + 1)
            .map_or(String::from("—"), |next| format!("{:.3}", e / next));
        eprintln!("| {} | {e:.4e} | {ratio} |", p * 1e3);
    }
    for w in errors.windows(2) {
        let ratio = w[0] / w[1];
        assert!(
            (ratio - 2.0).abs() < 0.25,
            "error ratio {ratio} for halving T (first order: 2)"
        );
    }
}

/// A passive arm (no torque, no friction) keeps its energy under RK4, and the drift falls by
/// ≈ 2⁴ when dt halves (RK4 is fourth order).
#[test]
fn passive_arm_conserves_energy_at_rk4_order() {
    let mut rng = Rng::new(5);
    let (table, _) = random_dh_arm(&mut rng, 4, DhConvention::Standard);
    let plant = frictionless(&table);
    let q0 = random_q(&mut rng, &plant);
    let qd0 = rng.vector(4, -1.0, 1.0);
    let drift = |dt: f64| {
        let options = SimOptions {
            tf: 1.0,
            dt,
            q0: Some(dv(&q0)),
            qd0: Some(dv(&qd0)),
            ..SimOptions::default()
        };
        let log = simulate(
            &plant,
            &mut Constant(vec![0.0; 4]),
            &ReferenceSource::Setpoint(dv(&q0)),
            &options,
        )
        .unwrap();
        let e0 = log.energy[0];
        let worst = log.energy.iter().fold(0.0f64, |m, e| m.max((e - e0).abs()));
        (worst, e0)
    };
    let (coarse, e0) = drift(4e-3);
    let (fine, _) = drift(2e-3);
    let ratio = coarse / fine;
    eprintln!(
        "energy E0 = {e0:.6} J; drift dt = 4 ms: {coarse:.3e} J, dt = 2 ms: {fine:.3e} J, ratio {ratio:.2} (2⁴ = 16)"
    );
    assert!(fine < 1e-6 * e0.abs().max(1.0), "drift {fine:.3e} J");
    assert!(
        (12.0..21.0).contains(&ratio),
        "drift ratio {ratio} (fourth order: 16)"
    );
    // semi-implicit Euler is first order in the drift
    let options = SimOptions {
        tf: 1.0,
        dt: 1e-3,
        q0: Some(dv(&q0)),
        qd0: Some(dv(&qd0)),
        integrator: Integrator::SemiImplicitEuler,
        ..SimOptions::default()
    };
    let log = simulate(
        &plant,
        &mut Constant(vec![0.0; 4]),
        &ReferenceSource::Setpoint(dv(&q0)),
        &options,
    )
    .unwrap();
    let euler = log
        .energy
        .iter()
        .fold(0.0f64, |m, e| m.max((e - log.energy[0]).abs()));
    assert!(
        euler > 10.0 * fine && euler < 1e-1 * e0.abs().max(1.0),
        "Euler drift {euler:.3e}"
    );
}

/// A tool wrench disturbance (world axes, on the tool) is held by the torques statics gives:
/// τ = G(q) − ⁰Jᵀ F_env, which equals `static_torques` with the wrench the tool exerts, in
/// tool axes, −[Rᵀ f; Rᵀ n]; under those torques the arm does not move.
#[test]
fn tool_wrench_disturbance_matches_statics() {
    // without Coulomb friction, which would chatter about q̇ = 0
    let plant = frictionless(zoo::puma560().unwrap().dh().unwrap());
    let q = [0.2, -0.6, 0.4, 0.3, 0.7, -0.2];
    let env = Vector6::new(20.0, -10.0, 35.0, 2.0, -1.5, 3.0); // N, N·m on the tool, world axes
    let mut ws = DynamicsWorkspace::new(&plant);
    let mut data = Data::new(&plant);
    let mut j = Matrix6xX::zeros(6);
    jacobian(&plant, &mut data, &q, ReferenceFrame::Aligned, &mut j).unwrap();
    let hold: Vec<f64> = (gravity(&plant, &mut ws, &q, None).unwrap().clone() - j.transpose() * env)
        .iter()
        .copied()
        .collect();
    forward_kinematics(&plant, &mut data, &q).unwrap();
    let rt = data.tool_pose.rotation.inverse();
    let (f, n) = (rt * env.fixed_rows::<3>(0), rt * env.fixed_rows::<3>(3));
    let exerted = [-f.x, -f.y, -f.z, -n.x, -n.y, -n.z];
    let statics = static_torques(&plant, &mut ws, &q, &exerted, None).unwrap();
    for k in 0..6 {
        assert!(
            (statics[k] - hold[k]).abs() < 1e-9,
            "joint {k}: {} vs {}",
            statics[k],
            hold[k]
        );
    }
    let options = SimOptions {
        tf: 0.5,
        q0: Some(dv(&q)),
        disturbances: vec![Disturbance::ToolWrench {
            value: env,
            kind: DisturbanceKind::Constant,
        }],
        ..SimOptions::default()
    };
    let log = simulate(
        &plant,
        &mut Constant(hold.clone()),
        &ReferenceSource::Setpoint(dv(&q)),
        &options,
    )
    .unwrap();
    let moved = log
        .q
        .chunks(6)
        .flat_map(|row| row.iter().zip(&q).map(|(a, b)| (a - b).abs()))
        .fold(0.0, f64::max);
    // rounding (q̈(0) ~ 1e-11 at the light wrist) grows on the unstable equilibrium to ~1e-8;
    // a wrong sign or frame of the wrench would move the arm by tenths of a radian
    assert!(moved < 1e-6, "the held arm moved {moved:.3e} rad");
    // without the wrench the same torques do move it
    let options = SimOptions {
        disturbances: vec![],
        ..options
    };
    let log = simulate(
        &plant,
        &mut Constant(hold),
        &ReferenceSource::Setpoint(dv(&q)),
        &options,
    )
    .unwrap();
    let moved = log
        .q
        .chunks(6)
        .flat_map(|row| row.iter().zip(&q).map(|(a, b)| (a - b).abs()))
        .fold(0.0, f64::max);
    assert!(moved > 1e-3);
}

/// The reference's tool fields of a joint trajectory and the joint fields of a Cartesian path
/// agree with finite differences of themselves: twist = d(position)/dt, acceleration =
/// d(twist)/dt (J̇q̇ included), q̇_d = dq_d/dt, q̈_d = dq̇_d/dt.
#[test]
fn references_are_consistent_with_their_derivatives() {
    // a joint trajectory on the Puma: record what the controller is given
    let plant = zoo::puma560().unwrap();
    let traj = quintic(
        &[0.0, -0.5, 0.3, 0.1, 0.4, 0.0],
        &[1.0, 0.3, -0.6, 0.8, -0.5, 1.2],
        1.0,
        None,
        None,
        None,
        None,
    )
    .unwrap();
    let options = SimOptions {
        tf: 1.0,
        dt: 1e-3,
        control_dt: Some(1e-3),
        ..SimOptions::default()
    };
    let rec = Recorder::default();
    simulate(&plant, &mut rec.clone(), &ReferenceSource::Joint(traj), &options).unwrap();
    let calls = rec.calls.lock().unwrap();
    for k in (100..900).step_by(97) {
        let (a, b, c) = (&calls[k - 1].2, &calls[k].2, &calls[k + 1].2);
        let h = calls[k + 1].0 - calls[k].0;
        let v_fd = (c.pose.translation.vector - a.pose.translation.vector) / (2.0 * h);
        let acc_fd = (c.twist - a.twist) / (2.0 * h);
        assert!((v_fd - b.twist.fixed_rows::<3>(0)).norm() < 1e-5 * (1.0 + v_fd.norm()));
        assert!(
            (acc_fd - b.acceleration).norm() < 1e-4 * (1.0 + acc_fd.norm()),
            "{acc_fd} vs {}",
            b.acceleration
        );
    }
    drop(calls);

    // a Cartesian line of the planar 2R arm, tracked by computed torque in x, y
    let arm = zoo::planar_2r(1.0, 1.0).unwrap();
    let mut data = Data::new(&arm);
    let q_start = [0.3, 1.2];
    forward_kinematics(&arm, &mut data, &q_start).unwrap();
    let start = data.tool_pose;
    let goal = jointspace::spatial::transl(-0.3, 0.4, 0.0) * start;
    let path = CartesianPath::line(&start, &goal, 1.0, TimeScaling::Quintic, Orientation::AxisAngle).unwrap();
    let mut options = SimOptions {
        tf: 1.2,
        dt: 1e-3,
        q0: Some(dv(&q_start)),
        ..SimOptions::default()
    };
    options.ik.mask = [true, true, false, false, false, false];
    let mut ct = ComputedTorque::new(&arm, 100.0, 20.0);
    let log = simulate(&arm, &mut ct, &ReferenceSource::Cartesian(path), &options).unwrap();
    assert!(
        max_error(&log) < 1e-6,
        "Cartesian tracking error {:.3e}",
        max_error(&log)
    );
    let end = log.len() - 1;
    let p = log.row(&log.pose, end);
    let g = goal.translation.vector;
    assert!(
        (p[3] - g.x).abs() < 1e-6 && (p[7] - g.y).abs() < 1e-6,
        "tool ends at ({}, {})",
        p[3],
        p[7]
    );
    let h = log.t[1] - log.t[0];
    for k in (50..950).step_by(101) {
        for j in 0..2 {
            let i = k * 2 + j;
            let qd_fd = (log.q_ref[i + 2] - log.q_ref[i - 2]) / (2.0 * h);
            let qdd_fd = (log.qd_ref[i + 2] - log.qd_ref[i - 2]) / (2.0 * h);
            assert!(
                (qd_fd - log.qd_ref[i]).abs() < 1e-5,
                "q̇_d {qd_fd} vs {}",
                log.qd_ref[i]
            );
            assert!(
                (qdd_fd - log.qdd_ref[i]).abs() < 1e-3,
                "q̈_d {qdd_fd} vs {}",
                log.qdd_ref[i]
            );
        }
    }
}

/// A digital controller with a sensor delay of d periods sees, at instant k, the state of
/// instant k − d (the first sample before that); the torque is held between instants.
#[test]
fn digital_sampling_holds_and_delays() {
    let plant = prismatic_mass(1.0);
    let (period, delay) = (4e-3, 2);
    let options = SimOptions {
        tf: 0.2,
        dt: 1e-3,
        control_dt: Some(period),
        sensor_delay: delay as f64 * period,
        q0: Some(dv(&[0.0])),
        qd0: Some(dv(&[1.0])), // q = t
        ..SimOptions::default()
    };
    let rec = Recorder::default();
    let log = simulate(
        &plant,
        &mut rec.clone(),
        &ReferenceSource::Setpoint(dv(&[0.0])),
        &options,
    )
    .unwrap();
    let calls = rec.calls.lock().unwrap();
    assert_eq!(calls.len(), 51); // t = 0, 4 ms, …, 200 ms
    for (k, (t, q, _)) in calls.iter().enumerate() {
        assert!((t - k as f64 * period).abs() < 1e-12);
        let seen = (k.saturating_sub(delay)) as f64 * period;
        assert!(
            (q[0] - seen).abs() < 1e-12,
            "instant {k}: saw {} expected {seen}",
            q[0]
        );
    }
    assert!((log.q.last().unwrap() - 0.2).abs() < 1e-12);
}

/// Bad options are errors that say what to change.
#[test]
fn bad_options_are_clear_errors() {
    let plant = zoo::planar_2r(1.0, 1.0).unwrap();
    let setpoint = ReferenceSource::Setpoint(dv(&[0.0, 0.0]));
    let run = |options: SimOptions| {
        let mut pd = Pid {
            kp: 10.0,
            kv: 1.0,
            ki: 0.0,
            n: 2,
        };
        simulate(&plant, &mut pd, &setpoint, &options)
            .unwrap_err()
            .to_string()
    };
    let base = SimOptions {
        tf: 0.1,
        ..SimOptions::default()
    };
    let cases: Vec<(SimOptions, &str)> = vec![
        (
            SimOptions {
                dt: 0.0,
                ..base.clone()
            },
            "dt",
        ),
        (
            SimOptions {
                tf: f64::NAN,
                ..base.clone()
            },
            "tf",
        ),
        (
            SimOptions {
                control_dt: Some(2.5e-3),
                ..base.clone()
            },
            "whole multiple",
        ),
        (
            SimOptions {
                control_dt: Some(-1e-3),
                ..base.clone()
            },
            "control_dt",
        ),
        (
            SimOptions {
                sensor_delay: 1e-3,
                ..base.clone()
            },
            "digital controller",
        ),
        (
            SimOptions {
                control_dt: Some(2e-3),
                sensor_delay: 3e-3,
                ..base.clone()
            },
            "sensor_delay",
        ),
        (
            SimOptions {
                q0: Some(dv(&[0.0])),
                ..base.clone()
            },
            "q0 has length 1, expected 2",
        ),
        (
            SimOptions {
                qd0: Some(dv(&[0.0, f64::NAN])),
                ..base.clone()
            },
            "qd0",
        ),
        (
            SimOptions {
                log_every: 0,
                ..base.clone()
            },
            "log_every",
        ),
        (
            SimOptions {
                sensors: vec![None],
                ..base.clone()
            },
            "one per joint",
        ),
        (
            SimOptions {
                disturbances: vec![Disturbance::JointTorque {
                    value: dv(&[1.0]),
                    kind: DisturbanceKind::Constant,
                }],
                ..base.clone()
            },
            "disturbances[0]",
        ),
        (
            SimOptions {
                disturbances: vec![Disturbance::JointTorque {
                    value: dv(&[1.0, -1.0]),
                    kind: DisturbanceKind::Noise,
                }],
                ..base.clone()
            },
            "standard deviations",
        ),
    ];
    for (options, expected) in cases {
        let message = run(options);
        assert!(
            message.contains(expected),
            "{message:?} should mention {expected:?}"
        );
    }
    // a reference of the wrong size
    let mut pd = Pid {
        kp: 10.0,
        kv: 1.0,
        ki: 0.0,
        n: 2,
    };
    let message = simulate(&plant, &mut pd, &ReferenceSource::Setpoint(dv(&[0.0])), &base)
        .unwrap_err()
        .to_string();
    assert!(message.contains("setpoint"), "{message}");
    // divergence: stiff gains with a coarse step blow up, with the time and advice
    let mut stiff = Pid {
        kp: 1e9,
        kv: 0.0,
        ki: 0.0,
        n: 2,
    };
    let options = SimOptions {
        tf: 5.0,
        dt: 1e-2,
        q0: Some(dv(&[0.5, 0.5])),
        ..SimOptions::default()
    };
    let message = simulate(&plant, &mut stiff, &setpoint, &options)
        .unwrap_err()
        .to_string();
    assert!(
        message.contains("diverged at t =") && message.contains("smaller dt"),
        "{message}"
    );
}

/// A batch gives exactly what the same runs give one by one.
#[test]
fn batch_equals_single_runs() {
    let plant = Arc::new(zoo::puma560().unwrap());
    let traj = quintic(
        &[0.0; 6],
        &[0.5, -0.3, 0.2, 0.4, -0.1, 0.3],
        0.5,
        None,
        None,
        None,
        None,
    )
    .unwrap();
    let mut rng = Rng::new(3);
    let cases: Vec<(Vec<f64>, f64)> = (0..6)
        .map(|k| (rng.vector(6, -0.1, 0.1), 50.0 + 25.0 * k as f64))
        .collect();
    let make = |(q0, kp): &(Vec<f64>, f64)| SimCase {
        plant: plant.clone(),
        controller: Box::new(ComputedTorque::new(&plant, *kp, 2.0 * kp.sqrt())),
        reference: ReferenceSource::Joint(traj.clone()),
        options: SimOptions {
            tf: 0.6,
            dt: 2e-3,
            control_dt: Some(4e-3),
            q0: Some(dv(q0)),
            log_every: 5,
            ..SimOptions::default()
        },
    };
    let batch = simulate_batch(cases.iter().map(make).collect());
    assert_eq!(batch.len(), cases.len());
    for (case, result) in cases.iter().zip(batch) {
        let mut single = make(case);
        let alone = simulate(
            &single.plant,
            single.controller.as_mut(),
            &single.reference,
            &single.options,
        )
        .unwrap();
        assert_eq!(result.unwrap(), alone);
    }
    // an error stays with its case
    let mut bad = make(&cases[0]);
    bad.options.dt = -1.0;
    let results = simulate_batch(vec![make(&cases[1]), bad]);
    assert!(results[0].is_ok() && results[1].is_err());
}

/// Effort limits clamp the command (a 1 kg mass pushed by 10 N through a 2 N limit
/// accelerates at 2 m/s²), velocity limits clamp q̇, and the log's notes say when each began.
#[test]
fn limits_clamp_torque_and_velocity() {
    let mut plant = prismatic_mass(1.0);
    let joint = Joint {
        limits: Limits {
            effort: 2.0,
            velocity: 0.5,
            ..Limits::default()
        },
        ..plant.joints()[0].clone()
    };
    plant = ModelBuilder::new("limited")
        .joint(joint, Inertial::point_mass(1.0, Vector3::zeros()))
        .gravity(Vector3::zeros())
        .build()
        .unwrap();
    let options = SimOptions {
        tf: 0.1,
        q0: Some(dv(&[0.0])),
        limit_torque: true,
        ..SimOptions::default()
    };
    let log = simulate(
        &plant,
        &mut Constant(vec![10.0]),
        &ReferenceSource::Setpoint(dv(&[0.0])),
        &options,
    )
    .unwrap();
    assert!((log.qdd.last().unwrap() - 2.0).abs() < 1e-12 && (log.tau.last().unwrap() - 2.0).abs() < 1e-12);
    assert_eq!(*log.tau_command.last().unwrap(), 10.0);
    assert!(
        log.notes
            .iter()
            .any(|n| n.contains("effort limit") && n.contains("t = 0.000000")),
        "{:?}",
        log.notes
    );
    let options = SimOptions {
        tf: 1.0,
        limit_velocity: true,
        ..options
    };
    let log = simulate(
        &plant,
        &mut Constant(vec![10.0]),
        &ReferenceSource::Setpoint(dv(&[0.0])),
        &options,
    )
    .unwrap();
    assert!(log.qd.iter().all(|&v| v <= 0.5));
    assert_eq!(*log.qd.last().unwrap(), 0.5);
    assert!(
        log.notes.iter().any(|n| n.contains("velocity clamped")),
        "{:?}",
        log.notes
    );
}

/// Noise (disturbances, sensors) is seeded: the same seed repeats a run, another seed does not;
/// a noisy tachometer's readings reach a continuous controller.
#[test]
fn noise_is_seeded() {
    let plant = prismatic_mass(1.0);
    let options = |seed: u64| SimOptions {
        tf: 0.2,
        q0: Some(dv(&[0.0])),
        seed,
        sensors: vec![Some(jointspace::drives::Sensor::Tachometer { noise: 0.05 })],
        disturbances: vec![Disturbance::JointTorque {
            value: dv(&[1.0]),
            kind: DisturbanceKind::Noise,
        }],
        ..SimOptions::default()
    };
    let run = |seed: u64| {
        let mut pd = Pid {
            kp: 100.0,
            kv: 20.0,
            ki: 0.0,
            n: 1,
        };
        simulate(
            &plant,
            &mut pd,
            &ReferenceSource::Setpoint(dv(&[0.0])),
            &options(seed),
        )
        .unwrap()
    };
    let (a, b, c) = (run(1), run(1), run(2));
    assert_eq!(a, b);
    assert_ne!(a.q, c.q);
    assert!(a.q.iter().any(|&q| q != 0.0));
}
