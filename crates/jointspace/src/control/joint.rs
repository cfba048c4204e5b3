//! Joint-space control laws (Craig ch. 9–10): PD, PID with anti-windup, PD with gravity
//! compensation, and the model-based computed-torque controller of Craig Fig. 10.5.
//!
//! All of them servo on the joint error e = q_d − q and ė = q̇_d − q̇ (rad or m, rad/s or m/s),
//! with diagonal gains, one entry per joint. The integral state z (length n, ż = e) belongs to
//! the caller, who integrates it (see [`crate::control::Controller`]).

use nalgebra::DVector;

use super::{Controller, Reference, Sensed};
use crate::dynamics::rnea::inverse_dynamics_checked_state;
use crate::dynamics::{DynamicsOptions, DynamicsWorkspace, gravity};
use crate::error::{Error, Result, check_finite, check_vector, joint_label};
use crate::model::Model;

/// Diagonal joint-servo gains: τᵢ (or τ′ᵢ) = kpᵢ eᵢ + kvᵢ ėᵢ + kiᵢ zᵢ with ż = e, each of
/// length n.
///
/// Units: for a plain PD/PID kp is N·m/rad (N/m), kv N·m·s/rad, ki N·m/(rad·s); inside
/// [`ComputedTorque`] the servo acts on a unit mass, so kp is 1/s², kv 1/s and ki 1/s³
/// (Craig §9.4, §10.3).
///
/// `integral_limit` is the anti-windup clamp of each integral zᵢ = ∫eᵢ dt (rad·s or m·s,
/// ≥ 0, `f64::INFINITY` for none): the law uses zᵢ clamped to ±limitᵢ and stops integrating
/// (żᵢ = 0) while |zᵢ| ≥ limitᵢ and eᵢ pushes it further out.
///
/// ```
/// use jointspace::control::JointGains;
/// let g = JointGains::critical(2, 10.0).unwrap(); // kp = ωn², kv = 2 ωn
/// assert_eq!((g.kp[0], g.kv[1]), (100.0, 20.0));
/// let g = g.with_integral(&[50.0, 50.0], &[0.1, f64::INFINITY]).unwrap();
/// assert_eq!(g.ki[1], 50.0);
/// assert!(JointGains::new(&[1.0, -2.0], &[1.0, 1.0]).is_err()); // a negative gain is unstable
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct JointGains {
    /// Kp: position gains, length n (≥ 0).
    pub kp: DVector<f64>,
    /// Kv: velocity gains, length n (≥ 0).
    pub kv: DVector<f64>,
    /// Ki: integral gains, length n (≥ 0; zero for none).
    pub ki: DVector<f64>,
    /// The clamp of |∫e dt| per joint (≥ 0, infinite for none), length n.
    pub integral_limit: DVector<f64>,
}

impl JointGains {
    /// PD gains `kp`, `kv` (each length n, finite, ≥ 0), no integral action.
    ///
    /// Errors if the lengths differ, a gain is not finite, or a gain is negative.
    pub fn new(kp: &[f64], kv: &[f64]) -> Result<JointGains> {
        let n = kp.len();
        let gains = JointGains {
            kp: DVector::from_column_slice(kp),
            kv: DVector::from_column_slice(kv),
            ki: DVector::zeros(n),
            integral_limit: DVector::from_element(n, f64::INFINITY),
        };
        gains.validate(None)?;
        Ok(gains)
    }

    /// The same gains with integral gains `ki` (length n, finite, ≥ 0) and anti-windup limits
    /// `limit` on |∫e dt| (length n, ≥ 0, `f64::INFINITY` for none).
    pub fn with_integral(self, ki: &[f64], limit: &[f64]) -> Result<JointGains> {
        let gains = JointGains {
            ki: DVector::from_column_slice(ki),
            integral_limit: DVector::from_column_slice(limit),
            ..self
        };
        gains.validate(None)?;
        Ok(gains)
    }

