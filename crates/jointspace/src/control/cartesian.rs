//! Cartesian-based control (Craig §10.7, Figs. 10.12–10.15): the inverse-Jacobian and the
//! transpose-Jacobian schemes and the Cartesian model-based (computed-torque) scheme.
//!
//! All three work in world axes at the tool origin, task rows [x y z ωx ωy ωz] (the `Aligned`
//! Jacobian of [`crate::kinematics::jacobian()`]), on the rows a mask selects: a planar 2R arm is
//! controlled in [x, y], a planar 3R arm in [x, y, ωz]. Errors:
//!
//! - pose error e_x = [p_d − p; θk], θk the rotation vector (axis-angle) of R_d Rᵀ
//!   ([`pose_error`]);
//! - velocity error ė_x = twist_d − J q̇.
//!
//! **Near a singularity** the inverse-Jacobian scheme and the Cartesian computed torque invert
//! with damping instead of blowing up, and all three keep a [`SingularityReport`]
//! (see [`CartesianGains::damping`] for the damping and [`crate::control::Controller::report`]
//! for the sentence it gives).

use nalgebra::{DVector, DVectorView, DVectorViewMut, Matrix6, Matrix6xX, SymmetricEigen, Vector6};

use super::joint::{check_io, check_same_arm};
use super::{Controller, JointGains, Reference, Sensed};
use crate::data::Data;
use crate::dynamics::cartesian::{
    TASK_ROW_NAMES, check_mask, invert_masked, masked_gram, project, rank_bound, row_names, singular_range,
    task_terms, zero_outside,
};
use crate::dynamics::{DynamicsOptions, DynamicsWorkspace, gravity};
use crate::error::{Error, Result, check_finite};
use crate::kinematics::{ReferenceFrame, jacobian};
use crate::model::Model;
use crate::spatial::{Pose, rotation_log};

/// The default damping λ of [`CartesianGains`]: damping starts when σ_min/σ_max < 0.01.
pub const DEFAULT_DAMPING: f64 = 0.01;

/// The pose error e_x = [p_d − p; θk] (m, rad) of the tool at `pose` from the `desired` pose,
/// both world poses of the tool: θk is the rotation vector of R_d Rᵀ (world axes), the
/// rotation that takes the tool's orientation to the desired one (Craig §10.7's δx, with the
/// orientation by its axis-angle, eq. 2.80–2.82).
///
/// ```
/// use jointspace::control::cartesian::pose_error;
/// use jointspace::spatial::{Pose, rot_z};
/// use nalgebra::{Translation3, Vector3};
/// let desired = Pose::from_parts(Translation3::new(1.0, 0.0, 0.0), rot_z(0.3));
/// let e = pose_error(&Pose::identity(), &desired);
/// assert!((e.fixed_rows::<3>(0) - Vector3::x()).norm() < 1e-15);
/// assert!((e.fixed_rows::<3>(3) - Vector3::z() * 0.3).norm() < 1e-15);
/// ```
pub fn pose_error(pose: &Pose, desired: &Pose) -> Vector6<f64> {
    let dp = desired.translation.vector - pose.translation.vector; // p_d − p
    let dr = rotation_log(&(desired.rotation * pose.rotation.inverse())); // log(R_d Rᵀ)
    Vector6::new(dp.x, dp.y, dp.z, dr.x, dr.y, dr.z)
}

/// Gains of a Cartesian scheme, per task row [x y z ωx ωy ωz] (world axes at the tool):
/// F = Kp e_x + Kv ė_x on the rows `mask` selects.
///
/// Units: in [`TransposeJacobian`] kp is a stiffness (N/m on the linear rows, N·m/rad on the
/// angular ones) and kv a damping (N·s/m, N·m·s/rad); in [`CartesianComputedTorque`] the servo
/// sees a unit mass, so kp is 1/s² and kv 1/s.
///
/// `damping` λ (dimensionless, 0 ≤ λ < 1) shapes the inverses near a singularity. With
/// σ₁ ≥ … ≥ σ_r the singular values of the masked Jacobian J_m (r = min(m, n)) and
/// ρ = σ_r/σ₁, the inverse is exact while ρ ≥ λ; below, J_m⁺ = J_mᵀ(J_m J_mᵀ + μ I)⁻¹ with
/// μ = λ²σ₁² − σ_r² (damped least squares, Nakamura & Hanafusa 1986, Wampler 1986, with the
/// damping faded in as in Chiaverini 1997: μ is 0 at ρ = λ and grows as ρ falls), which holds
/// the smallest damped value σ_r² + μ at λ²σ₁². [`CartesianComputedTorque`] damps
/// Mₓ = (J_m M⁻¹ J_mᵀ + μ I)⁻¹ with μ = (λ² − ρ²) a₁ (a₁ the largest eigenvalue of
/// J_m M⁻¹ J_mᵀ), switched by the same kinematic ratio ρ, not by the conditioning of
/// J_m M⁻¹ J_mᵀ itself, which also reflects how unequal the link inertias are (a light wrist
/// on a heavy arm) and would damp far from any singularity. λ = 0 turns damping off: the plain
/// inverse, or where that does not exist the pseudo-inverse, which drops singular values below
/// 1e-7 σ₁.
///
/// ```
/// use jointspace::control::CartesianGains;
/// let g = CartesianGains::critical(10.0).unwrap().with_mask([true, true, false, false, false, true]).unwrap();
/// assert_eq!((g.kp[0], g.kv[5], g.task_rows()), (100.0, 20.0, 3));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CartesianGains {
    /// Kp per task row (≥ 0).
    pub kp: Vector6<f64>,
    /// Kv per task row (≥ 0).
    pub kv: Vector6<f64>,
    /// The task rows controlled: true for each of [x y z ωx ωy ωz] in the task.
    pub mask: [bool; 6],
    /// λ: the σ_min/σ_max ratio below which inverses are damped, and the floor they are held
    /// at (0 ≤ λ < 1; [`DEFAULT_DAMPING`]).
    pub damping: f64,
}

