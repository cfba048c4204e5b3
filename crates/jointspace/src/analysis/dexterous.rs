//! The dexterous workspace WS₂ (Craig §4.3 and §8.5): the tool positions the arm reaches in
//! every orientation, measured here as the fraction of a near-uniform set of orientations that
//! inverse kinematics reaches at each given position.

use nalgebra::{Quaternion, Rotation3, Translation3, UnitQuaternion, Vector3};
use rayon::prelude::*;

use crate::error::{Error, Result};
use crate::ik::numeric::Rng;
use crate::ik::{IkOptions, IkSolver, IkWorkspace};
use crate::model::Model;
use crate::spatial::Pose;

/// The generalised golden ratio φ₃ of three dimensions (the real root > 1 of x⁴ = x + 1): the
/// steps 1/φ₃, 1/φ₃², 1/φ₃³ make the additive recurrence with the lowest known discrepancy in
/// three dimensions (Roberts 2018). (The root of x³ = x + 1 would give steps with
/// 1/φ² + 1/φ³ = 1, a set on planes.)
const PHI3: f64 = 1.220_744_084_605_759_5;

/// `count` tool orientations spread near-uniformly over SO(3), deterministic for a `seed`.
///
/// Point k of the three-dimensional Kronecker (R₃) sequence uₖ = frac(s + k (1/φ₃, 1/φ₃²,
/// 1/φ₃³)), shifted by a seeded random s, is mapped to a unit quaternion by Shoemake's
/// uniform-rotation map q = (√(1−u₁) sin 2πu₂, √(1−u₁) cos 2πu₂, √u₁ sin 2πu₃, √u₁ cos 2πu₃)
/// (Shoemake, "Uniform random rotations", Graphics Gems III, 1992). The map carries the
/// uniform measure on the unit cube to the Haar measure on SO(3), so a low-discrepancy set in
/// the cube gives a near-uniform set of rotations (tested: the mean rotation matrix → 0, the
/// rotation angle's density (1 − cos θ)/π, the tool axis uniform on the sphere).
///
/// Errors: `count` = 0.
///
/// ```
/// let r = jointspace::analysis::uniform_rotations(500, 0).unwrap();
/// let mean_zz: f64 = r.iter().map(|r| r[(2, 2)]).sum::<f64>() / 500.0;
/// assert!(mean_zz.abs() < 0.02); // E[R] = 0 under the Haar measure
/// ```
pub fn uniform_rotations(count: usize, seed: u64) -> Result<Vec<Rotation3<f64>>> {
    if count == 0 {
        return Err(Error::invalid_argument("count", "need at least one orientation"));
    }
    let mut rng = Rng::new(seed);
    let shift = [rng.uniform(), rng.uniform(), rng.uniform()];
    let step = [1.0 / PHI3, 1.0 / (PHI3 * PHI3), 1.0 / (PHI3 * PHI3 * PHI3)];
    let tau = std::f64::consts::TAU;
    Ok((0..count)
        .map(|k| {
            let u = |i: usize| (shift[i] + k as f64 * step[i]).fract();
            let (u1, u2, u3) = (u(0), u(1), u(2));
            let (a, b) = ((1.0 - u1).sqrt(), u1.sqrt());
            // Shoemake: (x, y, z, w)
            let q = Quaternion::new(
                b * (tau * u3).cos(),
                a * (tau * u2).sin(),
                a * (tau * u2).cos(),
                b * (tau * u3).sin(),
            );
            UnitQuaternion::from_quaternion(q).to_rotation_matrix()
        })
        .collect())
}

/// `count` tool orientations of a planar arm: `reference` turned about the plane's `normal`
/// (world, any length > 0) by 2πk/count, k = 0..count — the in-plane orientations a planar
/// arm's dexterous workspace asks for (WS₂ of a planar arm is about φ only).
///
/// Errors: `count` = 0, a zero or non-finite normal.
///
/// ```
/// use jointspace::analysis::in_plane_rotations;
/// use nalgebra::{Rotation3, Vector3};
/// let r = in_plane_rotations(&Rotation3::identity(), &Vector3::z(), 4).unwrap();
/// assert!((r[1] * Vector3::x() - Vector3::y()).norm() < 1e-15); // a quarter turn
/// ```
pub fn in_plane_rotations(
    reference: &Rotation3<f64>,
    normal: &Vector3<f64>,
    count: usize,
) -> Result<Vec<Rotation3<f64>>> {
    if count == 0 {
        return Err(Error::invalid_argument("count", "need at least one orientation"));
    }
    let length = normal.norm();
    if !(length.is_finite() && length > 0.0) {
        return Err(Error::invalid_argument(
            "normal",
            "the plane's normal must be finite and non-zero",
        ));
    }
    let axis = nalgebra::Unit::new_unchecked(normal / length);
    let tau = std::f64::consts::TAU;
    Ok((0..count)
        .map(|k| Rotation3::from_axis_angle(&axis, tau * k as f64 / count as f64) * reference)
        .collect())
}