    /// Critically damped gains for a unit mass with natural frequency `wn` (rad/s, > 0) on
    /// each of `n` joints: kp = ωn², kv = 2ωn, so that ë + kv ė + kp e = 0 has the double pole
    /// −ωn (Craig §9.3–9.4, kv = 2√kp). Meant for [`ComputedTorque`], where the servo sees a
    /// unit mass.
    pub fn critical(n: usize, wn: f64) -> Result<JointGains> {
        if !(wn.is_finite() && wn > 0.0) {
            return Err(Error::invalid_argument(
                "wn",
                format!("natural frequency {wn} must be finite and > 0 (rad/s)"),
            ));
        }
        JointGains::new(&vec![wn * wn; n], &vec![2.0 * wn; n])
    }

    /// Number of joints the gains are for.
    pub fn len(&self) -> usize {
        self.kp.len()
    }

    /// Whether the gains are for no joint at all.
    pub fn is_empty(&self) -> bool {
        self.kp.is_empty()
    }

    /// Whether any joint has integral action (kiᵢ > 0).
    pub fn has_integral(&self) -> bool {
        self.ki.iter().any(|&k| k > 0.0)
    }

    /// Errors unless the gains fit `model`: length n, finite, non-negative (a message naming
    /// the joint for a negative gain), limits ≥ 0.
    pub fn check(&self, model: &Model) -> Result<()> {
        if self.len() != model.dof() {
            return Err(Error::dimension("gains.kp", self.len(), model.dof()));
        }
        self.validate(Some(model))
    }

    /// Errors unless the error dynamics s³ + kv s² + kp s + ki of every joint with ki > 0 are
    /// Hurwitz (Routh: kp > 0, kv > 0 and kv·kp > ki), as the computed-torque servo needs
    /// (Craig §9.7 with the integral term, §10.3).
    pub fn check_hurwitz(&self, model: Option<&Model>) -> Result<()> {
        for i in 0..self.len() {
            let (kp, kv, ki) = (self.kp[i], self.kv[i], self.ki[i]);
            if ki > 0.0 && !(kp > 0.0 && kv > 0.0 && kv * kp > ki) {
                return Err(Error::invalid_argument(
                    "gains.ki",
                    format!(
                        "{}: the error dynamics s³ + kv s² + kp s + ki are not Hurwitz (they need kp > 0, kv > 0 and kv·kp > ki; here kv·kp = {} and ki = {ki}); lower ki or raise kp and kv",
                        label(model, i),
                        kv * kp
                    ),
                ));
            }
        }
        Ok(())
    }

    /// Lengths, finiteness and signs; `model` names the joints in messages when given.
    fn validate(&self, model: Option<&Model>) -> Result<()> {
        let n = self.kp.len();
        for (name, v) in [
            ("kv", &self.kv),
            ("ki", &self.ki),
            ("integral_limit", &self.integral_limit),
        ] {
            if v.len() != n {
                return Err(Error::dimension(name, v.len(), n));
            }
        }
        for (name, v) in [("kp", &self.kp), ("kv", &self.kv), ("ki", &self.ki)] {
            check_finite(name, v.as_slice())?;
            if let Some(i) = v.iter().position(|&g| g < 0.0) {
                return Err(Error::invalid_argument(
                    name,
                    format!(
                        "{}: {name} = {} < 0 makes unstable gains (a negative gain feeds the error back with the wrong sign); use {name} ≥ 0",
                        label(model, i),
                        v[i]
                    ),
                ));
            }
        }
        if let Some(i) = self.integral_limit.iter().position(|&l| !(l >= 0.0)) {
            return Err(Error::invalid_argument(
                "integral_limit",
                format!(
                    "{}: the anti-windup limit {} must be ≥ 0 (f64::INFINITY for none)",
                    label(model, i),
                    self.integral_limit[i]
                ),
            ));
        }
        Ok(())
    }

    /// Errors if any joint has integral action: `law` (e.g. "Pd") has no integral term.
    fn reject_integral(&self, law: &str, model: Option<&Model>) -> Result<()> {
        match self.ki.iter().position(|&k| k != 0.0) {
            Some(i) => Err(Error::invalid_argument(
                "gains.ki",
                format!(
                    "{law} has no integral term but ki = {} at {}; use Pid (or ComputedTorque) for integral action",
                    self.ki[i],
                    label(model, i)
                ),
            )),
            None => Ok(()),
        }
    }

