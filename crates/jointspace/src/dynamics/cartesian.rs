//! Cartesian-space dynamics F = Mₓ ẍ + Vₓ + Gₓ (Craig §6.12, eq. 6.98–6.99), on all six
//! task rows or on the rows a mask selects (Khatib 1987's operational-space formulation for a
//! task of fewer than six coordinates).

use nalgebra::{DMatrix, DVector, Matrix6, Matrix6xX, Vector3, Vector6};

use super::crba::{crba, factor_mass_matrix, solve_factored};
use super::rnea::newton_euler;
use super::{DynamicsOptions, DynamicsWorkspace};
use crate::error::{Error, Result};
use crate::kinematics::{ReferenceFrame, jacobian};
use crate::model::Model;
use crate::spatial::Motion;

/// Smallest ratio σ_min/σ_max of the Jacobian's singular values accepted as non-singular.
const SINGULAR_RATIO: f64 = 1e-10;

/// The names of the six task rows, world axes at the tool origin: [x y z ωx ωy ωz].
pub const TASK_ROW_NAMES: [&str; 6] = ["x", "y", "z", "ωx", "ωy", "ωz"];

/// The mask that selects all six task rows.
pub const ALL_ROWS: [bool; 6] = [true; 6];

/// The tool's Cartesian dynamics at one (q, q̇), world axes at the tool origin, every field
/// filled by [`cartesian_dynamics`] or [`cartesian_dynamics_masked`].
///
/// **Layout of a masked result.** Rows and columns keep their Cartesian meaning, row k being
/// task row k of [x y z ωx ωy ωz] whether or not it is selected: for a mask selecting m rows,
/// Mₓ holds the m×m matrix (J_m M⁻¹ J_mᵀ)⁻¹ in the selected rows and columns, Vₓ and Gₓ their
/// m entries in the selected rows, and every other entry is exactly zero. So τ = Jᵀ F holds
/// with the full 6×n Jacobian J for any F that is zero outside the mask, and M = Jᵀ Mₓ J when
/// the masked Jacobian J_m is square. [`CartesianDynamics::mask`] and
/// [`CartesianDynamics::dim`] read the selection back (a selected diagonal entry of Mₓ is
/// positive, Mₓ being positive definite on the selected rows).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CartesianDynamics {
    /// Mₓ: Cartesian mass matrix, 6×6 (kg, kg·m, kg·m² by row kinds), zero outside the mask.
    pub mx: Matrix6<f64>,
    /// Vₓ: Cartesian velocity terms, length 6 (N, N·m), zero outside the mask.
    pub vx: Vector6<f64>,
    /// Gₓ: Cartesian gravity terms, length 6 (N, N·m), zero outside the mask.
    pub gx: Vector6<f64>,
    /// J̇q̇: the tool's classical acceleration [a; α] with q̈ = 0 (m/s², rad/s²), all six rows
    /// whatever the mask.
    pub jdot_qd: Vector6<f64>,
}

impl CartesianDynamics {
    /// All zero.
    pub const ZERO: CartesianDynamics = CartesianDynamics {
        mx: Matrix6::new(
            0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
            0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
        ),
        vx: Vector6::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
        gx: Vector6::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
        jdot_qd: Vector6::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    };

    /// The task rows the result is for: row k is selected when Mₓ[(k, k)] > 0.
    ///
    /// ```
    /// use jointspace::{model::zoo, dynamics::*};
    /// use jointspace::dynamics::cartesian::cartesian_dynamics_masked;
    /// let arm = zoo::planar_2r(1.0, 1.0).unwrap();
    /// let mut ws = DynamicsWorkspace::new(&arm);
    /// let xy = [true, true, false, false, false, false];
    /// let cd = cartesian_dynamics_masked(&arm, &mut ws, &[0.3, 1.0], &[0.0; 2], xy, &DynamicsOptions::default()).unwrap();
    /// assert_eq!((cd.mask(), cd.dim()), (xy, 2));
    /// ```
    pub fn mask(&self) -> [bool; 6] {
        std::array::from_fn(|k| self.mx[(k, k)] > 0.0)
    }