impl CartesianGains {
    /// Gains `kp`, `kv` on all six task rows, the default damping.
    pub fn new(kp: Vector6<f64>, kv: Vector6<f64>) -> Result<CartesianGains> {
        let gains = CartesianGains {
            kp,
            kv,
            mask: [true; 6],
            damping: DEFAULT_DAMPING,
        };
        gains.validate()?;
        Ok(gains)
    }

    /// Critically damped unit-mass gains on every row: kp = ωn², kv = 2ωn, `wn` > 0 rad/s (for
    /// [`CartesianComputedTorque`], where the servo sees a unit mass).
    pub fn critical(wn: f64) -> Result<CartesianGains> {
        if !(wn.is_finite() && wn > 0.0) {
            return Err(Error::invalid_argument(
                "wn",
                format!("natural frequency {wn} must be finite and > 0 (rad/s)"),
            ));
        }
        CartesianGains::new(Vector6::repeat(wn * wn), Vector6::repeat(2.0 * wn))
    }

    /// The same gains on the task rows `mask` selects (at least one).
    pub fn with_mask(self, mask: [bool; 6]) -> Result<CartesianGains> {
        let gains = CartesianGains { mask, ..self };
        gains.validate()?;
        Ok(gains)
    }

    /// The same gains with damping λ (0 ≤ λ < 1).
    pub fn with_damping(self, damping: f64) -> Result<CartesianGains> {
        let gains = CartesianGains { damping, ..self };
        gains.validate()?;
        Ok(gains)
    }

    /// Number m of task rows.
    pub fn task_rows(&self) -> usize {
        self.mask.iter().filter(|&&s| s).count()
    }

    /// Finite, non-negative gains, a non-empty mask, 0 ≤ λ < 1.
    fn validate(&self) -> Result<()> {
        for (name, v) in [("kp", &self.kp), ("kv", &self.kv)] {
            check_finite(name, v.as_slice())?;
            if let Some(k) = (0..6).find(|&k| v[k] < 0.0) {
                return Err(Error::invalid_argument(
                    name,
                    format!(
                        "task row {}: {name} = {} < 0 makes unstable gains; use {name} ≥ 0",
                        TASK_ROW_NAMES[k], v[k]
                    ),
                ));
            }
        }
        check_mask(self.mask)?;
        check_damping(self.damping)
    }

    /// F′ or F = Kp e + Kv ė on the mask, zero elsewhere.
    #[inline]
    fn servo(&self, e: &Vector6<f64>, ed: &Vector6<f64>) -> Vector6<f64> {
        Vector6::from_fn(|k, _| {
            if self.mask[k] {
                self.kp[k] * e[k] + self.kv[k] * ed[k]
            } else {
                0.0
            }
        })
    }
}

/// Errors unless 0 ≤ λ < 1.
fn check_damping(damping: f64) -> Result<()> {
    if !(0.0..1.0).contains(&damping) {
        return Err(Error::invalid_argument(
            "damping",
            format!(
                "λ = {damping} must lie in [0, 1): it is the σ_min/σ_max ratio below which inverses are damped ({DEFAULT_DAMPING} by default, 0 for none)"
            ),
        ));
    }
    Ok(())
}

/// How close to singular a Cartesian controller came over its evaluations so far.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SingularityReport {
    /// Number of `torque` evaluations.
    pub evaluations: usize,
    /// How many of them were damped.
    pub damped: usize,
    /// The smallest σ_min/σ_max seen (1 before any evaluation).
    pub min_ratio: f64,
    /// The time t (s) of that evaluation.
    pub t_at_min: f64,
}

impl Default for SingularityReport {
    fn default() -> Self {
        SingularityReport {
            evaluations: 0,
            damped: 0,
            min_ratio: 1.0,
            t_at_min: 0.0,
        }
    }
}

