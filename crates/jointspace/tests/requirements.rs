//! Task requirements by hand on the 2R (course §10): the task's DOF, the payload against
//! statics, the tool speed against J⁻¹, the resolution from encoder counts through J.

use std::f64::consts::{PI, TAU};

use jointspace::analysis::{
    RequirementsWorkspace, TaskAxes, max_tool_speed, payload_capacity, payload_map, positioning_resolution,
    task_fit,
};
use jointspace::drives::{EncoderSide, Sensor};
use jointspace::dynamics::{DynamicsWorkspace, gravity};
use jointspace::model::{DhConvention, DhRow, DhTable, Drive, Limits, zoo};
use jointspace::spatial::{Inertial, transl};
use jointspace::{Model, nalgebra::Vector3};

const G: f64 = 9.81;
const L1: f64 = 0.8;
const L2: f64 = 0.5;
const M1: f64 = 2.0;
const M2: f64 = 1.0;

/// The 2R of Craig Example 6.7 (point masses at the link ends), gravity −y in its plane,
/// effort limits τmax, velocity limits q̇max and gear ratios η.
fn arm(tau_max: [f64; 2], qd_max: [f64; 2], eta: [f64; 2]) -> Model {
    let row = |a: f64, m: f64, l: f64, i: usize| DhRow {
        limits: Limits {
            lower: -PI,
            upper: PI,
            velocity: qd_max[i],
            effort: tau_max[i],
        },
        inertial: Inertial {
            mass: m,
            com: Vector3::new(l, 0.0, 0.0),
            inertia: nalgebra::Matrix3::zeros(),
        },
        drive: Drive {
            gear_ratio: eta[i],
            ..Drive::default()
        },
        ..DhRow::revolute(a, 0.0, 0.0, 0.0)
    };
    DhTable::new(
        DhConvention::Modified,
        vec![row(0.0, M1, L1, 0), row(L1, M2, L2, 1)],
    )
    .builder("2r")
    .unwrap()
    .tool(transl(L2, 0.0, 0.0))
    .gravity(Vector3::new(0.0, -G, 0.0))
    .build()
    .unwrap()
}

/// Circuit assembly (x, y, z, yaw) on the SCARA, a 3-DoF haptic positioner on the Puma, a
/// planar arm asked for z, the 7-DoF Panda on a 6-D task.
#[test]
fn task_dof_examples() {
    let assembly = TaskAxes::parse("vx vy vz wz").unwrap();
    let fit = task_fit(&zoo::scara().unwrap(), assembly, 200, 1, 1e-9).unwrap();
    assert_eq!((fit.task_dof, fit.robot_dof, fit.redundancy), (4, 4, 0));
    assert_eq!((fit.full_rank, fit.min_rank), (200, 4));
    let haptic = task_fit(&zoo::puma560().unwrap(), TaskAxes::Translation, 200, 1, 1e-9).unwrap();
    assert_eq!(
        (haptic.task_dof, haptic.redundancy, haptic.full_rank),
        (3, 3, 200)
    );
    let planar = task_fit(
        &zoo::planar_2r(1.0, 1.0).unwrap(),
        TaskAxes::Translation,
        50,
        1,
        1e-9,
    )
    .unwrap();
    assert_eq!((planar.redundancy, planar.full_rank, planar.min_rank), (-1, 0, 2));
    let panda = task_fit(&zoo::panda().unwrap(), TaskAxes::All, 100, 1, 1e-9).unwrap();
    assert_eq!((panda.redundancy, panda.full_rank), (1, 100));
    // the SCARA cannot roll
    let roll = task_fit(
        &zoo::scara().unwrap(),
        TaskAxes::parse("vx wx").unwrap(),
        20,
        1,
        1e-9,
    )
    .unwrap();
    assert_eq!(roll.full_rank, 0);
    assert!(task_fit(&zoo::scara().unwrap(), assembly, 0, 1, 1e-9).is_err());
}

