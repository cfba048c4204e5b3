//! The sampled reachable workspace against closed forms and independent estimates: the 2R
//! arm's annulus (Craig §8.2), a 2R with joint limits against an area integrated by the arm's
//! closed-form inverse kinematics, a Cartesian PPP arm's box, the Puma 560 against a Monte
//! Carlo estimate binned here, convergence, the standard error against the seed-to-seed
//! spread, and bad input.

mod common;
mod design_arms;

use std::collections::HashSet;
use std::f64::consts::PI;

use common::Rng;
use design_arms::{cartesian_ppp, limited_2r};
use jointspace::analysis::{VoxelGrid, Workspace, WorkspaceOptions, reachable_workspace};
use jointspace::kinematics::forward_kinematics;
use jointspace::model::zoo;
use jointspace::{Data, Error, Model};
use nalgebra::{Matrix3, Vector3};

fn run(model: &Model, samples: usize, voxel: f64, seed: u64) -> Workspace {
    let options = WorkspaceOptions {
        samples,
        seed,
        voxel: Some(voxel),
        grid: None,
    };
    reachable_workspace(model, &options).unwrap()
}

/// Whether the 2R arm reaches (x, y) within its limits: θ₂ = ±acos((r² − l₁² − l₂²)/(2 l₁ l₂)),
/// θ₁ = atan2(y, x) − atan2(l₂ sin θ₂, l₁ + l₂ cos θ₂) (Craig §4.4), θ₁ taken modulo 2π.
fn reachable_2r(x: f64, y: f64, l1: f64, l2: f64, limits: [(f64, f64); 2]) -> bool {
    let c2 = (x * x + y * y - l1 * l1 - l2 * l2) / (2.0 * l1 * l2);
    if c2.abs() > 1.0 {
        return false;
    }
    [c2.acos(), -c2.acos()].into_iter().any(|t2| {
        let t1 = y.atan2(x) - (l2 * t2.sin()).atan2(l1 + l2 * t2.cos());
        let inside = |v: f64, (lo, hi): (f64, f64)| {
            [v - 2.0 * PI, v, v + 2.0 * PI]
                .iter()
                .any(|w| *w >= lo && *w <= hi)
        };
        inside(t1, limits[0]) && inside(t2, limits[1])
    })
}

/// The 2R annulus π((l₁ + l₂)² − (l₁ − l₂)²) (Craig §8.2), 2 M samples, 5 mm cells: within 1 %.
#[test]
fn annulus_area_of_the_2r_arm() {
    let (l1, l2) = (1.0, 0.5);
    let ws = run(&zoo::planar_2r(l1, l2).unwrap(), 2_000_000, 0.005, 1);
    assert!(ws.grid().is_planar());
    let exact = PI * ((l1 + l2).powi(2) - (l1 - l2).powi(2));
    let area = ws.reachable_volume();
    assert!((area / exact - 1.0).abs() < 0.01, "area {area}, exact {exact}");
    assert_eq!(ws.outside(), 0);
}

/// A 2R with limits θ₁ ∈ [−π/3, 2π/3], θ₂ ∈ [0.3, 2.5]: against the area of a 1 mm grid of
/// points tested by closed-form IK; 2 M samples, 5 mm cells, within 1.5 %.
#[test]
fn limited_2r_area_against_inverse_kinematics() {
    let (l1, l2) = (1.0, 0.7);
    let limits = [(-PI / 3.0, 2.0 * PI / 3.0), (0.3, 2.5)];
    let ws = run(&limited_2r(l1, l2, limits), 2_000_000, 0.005, 2);
    let (h, reach) = (0.001, l1 + l2);
    let n = (2.0 * reach / h) as usize;
    let inside = (0..n * n)
        .filter(|&k| {
            let (x, y) = (
                -reach + h * ((k % n) as f64 + 0.5),
                -reach + h * ((k / n) as f64 + 0.5),
            );
            reachable_2r(x, y, l1, l2, limits)
        })
        .count();
    let exact = inside as f64 * h * h;
    let area = ws.reachable_volume();
    assert!((area / exact - 1.0).abs() < 0.015, "area {area}, IK grid {exact}");
}