impl SingularityReport {
    /// Records one evaluation at time `t` with ratio `ratio`, damped or not.
    pub(crate) fn record(&mut self, t: f64, ratio: f64, damped: bool) {
        self.evaluations += 1;
        self.damped += usize::from(damped);
        if ratio < self.min_ratio || self.evaluations == 1 {
            self.min_ratio = ratio;
            self.t_at_min = t;
        }
    }

    /// The sentence of [`Controller::report`]: `law` names the controller, `what` the matrix
    /// whose ratio was watched, `damping` its λ (`None`: the law needs no inverse).
    pub(crate) fn sentence(&self, law: &str, what: &str, damping: Option<f64>) -> Option<String> {
        if self.evaluations == 0 {
            return None;
        }
        let where_ = format!(
            "{law}: over {} evaluations {what} came closest to singular at t = {:.4} s, where σ_min/σ_max = {:.3e}",
            self.evaluations, self.t_at_min, self.min_ratio
        );
        Some(match damping {
            Some(lambda) if self.damped > 0 => format!(
                "{where_}; {} evaluations ({:.1} %) were damped (λ = {lambda}), and there the tool lags its reference. Keep the path away from that configuration, or raise λ for smaller torques at the cost of tracking.",
                self.damped,
                100.0 * self.damped as f64 / self.evaluations as f64
            ),
            Some(lambda) => format!("{where_}; no evaluation needed damping (it starts below λ = {lambda})."),
            None if self.min_ratio < 1e-3 => format!(
                "{where_}; the transpose scheme needs no inverse, but near there the joints cannot push the tool along the lost direction, so expect a tracking error: keep the path away from that configuration."
            ),
            None => format!("{where_}; that is well conditioned."),
        })
    }
}

/// ρ = σ_r/σ₁ from the `rank` largest singular values (σ_r, σ₁) of a Jacobian (0 for a zero
/// Jacobian).
#[inline]
pub(crate) fn ratio_of((lo, hi): (f64, f64)) -> f64 {
    if hi > 0.0 { lo / hi } else { 0.0 }
}

/// A damped inverse of the symmetric positive semi-definite `gram` (6×6, task-row layout) on
/// its `rank` largest eigenvalues e₁ ≥ … ≥ e_r: Σᵢ uᵢuᵢᵀ/(eᵢ + μ) with μ = (λ² − ρ²) e₁ while
/// the Jacobian's ratio ρ < λ, else μ = 0; zero outside `mask`. For `gram` = J_m J_mᵀ
/// (ρ² = e_r/e₁) this holds the smallest damped eigenvalue e_r + μ at λ²e₁. Returns the
/// inverse and whether it was damped. Fixed-size (no allocation).
pub(crate) fn damped_inverse(
    gram: &Matrix6<f64>,
    rank: usize,
    rho: f64,
    lambda: f64,
    mask: [bool; 6],
) -> (Matrix6<f64>, bool) {
    let damped = rho < lambda;
    if !damped && rank == mask.iter().filter(|&&s| s).count() {
        // Full row rank and well conditioned: the plain inverse by Cholesky (about 4 µs
        // cheaper than the eigen-decomposition on a 6×6).
        if let Some(inv) = invert_masked(gram, mask) {
            return (inv, false);
        }
    }
    let eig = SymmetricEigen::new(*gram);
    let mut order = [0, 1, 2, 3, 4, 5];
    order.sort_by(|&a, &b| eig.eigenvalues[b].total_cmp(&eig.eigenvalues[a]));
    let value = |i: usize| eig.eigenvalues[order[i]].max(0.0);
    let e1 = value(0);
    let mu = if damped {
        (lambda * lambda - rho * rho) * e1
    } else {
        0.0
    };
    let floor = 1e-14 * e1; // below this an undamped eigenvalue counts as zero
    let mut inv = Matrix6::zeros();
    for i in 0..rank.clamp(1, 6) {
        let d = value(i) + mu;
        if d > floor && d > 0.0 {
            let u = eig.eigenvectors.column(order[i]);
            inv += u * u.transpose() / d;
        }
    }
    zero_outside(&mut inv, mask);
    (inv, damped)
}

/// Errors unless the Cartesian fields of `reference` are finite.
pub(crate) fn check_cartesian_reference(reference: &Reference) -> Result<()> {
    check_finite(
        "reference.pose (translation)",
        reference.pose.translation.vector.as_slice(),
    )?;
    check_finite(
        "reference.pose (rotation)",
        reference.pose.rotation.matrix().as_slice(),
    )?;
    check_finite("reference.twist", reference.twist.as_slice())?;
    check_finite("reference.acceleration", reference.acceleration.as_slice())
}

/// The vector zeroed outside the mask.
#[inline]
pub(crate) fn masked(v: Vector6<f64>, mask: [bool; 6]) -> Vector6<f64> {
    Vector6::from_fn(|k, _| if mask[k] { v[k] } else { 0.0 })
}