    /// Number m of task rows (1 to 6; 0 only for [`CartesianDynamics::ZERO`]).
    pub fn dim(&self) -> usize {
        self.mask().iter().filter(|&&s| s).count()
    }
}

/// The tool's Cartesian dynamics at (`q`, `qd`) on all six task rows: Mₓ (6×6), Vₓ and Gₓ
/// (length 6) with F = Mₓ ẍ + Vₓ + Gₓ, for F = [f; n] the wrench the joints exert at the tool
/// origin and ẍ = [a; α] its classical acceleration, both in world axes (Craig's ⁰J, our
/// `Aligned` frame), so that τ = Jᵀ F. The same as [`cartesian_dynamics_masked`] with
/// [`ALL_ROWS`].
///
/// For a square J (n = 6): Mₓ = J⁻ᵀ M J⁻¹, Vₓ = J⁻ᵀ(V − M J⁻¹ J̇q̇), Gₓ = J⁻ᵀ G (Craig
/// eq. 6.99). For a redundant arm (n > 6) J⁻¹ is replaced by the dynamically consistent
/// generalised inverse J̄ = M⁻¹Jᵀ Mₓ (Khatib 1987): Mₓ = (J M⁻¹ Jᵀ)⁻¹, Vₓ = J̄ᵀV − Mₓ J̇q̇,
/// Gₓ = J̄ᵀG, which equal the square-case formulas when n = 6. J̇q̇ is the tool's classical
/// acceleration with q̈ = 0 (exact, from the Newton–Euler outward pass). `options` gives
/// gravity and armature (friction, if asked, is added to V).
///
/// Errors: [`Error::Singular`] when J has rank < 6 (fewer than 6 joints: the message tells
/// which mask fits, see [`cartesian_dynamics_masked`]; or a singular configuration:
/// σ_min/σ_max < 1e-10).
///
/// ```
/// use jointspace::{model::zoo, Data, dynamics::*};
/// use jointspace::kinematics::{jacobian, ReferenceFrame};
/// let puma = zoo::puma560().unwrap();
/// let mut ws = DynamicsWorkspace::new(&puma);
/// let q = [0.1, -0.5, 0.3, 0.2, 0.6, -0.1];
/// let mx = cartesian_dynamics(&puma, &mut ws, &q, &[0.0; 6], &DynamicsOptions::default()).unwrap().mx;
/// let mut j = nalgebra::Matrix6xX::zeros(6);
/// jacobian(&puma, &mut Data::new(&puma), &q, ReferenceFrame::Aligned, &mut j).unwrap();
/// let m = mass_matrix(&puma, &mut ws, &q, false).unwrap();
/// assert!((j.transpose() * mx * &j - m).abs().max() < 1e-8); // M = Jᵀ Mₓ J
/// let singular = cartesian_dynamics(&puma, &mut ws, &[0.0; 6], &[0.0; 6], &DynamicsOptions::default());
/// assert!(singular.is_err()); // the wrist is singular at q = 0
/// ```
pub fn cartesian_dynamics<'w>(
    model: &Model,
    ws: &'w mut DynamicsWorkspace,
    q: &[f64],
    qd: &[f64],
    options: &DynamicsOptions,
) -> Result<&'w CartesianDynamics> {
    cartesian_dynamics_masked(model, ws, q, qd, ALL_ROWS, options)
}

