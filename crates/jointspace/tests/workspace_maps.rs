//! Dexterity maps against closed forms: the 2R arm's manipulability l₁ l₂ |sin θ₂| (Craig
//! §5.8 / the course) and condition number per sample, its GCI (Gosselin & Angeles 1991)
//! against an integral over the annulus written here, the isotropic Cartesian arm
//! (κ = 1, GCI = 1), the allocation-free kernel against `analysis::dexterity` on random
//! arms, determinism and bad input.

mod common;
mod design_arms;

use common::{Rng, random_dh_arm, random_q};
use design_arms::cartesian_ppp;
use jointspace::analysis::{
    DexterityMap, DexterityScratch, MapQuantity, MapRows, Statistic, TaskAxes, Workspace, WorkspaceOptions,
    dexterity, dexterity_map, reachable_workspace, sample_dexterity,
};
use jointspace::model::{DhConvention, zoo};
use jointspace::{Data, Model};

fn workspace(model: &Model, samples: usize, voxel: f64) -> Workspace {
    let options = WorkspaceOptions {
        samples,
        seed: 11,
        voxel: Some(voxel),
        grid: None,
    };
    reachable_workspace(model, &options).unwrap()
}

/// κ of the 2R arm's 2 × 2 Jacobian from its closed form at θ₁ = 0 (κ does not depend on θ₁):
/// J = [[−l₂ s₂, −l₂ s₂], [l₁ + l₂ c₂, l₂ c₂]], σ² = (T ± √(T² − 4D²)) / 2 with T = ‖J‖²_F and
/// D = det J = l₁ l₂ s₂.
fn condition_2r(l1: f64, l2: f64, t2: f64) -> f64 {
    let (s2, c2) = t2.sin_cos();
    let t = 2.0 * (l2 * s2).powi(2) + (l1 + l2 * c2).powi(2) + (l2 * c2).powi(2);
    let d = l1 * l2 * s2;
    let root = (t * t - 4.0 * d * d).max(0.0).sqrt();
    ((t + root) / (t - root)).sqrt()
}

/// θ₂ at radius r (cosine law).
fn elbow(l1: f64, l2: f64, r: f64) -> f64 {
    ((r * r - l1 * l1 - l2 * l2) / (2.0 * l1 * l2))
        .clamp(-1.0, 1.0)
        .acos()
}

/// Per sample: w = l₁ l₂ |sin θ₂| and κ from the closed form, at 2000 random configurations.
#[test]
fn the_2r_arm_per_sample() {
    let (l1, l2) = (1.0, 0.5);
    let arm = zoo::planar_2r(l1, l2).unwrap();
    let mut scratch = DexterityScratch::new(&arm);
    let mut rng = Rng::new(21);
    for _ in 0..2000 {
        let q = [rng.uniform(-3.1, 3.1), rng.uniform(-3.1, 3.1)];
        let d = sample_dexterity(&arm, &mut scratch, &q, MapRows::Position).unwrap();
        assert!(
            (d.manipulability - l1 * l2 * q[1].sin().abs()).abs() < 1e-7,
            "{q:?}"
        );
        if q[1].sin().abs() > 0.05 {
            let kappa = condition_2r(l1, l2, q[1]);
            assert!(
                (d.condition / kappa - 1.0).abs() < 1e-6,
                "{q:?}: {} vs {kappa}",
                d.condition
            );
        }
    }
}

/// The allocation-free kernel (eigenvalues of J Jᵀ) against `dexterity` (an SVD) on random
/// spatial arms of 3 to 7 joints: position rows against `TaskAxes::Translation`, full rows
/// with L = 1 m against `TaskAxes::All`.
#[test]
fn kernel_agrees_with_the_svd() {
    let mut rng = Rng::new(22);
    for n in 3..=7 {
        let (_, arm) = random_dh_arm(&mut rng, n, DhConvention::Standard);
        let (mut scratch, mut data) = (DexterityScratch::new(&arm), Data::new(&arm));
        for _ in 0..50 {
            let q = random_q(&mut rng, &arm);
            for (rows, axes) in [
                (MapRows::Position, TaskAxes::Translation),
                (MapRows::Full { length: 1.0 }, TaskAxes::All),
            ] {
                let fast = sample_dexterity(&arm, &mut scratch, &q, rows).unwrap();
                let svd = dexterity(&arm, &mut data, &q, axes, 1e-12).unwrap();
                let sigma1 = svd.singular_values[0];
                let sigma_min = svd.singular_values[svd.singular_values.len() - 1];
                assert!((fast.sigma_min - sigma_min).abs() < 1e-7 * sigma1, "n {n}");
                let scale = sigma1.powi(svd.singular_values.len() as i32).max(1e-300);
                assert!(
                    (fast.manipulability - svd.manipulability).abs() < 1e-7 * scale,
                    "n {n}"
                );
                if svd.condition < 1e3 {
                    assert!((fast.condition / svd.condition - 1.0).abs() < 1e-5, "n {n}");
                }
            }
        }
    }
}

