//! Impedance and admittance control checked against their target dynamics
//! M_d ë + B_d ė + K_d e = F_ext: at rest under a constant wrench on the tool the displacement
//! is K_d⁻¹ F_ext (Hooke's law of the target spring), with M_d = Λ(q) and no sensor, with a
//! given M_d and a noisy filtered sensor, and through an admittance around an inner position
//! loop; in free space the tool tracks its reference.

use jointspace::Data;
use jointspace::Model;
use jointspace::control::*;
use jointspace::drives::WrenchSensor;
use jointspace::kinematics::forward_kinematics;
use jointspace::model::zoo;
use jointspace::sim::{Disturbance, DisturbanceKind, ReferenceSource, SimLog, SimOptions, simulate};
use jointspace::spatial::{Pose, rotation_log, transl};
use jointspace::trajectory::{CartesianPath, Orientation, TimeScaling};
use nalgebra::{DVector, Matrix3, Rotation3, Vector3, Vector6};

/// The environment's wrench on the tool, N and N·m, world axes.
fn load() -> Vector6<f64> {
    Vector6::new(6.0, -4.0, 8.0, 0.3, -0.2, 0.4)
}

/// K_d: 500 N/m, 20 N·m/rad.
fn stiffness() -> Vector6<f64> {
    Vector6::new(500.0, 500.0, 500.0, 20.0, 20.0, 20.0)
}

/// B_d near critical for a few kg and a few hundredths of kg·m².
fn damping() -> Vector6<f64> {
    Vector6::new(80.0, 80.0, 80.0, 2.0, 2.0, 2.0)
}

/// M_d for the laws that are given one.
fn inertia() -> Vector6<f64> {
    Vector6::new(2.0, 2.0, 2.0, 0.05, 0.05, 0.05)
}

/// A sensor's noise, a six-axis sensor's order of magnitude: 0.05 N, 0.005 N·m.
fn noise() -> Vector6<f64> {
    Vector6::new(0.05, 0.05, 0.05, 0.005, 0.005, 0.005)
}

fn tool_pose(arm: &Model, q: &[f64]) -> Pose {
    let mut data = Data::new(arm);
    forward_kinematics(arm, &mut data, q).unwrap();
    data.tool_pose
}

/// x − x_d at the log's rows from `from` s on, averaged: [p − p_d; rotation vector of R R_dᵀ].
fn mean_displacement(log: &SimLog, desired: &Pose, from: f64) -> Vector6<f64> {
    let rows: Vec<usize> = (0..log.len()).filter(|&k| log.t[k] >= from).collect();
    let mut sum = Vector6::zeros();
    for &k in &rows {
        let h = log.row(&log.pose, k);
        let r = Rotation3::from_matrix_unchecked(Matrix3::new(
            h[0], h[1], h[2], h[4], h[5], h[6], h[8], h[9], h[10],
        ));
        let dp = Vector3::new(h[3], h[7], h[11]) - desired.translation.vector;
        let dr = rotation_log(&(r * desired.rotation.inverse()));
        sum += Vector6::new(dp.x, dp.y, dp.z, dr.x, dr.y, dr.z);
    }
    sum / rows.len() as f64
}

/// Runs `law` on `arm` held at `q0` under the constant `load()` and checks that the
/// displacement at rest is K_d⁻¹ F_ext within 1 % per component.
fn check_hookes_law(
    arm: &Model,
    law: &mut dyn Controller,
    q0: &[f64],
    sensor: Option<WrenchSensor>,
    control_dt: Option<f64>,
) {
    let options = SimOptions {
        tf: 3.0,
        dt: 1e-3,
        control_dt,
        q0: Some(DVector::from_column_slice(q0)),
        disturbances: vec![Disturbance::ToolWrench {
            value: load(),
            kind: DisturbanceKind::Constant,
        }],
        wrench_sensor: sensor,
        ..SimOptions::default()
    };
    let log = simulate(
        arm,
        law,
        &ReferenceSource::Setpoint(DVector::from_column_slice(q0)),
        &options,
    )
    .unwrap();
    let shift = mean_displacement(&log, &tool_pose(arm, q0), 1.5);
    let expected = load().component_div(&stiffness()); // K_d⁻¹ F_ext
    eprintln!(
        "{}: displacement {:?}, K_d⁻¹F {:?}",
        law.name(),
        shift.as_slice(),
        expected.as_slice()
    );
    for k in 0..6 {
        assert!(
            (shift[k] - expected[k]).abs() < 0.01 * expected[k].abs(),
            "{}: row {k}: {} vs K_d⁻¹F = {}",
            law.name(),
            shift[k],
            expected[k]
        );
    }
}