/// out = Jᵀ f (length n), without allocating.
#[inline]
pub(crate) fn jt_times(j: &Matrix6xX<f64>, f: &Vector6<f64>, out: &mut [f64]) {
    let n = out.len();
    out.fill(0.0); // gemv with β = 0 must not see what the caller's buffer held
    DVectorViewMut::from_slice(out, n).gemv_tr(1.0, j, f, 0.0);
}

/// J q̇ (length 6).
#[inline]
pub(crate) fn j_times(j: &Matrix6xX<f64>, qd: &[f64]) -> Vector6<f64> {
    j * DVectorView::from_slice(qd, qd.len())
}

/// τ −= k (M̂ q̇ − J_mᵀ Mₓ J_m q̇) = (I − J_mᵀ J̄ᵀ) M̂ (−k q̇), the null-space damping of a
/// redundant arm (Khatib 1987), with M̂ and the aligned Jacobian left in `ws` by
/// `task_terms`, `task` = Mₓ J_m q̇ (task-row layout) and `m_qd` scratch of length n.
pub(crate) fn add_null_damping(
    ws: &DynamicsWorkspace,
    qd: &[f64],
    task: &Vector6<f64>,
    k: f64,
    m_qd: &mut DVector<f64>,
    tau: &mut [f64],
) {
    let (n, j) = (qd.len(), &ws.jacobian);
    m_qd.gemv(1.0, &ws.mass_matrix, &DVectorView::from_slice(qd, n), 0.0); // M̂ q̇
    for i in 0..n {
        let jt_task: f64 = (0..6).map(|r| j[(r, i)] * task[r]).sum();
        tau[i] -= k * (m_qd[i] - jt_task);
    }
}

/// τ += (I − Jᵀ J̄ᵀ) v = v − Jᵀ Λ J M̂⁻¹ v: the joint torque `v` (length n) projected on the
/// null space of the task (J̄ = M̂⁻¹ Jᵀ Λ, Khatib 1987), so that it produces no task
/// acceleration; J and Y = M̂⁻¹ Jᵀ left in `ws` by `task_terms`, Λ = `lambda`.
pub(crate) fn add_null_space_torque(
    ws: &DynamicsWorkspace,
    lambda: &Matrix6<f64>,
    v: &DVector<f64>,
    tau: &mut [f64],
) {
    let task = lambda * project(&ws.m_inv_jt, v); // Λ J M̂⁻¹ v
    for (i, t) in tau.iter_mut().enumerate() {
        let jt_task: f64 = (0..6).map(|r| ws.jacobian[(r, i)] * task[r]).sum();
        *t += v[i] - jt_task;
    }
}

/// What the two kinematic schemes share: the controller's model, the Jacobian and Ĝ, the
/// report.
#[derive(Debug, Clone)]
struct Kinematic {
    model: Model,
    data: Data,
    ws: DynamicsWorkspace,
    jacobian: Matrix6xX<f64>,
    gravity_compensation: bool,
    report: SingularityReport,
}

impl Kinematic {
    fn new(model: Model) -> Kinematic {
        let n = model.dof();
        Kinematic {
            data: Data::new(&model),
            ws: DynamicsWorkspace::new(&model),
            jacobian: Matrix6xX::zeros(n),
            gravity_compensation: true,
            report: SingularityReport::default(),
            model,
        }
    }

    /// J at q (into `self.jacobian`, FK into `self.data`) and the errors e_x, ė_x, masked.
    fn errors(
        &mut self,
        q: &[f64],
        qd: &[f64],
        reference: &Reference,
        mask: [bool; 6],
    ) -> Result<(Vector6<f64>, Vector6<f64>)> {
        check_cartesian_reference(reference)?;
        jacobian(
            &self.model,
            &mut self.data,
            q,
            ReferenceFrame::Aligned,
            &mut self.jacobian,
        )?;
        let e = pose_error(&self.data.tool_pose, &reference.pose); // e_x
        let ed = reference.twist - j_times(&self.jacobian, qd); // ė_x = twist_d − J q̇
        Ok((masked(e, mask), masked(ed, mask)))
    }

    /// τ += Ĝ(q) when gravity compensation is on.
    fn add_gravity(&mut self, q: &[f64], tau: &mut [f64]) -> Result<()> {
        if self.gravity_compensation {
            let g = gravity(&self.model, &mut self.ws, q, None)?;
            for (t, gi) in tau.iter_mut().zip(g.iter()) {
                *t += gi;
            }
        }
        Ok(())
    }
}