/// The tool's Cartesian dynamics at (`q`, `qd`) on the task rows `mask` selects (m of the six
/// rows [x y z ωx ωy ωz], world axes at the tool origin): with J_m the m selected rows of the
/// Jacobian (m×n),
///
/// - Mₓ = (J_m M⁻¹ J_mᵀ)⁻¹ (m×m),
/// - Vₓ = Mₓ (J_m M⁻¹ V − J̇_m q̇), Gₓ = Mₓ J_m M⁻¹ G (m),
///
/// so that F_m = Mₓ ẍ_m + Vₓ + Gₓ for the wrench F_m on the selected rows (τ = J_mᵀ F_m) and
/// the selected rows ẍ_m of the tool's acceleration (Khatib 1987, eq. 6–8; Craig eq. 6.99 when
/// J_m is square). A planar 2R arm thus has Cartesian dynamics in [x, y], a planar 3R arm in
/// [x, y, ωz]. The result is laid out in the rows and columns of the six task rows, zero
/// outside the mask (see [`CartesianDynamics`]).
///
/// Errors: [`Error::InvalidArgument`] for a mask that selects nothing; [`Error::Singular`]
/// when the task is rank-deficient: more task rows than joints (the message says how many rows
/// the arm can have), or J_m singular at this q (σ_min/σ_max < 1e-10).
///
/// ```
/// use jointspace::{model::zoo, Data, dynamics::*};
/// use jointspace::dynamics::cartesian::cartesian_dynamics_masked;
/// use jointspace::kinematics::{jacobian, ReferenceFrame};
/// let arm = zoo::planar_2r(1.0, 1.0).unwrap();
/// let mut ws = DynamicsWorkspace::new(&arm);
/// let (q, xy) = ([0.3, 1.2], [true, true, false, false, false, false]);
/// let mx = cartesian_dynamics_masked(&arm, &mut ws, &q, &[0.0; 2], xy, &DynamicsOptions::default()).unwrap().mx;
/// let mut j = nalgebra::Matrix6xX::zeros(2);
/// jacobian(&arm, &mut Data::new(&arm), &q, ReferenceFrame::Aligned, &mut j).unwrap();
/// let m = mass_matrix(&arm, &mut ws, &q, false).unwrap();
/// assert!((j.transpose() * mx * &j - m).abs().max() < 1e-10); // M = J_mᵀ Mₓ J_m
/// let err = cartesian_dynamics(&arm, &mut ws, &q, &[0.0; 2], &DynamicsOptions::default()).unwrap_err();
/// assert!(err.to_string().contains("pass a mask with at most 2 task rows"));
/// ```
pub fn cartesian_dynamics_masked<'w>(
    model: &Model,
    ws: &'w mut DynamicsWorkspace,
    q: &[f64],
    qd: &[f64],
    mask: [bool; 6],
    options: &DynamicsOptions,
) -> Result<&'w CartesianDynamics> {
    let n = model.dof();
    let m = check_mask(mask)?;
    if m > n {
        return Err(Error::Singular {
            reason: format!(
                "Cartesian dynamics on {m} task rows ({}) needs a Jacobian of rank {m}, but the arm has {n} joints; pass a mask with at most {n} task rows (e.g. [x, y] or [x, y, ωz] for a planar arm)",
                row_names(mask)
            ),
        });
    }
    let terms = task_terms(model, ws, q, qd, mask, options)?;
    let (lo, hi) = terms.singular_values;
    if !(lo > SINGULAR_RATIO * hi && lo.is_finite()) {
        return Err(Error::Singular {
            reason: format!(
                "the Jacobian's task rows ({}) are singular at this q (singular values from {lo:.3e} to {hi:.3e}); Cartesian dynamics is undefined there: move away from the singularity or drop a task row from the mask",
                row_names(mask)
            ),
        });
    }
    let mx = invert_masked(&terms.inv_mx, mask).ok_or_else(|| Error::Singular {
        reason: "J M⁻¹ Jᵀ is not positive definite at this q".into(),
    })?;
    ws.cartesian = CartesianDynamics {
        mx,
        vx: mx * (terms.velocity - terms.jdot_qd), // Mₓ (J M⁻¹ V − J̇q̇)
        gx: mx * terms.gravity,                    // Mₓ J M⁻¹ G = J̄ᵀ G
        jdot_qd: terms.jdot_qd,
    };
    Ok(&ws.cartesian)
}

/// The joint-space pieces of Cartesian dynamics on a mask, before Mₓ is inverted: what
/// [`cartesian_dynamics_masked`] inverts strictly and the Cartesian controllers invert with
/// damping. Vectors and matrices in task-row layout, zero outside the mask.
#[derive(Debug, Clone, Copy)]
pub(crate) struct TaskTerms {
    /// Λ⁻¹ = J_m M⁻¹ J_mᵀ (6×6, symmetric).
    pub(crate) inv_mx: Matrix6<f64>,
    /// J_m M⁻¹ V (with friction if asked).
    pub(crate) velocity: Vector6<f64>,
    /// J_m M⁻¹ G.
    pub(crate) gravity: Vector6<f64>,
    /// J̇q̇, all six rows.
    pub(crate) jdot_qd: Vector6<f64>,
    /// (σ_min, σ_max) of J_m (its min(m, n) largest singular values).
    pub(crate) singular_values: (f64, f64),
}

