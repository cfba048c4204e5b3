//! Isotropic configurations (Salisbury & Craig 1982; Craig §8.5): the joint vector inside the
//! limits where the task Jacobian's singular values are all equal (κ = σ₁/σₖ = 1), found by a
//! multi-start Nelder–Mead search that maximises 1/κ.

use nalgebra::{Matrix6, Matrix6xX, SymmetricEigen};
use rayon::prelude::*;

use super::TaskAxes;
use crate::data::Data;
use crate::error::{Error, Result};
use crate::ik::numeric::Rng;
use crate::kinematics::{ReferenceFrame, jacobian};
use crate::model::Model;

/// Options of [`isotropic_configuration`]; `IsotropyOptions::default()` searches the position
/// rows with 8 starts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IsotropyOptions {
    /// Rows of the aligned tool Jacobian that count (default [`TaskAxes::Translation`]).
    pub axes: TaskAxes,
    /// Characteristic length L, m (default 1): the linear rows are divided by L so that a
    /// Jacobian with both linear and angular rows has one unit, [v/L; ω] (Angeles). It has no
    /// effect on κ when only linear or only angular rows are selected.
    pub length: f64,
    /// Random starts inside the joints' sample ranges (default 8).
    pub starts: usize,
    /// Seed of the starts (default 0).
    pub seed: u64,
    /// Objective evaluations per start (default 2000).
    pub max_evaluations: usize,
}

impl Default for IsotropyOptions {
    fn default() -> Self {
        IsotropyOptions {
            axes: TaskAxes::Translation,
            length: 1.0,
            starts: 8,
            seed: 0,
            max_evaluations: 2000,
        }
    }
}

/// The best configuration [`isotropic_configuration`] found.
#[derive(Debug, Clone, PartialEq)]
pub struct Isotropic {
    /// Joint values, rad or m, length n, inside the sample ranges.
    pub q: Vec<f64>,
    /// 1/κ = σₖ/σ₁ ∈ [0, 1] at `q` (1 is isotropic).
    pub inverse_condition: f64,
    /// Objective evaluations over all starts.
    pub evaluations: usize,
}

/// The singular values σ₁ ≥ … ≥ σₖ (k = min(m, n)) of the rows `rows` of the 6×n Jacobian
/// `j`, the linear rows divided by `length`, with no heap allocation: the k×k Gram matrix
/// (A Aᵀ when m ≤ n, else Aᵀ A, so k ≤ 6) sits in a 6×6 block diagonal padded with −1, whose
/// eigenvalues are those of the Gram matrix and the pads. Returns (σ in the first k entries,
/// k). The Gram matrix squares the condition number: σᵢ below about √ε σ₁ ≈ 1.5e-8 σ₁ come out
/// as round-off (tested against nalgebra's SVD to 1e-7 σ₁).
pub(crate) fn task_singular_values(j: &Matrix6xX<f64>, rows: [bool; 6], length: f64) -> ([f64; 6], usize) {
    let mut idx = [0usize; 6];
    let mut m = 0;
    for (r, &on) in rows.iter().enumerate() {
        if on {
            idx[m] = r;
            m += 1;
        }
    }
    let n = j.ncols();
    let scale = |r: usize| if r < 3 { 1.0 / length } else { 1.0 };
    let entry = |a: usize, c: usize| j[(idx[a], c)] * scale(idx[a]);
    let k = m.min(n);
    let mut g = Matrix6::from_diagonal_element(-1.0);
    for a in 0..k {
        for b in 0..=a {
            // G = A Aᵀ (m ≤ n) or Aᵀ A (m > n)
            let v: f64 = if m <= n {
                (0..n).map(|c| entry(a, c) * entry(b, c)).sum()
            } else {
                (0..m).map(|r| entry(r, a) * entry(r, b)).sum()
            };
            g[(a, b)] = v;
            g[(b, a)] = v;
        }
    }
    let mut lambda: [f64; 6] = SymmetricEigen::new(g).eigenvalues.into();
    lambda.sort_by(|x, y| y.total_cmp(x));
    let mut sigma = [0.0; 6];
    for i in 0..k {
        sigma[i] = lambda[i].max(0.0).sqrt();
    }
    (sigma, k)
}