    /// τᵢ′ = kpᵢ eᵢ + kvᵢ ėᵢ + kiᵢ clamp(zᵢ) into `out` and the anti-windup ż into `zdot`
    /// (when it is not empty), with e = q_d − q and ė = q̇_d − q̇.
    #[inline]
    fn servo(
        &self,
        q: &[f64],
        qd: &[f64],
        reference: &Reference,
        z: &[f64],
        out: &mut [f64],
        zdot: &mut [f64],
    ) {
        for i in 0..out.len() {
            let e = reference.q[i] - q[i]; // e = q_d − q
            let ed = reference.qd[i] - qd[i]; // ė = q̇_d − q̇
            out[i] = self.kp[i] * e + self.kv[i] * ed;
            if !z.is_empty() {
                let limit = self.integral_limit[i];
                out[i] += self.ki[i] * z[i].clamp(-limit, limit);
                zdot[i] = windup_rate(z[i], e, limit);
            }
        }
    }
}

/// ż = e, or 0 while |z| ≥ `limit` and e drives z further out (conditional integration, the
/// clamping form of anti-windup: Åström & Hägglund, *Advanced PID Control*, 2006, §3.5).
#[inline]
fn windup_rate(z: f64, e: f64, limit: f64) -> f64 {
    if (z >= limit && e > 0.0) || (z <= -limit && e < 0.0) {
        0.0
    } else {
        e
    }
}

/// "joint 3 'elbow'" with a model, "joint 3" without.
fn label(model: Option<&Model>, i: usize) -> String {
    match model.and_then(|m| m.joints().get(i)) {
        Some(joint) => joint_label(i, &joint.name),
        None => format!("joint {}", i + 1),
    }
}

/// Checks the arguments of [`Controller::torque`] for `n` joints and state length `state`.
#[allow(clippy::too_many_arguments)]
pub(crate) fn check_io(
    n: usize,
    state: usize,
    q: &[f64],
    qd: &[f64],
    reference: &Reference,
    z: &[f64],
    tau: &[f64],
    zdot: &[f64],
) -> Result<()> {
    check_vector("q", q, n)?;
    check_vector("qd", qd, n)?;
    check_vector("reference.q", reference.q.as_slice(), n)?;
    check_vector("reference.qd", reference.qd.as_slice(), n)?;
    check_vector("reference.qdd", reference.qdd.as_slice(), n)?;
    check_vector("z", z, state)?;
    if tau.len() != n {
        return Err(Error::dimension("tau", tau.len(), n));
    }
    if zdot.len() != state {
        return Err(Error::dimension("zdot", zdot.len(), state));
    }
    Ok(())
}

/// Errors unless a model-based controller's own `model` describes the same arm as the
/// `plant`: the same number of joints, of the same kinds (the parameters may differ).
pub(crate) fn check_same_arm(law: &str, model: &Model, plant: &Model) -> Result<()> {
    if model.dof() != plant.dof() {
        return Err(Error::invalid_argument(
            "plant",
            format!(
                "the {law} controller's model '{}' has {} joints but the plant '{}' has {}; give the controller a model of the same arm",
                model.name(),
                model.dof(),
                plant.name(),
                plant.dof()
            ),
        ));
    }
    for (i, (a, b)) in model.joints().iter().zip(plant.joints()).enumerate() {
        if a.kind != b.kind {
            return Err(Error::invalid_argument(
                "plant",
                format!(
                    "{} is {} in the {law} controller's model but {} in the plant",
                    joint_label(i, &b.name),
                    a.kind.as_str(),
                    b.kind.as_str()
                ),
            ));
        }
    }
    Ok(())
}

/// Joint-space PD control: τ = Kp e + Kv ė with e = q_d − q, ė = q̇_d − q̇ (Craig §9.4, §10.2
/// without the model-based part). Without gravity compensation it leaves the steady-state
/// error e = K_p⁻¹ G(q) (the course's e_ss = f_dist / kp).
///
/// ```
/// use jointspace::control::{Controller, JointGains, Pd, Reference, Sensed};
/// use jointspace::spatial::Pose;
/// let mut pd = Pd::new(JointGains::new(&[100.0, 50.0], &[20.0, 10.0]).unwrap()).unwrap();
/// let reference = Reference::at_rest(&[1.0, 0.0], Pose::identity());
/// let mut tau = [0.0; 2];
/// pd.torque(0.0, &Sensed::joints(&[0.5, 0.0], &[0.0, 1.0]), &reference, &[], &mut tau, &mut []).unwrap();
/// assert_eq!(tau, [100.0 * 0.5, -10.0]);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Pd {
    gains: JointGains,
}

