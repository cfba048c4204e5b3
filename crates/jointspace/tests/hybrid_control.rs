//! Hybrid position/force control (Craig §11.6, Fig. 11.12) of the 7-DoF Franka Panda pressing
//! on a horizontal plane while it strokes along it, checked against the physics of the
//! closed loop: the normal force holds the command, the tangential path follows the
//! reference, a step in the force command leaves the path alone (decoupling), across
//! environment stiffnesses k_e from 1e3 to 1e6 N/m under digital control; and against the
//! course's stiff-environment problem: the force loop's stability limit in k_e falls with the
//! control rate.

use jointspace::Model;
use jointspace::control::*;
use jointspace::drives::WrenchSensor;
use jointspace::dynamics::{
    DynamicsOptions, DynamicsWorkspace, ForwardMethod, cartesian_dynamics, forward_dynamics,
};
use jointspace::kinematics::{ReferenceFrame, forward_kinematics, jacobian};
use jointspace::model::zoo;
use jointspace::sim::{
    Disturbance, DisturbanceKind, Plane, ReferenceSource, SimLog, SimOptions, WrenchProfile, simulate,
};
use jointspace::spatial::Pose;
use jointspace::trajectory::{CartesianPath, Orientation, TimeScaling};
use jointspace::{Data, Result};
use nalgebra::{DVector, Translation3, Vector3, Vector6};

/// The normal force commanded, N (the tool pushes down on the plane: F_d,z = −PRESS).
const PRESS: f64 = 10.0;
/// The stroke along the plane, m, and its duration, s (after a hold while the force builds).
const STROKE: f64 = 0.1;
const HOLD: f64 = 0.3;
const STROKE_TIME: f64 = 1.5;
/// The circle's radius, m.
const RADIUS: f64 = 0.04;
/// The run, s; the force step (when asked) at STEP_AT.
const RUN: f64 = 2.4;
const STEP_AT: f64 = 1.0;
/// The time the force loop is given to settle after the step, s (≈ 5.8/ωn for ζ = 1 at the
/// softest environment).
const SETTLE: f64 = 0.25;

struct Setup {
    plant: Model,
    q0: DVector<f64>,
    start: Pose,
    /// The apparent mass of the tool along the normal, kg: 1 / (J M⁻¹ Jᵀ)_zz at q0.
    mass: f64,
}

fn setup() -> Setup {
    let plant = zoo::panda().unwrap();
    let q0 = plant.configuration("ready").unwrap().clone();
    let mut data = Data::new(&plant);
    forward_kinematics(&plant, &mut data, q0.as_slice()).unwrap();
    let mut ws = DynamicsWorkspace::new(&plant);
    let options = DynamicsOptions {
        armature: true,
        ..DynamicsOptions::default()
    };
    let mx = cartesian_dynamics(&plant, &mut ws, q0.as_slice(), &[0.0; 7], &options)
        .unwrap()
        .mx;
    let mass = 1.0 / mx.try_inverse().unwrap()[(2, 2)];
    Setup {
        start: data.tool_pose,
        plant,
        q0,
        mass,
    }
}

/// What one run measured after the transients (t ≥ HOLD, and outside SETTLE after a step).
#[derive(Debug)]
struct Outcome {
    /// RMS of (F_n − F_d,n) / F_d,n.
    force_rms: f64,
    /// Largest distance of the tool from the commanded path along the plane, m.
    path_error: f64,
    log: SimLog,
}

/// One press: the Panda at its ready pose, tool pointing down, pressing a plane of stiffness
/// `ke` (Coulomb coefficient `friction`) through its tool point while it follows `path` along
/// the plane, hybrid-controlled every `control_dt` (plant step `dt`) with force gain `kpf` (the
/// force loop critically damped for `ke`), F_d ramped to `PRESS` over 0.1 s, and to 2·PRESS
/// at STEP_AT if `step`.
struct Press {
    ke: f64,
    kpf: f64,
    control_dt: f64,
    dt: f64,
    sensor: WrenchSensor,
    step: bool,
    friction: f64,
    circle: bool,
    /// K_if, 1/s.
    kif: f64,
    /// Joint torques the controller does not know of (a model error), N·m.
    unmodelled: Option<DVector<f64>>,
}