/// 1/κ of the task Jacobian at `q` (0 at a singularity).
fn inverse_condition(
    model: &Model,
    data: &mut Data,
    j: &mut Matrix6xX<f64>,
    q: &[f64],
    o: &IsotropyOptions,
) -> f64 {
    if jacobian(model, data, q, ReferenceFrame::Aligned, j).is_err() {
        return 0.0;
    }
    let (s, k) = task_singular_values(j, o.axes.rows(), o.length);
    if s[0] > 0.0 { s[k - 1] / s[0] } else { 0.0 }
}

/// Maximises 1/κ of the task Jacobian (rows `options.axes` of the aligned tool Jacobian, the
/// linear rows divided by `options.length`) over q inside the joints' sample ranges
/// ([`crate::model::Joint::sample_range`], the position limits where finite): a Nelder–Mead
/// simplex search (reflection 1, expansion 2, contraction ½, shrink ½; trial points clamped
/// into the ranges) from `options.starts` seeded random starts, run in parallel. Reference:
/// Salisbury & Craig (1982), Craig §8.5 (isotropic points); Nelder & Mead (1965).
///
/// Errors: no starts or evaluations, a length that is not finite and > 0.
///
/// ```
/// use jointspace::{model::zoo, analysis::{isotropic_configuration, IsotropyOptions, TaskAxes}};
/// // l₁ = √2 l₂: isotropic at θ₂ = ±135° (Salisbury & Craig).
/// let arm = zoo::planar_2r(2f64.sqrt(), 1.0).unwrap();
/// let opts = IsotropyOptions { axes: TaskAxes::parse("vx vy").unwrap(), ..Default::default() };
/// let best = isotropic_configuration(&arm, &opts).unwrap();
/// assert!(best.inverse_condition > 1.0 - 1e-8);
/// assert!((best.q[1].abs() - 0.75 * std::f64::consts::PI).abs() < 1e-3);
/// ```
pub fn isotropic_configuration(model: &Model, options: &IsotropyOptions) -> Result<Isotropic> {
    if options.starts == 0 || options.max_evaluations == 0 {
        return Err(Error::invalid_argument(
            "starts",
            "need at least one start and one evaluation per start",
        ));
    }
    if !(options.length.is_finite() && options.length > 0.0) {
        return Err(Error::invalid_argument(
            "length",
            format!(
                "characteristic length {} m must be finite and > 0",
                options.length
            ),
        ));
    }
    let ranges: Vec<(f64, f64)> = model.joints().iter().map(|j| j.sample_range()).collect();
    let mut rng = Rng::new(options.seed);
    let starts: Vec<Vec<f64>> = (0..options.starts)
        .map(|_| {
            ranges
                .iter()
                .map(|&(lo, hi)| lo + (hi - lo) * rng.uniform())
                .collect()
        })
        .collect();
    let results: Vec<(Vec<f64>, f64, usize)> = starts
        .into_par_iter()
        .map(|q0| {
            let mut data = Data::new(model);
            let mut j = Matrix6xX::zeros(model.dof());
            let f = |q: &[f64]| -inverse_condition(model, &mut data, &mut j, q, options);
            nelder_mead(f, q0, &ranges, options.max_evaluations)
        })
        .collect();
    let evaluations = results.iter().map(|r| r.2).sum();
    let best = results
        .into_iter()
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .ok_or_else(|| Error::invalid_argument("starts", "no start ran"))?;
    Ok(Isotropic {
        q: best.0,
        inverse_condition: -best.1,
        evaluations,
    })
}

