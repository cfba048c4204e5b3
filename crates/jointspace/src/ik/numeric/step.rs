//! The damped least-squares step over the free joints and its bounded version, which keeps q
//! inside the joint limits (shared by Newton, LM and the null-space polish). The normal
//! equations are at most 6×6 and solved by a Cholesky factorisation on the stack.

use nalgebra::{Matrix6xX, Vector6};

use super::{limits, Ctx};

/// A symmetric 6×6 matrix (row-major); the Cholesky factor L replaces its lower triangle.
pub(crate) type Mat6 = [[f64; 6]; 6];

/// In-place Cholesky factorisation A = L Lᵀ of the symmetric positive definite `a` (lower
/// triangle read and overwritten); returns the reciprocals of L's diagonal, or `None` if a
/// pivot is not positive.
fn cholesky(a: &mut Mat6) -> Option<[f64; 6]> {
    let mut inv = [0.0; 6];
    for i in 0..6 {
        for j in 0..=i {
            let mut s = a[i][j];
            for k in 0..j {
                s -= a[i][k] * a[j][k];
            }
            if i == j {
                if !(s > 0.0) {
                    return None;
                }
                let d = s.sqrt();
                a[i][i] = d;
                inv[i] = 1.0 / d;
            } else {
                a[i][j] = s * inv[j];
            }
        }
    }
    Some(inv)
}

/// x = (L Lᵀ)⁻¹ b for the factor of [`cholesky`] (`inv`: its reciprocal diagonal).
fn solve(l: &Mat6, inv: &[f64; 6], b: &[f64; 6]) -> [f64; 6] {
    let mut y = [0.0; 6];
    for i in 0..6 {
        let mut s = b[i];
        for k in 0..i {
            s -= l[i][k] * y[k];
        }
        y[i] = s * inv[i];
    }
    for i in (0..6).rev() {
        let mut s = y[i];
        for k in i + 1..6 {
            s -= l[k][i] * y[k];
        }
        y[i] = s * inv[i];
    }
    y
}

/// Column k of J (6 entries, column-major storage), rows weighted by `w`.
#[inline]
fn column(j: &[f64], w: &[f64; 6], k: usize) -> [f64; 6] {
    let c = &j[6 * k..6 * k + 6];
    [w[0] * c[0], w[1] * c[1], w[2] * c[2], w[3] * c[3], w[4] * c[4], w[5] * c[5]]
}

/// G = J W Jᵀ (6×6; `w` the 0/1 row weights), the Gram matrix every step of one linearisation
/// starts from.
pub(crate) fn gram(j: &Matrix6xX<f64>, w: &[f64; 6]) -> Mat6 {
    let js = j.as_slice();
    let mut g: Mat6 = [[0.0; 6]; 6];
    for k in 0..j.ncols() {
        let c = column(js, w, k);
        for r in 0..6 {
            for s in 0..6 {
                g[r][s] += c[r] * c[s];
            }
        }
    }
    g
}

/// Solves the damped normal equations for the step dq into `dq`, over the joints whose column
/// weight `cols[k]` is 1 (0 locks joint k: dq_k = 0): with J_c = J diag(cols),
/// dq = J_cᵀ(J_c J_cᵀ + λI)⁻¹ e when n ≥ m (the minimum-norm step, J⁺e at λ = 0), else
/// dq = (J_cᵀJ_c + λI)⁻¹ J_cᵀ e (least squares). Rows of J and e are weighted by `w` (0 or 1;
/// e is already weighted); `g` is [`gram`] of J. Adds the null-space motion
/// (I − J_c⁺J_c) z over the free joints when n > m and `z` is given. Returns false if singular.
#[allow(clippy::too_many_arguments)]
pub(crate) fn damped_step(j: &Matrix6xX<f64>, g: &Mat6, w: &[f64; 6], m: usize, e: &Vector6<f64>, lambda: f64, cols: &[f64], dq: &mut [f64], z: Option<&[f64]>) -> bool {
    let n = j.ncols();
    let js = j.as_slice();
    let mut a: Mat6 = [[0.0; 6]; 6];
    if n >= m {
        // A = J_c W J_cᵀ + λI (masked rows: identity): G less the locked columns
        a = *g;
        for k in (0..n).filter(|&k| cols[k] == 0.0) {
            let c = column(js, w, k);
            for r in 0..6 {
                for s in 0..6 {
                    a[r][s] -= c[r] * c[s];
                }
            }
        }
        for r in 0..6 {
            a[r][r] += if w[r] == 0.0 { 1.0 } else { lambda };
        }
        let Some(inv) = cholesky(&mut a) else { return false };
        let y = solve(&a, &inv, &[e[0], e[1], e[2], e[3], e[4], e[5]]);
        for (k, (d, &ck)) in dq.iter_mut().zip(cols).enumerate() {
            let c = column(js, w, k);
            *d = ck * (c[0] * y[0] + c[1] * y[1] + c[2] * y[2] + c[3] * y[3] + c[4] * y[4] + c[5] * y[5]);
        }
        if let (Some(z), true) = (z, n > m) {
            // (I − J_c⁺J_c) z = z − J_cᵀ (J_c J_cᵀ + λI)⁻¹ J_c z, on the free joints
            let mut jz = [0.0; 6];
            for (k, (&zk, &ck)) in z.iter().zip(cols).enumerate() {
                let c = column(js, w, k);
                for r in 0..6 {
                    jz[r] += c[r] * ck * zk;
                }
            }
            let y = solve(&a, &inv, &jz);
            for (k, ((d, &zk), &ck)) in dq.iter_mut().zip(z).zip(cols).enumerate() {
                let c = column(js, w, k);
                *d += ck * (zk - (c[0] * y[0] + c[1] * y[1] + c[2] * y[2] + c[3] * y[3] + c[4] * y[4] + c[5] * y[5]));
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
            let cp = column(js, w, p);
            for c in 0..=p {
                if cols[c] == 0.0 {
                    continue;
                }
                let cc = column(js, w, c);
                a[p][c] = (0..6).map(|r| cp[r] * cc[r]).sum();
            }
            a[p][p] += lambda;
            rhs[p] = (0..6).map(|r| cp[r] * e[r]).sum();
        }
        let Some(inv) = cholesky(&mut a) else { return false };
        let x = solve(&a, &inv, &rhs);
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
        let z = if use_z { Some(b.z.as_slice()) } else { None };
        if !damped_step(j, &ctx.gram, &ctx.w, ctx.m, &rest, lambda, b.cols.as_slice(), b.dq.as_mut_slice(), z) {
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
                    let c = column(j.as_slice(), &ctx.w, k);
                    for r in 0..6 {
                        rest[r] -= c[r] * moved;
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