impl Press {
    /// 1 kHz control, plant step 0.1 ms, exact sensor, constant command, no friction, the
    /// straight stroke.
    fn new(ke: f64, kpf: f64) -> Press {
        Press {
            ke,
            kpf,
            control_dt: 1e-3,
            dt: 1e-4,
            sensor: exact(),
            step: false,
            friction: 0.0,
            circle: false,
            kif: 0.0,
            unmodelled: None,
        }
    }

    /// Rest while the force builds, `STROKE` along world y, rest (LSPB through via poses, Craig
    /// §7.5); or one lap in `RUN` of the circle of radius `RADIUS` through the start in the
    /// tool's x-y plane (quintic in the angle), its centre −`RADIUS` along the tool's x.
    fn path(&self, start: &Pose) -> Result<CartesianPath> {
        if self.circle {
            let x = start.rotation * Vector3::x();
            let center = Pose::from_parts(
                Translation3::from(start.translation.vector - RADIUS * x),
                start.rotation,
            );
            return CartesianPath::circle(&center, RADIUS, RUN, 1.0, TimeScaling::Quintic);
        }
        let at = |d: Vector3<f64>| {
            Pose::from_parts(Translation3::from(start.translation.vector + d), start.rotation)
        };
        let end = at(Vector3::new(0.0, STROKE, 0.0));
        let poses = [*start, *start, end, end];
        let times = [0.0, HOLD, HOLD + STROKE_TIME, RUN];
        CartesianPath::via(&poses, &times, 2.0, 2.0)
    }

    fn run(&self) -> Result<Outcome> {
        let s = setup();
        let surface = Pose::from_parts(
            Translation3::from(s.start.translation.vector),
            nalgebra::Rotation3::identity(),
        );
        let task = TaskConstraints::new(&[0, 1, 3, 4, 5], &[2])?;
        let gains = HybridGains::for_environment(30.0, self.ke, s.mass, self.kpf, self.kif)?;
        let mut law =
            HybridPositionForce::new(s.plant.clone(), ConstraintFrame::Fixed(surface), task, gains)?;
        let path = self.path(&s.start)?;
        let down = |f: f64| Vector6::new(0.0, 0.0, -f, 0.0, 0.0, 0.0);
        let (times, values) = if self.step {
            (
                vec![0.0, 0.1, STEP_AT, STEP_AT + self.control_dt],
                vec![down(0.0), down(PRESS), down(PRESS), down(2.0 * PRESS)],
            )
        } else {
            (vec![0.0, 0.1], vec![down(0.0), down(PRESS)])
        };
        let plane = Plane::new(s.start.translation.vector, Vector3::z(), self.ke, 0.0)?
            .with_friction(self.friction, 0.0)?;
        let options = SimOptions {
            tf: RUN,
            dt: self.dt,
            control_dt: Some(self.control_dt),
            q0: Some(s.q0.clone()),
            surfaces: vec![plane],
            wrench_sensor: Some(self.sensor),
            wrench_reference: WrenchProfile::piecewise_linear(times, values)?,
            disturbances: self
                .unmodelled
                .iter()
                .map(|value| Disturbance::JointTorque {
                    value: value.clone(),
                    kind: DisturbanceKind::Constant,
                })
                .collect(),
            ..SimOptions::default()
        };
        let log = simulate(
            &s.plant,
            &mut law,
            &ReferenceSource::Cartesian(path.clone()),
            &options,
        )?;
        let (mut sum, mut count, mut path_error) = (0.0, 0, 0.0f64);
        for k in 0..log.len() {
            let t = log.t[k];
            if t < HOLD || (self.step && (STEP_AT..STEP_AT + SETTLE).contains(&t)) {
                continue;
            }
            let f_d = -log.row(&log.wrench_ref, k)[2];
            let f_n = -log.row(&log.contact_force, k)[2];
            sum += ((f_n - f_d) / f_d).powi(2);
            count += 1;
            let pose = log.row(&log.pose, k);
            let p = Vector3::new(pose[3], pose[7], pose[11]);
            let p_d = path.evaluate(t)?.pose.translation.vector;
            path_error = path_error.max(((p - p_d).xy()).norm());
        }
        Ok(Outcome {
            force_rms: (sum / count as f64).sqrt(),
            path_error,
            log,
        })
    }
}

fn exact() -> WrenchSensor {
    WrenchSensor::new(Vector6::zeros(), None).unwrap()
}