/// The PPP arm's box t₁ t₂ t₃: exact on a grid aligned with the box, and between the box and
/// the box plus one voxel layer over its surface on a grid sized from the arm.
#[test]
fn cartesian_box_volume() {
    let travel = [0.6, 0.4, 0.3];
    let exact: f64 = travel.iter().product();
    let arm = cartesian_ppp(travel);
    let grid = VoxelGrid::new(Vector3::zeros(), Matrix3::identity(), 0.02, [30, 20, 15], false).unwrap();
    let options = WorkspaceOptions {
        samples: 300_000,
        grid: Some(grid),
        ..Default::default()
    };
    let ws = reachable_workspace(&arm, &options).unwrap();
    assert!(!ws.grid().is_planar());
    assert_eq!((ws.outside(), ws.occupied_count()), (0, 9000));
    assert!((ws.reachable_volume() - exact).abs() < 1e-12);
    // boundary voxels: all but the 28 × 18 × 13 interior ones
    assert_eq!(ws.boundary().len(), 9000 - 28 * 18 * 13);

    let h = 0.01;
    let ws = run(&arm, 2_000_000, h, 3);
    let surface = 2.0 * (travel[0] * travel[1] + travel[1] * travel[2] + travel[0] * travel[2]);
    let volume = ws.reachable_volume();
    assert!(
        volume >= exact * (1.0 - 1e-9) && volume <= exact + surface * h,
        "{volume} vs {exact}"
    );
}

/// The Puma 560 (within its limits) against a Monte Carlo estimate written here: its own
/// generator, forward kinematics, and 5 cm cells keyed by ⌊p / h⌋ in a hash set; 1 M samples
/// each, within 2 %.
#[test]
fn puma_volume_against_independent_monte_carlo() {
    let puma = zoo::puma560().unwrap();
    let (samples, h) = (1_000_000, 0.05);
    let volume = run(&puma, samples, h, 4).reachable_volume();
    let mut rng = Rng::new(44);
    let mut data = Data::new(&puma);
    let mut cells = HashSet::new();
    for _ in 0..samples {
        let q: Vec<f64> = puma
            .joints()
            .iter()
            .map(|j| rng.uniform(j.limits.lower, j.limits.upper))
            .collect();
        forward_kinematics(&puma, &mut data, &q).unwrap();
        let p = data.tool_pose.translation.vector / h;
        cells.insert((p.x.floor() as i64, p.y.floor() as i64, p.z.floor() as i64));
    }
    let independent = cells.len() as f64 * h.powi(3);
    assert!(
        (volume / independent - 1.0).abs() < 0.02,
        "{volume} vs {independent} m³"
    );
}

/// The volume grows towards the annulus as samples accumulate, and the run's last point is the
/// run's volume.
#[test]
fn volume_converges_with_samples() {
    let ws = run(&zoo::planar_2r(1.0, 0.5).unwrap(), 1_000_000, 0.01, 5);
    let exact = 2.0 * PI;
    let curve = ws.convergence();
    assert_eq!(curve.len(), 20);
    assert_eq!(curve[0].0, 100);
    assert_eq!(curve.last().copied(), Some((1_000_000, ws.reachable_volume())));
    assert!(curve.windows(2).all(|w| w[0].0 < w[1].0 && w[0].1 <= w[1].1));
    let error = |i: usize| (curve[i].1 / exact - 1.0).abs();
    assert!(error(0) > 0.5 && error(10) < error(0) && error(19) < error(10) && error(19) < 0.02);
}

/// The Chao1 standard error against the spread of 12 seeds, from sparse (a few hits per cell)
/// to dense sampling: the ratio of the two within [0.6, 1.6], and never zero.
#[test]
fn standard_error_matches_seed_spread() {
    let arm = zoo::planar_2r(1.0, 0.5).unwrap();
    for (samples, voxel) in [(50_000, 0.03), (5_000, 0.05), (200_000, 0.01)] {
        let runs: Vec<Workspace> = (0..12)
            .map(|seed| run(&arm, samples, voxel, 100 + seed))
            .collect();
        let volumes: Vec<f64> = runs.iter().map(|w| w.reachable_volume()).collect();
        let mean = volumes.iter().sum::<f64>() / 12.0;
        let spread = (volumes.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / 11.0).sqrt();
        let se = runs.iter().map(|w| w.volume_standard_error()).sum::<f64>() / 12.0;
        eprintln!(
            "{samples} samples, {voxel} m: SE {se:.3e}, spread {spread:.3e}, ratio {:.2}",
            se / spread
        );
        assert!(runs.iter().all(|w| w.volume_standard_error() > 0.0));
        assert!(
            spread > 0.0 && (0.6..1.6).contains(&(se / spread)),
            "{samples} samples, {voxel} m: SE {se}, spread {spread}"
        );
    }
}