/// The inverse-Jacobian Cartesian scheme of Craig Fig. 10.12: the Cartesian errors are mapped
/// to joint errors δθ = J_m⁺ e_x, δθ̇ = J_m⁺ ė_x on the masked rows, and a joint servo acts on
/// them: τ = Kp_j δθ + Kv_j δθ̇ (+ Ĝ(q) when gravity compensation is on, the default).
///
/// J_m⁺ is the pseudo-inverse of the masked Jacobian (J_m⁻¹ when it is square; the
/// minimum-norm inverse J_mᵀ(J_m J_mᵀ)⁻¹ for a redundant arm; least squares for more rows
/// than joints), damped near a singularity as [`CartesianGains::damping`] describes. It is
/// computed from the eigen-decomposition of the 6×6 J_m J_mᵀ (the left singular vectors and
/// the squared singular values of J_m: the SVD's factors, without allocating). The
/// [`SingularityReport`] watches σ_min/σ_max of J_m.
///
/// ```
/// use jointspace::{control::*, model::zoo, Data, kinematics::forward_kinematics, spatial::Pose};
/// let arm = zoo::planar_2r(1.0, 1.0).unwrap();
/// let xy = [true, true, false, false, false, false];
/// let mut law = InverseJacobian::new(arm.clone(), JointGains::new(&[50.0; 2], &[5.0; 2]).unwrap(), xy).unwrap();
/// let mut data = Data::new(&arm);
/// forward_kinematics(&arm, &mut data, &[0.3, 1.2]).unwrap();
/// let reference = Reference::at_rest(&[0.3, 1.2], data.tool_pose);
/// let mut tau = [1.0; 2];
/// law.torque(0.0, &Sensed::joints(&[0.3, 1.2], &[0.0; 2]), &reference, &[], &mut tau, &mut []).unwrap();
/// assert!(tau.iter().all(|t| t.abs() < 1e-12)); // on the reference (gravity is along the axes)
/// ```
#[derive(Debug, Clone)]
pub struct InverseJacobian {
    core: Kinematic,
    servo: JointGains,
    mask: [bool; 6],
    damping: f64,
    /// δθ, δθ̇ (length n).
    dtheta: Vec<f64>,
    dtheta_dot: Vec<f64>,
}

impl InverseJacobian {
    /// The scheme on the task rows `mask` selects, with the controller's own `model` (its
    /// kinematics give J and the tool pose, its masses Ĝ) and the joint `servo` gains (ki must
    /// be zero); damping [`DEFAULT_DAMPING`], gravity compensation on.
    pub fn new(model: Model, servo: JointGains, mask: [bool; 6]) -> Result<InverseJacobian> {
        servo.check(&model)?;
        if servo.has_integral() {
            return Err(Error::invalid_argument(
                "servo.ki",
                "InverseJacobian's joint servo is PD (Craig Fig. 10.12); set ki to zero",
            ));
        }
        check_mask(mask)?;
        let n = model.dof();
        Ok(InverseJacobian {
            core: Kinematic::new(model),
            servo,
            mask,
            damping: DEFAULT_DAMPING,
            dtheta: vec![0.0; n],
            dtheta_dot: vec![0.0; n],
        })
    }

    /// The same scheme with damping λ (0 ≤ λ < 1, see [`CartesianGains::damping`]).
    pub fn with_damping(mut self, damping: f64) -> Result<InverseJacobian> {
        check_damping(damping)?;
        self.damping = damping;
        Ok(self)
    }

    /// The same scheme with gravity compensation Ĝ(q) on or off.
    pub fn with_gravity_compensation(mut self, on: bool) -> InverseJacobian {
        self.core.gravity_compensation = on;
        self
    }

    /// δθ = J_m⁺ e_x of the last call (rad or m, length n).
    pub fn joint_error(&self) -> &[f64] {
        &self.dtheta
    }

    /// How close to singular the scheme came so far.
    pub fn singularity(&self) -> &SingularityReport {
        &self.core.report
    }

    /// Starts a new report (before another run).
    pub fn clear_report(&mut self) {
        self.core.report = SingularityReport::default();
    }
}

impl Controller for InverseJacobian {
    fn name(&self) -> &'static str {
        "inverse-jacobian"
    }

    fn check(&self, model: &Model) -> Result<()> {
        check_same_arm("inverse-jacobian", &self.core.model, model)
    }

    fn torque(
        &mut self,
        t: f64,
        sensed: &Sensed<'_>,
        reference: &Reference,
        z: &[f64],
        tau: &mut [f64],
        zdot: &mut [f64],
    ) -> Result<()> {
        let (q, qd) = (sensed.q, sensed.qd);
        let n = self.core.model.dof();
        check_io(n, 0, q, qd, reference, z, tau, zdot)?;
        let (e, ed) = self.core.errors(q, qd, reference, self.mask)?;
        let j = &self.core.jacobian;
        // J_m⁺ = J_mᵀ (J_m J_mᵀ)⁺, damped near a singularity
        let gram = masked_gram(j, self.mask);
        let rank = rank_bound(self.mask, n);
        let ratio = ratio_of(singular_range(&gram, rank));
        let (inv, damped) = damped_inverse(&gram, rank, ratio, self.damping, self.mask);
        self.core.report.record(t, ratio, damped);
        jt_times(j, &(inv * e), &mut self.dtheta); // δθ = J⁺ e_x
        jt_times(j, &(inv * ed), &mut self.dtheta_dot); // δθ̇ = J⁺ ė_x
        for i in 0..n {
            tau[i] = self.servo.kp[i] * self.dtheta[i] + self.servo.kv[i] * self.dtheta_dot[i];
        }
        self.core.add_gravity(q, tau)
    }

    /// A copy with its own scratch space and a fresh report.
    fn boxed_clone(&self) -> Box<dyn Controller> {
        let mut copy = self.clone();
        copy.core.report = SingularityReport::default();
        Box::new(copy)
    }

    fn report(&self) -> Option<String> {
        let what = format!("the Jacobian of the task rows ({})", row_names(self.mask));
        self.core
            .report
            .sentence("inverse-jacobian", &what, Some(self.damping))
    }
}

