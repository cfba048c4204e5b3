//! The dexterous workspace WS₂: the near-uniform orientation set, and the fraction of
//! orientations reached at a position against the spherical-cap formula of an arm whose
//! wrist centre reaches a full ball.

use std::f64::consts::{FRAC_PI_2, PI};

use jointspace::analysis::{dexterous_volume, orientation_fractions, uniform_rotations};
use jointspace::ik::{IkOptions, IkSolver};
use jointspace::model::{DhConvention, DhRow, DhTable};
use jointspace::spatial::axis_angle::axis_angle_from_rotation;
use jointspace::{Model, spatial::transl};

/// Haar measure on SO(3): E[R] = 0, the rotation angle has density (1 − cos θ)/π, a body axis
/// is uniform on the sphere (so a band z ∈ [a, b] holds (b − a)/2 of them).
#[test]
fn uniform_rotations_are_near_uniform() {
    let n = 4000;
    let set = uniform_rotations(n, 3).unwrap();
    let mut mean = nalgebra::Matrix3::zeros();
    for r in &set {
        mean += r.matrix() / n as f64;
        assert!(
            (r.matrix().transpose() * r.matrix() - nalgebra::Matrix3::identity())
                .abs()
                .max()
                < 1e-12
        );
    }
    assert!(mean.abs().max() < 0.01, "{mean}");
    // the angle's distribution in 6 bins: P(θ ≤ t) = (t − sin t)/π
    let cdf = |t: f64| (t - t.sin()) / PI;
    let mut bins = [0usize; 6];
    for r in &set {
        let (_, angle) = axis_angle_from_rotation(r);
        bins[((angle / PI * 6.0) as usize).min(5)] += 1;
    }
    for (k, &count) in bins.iter().enumerate() {
        let (a, b) = (k as f64 * PI / 6.0, (k + 1) as f64 * PI / 6.0);
        let expected = cdf(b) - cdf(a);
        assert!(
            (count as f64 / n as f64 - expected).abs() < 0.01,
            "bin {k}: {count} vs {expected}"
        );
    }
    // the tool z axis in 5 bands of equal area
    let mut bands = [0usize; 5];
    for r in &set {
        let z = r.matrix()[(2, 2)];
        bands[(((z + 1.0) / 2.0 * 5.0) as usize).min(4)] += 1;
    }
    for &count in &bands {
        assert!((count as f64 / n as f64 - 0.2).abs() < 0.01, "{bands:?}");
    }
    // deterministic per seed
    assert_eq!(uniform_rotations(10, 3).unwrap(), set[..10].to_vec());
    assert_ne!(uniform_rotations(10, 4).unwrap(), set[..10].to_vec());
    assert!(uniform_rotations(0, 0).is_err());
}

/// Upper arm and forearm 0.5 m, no offsets, unlimited joints: the wrist centre reaches the
/// ball of radius 1 about the shoulder; the tool sits ℓ along z₆.
fn ball_arm(tool: f64) -> Model {
    let rows = vec![
        DhRow::revolute(0.0, 0.0, 0.0, 0.0),
        DhRow::revolute(0.0, -FRAC_PI_2, 0.0, 0.0),
        DhRow::revolute(0.5, 0.0, 0.0, 0.0),
        DhRow::revolute(0.0, -FRAC_PI_2, 0.5, 0.0),
        DhRow::revolute(0.0, FRAC_PI_2, 0.0, 0.0),
        DhRow::revolute(0.0, -FRAC_PI_2, 0.0, 0.0),
    ];
    DhTable::new(DhConvention::Modified, rows)
        .builder("ball")
        .unwrap()
        .tool(transl(0.0, 0.0, tool))
        .build()
        .unwrap()
}

/// The tool at distance ρ from the shoulder in orientation R reaches iff the wrist centre
/// p − ℓ R ẑ lies in the unit ball; R ẑ is uniform on the sphere, so the fraction is the cap
/// (1 − c)/2 with c = (ρ² + ℓ² − 1)/(2ρℓ), clamped to [0, 1].
#[test]
fn fractions_match_the_spherical_cap() {
    let ell = 0.3;
    let arm = ball_arm(ell);
    let solver = IkSolver::new(&arm);
    assert!(solver.has_closed_form());
    let rotations = uniform_rotations(600, 1).unwrap();
    let dir = nalgebra::Vector3::new(1.0, 0.6, 0.4).normalize();
    let rhos = [0.5, 0.8, 0.95, 1.1, 1.25, 1.4];
    let positions: Vec<[f64; 3]> = rhos.iter().map(|&r| (dir * r).into()).collect();
    let fractions =
        orientation_fractions(&arm, &solver, &positions, &rotations, &IkOptions::default()).unwrap();
    for (&rho, &f) in rhos.iter().zip(&fractions) {
        let c = (rho * rho + ell * ell - 1.0) / (2.0 * rho * ell);
        let expected = ((1.0 - c) / 2.0).clamp(0.0, 1.0);
        assert!((f - expected).abs() < 0.02, "ρ = {rho}: {f} vs {expected}");
    }
    assert_eq!(fractions[0], 1.0); // ρ + ℓ < 1: every orientation
    assert_eq!(fractions[5], 0.0); // ρ − ℓ > 1: none
    // the dexterous volume counts the cells with every orientation
    assert_eq!(dexterous_volume(&fractions, 1.0, 0.001).unwrap(), 0.001);
}