impl Pd {
    /// A PD law with `gains` (their ki must be zero: [`Pid`] has the integral).
    pub fn new(gains: JointGains) -> Result<Pd> {
        gains.validate(None)?;
        gains.reject_integral("Pd", None)?;
        Ok(Pd { gains })
    }

    /// The gains.
    pub fn gains(&self) -> &JointGains {
        &self.gains
    }
}

impl Controller for Pd {
    fn name(&self) -> &'static str {
        "pd"
    }

    fn check(&self, model: &Model) -> Result<()> {
        self.gains.check(model)
    }

    fn torque(
        &mut self,
        _t: f64,
        sensed: &Sensed<'_>,
        reference: &Reference,
        z: &[f64],
        tau: &mut [f64],
        zdot: &mut [f64],
    ) -> Result<()> {
        let (q, qd) = (sensed.q, sensed.qd);
        check_io(self.gains.len(), 0, q, qd, reference, z, tau, zdot)?;
        self.gains.servo(q, qd, reference, &[], tau, &mut []);
        Ok(())
    }

    fn boxed_clone(&self) -> Box<dyn Controller> {
        Box::new(self.clone())
    }

    fn reads_tool_reference(&self) -> bool {
        false
    }
}

/// Joint-space PID control: τ = Kp e + Kv ė + Ki z with ż = e (Craig §9.7, eq. 9.49's
/// integral term), z clamped to ±`integral_limit` and held while it is at the limit and e
/// pushes it outward (anti-windup). Its state z (length n) is the integral of the error.
///
/// ```
/// use jointspace::control::{Controller, JointGains, Pid, Reference, Sensed};
/// use jointspace::spatial::Pose;
/// let gains = JointGains::new(&[10.0], &[1.0]).unwrap().with_integral(&[5.0], &[0.2]).unwrap();
/// let mut pid = Pid::new(gains).unwrap();
/// let reference = Reference::at_rest(&[1.0], Pose::identity());
/// let (mut tau, mut zdot) = ([0.0], [0.0]);
/// // z = 0.3 is beyond the limit 0.2: the law uses 0.2, and e = 1 > 0 stops the integration.
/// pid.torque(0.0, &Sensed::joints(&[0.0], &[0.0]), &reference, &[0.3], &mut tau, &mut zdot).unwrap();
/// assert_eq!((tau[0], zdot[0]), (10.0 + 5.0 * 0.2, 0.0));
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Pid {
    gains: JointGains,
}

impl Pid {
    /// A PID law with `gains`.
    pub fn new(gains: JointGains) -> Result<Pid> {
        gains.validate(None)?;
        Ok(Pid { gains })
    }

    /// The gains.
    pub fn gains(&self) -> &JointGains {
        &self.gains
    }
}

impl Controller for Pid {
    fn name(&self) -> &'static str {
        "pid"
    }

    fn state_len(&self) -> usize {
        self.gains.len()
    }

    fn check(&self, model: &Model) -> Result<()> {
        self.gains.check(model)
    }

    fn torque(
        &mut self,
        _t: f64,
        sensed: &Sensed<'_>,
        reference: &Reference,
        z: &[f64],
        tau: &mut [f64],
        zdot: &mut [f64],
    ) -> Result<()> {
        let (q, qd) = (sensed.q, sensed.qd);
        let n = self.gains.len();
        check_io(n, n, q, qd, reference, z, tau, zdot)?;
        self.gains.servo(q, qd, reference, z, tau, zdot);
        Ok(())
    }

    fn boxed_clone(&self) -> Box<dyn Controller> {
        Box::new(self.clone())
    }

    fn reads_tool_reference(&self) -> bool {
        false
    }
}