/// The transpose-Jacobian Cartesian scheme of Craig Fig. 10.13: a Cartesian PD force
/// F = Kp e_x + Kv ė_x on the masked rows, applied through the statics τ = Jᵀ F (Craig
/// eq. 5.105) (+ Ĝ(q) when gravity compensation is on, the default).
///
/// It inverts nothing, so it works at a singular J (where it cannot push the tool along the
/// lost direction); its [`SingularityReport`] still records σ_min/σ_max of J_m, and
/// `gains.damping` is not used.
///
/// ```
/// use jointspace::{control::*, model::zoo, spatial::{Pose, transl}};
/// let arm = zoo::planar_2r(1.0, 1.0).unwrap();
/// let gains = CartesianGains::new([100.0; 6].into(), [0.0; 6].into()).unwrap()
///     .with_mask([true, true, false, false, false, false]).unwrap();
/// let mut law = TransposeJacobian::new(arm, gains).unwrap();
/// // Stretched along x (singular for x), asked 0.1 m along y: F = (0, 10), τ = Jᵀ F = (20, 10).
/// let reference = Reference::at_rest(&[0.0, 0.0], transl(2.0, 0.1, 0.0));
/// let mut tau = [0.0; 2];
/// law.torque(0.0, &Sensed::joints(&[0.0, 0.0], &[0.0; 2]), &reference, &[], &mut tau, &mut []).unwrap();
/// assert!((tau[0] - 20.0).abs() < 1e-12 && (tau[1] - 10.0).abs() < 1e-12);
/// ```
#[derive(Debug, Clone)]
pub struct TransposeJacobian {
    core: Kinematic,
    gains: CartesianGains,
}

impl TransposeJacobian {
    /// The scheme with the controller's own `model` and Cartesian `gains` (stiffness and
    /// damping per task row, their mask); gravity compensation on.
    pub fn new(model: Model, gains: CartesianGains) -> Result<TransposeJacobian> {
        gains.validate()?;
        Ok(TransposeJacobian {
            core: Kinematic::new(model),
            gains,
        })
    }

    /// The same scheme with gravity compensation Ĝ(q) on or off.
    pub fn with_gravity_compensation(mut self, on: bool) -> TransposeJacobian {
        self.core.gravity_compensation = on;
        self
    }

    /// How close to singular the scheme came so far.
    pub fn singularity(&self) -> &SingularityReport {
        &self.core.report
    }

    /// Starts a new report (before another run).
    pub fn clear_report(&mut self) {
        self.core.report = SingularityReport::default();
    }
}

impl Controller for TransposeJacobian {
    fn name(&self) -> &'static str {
        "transpose-jacobian"
    }

    fn check(&self, model: &Model) -> Result<()> {
        check_same_arm("transpose-jacobian", &self.core.model, model)
    }

    fn torque(
        &mut self,
        t: f64,
        sensed: &Sensed<'_>,
        reference: &Reference,
        z: &[f64],
        tau: &mut [f64],
        zdot: &mut [f64],
    ) -> Result<()> {
        let (q, qd) = (sensed.q, sensed.qd);
        let n = self.core.model.dof();
        check_io(n, 0, q, qd, reference, z, tau, zdot)?;
        let mask = self.gains.mask;
        let (e, ed) = self.core.errors(q, qd, reference, mask)?;
        let ratio = ratio_of(singular_range(
            &masked_gram(&self.core.jacobian, mask),
            rank_bound(mask, n),
        ));
        self.core.report.record(t, ratio, false);
        let f = self.gains.servo(&e, &ed); // F = Kp e_x + Kv ė_x
        jt_times(&self.core.jacobian, &f, tau); // τ = Jᵀ F
        self.core.add_gravity(q, tau)
    }

    /// A copy with its own scratch space and a fresh report.
    fn boxed_clone(&self) -> Box<dyn Controller> {
        let mut copy = self.clone();
        copy.core.report = SingularityReport::default();
        Box::new(copy)
    }

    fn report(&self) -> Option<String> {
        let what = format!("the Jacobian of the task rows ({})", row_names(self.gains.mask));
        self.core.report.sentence("transpose-jacobian", &what, None)
    }
}