/// The tool's position along the plane at every log row, m.
fn tangential(log: &SimLog) -> Vec<[f64; 2]> {
    (0..log.len())
        .map(|k| {
            let pose = log.row(&log.pose, k);
            [pose[3], pose[7]]
        })
        .collect()
}

/// For k_e from 1e3 to 1e6 N/m at 1 kHz control (the force loop critically damped for each
/// k_e, K_pf = 3, 1, 0, 0): after the transient the normal force holds the command within 2 %
/// RMS and the tool the path within 1 mm; a step of the command from 10 to 20 N moves the
/// path by less than 0.2 mm.
#[test]
fn hybrid_holds_force_and_path_from_soft_to_stiff_at_1_khz() {
    for (ke, kpf) in [(1e3, 3.0), (1e4, 1.0), (1e5, 0.0), (1e6, 0.0)] {
        let steady = Press::new(ke, kpf).run().unwrap();
        let stepped = Press {
            step: true,
            ..Press::new(ke, kpf)
        }
        .run()
        .unwrap();
        let moved = tangential(&steady.log)
            .iter()
            .zip(tangential(&stepped.log))
            .map(|(a, b)| (a[0] - b[0]).hypot(a[1] - b[1]))
            .fold(0.0, f64::max);
        eprintln!(
            "k_e {ke:.0e} N/m, K_pf {kpf}: force RMS {:.4} %, path {:.4} mm; after the step: force RMS {:.4} %, path moved {:.5} mm",
            100.0 * steady.force_rms,
            1e3 * steady.path_error,
            100.0 * stepped.force_rms,
            1e3 * moved
        );
        assert!(
            steady.force_rms < 0.02 && stepped.force_rms < 0.02,
            "k_e {ke:.0e}: force RMS {} / {}",
            steady.force_rms,
            stepped.force_rms
        );
        assert!(
            steady.path_error < 1e-3,
            "k_e {ke:.0e}: path error {} m",
            steady.path_error
        );
        assert!(
            moved < 0.2e-3,
            "k_e {ke:.0e}: the force step moved the path by {moved} m"
        );
        // the step is held: 2·PRESS at the end
        let last = stepped.log.len() - 1;
        let f_n = -stepped.log.row(&stepped.log.contact_force, last)[2];
        assert!(
            (f_n / (2.0 * PRESS) - 1.0).abs() < 0.02,
            "k_e {ke:.0e}: {f_n} N after the step"
        );
    }
}

/// With a noisy (0.2 N), filtered (200 Hz) sensor the loop at k_e = 1e4 N/m still holds the
/// force within 2 % RMS and the path within 1 mm.
#[test]
fn hybrid_tolerates_sensor_noise_and_filter_delay() {
    let sensor = WrenchSensor::new(Vector6::repeat(0.2), Some(200.0)).unwrap();
    let o = Press {
        sensor,
        ..Press::new(1e4, 1.0)
    }
    .run()
    .unwrap();
    eprintln!(
        "noisy sensor: force RMS {:.4} %, path {:.4} mm",
        100.0 * o.force_rms,
        1e3 * o.path_error
    );
    assert!(
        o.force_rms < 0.02 && o.path_error < 1e-3,
        "{} / {} m",
        o.force_rms,
        o.path_error
    );
}

/// Round a circle on a plane with Coulomb friction μ = 0.3 (the surface drags the tool back
/// with 3 N): the sensed wrench, friction included, is decoupled from the motion directions,
/// so the force holds within 2 % RMS and the path within 1 mm (`CartesianPath::circle`).
#[test]
fn hybrid_traces_a_circle_on_a_rough_plane() {
    let o = Press {
        circle: true,
        friction: 0.3,
        ..Press::new(1e4, 1.0)
    }
    .run()
    .unwrap();
    eprintln!(
        "circle with friction: force RMS {:.4} %, path {:.4} mm",
        100.0 * o.force_rms,
        1e3 * o.path_error
    );
    assert!(
        o.force_rms < 0.02 && o.path_error < 1e-3,
        "{} / {} m",
        o.force_rms,
        o.path_error
    );
    // the tool went round: it came within 5 mm of the far side of the circle, 2 R back along
    // the tool's x axis (row-major poses: x axis in entries 0, 4, 8, origin in 3, 7, 11)
    let h0 = &o.log.pose[..16];
    let far_side = Vector3::new(h0[3], h0[7], h0[11]) - 2.0 * RADIUS * Vector3::new(h0[0], h0[4], h0[8]);
    let far = o
        .log
        .pose
        .chunks(16)
        .map(|h| (Vector3::new(h[3], h[7], h[11]) - far_side).norm())
        .fold(f64::INFINITY, f64::min);
    assert!(far < 5e-3, "the tool stayed {far} m from the far side");
}