/// For each tool position in `positions` (world frame, m), the fraction of `orientations`
/// (world frame) in which the tool reaches it: a pose counts when [`IkSolver::solve`] with
/// `options` succeeds (closed form where the arm has one; the joint limits respected), with
/// the solve for the previous orientation as the seed. Positions run in parallel on rayon,
/// each worker with its own [`IkWorkspace`]; no allocation per pose.
///
/// WS₂ is the set where the fraction is 1 (Craig §4.3: the dexterous workspace); the
/// fraction itself is a service-region measure. A numeric solver spends all its restarts on
/// each unreachable pose: lower `options.max_restarts` for arms without a closed form.
///
/// Errors: a solver built for another model, bad options, no orientations, a non-finite
/// position.
///
/// ```
/// use jointspace::{ik::IkSolver, model::zoo, analysis::{orientation_fractions, uniform_rotations}};
/// let puma = zoo::puma560().unwrap();
/// let solver = IkSolver::new(&puma);
/// let rotations = uniform_rotations(50, 0).unwrap();
/// let f = orientation_fractions(&puma, &solver, &[[0.5, 0.1, 0.3], [3.0, 0.0, 0.0]], &rotations, &Default::default())
///     .unwrap();
/// assert!(f[0] > 0.0 && f[1] == 0.0); // 3 m is out of reach
/// ```
pub fn orientation_fractions(
    model: &Model,
    solver: &IkSolver,
    positions: &[[f64; 3]],
    orientations: &[Rotation3<f64>],
    options: &IkOptions,
) -> Result<Vec<f64>> {
    if orientations.is_empty() {
        return Err(Error::invalid_argument(
            "orientations",
            "need at least one orientation",
        ));
    }
    if let Some(k) = positions.iter().position(|p| p.iter().any(|v| !v.is_finite())) {
        return Err(Error::invalid_argument(
            "positions",
            format!("position {k} has a non-finite coordinate"),
        ));
    }
    // one solve up front reports bad options or a mismatched solver as an error
    let mut work = IkWorkspace::new(model);
    let mut q = vec![0.0; model.dof()];
    let probe = Pose::from_parts(Translation3::new(0.0, 0.0, 0.0), orientations[0]);
    solver.solve(model, &mut work, &probe, None, options, &mut q)?;
    let n = model.dof();
    Ok(positions
        .par_iter()
        .map_init(
            || (IkWorkspace::new(model), vec![0.0; n], vec![0.0; n]),
            |(work, q, seed), p| {
                let mut reached = 0usize;
                let mut have_seed = false;
                for r in orientations {
                    let target = Pose::from_parts(Translation3::new(p[0], p[1], p[2]), *r);
                    let q0 = have_seed.then_some(seed.as_slice());
                    let ok = solver
                        .solve(model, work, &target, q0, options, q)
                        .is_ok_and(|report| report.success);
                    if ok {
                        reached += 1;
                        seed.copy_from_slice(q);
                        have_seed = true;
                    }
                }
                reached as f64 / orientations.len() as f64
            },
        )
        .collect())
}

/// The dexterous volume at fraction `fraction` ∈ (0, 1]: the number of cells whose
/// orientation fraction (from [`orientation_fractions`], one per cell) is at least `fraction`,
/// times the cell volume `voxel_volume` (m³). `fraction` = 1 gives WS₂'s volume.
///
/// Errors: a fraction outside (0, 1], a voxel volume that is not finite and > 0.
///
/// ```
/// let v = jointspace::analysis::dexterous_volume(&[1.0, 0.5, 1.0, 0.0], 1.0, 1e-3).unwrap();
/// assert!((v - 2e-3).abs() < 1e-18);
/// ```
pub fn dexterous_volume(fractions: &[f64], fraction: f64, voxel_volume: f64) -> Result<f64> {
    if !(fraction > 0.0 && fraction <= 1.0) {
        return Err(Error::invalid_argument(
            "fraction",
            format!("{fraction} must lie in (0, 1]"),
        ));
    }
    if !(voxel_volume.is_finite() && voxel_volume > 0.0) {
        return Err(Error::invalid_argument(
            "voxel_volume",
            format!("{voxel_volume} m³ must be finite and > 0"),
        ));
    }
    // a fraction k/N compared with 1 − ε so that round-off does not drop full cells
    let count = fractions.iter().filter(|&&f| f >= fraction - 1e-12).count();
    Ok(count as f64 * voxel_volume)
}