/// The [`TaskTerms`] at (`q`, `qd`) on `mask`. Leaves in `ws`: the aligned Jacobian
/// (`ws.jacobian`), the forward kinematics (`ws.data`, with the tool pose), M (`ws.mass_matrix`,
/// armature as `options` asks), its Cholesky factor (`ws.cholesky`) and Y = M⁻¹ J_mᵀ
/// (`ws.m_inv_jt`, n×6, zero columns outside the mask).
pub(crate) fn task_terms(
    model: &Model,
    ws: &mut DynamicsWorkspace,
    q: &[f64],
    qd: &[f64],
    mask: [bool; 6],
    options: &DynamicsOptions,
) -> Result<TaskTerms> {
    ws.check_model(model)?;
    model.check_q("q", q)?;
    model.check_q("qd", qd)?;
    options.check()?;
    check_mask(mask)?;
    let n = model.dof();
    // The Jacobian also leaves the FK and the joint transforms in ws.data.
    jacobian(model, &mut ws.data, q, ReferenceFrame::Aligned, &mut ws.jacobian)?;
    let j = &ws.jacobian;
    let singular_values = singular_range(&masked_gram(j, mask), rank_bound(mask, n));
    let x = &ws.data.joint_local;
    crba(model, x, &mut ws.composite, &mut ws.mass_matrix, options.armature);
    factor_mass_matrix(model, &ws.mass_matrix, &mut ws.cholesky)?;
    // Y = M⁻¹ J_mᵀ (n×6), A = J_m Y = J_m M⁻¹ J_mᵀ
    let y = &mut ws.m_inv_jt;
    for r in 0..6 {
        let mut col = y.column_mut(r);
        for (k, v) in col.iter_mut().enumerate() {
            *v = if mask[r] { j[(r, k)] } else { 0.0 };
        }
        if mask[r] {
            solve_factored(&ws.cholesky, col.as_mut_slice());
        }
    }
    let mut a = Matrix6::zeros();
    for r in 0..6 {
        for c in 0..6 {
            if mask[r] && mask[c] {
                a[(r, c)] = (0..n).map(|k| j[(r, k)] * y[(k, c)]).sum();
            }
        }
    }
    let a = (a + a.transpose()) * 0.5;
    // V with q̈ = 0 and no gravity; the tip's outward-pass accelerations then give J̇q̇.
    let v = &mut ws.velocity;
    newton_euler(
        model,
        x,
        &mut ws.links,
        Some(qd),
        None,
        &Vector3::zeros(),
        None,
        v.as_mut_slice(),
    );
    if options.friction {
        for (i, joint) in model.joints().iter().enumerate() {
            v[i] += joint.drive.friction(qd[i]);
        }
    }
    let tip = model.tip();
    let p = model.tip_from_joint().translation.vector;
    let (w, wd) = (ws.links.omega[tip], ws.links.omega_dot[tip]);
    let a_tool = ws.links.acceleration[tip] + wd.cross(&p) + w.cross(&w.cross(&p)); // v̇ of the tool origin
    let r = ws.data.joint_world[tip].rotation;
    let jdot_qd = Motion::new(r * a_tool, r * wd).to_vector(); // world axes (a rotation only)
    let g = &mut ws.gravity;
    newton_euler(
        model,
        x,
        &mut ws.links,
        None,
        None,
        &options.base_gravity(model),
        None,
        g.as_mut_slice(),
    );
    Ok(TaskTerms {
        inv_mx: a,
        velocity: project(y, v),
        gravity: project(y, g),
        jdot_qd,
        singular_values,
    })
}