/// Unmodelled joint torques (a model error the wrench sensor does not see) leave a force error
/// under the proportional force law; the force integral (K_if = 0.2 ωn (1 + K_pf), inside the
/// Routh bound K_vf (1 + K_pf) = 2 ωn (1 + K_pf)) removes it.
#[test]
fn force_integral_removes_the_error_of_a_model_mismatch() {
    let unmodelled = Some(DVector::from_column_slice(&[0.0, 3.0, 0.0, 2.0, 0.0, 1.0, 0.0]));
    let (ke, kpf) = (1e4, 1.0);
    let wn = ((1.0 + kpf) * ke / setup().mass).sqrt();
    let error_at_end = |kif: f64| {
        let o = Press {
            kif,
            unmodelled: unmodelled.clone(),
            ..Press::new(ke, kpf)
        }
        .run()
        .unwrap();
        let last = o.log.len() - 1;
        -o.log.row(&o.log.contact_force, last)[2] / PRESS - 1.0
    };
    let (proportional, integral) = (error_at_end(0.0), error_at_end(0.2 * wn * (1.0 + kpf)));
    eprintln!(
        "model mismatch: force error {:.3} % without the integral, {:.2e} % with it",
        100.0 * proportional,
        100.0 * integral
    );
    assert!(
        proportional.abs() > 0.05,
        "the mismatch should show without the integral: {proportional}"
    );
    assert!(integral.abs() < 1e-3, "the integral leaves {integral}");
}

/// Whether the force loop holds F_d (within 2 % over the last 0.1 s of a 0.4 s press) at
/// stiffness `ke`, control period `control_dt` and force gain `kpf` (ζ = 1 design).
fn force_loop_holds(ke: f64, control_dt: f64, kpf: f64) -> bool {
    let s = setup();
    let plant_dt = control_dt / (control_dt * (ke / s.mass).sqrt() / 0.05).ceil().max(10.0);
    let surface = Pose::from_parts(
        Translation3::from(s.start.translation.vector),
        nalgebra::Rotation3::identity(),
    );
    let task = TaskConstraints::new(&[0, 1, 3, 4, 5], &[2]).unwrap();
    let gains = HybridGains::for_environment(30.0, ke, s.mass, kpf, 0.0).unwrap();
    let mut law =
        HybridPositionForce::new(s.plant.clone(), ConstraintFrame::Fixed(surface), task, gains).unwrap();
    let options = SimOptions {
        tf: 0.4,
        dt: plant_dt,
        control_dt: Some(control_dt),
        q0: Some(s.q0.clone()),
        surfaces: vec![Plane::new(s.start.translation.vector, Vector3::z(), ke, 0.0).unwrap()],
        wrench_sensor: Some(exact()),
        wrench_reference: WrenchProfile::piecewise_linear(
            vec![0.0, 0.1],
            vec![Vector6::zeros(), Vector6::new(0.0, 0.0, -PRESS, 0.0, 0.0, 0.0)],
        )
        .unwrap(),
        log_every: 10,
        ..SimOptions::default()
    };
    let path = CartesianPath::line(
        &s.start,
        &s.start,
        1.0,
        TimeScaling::Quintic,
        Orientation::AxisAngle,
    )
    .unwrap();
    match simulate(&s.plant, &mut law, &ReferenceSource::Cartesian(path), &options) {
        Err(_) => false,
        Ok(log) => (0..log.len())
            .filter(|&k| log.t[k] >= 0.3)
            .all(|k| (-log.row(&log.contact_force, k)[2] / PRESS - 1.0).abs() < 0.02),
    }
}

/// The largest k_e (N/m) the force loop holds at `control_dt`, by bisection in log k_e.
fn stiffness_limit(control_dt: f64, kpf: f64) -> f64 {
    let (mut lo, mut hi) = (1e5f64, 1e9f64);
    assert!(force_loop_holds(lo, control_dt, kpf) && !force_loop_holds(hi, control_dt, kpf));
    while hi / lo > 1.05 {
        let mid = (lo * hi).sqrt();
        if force_loop_holds(mid, control_dt, kpf) {
            lo = mid
        } else {
            hi = mid
        }
    }
    lo
}

