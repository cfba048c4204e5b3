//! Force control of a mass against a spring (Craig §11.4) checked against the course's
//! formulas: the steady-state force errors f_dist/α and f_dist/(1 + α) of the three laws, and
//! the error dynamics ë_f + k_vf ė_f + k_pf e_f = 0 of the model-based law. Bad input to the
//! force-control laws of `control::{force, constraints, hybrid, impedance}` is a clear error.

use std::f64::consts::FRAC_PI_2;

use jointspace::Model;
use jointspace::control::*;
use jointspace::drives::WrenchSensor;
use jointspace::model::{Drive, Joint, JointKind, Limits, ModelBuilder, zoo};
use jointspace::sim::{
    Disturbance, DisturbanceKind, Plane, ReferenceSource, SimLog, SimOptions, WrenchProfile, simulate,
};
use jointspace::spatial::{Inertial, Pose, rot_y};
use nalgebra::{DVector, Matrix3, Rotation3, Translation3, Vector3, Vector6};

const MASS: f64 = 2.0; // kg
const STIFFNESS: f64 = 1e3; // N/m
const FORCE: f64 = 20.0; // f_d, N

/// A 1-DoF prismatic joint along world x carrying `MASS`, gravity off; its tool point starts at
/// the origin.
fn slide() -> Model {
    let joint = Joint {
        name: "slide".into(),
        kind: JointKind::Prismatic,
        parent: None,
        placement: Pose::from_parts(Translation3::identity(), rot_y(FRAC_PI_2)), // z → x
        link_frame: Pose::identity(),
        limits: Limits::default(),
        drive: Drive::default(),
    };
    ModelBuilder::new("slide")
        .joint(joint, Inertial::point_mass(MASS, Vector3::zeros()))
        .gravity(Vector3::zeros())
        .build()
        .unwrap()
}

/// The slide pressing the wall x ≥ 0 (stiffness `STIFFNESS`, no damping) with f_d = `FORCE`
/// along +x, continuous control, an exact sensor, the course's f_dist (plant
/// f = m ẍ + k_e x + f_dist, i.e. a joint torque −f_dist).
fn press(law: &mut MassSpringForce, f_dist: f64, tf: f64) -> SimLog {
    let plant = slide();
    let options = SimOptions {
        tf,
        dt: 1e-3,
        q0: Some(DVector::zeros(1)),
        surfaces: vec![Plane::new(Vector3::zeros(), -Vector3::x(), STIFFNESS, 0.0).unwrap()],
        wrench_sensor: Some(WrenchSensor::new(Vector6::zeros(), None).unwrap()),
        wrench_reference: WrenchProfile::constant(Vector6::new(FORCE, 0.0, 0.0, 0.0, 0.0, 0.0)),
        disturbances: vec![Disturbance::JointTorque {
            value: DVector::from_element(1, -f_dist),
            kind: DisturbanceKind::Constant,
        }],
        ..SimOptions::default()
    };
    simulate(
        &plant,
        law,
        &ReferenceSource::Setpoint(DVector::zeros(1)),
        &options,
    )
    .unwrap()
}

/// e_f = f_d − f_e at every log row, f_e what the tool exerts on the wall along +x.
fn force_error(log: &SimLog) -> Vec<f64> {
    log.contact_force.chunks(3).map(|f| FORCE - f[0]).collect()
}