/// Yᵀ b (length 6) for Y (n×6) and b (length n).
#[inline]
pub(crate) fn project(y: &DMatrix<f64>, b: &DVector<f64>) -> Vector6<f64> {
    Vector6::from_fn(|r, _| y.column(r).dot(b))
}

/// J_m J_mᵀ in task-row layout (6×6, zero outside the mask): Σₖ Jₖ Jₖᵀ over the columns.
pub(crate) fn masked_gram(j: &Matrix6xX<f64>, mask: [bool; 6]) -> Matrix6<f64> {
    let mut jjt = Matrix6::zeros();
    for col in j.column_iter() {
        let c = Vector6::from_fn(|r, _| if mask[r] { col[r] } else { 0.0 });
        jjt += c * c.transpose();
    }
    jjt
}

/// The largest singular value and the `rank`-th largest one (σ = √λ of the Gram matrix
/// `gram` = J Jᵀ): the range of J's nonzero singular values when J has full rank `rank`.
pub(crate) fn singular_range(gram: &Matrix6<f64>, rank: usize) -> (f64, f64) {
    let mut eig: [f64; 6] = gram.symmetric_eigenvalues().into();
    eig.sort_by(|a, b| b.total_cmp(a));
    let hi = eig[0].max(0.0).sqrt();
    let lo = eig[rank.clamp(1, 6) - 1].max(0.0).sqrt();
    (lo, hi)
}

/// min(m, n): the rank of a full-rank masked Jacobian with m task rows and n joints.
pub(crate) fn rank_bound(mask: [bool; 6], n: usize) -> usize {
    mask.iter().filter(|&&s| s).count().min(n)
}

/// The number m of selected rows; an error if it is 0.
pub(crate) fn check_mask(mask: [bool; 6]) -> Result<usize> {
    match mask.iter().filter(|&&s| s).count() {
        0 => Err(Error::invalid_argument(
            "mask",
            "selects no task row; select at least one of [x y z ωx ωy ωz] (true where a row is controlled)",
        )),
        m => Ok(m),
    }
}

/// "x, y, ωz": the selected rows' names.
pub(crate) fn row_names(mask: [bool; 6]) -> String {
    TASK_ROW_NAMES
        .iter()
        .zip(mask)
        .filter(|(_, s)| *s)
        .map(|(name, _)| *name)
        .collect::<Vec<_>>()
        .join(", ")
}

/// The inverse of the selected block of `a` (task-row layout), zero outside the mask; `None`
/// unless that block is positive definite. The unselected diagonal is set to 1 for the
/// fixed-size Cholesky (no allocation) and zeroed again after.
pub(crate) fn invert_masked(a: &Matrix6<f64>, mask: [bool; 6]) -> Option<Matrix6<f64>> {
    let mut padded = *a;
    for k in 0..6 {
        if !mask[k] {
            padded[(k, k)] = 1.0;
        }
    }
    let mut inv = padded.cholesky()?.inverse();
    zero_outside(&mut inv, mask);
    Some(inv)
}

/// Zeroes the rows and columns of `m` outside the mask.
pub(crate) fn zero_outside(m: &mut Matrix6<f64>, mask: [bool; 6]) {
    for k in 0..6 {
        if !mask[k] {
            m.row_mut(k).fill(0.0);
            m.column_mut(k).fill(0.0);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn row_names_and_masks() {
        assert_eq!(row_names([true, true, false, false, false, true]), "x, y, ωz");
        assert!(check_mask([false; 6]).is_err());
        assert_eq!(rank_bound(ALL_ROWS, 2), 2);
    }

    #[test]
    fn masked_inverse_is_the_block_inverse() {
        let mask = [true, false, true, false, false, false];
        let mut a = Matrix6::zeros();
        a[(0, 0)] = 2.0;
        a[(0, 2)] = 0.5;
        a[(2, 0)] = 0.5;
        a[(2, 2)] = 1.0;
        let inv = invert_masked(&a, mask).unwrap();
        let det = 2.0 - 0.25;
        assert!((inv[(0, 0)] - 1.0 / det).abs() < 1e-15);
        assert!((inv[(0, 2)] + 0.5 / det).abs() < 1e-15);
        assert_eq!(inv[(1, 1)], 0.0);
    }
}