/// The Cartesian model-based (computed-torque) scheme of Craig Figs. 10.14/10.15, in the
/// operational-space form of Khatib 1987 on the masked task:
///
/// - F′ = ẍ_d + Kv ė_x + Kp e_x (the unit-mass servo, ẍ_d = `reference.acceleration`);
/// - F = Mₓ F′ + Vₓ + Gₓ with the controller's own model (friction and rotor inertia on, as
///   in [`super::ComputedTorque`]): computed as F = Mₓ (F′ − J̇_m q̇ + J_m M⁻¹(V + G + F)),
///   which is Mₓ F′ + Vₓ + Gₓ of [`crate::dynamics::cartesian::cartesian_dynamics_masked`];
/// - τ = J_mᵀ F, plus for a redundant arm (n > m) the null-space damping
///   τ_null = (I − J_mᵀ J̄ᵀ) M̂ (−k_null q̇) with J̄ = M⁻¹J_mᵀMₓ the dynamically consistent
///   inverse (Khatib 1987), which simplifies to −k_null (M̂ − J_mᵀ Mₓ J_m) q̇.
///
/// With a model equal to the plant the tool then accelerates as J_m q̈ + J̇_m q̇ = F′, so the
/// task error obeys ë + Kv ė + Kp e = 0 row by row. The null-space term produces no task
/// acceleration (J_m M⁻¹ (I − J_mᵀJ̄ᵀ) = 0) and only dissipates: its power is
/// −k_null (Nq̇)ᵀ M (Nq̇) ≤ 0 with N = I − J̄J_m, so the self-motion of a redundant arm decays
/// at about the rate k_null (1/s) instead of drifting. Near a singularity Mₓ is damped
/// ([`CartesianGains::damping`]); the [`SingularityReport`] watches σ_min/σ_max of J_m.
///
/// ```
/// use jointspace::{control::*, model::zoo, Data, kinematics::forward_kinematics};
/// let arm = zoo::planar_3r(1.0, 1.0, 0.5).unwrap();
/// let gains = CartesianGains::critical(5.0).unwrap().with_mask([true, true, false, false, false, true]).unwrap();
/// let mut law = CartesianComputedTorque::new(arm.clone(), gains).unwrap();
/// let q = [0.2, 0.9, -0.4];
/// let mut data = Data::new(&arm);
/// forward_kinematics(&arm, &mut data, &q).unwrap();
/// let mut tau = [1.0; 3];
/// law.torque(0.0, &Sensed::joints(&q, &[0.0; 3]), &Reference::at_rest(&q, data.tool_pose), &[], &mut tau, &mut []).unwrap();
/// assert!(tau.iter().all(|t| t.abs() < 1e-9)); // at rest on the reference, gravity along the axes
/// assert!(law.report().unwrap().contains("no evaluation needed damping"));
/// ```
#[derive(Debug, Clone)]
pub struct CartesianComputedTorque {
    model: Model,
    ws: DynamicsWorkspace,
    gains: CartesianGains,
    null_damping: f64,
    options: DynamicsOptions,
    /// F′ of the last call (task-row layout).
    servo: Vector6<f64>,
    /// M̂ q̇ (length n), scratch.
    m_qd: DVector<f64>,
    report: SingularityReport,
}

impl CartesianComputedTorque {
    /// The scheme with the controller's own `model` (which may differ from the plant in its
    /// parameters) and the unit-mass servo `gains`. The null-space damping k_null is the mean
    /// kv of the task rows (the task's own damping rate, 1/s).
    ///
    /// Errors if the mask has more task rows than the arm has joints ("pass a mask with at
    /// most n task rows"): Mₓ is then singular everywhere.
    pub fn new(model: Model, gains: CartesianGains) -> Result<CartesianComputedTorque> {
        gains.validate()?;
        let (n, m) = (model.dof(), gains.task_rows());
        if m > n {
            return Err(Error::invalid_argument(
                "gains.mask",
                format!(
                    "the Cartesian computed torque on {m} task rows ({}) needs a Jacobian of rank {m}, but the arm has {n} joints; pass a mask with at most {n} task rows (e.g. [x, y] or [x, y, ωz] for a planar arm)",
                    row_names(gains.mask)
                ),
            ));
        }
        let null_damping = (0..6)
            .filter(|&k| gains.mask[k])
            .map(|k| gains.kv[k])
            .sum::<f64>()
            / m as f64;
        Ok(CartesianComputedTorque {
            ws: DynamicsWorkspace::new(&model),
            m_qd: DVector::zeros(n),
            gains,
            null_damping,
            options: DynamicsOptions {
                friction: true,
                armature: true,
                ..DynamicsOptions::default()
            },
            servo: Vector6::zeros(),
            report: SingularityReport::default(),
            model,
        })
    }