/// Craig §11.4: without f_dist in the law, the model-based law leaves e_ss = f_dist/α and the
/// feedforward and practical laws f_dist/(1 + α), α = m k_pf / k_e; with f_dist known the
/// model-based law has none.
#[test]
fn steady_state_force_errors_are_the_courses() {
    let (kpf, kvf, f_dist) = (400.0, 28.0, 4.0);
    let alpha = MASS * kpf / STIFFNESS; // 0.8
    for (law, expected) in [
        (ForceLaw::Model, f_dist / alpha),
        (ForceLaw::Feedforward, f_dist / (1.0 + alpha)),
        (ForceLaw::Practical, f_dist / (1.0 + alpha)),
    ] {
        let mut controller = MassSpringForce::new(slide(), law, MASS, STIFFNESS, kpf, kvf).unwrap();
        assert!((controller.steady_state_error(f_dist) - expected).abs() < 1e-12);
        let log = press(&mut controller, f_dist, 3.0);
        let e_ss = *force_error(&log).last().unwrap();
        eprintln!("{law:?}: e_ss = {e_ss:.5} N, course {expected:.5} N");
        assert!(
            (e_ss - expected).abs() < 0.01 * expected,
            "{law:?}: e_ss = {e_ss:.5} N, the course gives {expected:.5} N"
        );
    }
    let mut known = MassSpringForce::new(slide(), ForceLaw::Model, MASS, STIFFNESS, kpf, kvf)
        .unwrap()
        .with_known_disturbance(f_dist)
        .unwrap();
    let e_ss = *force_error(&press(&mut known, f_dist, 3.0)).last().unwrap();
    assert!(e_ss.abs() < 1e-6, "known f_dist: e_ss = {e_ss:.3e} N");
}

/// Craig §11.4: the model-based law with f_dist = 0 gives ë_f + k_vf ė_f + k_pf e_f = 0. A
/// least-squares fit of ë_f = −a ė_f − b e_f over the simulated e_f(t) (central differences)
/// recovers ωn = √b and ζ = a / (2√b) within 1 % of the design.
#[test]
fn model_law_force_error_has_the_designed_frequency_and_damping() {
    let (wn, zeta) = (20.0, 0.4);
    let mut controller = MassSpringForce::new(
        slide(),
        ForceLaw::Model,
        MASS,
        STIFFNESS,
        wn * wn,
        2.0 * zeta * wn,
    )
    .unwrap();
    let log = press(&mut controller, 0.0, 2.0);
    let e = force_error(&log);
    let h = log.t[1] - log.t[0];
    let (mut s11, mut s12, mut s22, mut r1, mut r2) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for k in 10..e.len() - 1 {
        let ed = (e[k + 1] - e[k - 1]) / (2.0 * h);
        let edd = (e[k + 1] - 2.0 * e[k] + e[k - 1]) / (h * h);
        // normal equations of edd = −a ed − b e
        s11 += ed * ed;
        s12 += ed * e[k];
        s22 += e[k] * e[k];
        r1 -= edd * ed;
        r2 -= edd * e[k];
    }
    let det = s11 * s22 - s12 * s12;
    let a = (r1 * s22 - r2 * s12) / det;
    let b = (s11 * r2 - s12 * r1) / det;
    let (wn_fit, zeta_fit) = (b.sqrt(), a / (2.0 * b.sqrt()));
    eprintln!("fitted ωn = {wn_fit:.5} rad/s (designed {wn}), ζ = {zeta_fit:.5} (designed {zeta})");
    assert!(
        (wn_fit / wn - 1.0).abs() < 0.01,
        "ωn = {wn_fit:.4} rad/s, designed {wn}"
    );
    assert!(
        (zeta_fit / zeta - 1.0).abs() < 0.01,
        "ζ = {zeta_fit:.4}, designed {zeta}"
    );
    // and the error starts at f_d and dies out
    assert!((e[0] - FORCE).abs() < 1e-9 && e.last().unwrap().abs() < 1e-3);
}

fn message<T: std::fmt::Debug>(r: jointspace::Result<T>) -> String {
    r.unwrap_err().to_string()
}