/// Joint limits shrink the fractions; bad input is an error.
#[test]
fn limits_and_bad_input() {
    let arm = ball_arm(0.3);
    let solver = IkSolver::new(&arm);
    let rotations = uniform_rotations(200, 0).unwrap();
    let p = [[0.3, 0.2, 0.1]];
    let free = orientation_fractions(&arm, &solver, &p, &rotations, &IkOptions::default()).unwrap();
    let mut table = arm.dh().unwrap().clone();
    table.rows[4] = table.rows[4].clone().limits(-0.5, 0.5); // θ₅ within ±0.5 rad
    let limited = table
        .builder("ball-limited")
        .unwrap()
        .tool(*arm.tool())
        .build()
        .unwrap();
    let limited_solver = IkSolver::new(&limited);
    let f = orientation_fractions(&limited, &limited_solver, &p, &rotations, &IkOptions::default()).unwrap();
    assert_eq!(free[0], 1.0);
    assert!(f[0] < 0.9, "{f:?}");
    assert!(orientation_fractions(&arm, &solver, &p, &[], &IkOptions::default()).is_err());
    assert!(
        orientation_fractions(
            &arm,
            &solver,
            &[[f64::NAN, 0.0, 0.0]],
            &rotations,
            &IkOptions::default()
        )
        .is_err()
    );
    let other = jointspace::model::zoo::planar_2r(1.0, 1.0).unwrap();
    assert!(
        orientation_fractions(
            &arm,
            &IkSolver::new(&other),
            &p,
            &rotations,
            &IkOptions::default()
        )
        .is_err()
    );
    assert!(dexterous_volume(&[1.0], 0.0, 1.0).is_err());
    assert!(dexterous_volume(&[1.0], 1.0, -1.0).is_err());
}

/// The numeric solver (LM with restarts) finds the same fractions as the closed form.
#[test]
fn numeric_ik_agrees_with_the_closed_form() {
    let arm = ball_arm(0.3);
    let solver = IkSolver::new(&arm);
    let rotations = uniform_rotations(100, 2).unwrap();
    let positions = [[0.4, 0.3, 0.2], [0.7, 0.5, 0.4], [0.3, -0.9, 0.1]];
    let closed = orientation_fractions(&arm, &solver, &positions, &rotations, &IkOptions::default()).unwrap();
    let numeric_opts = IkOptions {
        method: jointspace::ik::IkMethod::Dls,
        max_restarts: 20,
        ..Default::default()
    };
    let numeric = orientation_fractions(&arm, &solver, &positions, &rotations, &numeric_opts).unwrap();
    for (c, n) in closed.iter().zip(&numeric) {
        assert!(
            (c - n).abs() <= 0.03,
            "closed form {closed:?}, numeric {numeric:?}"
        );
    }
}

/// The planar 3R's dexterous workspace (Craig §4.3, course §10): p is dexterous when the wrist
/// reaches the whole circle of radius l₃ around it inside the 2R annulus [d, l₁ + l₂],
/// d = |l₁ − l₂|, i.e. |p| ≤ l₁ + l₂ − l₃ and (|p| ≥ l₃ + d or |p| ≤ l₃ − d): a disc, an
/// annulus, both, or nothing, as the lengths dictate.
#[test]
fn the_planar_3r_dexterous_workspace_is_what_the_lengths_dictate() {
    use jointspace::analysis::in_plane_rotations;
    for (l1, l2, l3) in [
        (1.0, 0.8, 0.3),
        (1.0, 0.8, 0.9),
        (1.0, 1.0, 0.5),
        (0.5, 1.0, 0.2),
        (1.0, 0.3, 0.4),
    ] {
        let arm = jointspace::model::zoo::planar_3r(l1, l2, l3).unwrap();
        let solver = IkSolver::new(&arm);
        let rotations =
            in_plane_rotations(&nalgebra::Rotation3::identity(), &nalgebra::Vector3::z(), 36).unwrap();
        let radii: Vec<f64> = (0..=100).map(|k| 0.0201 * k as f64).collect();
        let points: Vec<[f64; 3]> = radii.iter().map(|r| [r * 0.6, r * 0.8, 0.0]).collect();
        let f = orientation_fractions(&arm, &solver, &points, &rotations, &IkOptions::default()).unwrap();
        let d = (l1 - l2).abs();
        let mut dexterous_count = 0;
        for (r, fraction) in radii.iter().zip(&f) {
            let margin = 0.05; // 36 orientations: a short unreachable arc can fall between two
            let inside = *r <= l1 + l2 - l3 - margin && (*r >= l3 + d + margin || *r <= l3 - d - margin);
            let outside = *r > l1 + l2 - l3 + margin || (*r < l3 + d - margin && *r > l3 - d + margin);
            if inside {
                assert_eq!(*fraction, 1.0, "({l1}, {l2}, {l3}), r = {r}");
                dexterous_count += 1;
            } else if outside {
                assert!(*fraction < 1.0, "({l1}, {l2}, {l3}), r = {r}: {fraction}");
            }
        }
        let empty = l3 - d <= 0.0 && l3 + d > l1 + l2 - l3;
        assert_eq!(dexterous_count == 0, empty, "({l1}, {l2}, {l3})");
    }
}