/// Statics by hand (Craig §5.9, Ex. 6.7): τ₁ = (m₁ + m₂ + m) g l₁ c₁ + (m₂ + m) g l₂ c₁₂,
/// τ₂ = (m₂ + m) g l₂ c₁₂, so m ≤ (τmaxᵢ − Gᵢ)/bᵢ with b₁ = g (l₁ c₁ + l₂ c₁₂), b₂ = g l₂ c₁₂.
#[test]
fn payload_against_statics_by_hand() {
    let model = arm([60.0, 12.0], [1.0; 2], [1.0; 2]);
    let q: [f64; 2] = [0.3, 0.5];
    let (c1, c12) = (q[0].cos(), (q[0] + q[1]).cos());
    let g1 = (M1 + M2) * G * L1 * c1 + M2 * G * L2 * c12;
    let g2 = M2 * G * L2 * c12;
    let bound1 = (60.0 - g1) / (G * (L1 * c1 + L2 * c12));
    let bound2 = (12.0 - g2) / (G * L2 * c12);
    let mut ws = RequirementsWorkspace::new(&model);
    let p = payload_capacity(&model, &mut ws, &q, None).unwrap();
    assert!(
        (p.mass - bound1.min(bound2)).abs() < 1e-12,
        "{p:?} vs {bound1}, {bound2}"
    );
    assert_eq!(p.limiting_joint, Some(if bound1 < bound2 { 0 } else { 1 }));
    assert!(p.self_supporting);
    // the payload as a body on the tool: the limiting joint's gravity torque is at its limit
    let loaded = model
        .clone()
        .with_payload(p.mass, Vector3::zeros(), nalgebra::Matrix3::zeros())
        .unwrap();
    let mut dws = DynamicsWorkspace::new(&loaded);
    let tau = gravity(&loaded, &mut dws, &q, None).unwrap();
    let i = p.limiting_joint.unwrap();
    assert!((tau[i].abs() - [60.0, 12.0][i]).abs() < 1e-9);
    assert!(tau.iter().zip([60.0, 12.0]).all(|(t, e)| t.abs() <= e + 1e-9));
    // too weak to hold itself: capacity 0
    let weak = arm([1.0, 12.0], [1.0; 2], [1.0; 2]);
    let p = payload_capacity(&weak, &mut RequirementsWorkspace::new(&weak), &q, None).unwrap();
    assert!(!p.self_supporting && p.mass == 0.0);
    // the map agrees with the pointwise call
    let map = payload_map(&model, &[0.3, 0.5, -0.2, 1.0, 1.0, -2.0], None).unwrap();
    assert_eq!(map[0], payload_capacity(&model, &mut ws, &q, None).unwrap());
    assert_eq!(map.len(), 3);
    assert!(payload_map(&model, &[0.3], None).is_err());
}