fn panda_ready() -> (Model, Vec<f64>) {
    let panda = zoo::panda().unwrap();
    let q0 = panda.configuration("ready").unwrap().as_slice().to_vec();
    (panda, q0)
}

#[test]
fn impedance_with_the_arms_own_inertia_needs_no_sensor_and_obeys_hookes_law() {
    let (panda, q0) = panda_ready();
    let mut law = Impedance::new(panda.clone(), damping(), stiffness())
        .unwrap()
        .with_posture(10.0, 2.0)
        .unwrap();
    assert!(!law.reads_wrench());
    check_hookes_law(&panda, &mut law, &q0, None, None);
}

#[test]
fn impedance_with_a_given_inertia_and_a_noisy_filtered_sensor_obeys_hookes_law() {
    let (panda, q0) = panda_ready();
    let mut law = Impedance::new(panda.clone(), damping(), stiffness())
        .unwrap()
        .with_inertia(inertia())
        .unwrap()
        .with_posture(10.0, 2.0)
        .unwrap();
    let sensor = WrenchSensor::new(noise(), Some(100.0)).unwrap();
    check_hookes_law(&panda, &mut law, &q0, Some(sensor), Some(1e-3));
}

#[test]
fn admittance_with_a_noisy_filtered_sensor_obeys_hookes_law() {
    let (panda, q0) = panda_ready();
    let inner = CartesianGains::critical(40.0).unwrap();
    let mut law = Admittance::new(panda.clone(), inertia(), damping(), stiffness(), inner).unwrap();
    let sensor = WrenchSensor::new(noise(), Some(100.0)).unwrap();
    check_hookes_law(&panda, &mut law, &q0, Some(sensor), Some(1e-3));
}

/// In free space (no load) the impedance law with M_d = Λ tracks a straight stroke: with ẍ_d
/// fed forward the target dynamics start at rest on the reference and stay there.
#[test]
fn impedance_tracks_its_reference_in_free_space() {
    let (panda, q0) = panda_ready();
    let start = tool_pose(&panda, &q0);
    let goal = transl(0.0, 0.1, -0.05) * start;
    let path = CartesianPath::line(&start, &goal, 1.5, TimeScaling::Quintic, Orientation::AxisAngle).unwrap();
    let mut law = Impedance::new(panda.clone(), damping(), stiffness())
        .unwrap()
        .with_posture(10.0, 2.0)
        .unwrap();
    let options = SimOptions {
        tf: 2.0,
        q0: Some(DVector::from_column_slice(&q0)),
        ..SimOptions::default()
    };
    let log = simulate(
        &panda,
        &mut law,
        &ReferenceSource::Cartesian(path.clone()),
        &options,
    )
    .unwrap();
    let worst = (0..log.len())
        .map(|k| {
            let h = log.row(&log.pose, k);
            let p_d = path
                .evaluate(log.t[k].min(path.end()))
                .unwrap()
                .pose
                .translation
                .vector;
            (Vector3::new(h[3], h[7], h[11]) - p_d).norm()
        })
        .fold(0.0, f64::max);
    eprintln!("free-space tracking: worst {:.3e} m", worst);
    assert!(worst < 1e-4, "the tool left the path by {worst} m");
}