/// The 2R arm's GCI against ∫ (1/κ(r)) 2πr dr / (π((l₁+l₂)² − (l₁−l₂)²)) by the midpoint rule
/// (1/κ depends on r only, through θ₂), 2 M samples, 1 cm cells: within 2 %; and the mean
/// manipulability of interior cells against l₁ l₂ sin θ₂(r) at their centres.
#[test]
fn gci_of_the_2r_arm() {
    let (l1, l2) = (1.0, 0.5);
    let arm = zoo::planar_2r(l1, l2).unwrap();
    let map = dexterity_map(&arm, &workspace(&arm, 2_000_000, 0.01), MapRows::Position).unwrap();
    let (r0, r1, steps) = (l1 - l2, l1 + l2, 100_000);
    let dr = (r1 - r0) / steps as f64;
    let integral: f64 = (0..steps)
        .map(|i| {
            let r = r0 + (i as f64 + 0.5) * dr;
            2.0 * std::f64::consts::PI * r * dr / condition_2r(l1, l2, elbow(l1, l2, r))
        })
        .sum();
    let exact = integral / (std::f64::consts::PI * (r1 * r1 - r0 * r0));
    let gci = map.global_conditioning_index();
    assert!((gci / exact - 1.0).abs() < 0.02, "GCI {gci}, integral {exact}");
    let w = map.values(MapQuantity::Manipulability, Statistic::Mean);
    for k in (0..w.len()).filter(|&k| map.counts()[k] > 0) {
        let r = map.grid().center(k).norm();
        if (0.6..1.4).contains(&r) {
            let expected = l1 * l2 * elbow(l1, l2, r).sin();
            assert!((w[k] - expected).abs() < 0.02, "r {r}: {} vs {expected}", w[k]);
        }
    }
}

/// A Cartesian arm is isotropic: w = 1, κ = 1 at every sample (J = I on the position rows;
/// the full rows add zero angular rows), so GCI = 1 and all of it is well conditioned.
#[test]
fn cartesian_arm_is_isotropic() {
    let arm = cartesian_ppp([0.6, 0.4, 0.3]);
    let ws = workspace(&arm, 100_000, 0.05);
    for rows in [MapRows::Position, MapRows::Full { length: 0.5 }] {
        let map = dexterity_map(&arm, &ws, rows).unwrap();
        assert!((map.global_conditioning_index() - 1.0).abs() < 1e-9);
        assert_eq!(
            map.well_conditioned_fraction(0.999, Statistic::Mean).unwrap(),
            1.0
        );
        let sigma = if rows == MapRows::Position { 1.0 } else { 2.0 };
        let mean_sigma = map.volume_average(MapQuantity::SigmaMin, Statistic::Max);
        assert!((mean_sigma - sigma).abs() < 1e-9, "{rows:?}");
        assert!((map.joint_space_mean(MapQuantity::InverseCondition) - 1.0).abs() < 1e-9);
    }
}

/// The same map on one thread and on all; slices are NaN where the arm does not reach.
#[test]
fn deterministic_and_sliced() {
    let arm = zoo::planar_2r(1.0, 0.5).unwrap();
    let ws = workspace(&arm, 300_000, 0.05);
    let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    let serial: DexterityMap = one.install(|| dexterity_map(&arm, &ws, MapRows::Position).unwrap());
    assert_eq!(serial, dexterity_map(&arm, &ws, MapRows::Position).unwrap());
    assert_eq!(serial.counts(), ws.hits());
    let slice = serial
        .slice(2, 0.0, MapQuantity::InverseCondition, Statistic::Mean)
        .unwrap();
    let centre = (slice.height / 2) * slice.width + slice.width / 2;
    assert!(slice.values[centre].is_nan());
    assert!(
        slice
            .values
            .iter()
            .filter(|v| !v.is_nan())
            .all(|v| (0.0..=1.0).contains(v))
    );
}

/// Bad input: a characteristic length that is not > 0, a workspace of another model, a
/// threshold outside [0, 1].
#[test]
fn bad_input_is_an_error() {
    let arm = zoo::planar_2r(1.0, 0.5).unwrap();
    let ws = workspace(&arm, 1000, 0.1);
    for length in [0.0, -1.0, f64::NAN] {
        assert!(dexterity_map(&arm, &ws, MapRows::Full { length }).is_err());
    }
    let puma = zoo::puma560().unwrap();
    let message = dexterity_map(&puma, &ws, MapRows::Position)
        .unwrap_err()
        .to_string();
    assert!(message.contains("another model"), "{message}");
    let map = dexterity_map(&arm, &ws, MapRows::Position).unwrap();
    for threshold in [-0.1, 1.5, f64::NAN] {
        assert!(map.well_conditioned_fraction(threshold, Statistic::Mean).is_err());
    }
    let mut scratch = DexterityScratch::new(&arm);
    assert!(sample_dexterity(&arm, &mut scratch, &[0.0], MapRows::Position).is_err());
}