/// PD control with gravity compensation: τ = Kp e + Kv ė + Ĝ(q), Ĝ from the controller's own
/// model (Craig §10.7's PD + gravity; with an exact Ĝ a set point is reached without
/// steady-state error, the Lyapunov argument of Craig §10.8 with Takegaki & Arimoto 1981).
///
/// ```
/// use jointspace::{control::*, model::zoo, spatial::Pose};
/// let puma = zoo::puma560().unwrap();
/// let mut law = PdGravity::new(puma.clone(), JointGains::critical(6, 5.0).unwrap()).unwrap();
/// let q = [0.0, -0.5, 0.3, 0.0, 0.2, 0.0];
/// let mut tau = [0.0; 6];
/// law.torque(0.0, &Sensed::joints(&q, &[0.0; 6]), &Reference::at_rest(&q, Pose::identity()), &[], &mut tau, &mut []).unwrap();
/// assert!(tau[1].abs() > 1.0); // on the reference, only gravity is left
/// ```
#[derive(Debug, Clone)]
pub struct PdGravity {
    gains: JointGains,
    model: Model,
    ws: DynamicsWorkspace,
}

impl PdGravity {
    /// PD + gravity with `gains` (zero ki) and the controller's own `model` of the arm (its
    /// gravity vector and link masses give Ĝ).
    pub fn new(model: Model, gains: JointGains) -> Result<PdGravity> {
        gains.check(&model)?;
        gains.reject_integral("PdGravity", Some(&model))?;
        let ws = DynamicsWorkspace::new(&model);
        Ok(PdGravity { gains, model, ws })
    }

    /// The gains.
    pub fn gains(&self) -> &JointGains {
        &self.gains
    }

    /// The controller's model.
    pub fn model(&self) -> &Model {
        &self.model
    }
}

impl Controller for PdGravity {
    fn name(&self) -> &'static str {
        "pd-gravity"
    }

    fn check(&self, model: &Model) -> Result<()> {
        check_same_arm("pd-gravity", &self.model, model)
    }

    fn torque(
        &mut self,
        _t: f64,
        sensed: &Sensed<'_>,
        reference: &Reference,
        z: &[f64],
        tau: &mut [f64],
        zdot: &mut [f64],
    ) -> Result<()> {
        let (q, qd) = (sensed.q, sensed.qd);
        check_io(self.model.dof(), 0, q, qd, reference, z, tau, zdot)?;
        let g = gravity(&self.model, &mut self.ws, q, None)?; // Ĝ(q)
        self.gains.servo(q, qd, reference, &[], tau, &mut []);
        for (t, gi) in tau.iter_mut().zip(g.iter()) {
            *t += gi;
        }
        Ok(())
    }

    fn boxed_clone(&self) -> Box<dyn Controller> {
        Box::new(self.clone())
    }

    fn reads_tool_reference(&self) -> bool {
        false
    }
}

/// The computed-torque (inverse-dynamics, model-based) controller of Craig Fig. 10.5:
/// τ = M̂(q) τ′ + V̂(q, q̇) + Ĝ(q) + F̂(q̇) with the servo law
/// τ′ = q̈_d + Kv ė + Kp e + Ki z, ż = e (Craig eq. 10.9–10.10, the integral as in §9.7).
///
/// The model-based part is **one** Newton–Euler call with q̈ = τ′ on the controller's own
/// model, with friction and the drives' rotor inertia included ([`DynamicsOptions`]
/// `friction: true, armature: true`): τ = RNEA(q, q̇, τ′) = M̂ τ′ + V̂ + Ĝ + F̂. With a model
/// equal to the plant the error obeys ë + Kv ė + Kp e + Ki ∫e = 0 joint by joint; a model
/// that differs from the plant (a payload, a mass error) leaves
/// q̈ − τ′ = M⁻¹((M̂ − M) τ′ + (V̂ − V) + (Ĝ − G) + (F̂ − F)) (Craig eq. 10.13).
///
/// Its state z (length n, only when some ki > 0, else none) is the integral of e, with the
/// anti-windup of [`JointGains`]. Gains with ki > 0 must make s³ + kv s² + kp s + ki Hurwitz.
///
/// ```
/// use jointspace::{control::*, dynamics::*, model::zoo, spatial::Pose};
/// let arm = zoo::planar_2r(1.0, 1.0).unwrap();
/// let mut ct = ComputedTorque::new(arm.clone(), JointGains::critical(2, 10.0).unwrap()).unwrap();
/// let (q, qd) = ([0.3, 0.8], [0.1, -0.2]);
/// let reference = Reference::at_rest(&[0.5, 0.5], Pose::identity());
/// let mut tau = [0.0; 2];
/// ct.torque(0.0, &Sensed::joints(&q, &qd), &reference, &[], &mut tau, &mut []).unwrap();
/// // The plant then accelerates as τ′ = Kp e + Kv ė.
/// let mut ws = DynamicsWorkspace::new(&arm);
/// let options = DynamicsOptions { friction: true, armature: true, ..Default::default() };
/// let qdd = forward_dynamics(&arm, &mut ws, &q, &qd, &tau, ForwardMethod::Aba, &options).unwrap();
/// assert!((qdd[0] - (100.0 * 0.2 + 20.0 * -0.1)).abs() < 1e-9);
/// ```
#[derive(Debug, Clone)]
pub struct ComputedTorque {
    gains: JointGains,
    model: Model,
    ws: DynamicsWorkspace,
    /// τ′, length n.
    servo: Vec<f64>,
    options: DynamicsOptions,
}