#[test]
fn bad_force_control_input_is_a_clear_error() {
    let arm = slide();
    let panda = zoo::panda().unwrap();
    // mass-spring laws: one joint, positive m and k_e, finite non-negative gains
    let law = |m: Model, mass, ke, kpf, kvf| MassSpringForce::new(m, ForceLaw::Model, mass, ke, kpf, kvf);
    assert!(message(law(panda.clone(), 1.0, 1e3, 1.0, 1.0)).contains("drive one joint"));
    assert!(message(law(arm.clone(), 0.0, 1e3, 1.0, 1.0)).contains("mass = 0"));
    assert!(message(law(arm.clone(), 1.0, -1e3, 1.0, 1.0)).contains("stiffness"));
    assert!(message(law(arm.clone(), 1.0, 1e3, -1.0, 1.0)).contains("kpf"));
    assert!(message(law(arm.clone(), 1.0, 1e3, 1.0, f64::NAN)).contains("kvf"));
    let ok = law(arm.clone(), 1.0, 1e3, 1.0, 1.0).unwrap();
    assert!(message(ok.clone().with_known_disturbance(f64::INFINITY)).contains("f_dist"));
    assert!(message(ok.check(&panda)).contains("has 1 joints but the plant"));
    // a force law without a sensor in the run
    let options = SimOptions::default();
    let mut no_sensor = ok.clone();
    let err = message(simulate(
        &arm,
        &mut no_sensor,
        &ReferenceSource::Setpoint(DVector::zeros(1)),
        &options,
    ));
    assert!(err.contains("wrench sensor"), "{err}");
    // selections: outside the six directions, overlapping, incomplete
    assert!(message(TaskConstraints::new(&[0, 1, 3, 4, 5], &[6])).contains("outside the six directions"));
    assert!(message(TaskConstraints::new(&[0, 1, 2, 3, 4, 5], &[2])).contains("again under force"));
    assert!(message(TaskConstraints::new(&[0, 1, 3, 4], &[2])).contains("in neither set"));
    // constraint frames that are not poses
    let skew = Rotation3::from_matrix_unchecked(Matrix3::new(1.0, 0.1, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0));
    let task = TaskConstraints::new(&[0, 1, 3, 4, 5], &[2]).unwrap();
    let gains = HybridGains::new(20.0, 1.0, 100.0, 1.0).unwrap();
    let frame = ConstraintFrame::Fixed(Pose::from_parts(Translation3::identity(), skew));
    assert!(message(HybridPositionForce::new(panda.clone(), frame, task, gains)).contains("not orthonormal"));
    let mirror = Rotation3::from_matrix_unchecked(Matrix3::from_diagonal(&Vector3::new(1.0, -1.0, 1.0)));
    let frame = ConstraintFrame::Fixed(Pose::from_parts(Translation3::identity(), mirror));
    assert!(message(HybridPositionForce::new(panda.clone(), frame, task, gains)).contains("det"));
    let frame = ConstraintFrame::Fixed(Pose::from_parts(
        Translation3::new(f64::NAN, 0.0, 0.0),
        Rotation3::identity(),
    ));
    assert!(message(HybridPositionForce::new(panda.clone(), frame, task, gains)).contains("non-finite"));
    // hybrid: bad gains, too few joints for the six directions
    assert!(message(HybridGains::new(20.0, -1.0, 100.0, 1.0)).contains("kpf = -1"));
    assert!(message(HybridGains::new(0.0, 1.0, 100.0, 1.0)).contains("wn"));
    assert!(message(HybridGains::for_environment(20.0, 1e4, 0.0, 1.0, 1.0)).contains("mass"));
    let planar = zoo::planar_3r(1.0, 1.0, 0.5).unwrap();
    let err = message(HybridPositionForce::new(
        planar.clone(),
        ConstraintFrame::Tool,
        task,
        gains,
    ));
    assert!(err.contains("has 3 joints"), "{err}");
    // impedance and admittance: too few joints, bad diagonals, partial inner mask, wrong plant
    let d = Vector6::repeat(10.0);
    assert!(message(Impedance::new(planar.clone(), d, d)).contains("has 3 joints"));
    assert!(message(Impedance::new(panda.clone(), d, -d)).contains("kd = -10"));
    assert!(
        message(
            Impedance::new(panda.clone(), d, d)
                .unwrap()
                .with_inertia(Vector6::zeros())
        )
        .contains("md = 0")
    );
    assert!(
        message(
            Impedance::new(panda.clone(), d, d)
                .unwrap()
                .with_posture(-1.0, 0.0)
        )
        .contains("kn")
    );
    let inner = CartesianGains::critical(30.0).unwrap();
    let xyz = inner.with_mask([true, true, true, false, false, false]).unwrap();
    assert!(message(Admittance::new(panda.clone(), d, d, d, xyz)).contains("all six"));
    assert!(message(Admittance::new(planar, d, d, d, inner)).contains("has 3 joints"));
    let imp = Impedance::new(panda.clone(), d, d).unwrap();
    assert!(message(imp.check(&zoo::puma560().unwrap())).contains("has 7 joints but the plant"));
}
