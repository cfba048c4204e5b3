//! The damped least-squares step over the free joints and its bounded version, which keeps q
//! inside the joint limits (shared by Newton, LM and the null-space polish). The normal
//! equations are at most 6×6 and solved by a Cholesky factorisation on the stack.

use nalgebra::{DVector, Matrix6xX, Vector6};

use super::{limits, Ctx};

/// A symmetric 6×6 matrix (row-major); the Cholesky factor L replaces its lower triangle.
type Mat6 = [[f64; 6]; 6];

/// In-place Cholesky factorisation A = L Lᵀ of the symmetric positive definite `a` (lower
/// triangle read and overwritten); false if a pivot is not positive.
fn cholesky(a: &mut Mat6) -> bool {
    for i in 0..6 {
        for j in 0..=i {
            let mut s = a[i][j];
            for k in 0..j {
                s -= a[i][k] * a[j][k];
            }
            if i == j {
                if !(s > 0.0) {
                    return false;
                }
                a[i][i] = s.sqrt();
            } else {
                a[i][j] = s / a[j][j];
            }
        }
    }
    true
}

/// x = (L Lᵀ)⁻¹ b for the factor of [`cholesky`].
fn solve(l: &Mat6, b: &[f64; 6]) -> [f64; 6] {
    let mut y = [0.0; 6];
    for i in 0..6 {
        let mut s = b[i];
        for k in 0..i {
            s -= l[i][k] * y[k];
        }
        y[i] = s / l[i][i];
    }
    for i in (0..6).rev() {
        let mut s = y[i];
        for k in i + 1..6 {
            s -= l[k][i] * y[k];
        }
        y[i] = s / l[i][i];
    }
    y
}

/// Column k of J (6 entries, column-major storage).
fn column(j: &Matrix6xX<f64>, k: usize) -> &[f64] {
    &j.as_slice()[6 * k..6 * k + 6]
}

/// Solves the damped normal equations for the step dq into `dq`, over the joints whose column
/// weight `cols[k]` is 1 (0 locks joint k: dq_k = 0): with J_c = J diag(cols),
/// dq = J_cᵀ(J_c J_cᵀ + λI)⁻¹ e when n ≥ m (the minimum-norm step, J⁺e at λ = 0), else
/// dq = (J_cᵀJ_c + λI)⁻¹ J_cᵀ e (least squares). Rows of J and e are weighted by `w` (0 or 1;
/// e is already weighted). Adds the null-space motion (I − J_c⁺J_c) z over the free joints
/// when n > m and `z` is given. Returns false if singular.
#[allow(clippy::too_many_arguments)]
pub(crate) fn damped_step(j: &Matrix6xX<f64>, w: &[f64; 6], m: usize, e: &Vector6<f64>, lambda: f64, cols: &DVector<f64>, dq: &mut DVector<f64>, z: Option<&DVector<f64>>) -> bool {
    let n = j.ncols();
    let mut a: Mat6 = [[0.0; 6]; 6];
    if n >= m {
        // A = J_c W Jᵀ_c + λI (masked rows: identity), 6×6
        for k in 0..n {
            if cols[k] == 0.0 {
                continue;
            }
            let c = column(j, k);
            for r in 0..6 {
                let v = w[r] * c[r];
                for s in 0..=r {
                    a[r][s] += v * w[s] * c[s];
                }
            }
        }
        for r in 0..6 {
            a[r][r] += if w[r] == 0.0 { 1.0 } else { lambda };
        }
        if !cholesky(&mut a) {
            return false;
        }
        let y = solve(&a, &[e[0], e[1], e[2], e[3], e[4], e[5]]);
        for k in 0..n {
            let c = column(j, k);
            let s: f64 = (0..6).map(|r| w[r] * c[r] * y[r]).sum();
            dq[k] = cols[k] * s;
        }
        if let (Some(z), true) = (z, n > m) {
            // (I − J_c⁺J_c) z = z − J_cᵀ (J_c J_cᵀ + λI)⁻¹ J_c z, on the free joints
            let mut jz = [0.0; 6];
            for k in 0..n {
                let c = column(j, k);
                let zk = cols[k] * z[k];
                for r in 0..6 {
                    jz[r] += w[r] * c[r] * zk;
                }
            }
            let y = solve(&a, &jz);
            for k in 0..n {
                let c = column(j, k);
                let s: f64 = (0..6).map(|r| w[r] * c[r] * y[r]).sum();
                dq[k] += cols[k] * (z[k] - s);
            }
        }
        true
    } else {
        // n < m ≤ 6: the n×n normal equations, padded to 6×6 (locked joints: identity rows).
        let mut rhs = [0.0; 6];
        for p in n..6 {
            a[p][p] = 1.0;
        }
        for p in 0..n {
            if cols[p] == 0.0 {
                a[p][p] = 1.0;
                continue;
            }
            let cp = column(j, p);
            for c in 0..=p {
                if cols[c] == 0.0 {
                    continue;
                }
                let cc = column(j, c);
                a[p][c] = (0..6).map(|r| w[r] * cp[r] * cc[r]).sum();
            }
            a[p][p] += lambda;
            rhs[p] = (0..6).map(|r| w[r] * cp[r] * e[r]).sum();
        }
        if !cholesky(&mut a) {
            return false;
        }
        let x = solve(&a, &rhs);
        for k in 0..n {
            dq[k] = cols[k] * x[k];
        }
        true
    }
}

/// The damped step of [`damped_step`] with the joint limits as bounds (an active set, as in
/// Flacco et al. 2012, "Prioritized multi-task motion control of redundant robots under hard
/// joint constraints"): a joint whose step would leave its range (and no 2π shift brings it
/// back) is moved exactly to the limit and locked, its motion is taken out of the task error,
/// and the step is solved again over the other joints, which so take over its share of the
/// task. Writes dq into `b.dq` and the trial q + dq, inside the limits, into `b.trial`.
/// Returns false if the normal equations are singular.
pub(crate) fn bounded_step(ctx: &mut Ctx, e: &Vector6<f64>, lambda: f64, use_z: bool) -> bool {
    let n = ctx.model.dof();
    let joints = ctx.model.joints();
    let j = &ctx.data.jacobian;
    let b = &mut ctx.b;
    b.cols.fill(1.0);
    let mut rest = *e;
    for _ in 0..=n {
        let z = if use_z { Some(&b.z) } else { None };
        if !damped_step(j, &ctx.w, ctx.m, &rest, lambda, &b.cols, &mut b.dq, z) {
            return false;
        }
        let mut locked_any = false;
        for k in 0..n {
            if b.cols[k] == 0.0 {
                b.dq[k] = b.trial[k] - b.q[k]; // the locked joint's move to its limit
                continue;
            }
            let v = b.q[k] + b.dq[k];
            match limits::wrapped(&joints[k], v) {
                Some(inside) => b.trial[k] = inside,
                None if v.is_finite() => {
                    let limit = v.clamp(joints[k].limits.lower, joints[k].limits.upper);
                    let moved = limit - b.q[k];
                    b.trial[k] = limit;
                    b.dq[k] = moved;
                    b.cols[k] = 0.0;
                    // e ← e − J_k Δq_k: the task part the locked joint still does
                    let c = column(j, k);
                    for r in 0..6 {
                        rest[r] -= ctx.w[r] * c[r] * moved;
                    }
                    locked_any = true;
                }
                None => return false,
            }
        }
        if !locked_any {
            return true;
        }
    }
    true
}