impl ComputedTorque {
    /// The computed-torque controller with the controller's own `model` of the arm (which may
    /// differ from the plant in its parameters) and the unit-mass servo `gains`.
    ///
    /// Errors if the gains do not fit the model, are negative, or (with ki > 0) do not make
    /// the error dynamics Hurwitz.
    pub fn new(model: Model, gains: JointGains) -> Result<ComputedTorque> {
        gains.check(&model)?;
        gains.check_hurwitz(Some(&model))?;
        let ws = DynamicsWorkspace::new(&model);
        let servo = vec![0.0; model.dof()];
        Ok(ComputedTorque {
            gains,
            model,
            ws,
            servo,
            options: DynamicsOptions {
                friction: true,
                armature: true,
                ..DynamicsOptions::default()
            },
        })
    }

    /// The gains.
    pub fn gains(&self) -> &JointGains {
        &self.gains
    }

    /// The controller's model.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// τ′ = q̈_d + Kv ė + Kp e + Ki z of the last call (rad/s² or m/s², length n): the joint
    /// acceleration the law asks of the plant.
    pub fn servo_acceleration(&self) -> &[f64] {
        &self.servo
    }
}

impl Controller for ComputedTorque {
    fn name(&self) -> &'static str {
        "computed-torque"
    }

    fn state_len(&self) -> usize {
        if self.gains.has_integral() {
            self.gains.len()
        } else {
            0
        }
    }

    fn check(&self, model: &Model) -> Result<()> {
        check_same_arm("computed-torque", &self.model, model)
    }

    fn torque(
        &mut self,
        _t: f64,
        sensed: &Sensed<'_>,
        reference: &Reference,
        z: &[f64],
        tau: &mut [f64],
        zdot: &mut [f64],
    ) -> Result<()> {
        let (q, qd) = (sensed.q, sensed.qd);
        check_io(self.model.dof(), self.state_len(), q, qd, reference, z, tau, zdot)?;
        // τ′ = Kp e + Kv ė + Ki z, then + q̈_d  (Craig eq. 10.10)
        self.gains.servo(q, qd, reference, z, &mut self.servo, zdot);
        for (s, a) in self.servo.iter_mut().zip(reference.qdd.iter()) {
            *s += a;
        }
        // τ = M̂ τ′ + V̂ + Ĝ + F̂ in one Newton–Euler pass (Craig Fig. 10.5)
        // q, q̇ passed check_io above and ws is the controller's own: not checked again
        let t = inverse_dynamics_checked_state(&self.model, &mut self.ws, q, qd, &self.servo, &self.options)?;
        tau.copy_from_slice(t.as_slice());
        Ok(())
    }

    fn boxed_clone(&self) -> Box<dyn Controller> {
        Box::new(self.clone())
    }

    fn reads_tool_reference(&self) -> bool {
        false
    }
}