/// One seed gives one result whatever the number of threads; another seed another.
#[test]
fn deterministic_across_thread_counts() {
    let puma = zoo::puma560().unwrap();
    let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    let serial = one.install(|| run(&puma, 100_000, 0.05, 9));
    assert_eq!(serial, run(&puma, 100_000, 0.05, 9));
    assert_ne!(serial.hits(), run(&puma, 100_000, 0.05, 10).hits());
}

/// The planar slice: the 2R arm's hole of radius l₁ − l₂ is empty, its annulus hit; the extent
/// covers the reach.
#[test]
fn slice_of_the_2r_annulus() {
    let ws = run(&zoo::planar_2r(1.0, 0.5).unwrap(), 200_000, 0.02, 6);
    let slice = ws.slice(2, 0.0).unwrap();
    assert_eq!(slice.values.len(), slice.width * slice.height);
    let [u0, u1, v0, v1] = slice.extent;
    assert!(u0 < -1.5 && u1 > 1.5 && v0 < -1.5 && v1 > 1.5);
    let at = |u: f64, v: f64| {
        let c = ((u - u0) / (u1 - u0) * slice.width as f64) as usize;
        let r = ((v - v0) / (v1 - v0) * slice.height as f64) as usize;
        slice.values[r * slice.width + c]
    };
    assert_eq!(at(0.05, 0.05), 0);
    assert!(at(1.0, 0.0) > 0 && at(0.0, -1.0) > 0);
    assert!(matches!(ws.slice(0, 0.0), Err(Error::InvalidArgument { .. })));
}

/// The default grid: the padded box holds about samples / 32 cells, every sample lands in it,
/// and the 2R annulus comes within 3 % (1 M samples, cells of about 1.9 cm).
#[test]
fn default_grid_sized_from_the_arm() {
    let arm = zoo::planar_2r(1.0, 0.5).unwrap();
    let ws = reachable_workspace(&arm, &WorkspaceOptions::default()).unwrap();
    let cells = ws.grid().len() as f64;
    assert!((cells / (1e6 / 32.0) - 1.0).abs() < 0.05, "{cells} cells");
    assert_eq!(ws.hits().iter().map(|&c| c as usize).sum::<usize>(), 1_000_000);
    assert!((ws.reachable_volume() / (2.0 * PI) - 1.0).abs() < 0.03);
    let puma = zoo::puma560().unwrap();
    let options = WorkspaceOptions {
        samples: 100_000,
        ..Default::default()
    };
    let ws = reachable_workspace(&puma, &options).unwrap();
    assert!(!ws.grid().is_planar() && ws.outside() == 0);
    assert_eq!(ws.hits().iter().map(|&c| c as usize).sum::<usize>(), 100_000);
}

/// Bad input is an error with a message, never a panic.
#[test]
fn bad_input_is_an_error() {
    let puma = zoo::puma560().unwrap();
    let zero = WorkspaceOptions {
        samples: 0,
        ..Default::default()
    };
    assert!(
        reachable_workspace(&puma, &zero)
            .unwrap_err()
            .to_string()
            .contains("samples")
    );
    for voxel in [0.0, -0.1, f64::NAN, f64::INFINITY] {
        let options = WorkspaceOptions {
            samples: 1000,
            voxel: Some(voxel),
            ..Default::default()
        };
        assert!(reachable_workspace(&puma, &options).is_err(), "voxel {voxel}");
    }
    let fine = WorkspaceOptions {
        samples: 1000,
        voxel: Some(1e-4),
        ..Default::default()
    };
    let message = reachable_workspace(&puma, &fine).unwrap_err().to_string();
    assert!(
        message.contains("voxels, more than the 16777216 allowed") && message.contains("at least"),
        "{message}"
    );
    assert!(VoxelGrid::new(Vector3::zeros(), Matrix3::identity(), 0.1, [0, 1, 1], false).is_err());
    assert!(VoxelGrid::new(Vector3::zeros(), Matrix3::identity() * 2.0, 0.1, [1, 1, 1], false).is_err());
    let ws = run(&puma, 1000, 0.1, 0);
    assert!(matches!(ws.slice(3, 0.0), Err(Error::InvalidArgument { .. })));
    assert!(matches!(ws.slice(2, 50.0), Err(Error::OutOfRange { .. })));
    assert!(ws.slice(2, f64::NAN).is_err());
}