/// The course's stiff-environment problem: a sampled force loop on a stiff environment goes
/// unstable. With the ζ = 1 design the environment mode is ωn = √((1 + K_pf) k_e / m), and the
/// loop holds while ωn T stays below a constant: the limit in k_e grows as 1/T² and falls as
/// 1/(1 + K_pf).
#[test]
fn stiff_environment_limit_scales_with_the_control_rate() {
    let mass = setup().mass;
    let mut products = Vec::new();
    for (control_dt, kpf) in [(1e-3, 0.0), (5e-4, 0.0), (1e-3, 1.0)] {
        let ke = stiffness_limit(control_dt, kpf);
        let wn_t = ((1.0 + kpf) * ke / mass).sqrt() * control_dt;
        eprintln!("T = {control_dt:.1e} s, K_pf = {kpf}: k_e limit {ke:.3e} N/m, ωn T = {wn_t:.3}");
        products.push(wn_t);
    }
    for p in &products {
        assert!(
            (p / products[0] - 1.0).abs() < 0.06,
            "ωn T at the limit: {products:?}"
        );
    }
}

/// The decoupling identity of the law: on the exact plant, whatever wrench the tool exerts on
/// the environment (and the sensor reads), the tool's acceleration along the
/// position-controlled directions of {C} is the same; only the force direction feels it. Here
/// {C} moves with the tool and the arm moves.
#[test]
fn motion_directions_do_not_feel_the_contact_wrench() {
    let s = setup();
    let q = s.q0.as_slice();
    let qd = [0.2, -0.1, 0.3, 0.1, -0.2, 0.15, 0.1];
    let task = TaskConstraints::new(&[0, 1, 3, 4, 5], &[2]).unwrap();
    let gains = HybridGains::new(20.0, 1.0, 100.0, 5.0).unwrap();
    let mut law = HybridPositionForce::new(s.plant.clone(), ConstraintFrame::Tool, task, gains).unwrap();
    let mut reference = Reference::at_rest(q, s.start);
    reference.wrench = Vector6::new(1.0, 2.0, -10.0, 0.1, 0.0, 0.2);
    let rt = s.start.rotation.inverse();
    let mut ws = DynamicsWorkspace::new(&s.plant);
    let mut data = Data::new(&s.plant);
    let mut j = nalgebra::Matrix6xX::zeros(7);
    jacobian(&s.plant, &mut data, q, ReferenceFrame::Aligned, &mut j).unwrap();
    // tool acceleration in {C} (tool axes) minus the J̇q̇ both share: Rᵀ J q̈
    let mut acceleration = |w: Vector6<f64>| {
        let (mut tau, mut zdot) = ([0.0; 7], [0.0; 6]);
        let sensed = Sensed {
            q,
            qd: &qd,
            wrench: Some(w),
        };
        law.torque(0.0, &sensed, &reference, &[0.3; 6], &mut tau, &mut zdot)
            .unwrap();
        let (f, n) = (rt * w.fixed_rows::<3>(0), rt * w.fixed_rows::<3>(3));
        let options = DynamicsOptions {
            wrench: Some(Vector6::new(f.x, f.y, f.z, n.x, n.y, n.z)),
            friction: true,
            armature: true,
            ..DynamicsOptions::default()
        };
        let qdd = forward_dynamics(&s.plant, &mut ws, q, &qd, &tau, ForwardMethod::Aba, &options)
            .unwrap()
            .clone();
        let x = &j * qdd;
        let (a, b) = (rt * x.fixed_rows::<3>(0), rt * x.fixed_rows::<3>(3));
        Vector6::new(a.x, a.y, a.z, b.x, b.y, b.z)
    };
    let free = acceleration(Vector6::zeros());
    let pressed = acceleration(Vector6::new(3.0, -2.0, -12.0, 0.4, -0.3, 0.2));
    for k in [0, 1, 3, 4, 5] {
        assert!(
            (free[k] - pressed[k]).abs() < 1e-9,
            "direction {k}: {} vs {}",
            free[k],
            pressed[k]
        );
    }
    assert!(
        (free[2] - pressed[2]).abs() > 1e-3,
        "the force direction must feel the contact"
    );
}