/// Minimises `f` from `x0` inside the box `ranges` by Nelder–Mead with at most `budget`
/// evaluations; returns (x, f(x), evaluations). The simplex and its buffers, sized once,
/// are the only allocations.
fn nelder_mead(
    mut f: impl FnMut(&[f64]) -> f64,
    x0: Vec<f64>,
    ranges: &[(f64, f64)],
    budget: usize,
) -> (Vec<f64>, f64, usize) {
    let n = x0.len();
    let clamp = |x: &mut [f64]| {
        for (v, &(lo, hi)) in x.iter_mut().zip(ranges) {
            *v = v.clamp(lo, hi);
        }
    };
    // vertices: x0 and x0 + 10 % of each range along each axis (stepped back inside the box)
    let mut pts: Vec<Vec<f64>> = vec![x0.clone(); n + 1];
    for i in 0..n {
        let (lo, hi) = ranges[i];
        let step = 0.1 * (hi - lo);
        pts[i + 1][i] = if x0[i] + step <= hi {
            x0[i] + step
        } else {
            x0[i] - step
        };
    }
    let mut fs: Vec<f64> = pts.iter().map(|p| f(p)).collect();
    let mut evals = n + 1;
    let (mut centroid, mut trial, mut trial2) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let along = |c: &[f64], p: &[f64], t: f64, out: &mut Vec<f64>| {
        for k in 0..n {
            out[k] = c[k] + t * (p[k] - c[k]);
        }
        clamp(out);
    };
    let mut order: Vec<usize> = (0..=n).collect();
    while evals < budget {
        order.sort_by(|&a, &b| fs[a].total_cmp(&fs[b]));
        let (best, worst, second) = (order[0], order[n], order[n.saturating_sub(1)]);
        if (fs[worst] - fs[best]).abs() < 1e-15 {
            break;
        }
        centroid.fill(0.0);
        for &v in &order[..n] {
            for k in 0..n {
                centroid[k] += pts[v][k] / n as f64;
            }
        }
        along(&centroid, &pts[worst], -1.0, &mut trial); // reflection
        let fr = f(&trial);
        evals += 1;
        if fr < fs[best] {
            along(&centroid, &pts[worst], -2.0, &mut trial2); // expansion
            let fe = f(&trial2);
            evals += 1;
            if fe < fr {
                pts[worst].copy_from_slice(&trial2);
                fs[worst] = fe;
            } else {
                pts[worst].copy_from_slice(&trial);
                fs[worst] = fr;
            }
        } else if fr < fs[second] {
            pts[worst].copy_from_slice(&trial);
            fs[worst] = fr;
        } else {
            along(&centroid, &pts[worst], 0.5, &mut trial2); // inside contraction
            let fc = f(&trial2);
            evals += 1;
            if fc < fs[worst] {
                pts[worst].copy_from_slice(&trial2);
                fs[worst] = fc;
            } else {
                // shrink towards the best vertex
                centroid.copy_from_slice(&pts[best]);
                for v in 0..=n {
                    if v != best {
                        trial.copy_from_slice(&pts[v]);
                        along(&centroid, &trial, 0.5, &mut pts[v]);
                        fs[v] = f(&pts[v]);
                        evals += 1;
                    }
                }
            }
        }
    }
    let best = (0..=n).min_by(|&a, &b| fs[a].total_cmp(&fs[b])).unwrap_or(0);
    (pts[best].clone(), fs[best], evals)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The padded-Gram singular values agree with nalgebra's SVD of the selected rows, for
    /// m < n, m = n and m > n, with and without the length scaling.
    #[test]
    fn task_singular_values_match_the_svd() {
        let mut rng = Rng::new(5);
        for n in [1, 2, 3, 6, 7] {
            let j = Matrix6xX::from_fn(n, |_, _| 2.0 * rng.uniform() - 1.0);
            for mask in 1u32..64 {
                let rows: [bool; 6] = std::array::from_fn(|r| mask & (1 << r) != 0);
                for length in [1.0, 0.3] {
                    let (s, k) = task_singular_values(&j, rows, length);
                    let picked: Vec<usize> = (0..6).filter(|&r| rows[r]).collect();
                    let a = nalgebra::DMatrix::from_fn(picked.len(), n, |r, c| {
                        let row = picked[r];
                        j[(row, c)] / if row < 3 { length } else { 1.0 }
                    });
                    let mut reference: Vec<f64> = a.singular_values().iter().copied().collect();
                    reference.sort_by(|x, y| y.total_cmp(x));
                    assert_eq!(k, reference.len().min(picked.len().min(n)));
                    for i in 0..k {
                        assert!(
                            (s[i] - reference[i]).abs() < 1e-7 * reference[0].max(1.0),
                            "n {n} mask {mask}"
                        );
                    }
                }
            }
        }
    }
}