/// v along u: q̇ = J⁻¹ u with J⁻¹ = (1/(l₁ l₂ s₂)) [[l₂ c₁₂, l₂ s₁₂], [−l₁ c₁ − l₂ c₁₂, −l₁ s₁ − l₂ s₁₂]]
/// (Craig Ex. 5.x), speed = minᵢ q̇maxᵢ / |q̇ᵢ|; at the stretched singularity radial is lost and
/// the tangent direction takes J⁺.
#[test]
fn tool_speed_against_inverse_jacobian() {
    let qd_max = [1.5, 2.5];
    let model = arm([1e3; 2], qd_max, [1.0; 2]);
    let mut ws = RequirementsWorkspace::new(&model);
    let q: [f64; 2] = [0.4, 1.1];
    let (s1, c1, s12, c12) = (q[0].sin(), q[0].cos(), (q[0] + q[1]).sin(), (q[0] + q[1]).cos());
    let det = L1 * L2 * q[1].sin();
    for u in [[1.0, 0.0], [0.0, 1.0], [0.6, -0.8]] {
        let qd1 = (L2 * c12 * u[0] + L2 * s12 * u[1]) / det;
        let qd2 = (-(L1 * c1 + L2 * c12) * u[0] - (L1 * s1 + L2 * s12) * u[1]) / det;
        let expected = (qd_max[0] / qd1.abs()).min(qd_max[1] / qd2.abs());
        let s = max_tool_speed(&model, &mut ws, &q, [u[0], u[1], 0.0]).unwrap();
        assert!(
            (s.speed - expected).abs() < 1e-9 * expected,
            "{u:?}: {s:?} vs {expected}"
        );
        assert!(!s.lost);
    }
    // stretched: the radial direction is lost, the tangent has q̇ = [l₁ + l₂, l₂] / ((l₁ + l₂)² + l₂²)
    let t = [-(0.4f64).sin(), (0.4f64).cos(), 0.0];
    let s = max_tool_speed(&model, &mut ws, &[0.4, 0.0], t).unwrap();
    let k = (L1 + L2).powi(2) + L2 * L2;
    let expected = (qd_max[0] / ((L1 + L2) / k)).min(qd_max[1] / (L2 / k));
    assert!((s.speed - expected).abs() < 1e-9 * expected);
    let radial = max_tool_speed(
        &model,
        &mut ws,
        &[0.4, 0.0],
        [(0.4f64).cos(), (0.4f64).sin(), 0.0],
    )
    .unwrap();
    assert!(radial.lost && radial.speed == 0.0);
    assert!(max_tool_speed(&model, &mut ws, &q, [0.0, 0.0, 1.0]).unwrap().lost); // out of the plane
    assert!(max_tool_speed(&model, &mut ws, &q, [0.0; 3]).is_err());
}

/// Encoders of N counts on the motor side through gears η: δqᵢ = 2π/(N ηᵢ); the worst case
/// δx = |J₁₁| δq₁ + |J₁₂| δq₂, δy = |J₂₁| δq₁ + |J₂₂| δq₂, and δp = √(δx² + δy²).
#[test]
fn resolution_by_hand() {
    let eta = [100.0, -50.0];
    let model = arm([1e3; 2], [1.0; 2], eta);
    let mut ws = RequirementsWorkspace::new(&model);
    let q: [f64; 2] = [0.4, 1.1];
    let (s1, c1, s12, c12) = (q[0].sin(), q[0].cos(), (q[0] + q[1]).sin(), (q[0] + q[1]).cos());
    let counts = 2048;
    let enc = Sensor::Encoder {
        counts_per_rev: counts,
        side: EncoderSide::Motor,
    };
    let r = positioning_resolution(&model, &mut ws, &q, &[enc, enc]).unwrap();
    let dq = [TAU / (2048.0 * 100.0), TAU / (2048.0 * 50.0)];
    assert!((r.joint[0] - dq[0]).abs() < 1e-18 && (r.joint[1] - dq[1]).abs() < 1e-18);
    let dx = (L1 * s1 + L2 * s12) * dq[0] + L2 * s12.abs() * dq[1];
    let dy = (L1 * c1 + L2 * c12).abs() * dq[0] + L2 * c12.abs() * dq[1];
    assert!(
        (r.axes[0] - dx).abs() < 1e-15 && (r.axes[1] - dy).abs() < 1e-15,
        "{r:?}"
    );
    assert!(r.axes[2] == 0.0 && (r.axes[5] - (dq[0] + dq[1])).abs() < 1e-15);
    assert!((r.position - dx.hypot(dy)).abs() < 1e-15);
    // joint side: η does not count
    let joint_side = Sensor::Encoder {
        counts_per_rev: counts,
        side: EncoderSide::Joint,
    };
    let r = positioning_resolution(&model, &mut ws, &q, &[joint_side, enc]).unwrap();
    assert!((r.joint[0] - TAU / 2048.0).abs() < 1e-15);
    let tacho = Sensor::Tachometer { noise: 0.0 };
    let err = positioning_resolution(&model, &mut ws, &q, &[enc, tacho])
        .unwrap_err()
        .to_string();
    assert!(err.contains("joint 2") && err.contains("tachometer"), "{err}");
    assert!(positioning_resolution(&model, &mut ws, &q, &[enc]).is_err());
}