    /// The same scheme with null-space damping `k` (1/s, ≥ 0; used only when n > m).
    pub fn with_null_damping(mut self, k: f64) -> Result<CartesianComputedTorque> {
        if !(k.is_finite() && k >= 0.0) {
            return Err(Error::invalid_argument(
                "null_damping",
                format!("k_null = {k} must be finite and ≥ 0 (1/s; 0 leaves the self-motion undamped)"),
            ));
        }
        self.null_damping = k;
        Ok(self)
    }

    /// k_null (1/s).
    pub fn null_damping(&self) -> f64 {
        self.null_damping
    }

    /// F′ = ẍ_d + Kv ė_x + Kp e_x of the last call (task-row layout, zero outside the mask):
    /// the tool acceleration the law asks of the plant.
    pub fn servo_acceleration(&self) -> &Vector6<f64> {
        &self.servo
    }

    /// How close to singular the scheme came so far.
    pub fn singularity(&self) -> &SingularityReport {
        &self.report
    }

    /// The aligned Jacobian J(q) of the last call (6×n).
    pub(crate) fn jacobian(&self) -> &Matrix6xX<f64> {
        &self.ws.jacobian
    }

    /// Starts a new report (before another run).
    pub fn clear_report(&mut self) {
        self.report = SingularityReport::default();
    }
}

impl Controller for CartesianComputedTorque {
    fn name(&self) -> &'static str {
        "cartesian-computed-torque"
    }

    fn check(&self, model: &Model) -> Result<()> {
        check_same_arm("cartesian-computed-torque", &self.model, model)
    }

    fn torque(
        &mut self,
        t: f64,
        sensed: &Sensed<'_>,
        reference: &Reference,
        z: &[f64],
        tau: &mut [f64],
        zdot: &mut [f64],
    ) -> Result<()> {
        let (q, qd) = (sensed.q, sensed.qd);
        let n = self.model.dof();
        check_io(n, 0, q, qd, reference, z, tau, zdot)?;
        check_cartesian_reference(reference)?;
        let mask = self.gains.mask;
        let m = self.gains.task_rows();
        // J, FK, M̂ and J_m M̂⁻¹ (V̂ + F̂), J_m M̂⁻¹ Ĝ, J̇q̇ from the controller's model
        let terms = task_terms(&self.model, &mut self.ws, q, qd, mask, &self.options)?;
        // Mₓ = (J_m M̂⁻¹ J_mᵀ + μ I)⁻¹, damped by the Jacobian's own conditioning
        let ratio = ratio_of(terms.singular_values);
        let (mx, damped) = damped_inverse(&terms.inv_mx, m, ratio, self.gains.damping, mask);
        self.report.record(t, ratio, damped);
        let j = &self.ws.jacobian;
        let e = pose_error(&self.ws.data.tool_pose, &reference.pose); // e_x
        let jqd = j_times(j, qd);
        let ed = reference.twist - jqd; // ė_x
        // F′ = ẍ_d + Kv ė_x + Kp e_x  (Craig Fig. 10.14)
        self.servo = masked(reference.acceleration, mask) + self.gains.servo(&e, &ed);
        // F = Mₓ (F′ − J̇q̇ + J M⁻¹ h) = Mₓ F′ + Vₓ + Gₓ
        let f = mx * (self.servo - terms.jdot_qd + terms.velocity + terms.gravity);
        jt_times(j, &f, tau); // τ = J_mᵀ F
        if n > m && self.null_damping > 0.0 {
            let task = mx * masked(jqd, mask); // Mₓ J_m q̇
            add_null_damping(&self.ws, qd, &task, self.null_damping, &mut self.m_qd, tau);
        }
        Ok(())
    }

    /// A copy with its own scratch space and a fresh report.
    fn boxed_clone(&self) -> Box<dyn Controller> {
        let mut copy = self.clone();
        copy.report = SingularityReport::default();
        Box::new(copy)
    }

    fn report(&self) -> Option<String> {
        let what = format!("the Jacobian of the task rows ({})", row_names(self.gains.mask));
        self.report
            .sentence("cartesian-computed-torque", &what, Some(self.gains.damping))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn damped_inverse_is_exact_when_well_conditioned_and_bounded_when_not() {
        let mask = [true, true, false, false, false, false];
        let mut a = Matrix6::zeros();
        a[(0, 0)] = 4.0;
        a[(1, 1)] = 1.0;
        let (inv, damped) = damped_inverse(&a, 2, 0.5, 0.01, mask);
        assert!(!damped);
        assert!((inv[(0, 0)] - 0.25).abs() < 1e-15 && (inv[(1, 1)] - 1.0).abs() < 1e-15);
        a[(1, 1)] = 1e-12; // ρ = 5e-7 < λ: the small eigenvalue is held at about λ² e₁
        let (inv, damped) = damped_inverse(&a, 2, 5e-7, 0.01, mask);
        assert!(damped && (inv[(1, 1)] * 1e-4 * 4.0 - 1.0).abs() < 1e-6);
        assert_eq!(inv[(2, 2)], 0.0);
    }
}
