//! The circle path against its geometry and its own finite differences: every pose lies at the
//! radius in the plane of the centre's x and y axes, it starts at c + r x̂ and passes c − r x̂
//! half-way, the orientation is held, and the twist and acceleration equal central differences
//! of the evaluated pose and twist.

use jointspace::spatial::{Pose, transl};
use jointspace::trajectory::{CartesianPath, TimeScaling};
use nalgebra::{Rotation3, Translation3, Vector3};

/// A tilted centre frame (a window pane), so that x̂ and ŷ are not world axes.
fn tilted_center() -> Pose {
    let rotation = Rotation3::from_euler_angles(0.4, -0.7, 1.1);
    Pose::from_parts(Translation3::new(0.5, -0.2, 0.8), rotation)
}

#[test]
fn circle_has_its_radius_plane_start_and_held_orientation() {
    let center = tilted_center();
    let (c, r) = (center.translation.vector, 0.15);
    let x: Vector3<f64> = center.rotation.matrix().column(0).into();
    let z: Vector3<f64> = center.rotation.matrix().column(2).into();
    for scaling in [
        TimeScaling::Cubic,
        TimeScaling::Quintic,
        TimeScaling::Lspb { acc: None },
    ] {
        let path = CartesianPath::circle(&center, r, 3.0, 2.0, scaling).unwrap();
        let start = path.evaluate(0.0).unwrap();
        assert!((start.pose.translation.vector - (c + r * x)).norm() < 1e-14);
        assert!(start.twist.norm() < 1e-14, "starts at rest");
        let end = path.evaluate(3.0).unwrap();
        assert!(
            (end.pose.translation.vector - (c + r * x)).norm() < 1e-12,
            "two whole turns"
        );
        assert!(end.twist.norm() < 1e-12, "ends at rest");
        // These profiles are symmetric, s(tf/2) = 1/2: φ = 2π, one of the two turns.
        let half = path.evaluate(1.5).unwrap().pose.translation.vector;
        assert!((half - (c + r * x)).norm() < 1e-12, "one whole turn at t = tf/2");
        for k in 0..=300 {
            let t = 3.0 * k as f64 / 300.0;
            let state = path.evaluate(t).unwrap();
            let d = state.pose.translation.vector - c;
            assert!((d.norm() - r).abs() < 1e-14, "radius at t = {t}");
            assert!(d.dot(&z).abs() < 1e-14, "in the plane at t = {t}");
            assert!((state.pose.rotation.matrix() - center.rotation.matrix()).norm() < 1e-15);
            assert!(state.twist.fixed_rows::<3>(3).norm() == 0.0);
            assert!(state.twist.fixed_rows::<3>(0).dot(&z).abs() < 1e-13);
        }
    }
}

#[test]
fn half_a_turn_reaches_the_opposite_point_counter_clockwise() {
    let center = transl(1.0, 2.0, 0.0);
    let path = CartesianPath::circle(&center, 0.5, 2.0, 0.5, TimeScaling::Quintic).unwrap();
    // Half a turn: at t = tf/2, s = 1/2 and φ = π/2, the point c + r ŷ; at the end c − r x̂.
    let mid = path.evaluate(1.0).unwrap().pose.translation.vector;
    assert!((mid - Vector3::new(1.0, 2.5, 0.0)).norm() < 1e-14, "{mid}");
    let end = path.evaluate(2.0).unwrap().pose.translation.vector;
    assert!((end - Vector3::new(0.5, 2.0, 0.0)).norm() < 1e-14, "{end}");
    let backwards = CartesianPath::circle(&center, 0.5, 2.0, -0.5, TimeScaling::Quintic).unwrap();
    let mid = backwards.evaluate(1.0).unwrap().pose.translation.vector;
    assert!(
        (mid - Vector3::new(1.0, 1.5, 0.0)).norm() < 1e-14,
        "clockwise: {mid}"
    );
}

#[test]
fn twist_and_acceleration_match_finite_differences() {
    let center = tilted_center();
    for scaling in [
        TimeScaling::Cubic,
        TimeScaling::Quintic,
        TimeScaling::Lspb { acc: Some(1.0) },
    ] {
        let path = CartesianPath::circle(&center, 0.2, 3.0, 1.5, scaling).unwrap();
        let h = 1e-5;
        for k in 1..60 {
            let t = 3.0 * k as f64 / 60.0 + 0.0123; // off the LSPB blend knots
            let (before, now, after) = (
                path.evaluate(t - h).unwrap(),
                path.evaluate(t).unwrap(),
                path.evaluate(t + h).unwrap(),
            );
            let v_fd = (after.pose.translation.vector - before.pose.translation.vector) / (2.0 * h);
            let a_fd = (after.twist - before.twist) / (2.0 * h);
            let v = now.twist.fixed_rows::<3>(0).into_owned();
            assert!(
                (v - v_fd).norm() < 1e-8 * (1.0 + v.norm()),
                "ṗ at t = {t}: {v} vs {v_fd}"
            );
            assert!(
                (now.acceleration - a_fd).norm() < 1e-6 * (1.0 + now.acceleration.norm()),
                "p̈ at t = {t}: {} vs {a_fd}",
                now.acceleration
            );
        }
    }
}

#[test]
fn bad_circles_are_errors() {
    let center = transl(0.0, 0.0, 0.0);
    let q = TimeScaling::Quintic;
    for (radius, tf, turns, what) in [
        (0.0, 1.0, 1.0, "radius"),
        (-0.1, 1.0, 1.0, "radius"),
        (f64::NAN, 1.0, 1.0, "radius"),
        (0.1, 0.0, 1.0, "tf"),
        (0.1, -1.0, 1.0, "tf"),
        (0.1, f64::NAN, 1.0, "tf"),
        (0.1, 1.0, f64::NAN, "turns"),
        (0.1, 1.0, 0.0, "turns"),
        (0.1, 1.0, f64::INFINITY, "turns"),
    ] {
        let err = CartesianPath::circle(&center, radius, tf, turns, q)
            .unwrap_err()
            .to_string();
        assert!(err.contains(what), "({radius}, {tf}, {turns}): {err}");
    }
    let mut nan = center;
    nan.translation.vector.x = f64::NAN;
    let err = CartesianPath::circle(&nan, 0.1, 1.0, 1.0, q)
        .unwrap_err()
        .to_string();
    assert!(err.contains("center"), "{err}");
}
