//! Hybrid position/force control (Raibert & Craig 1981; Craig §11.6, Fig. 11.12) on the
//! Cartesian decoupling of Fig. 11.11.

use nalgebra::{DVector, Matrix3, Matrix6, Vector6};

use super::cartesian::{
    add_null_damping, add_null_space_torque, check_cartesian_reference, damped_inverse, j_times, jt_times,
    pose_error, ratio_of,
};
use super::constraints::{ConstraintFrame, DIRECTION_NAMES, TaskConstraints};
use super::force::{nonnegative, positive};
use super::joint::{check_io, check_same_arm};
use super::{Controller, Reference, Sensed, SingularityReport};
use crate::dynamics::cartesian::{ALL_ROWS, task_terms};
use crate::dynamics::{DynamicsOptions, DynamicsWorkspace};
use crate::error::{Error, Result, check_finite};
use crate::model::Model;

/// Gains of [`HybridPositionForce`], per direction [x y z rx ry rz] of the constraint frame;
/// each direction uses its position or its force gains as the task selects.
///
/// Position (unit-mass servo): kp in 1/s², kv in 1/s. Force: kpf dimensionless, kvf (active
/// damping) in 1/s, kif in 1/s. Along a force direction of apparent mass m pressing on a
/// stiffness k_e the loop is m ẍ + m k_vf ẋ + (1 + k_pf) k_e x = (1 + k_pf) F_d (+ the
/// integral), so ωn² = (1 + k_pf) k_e / m and k_vf = 2ζωn; the integral adds a pole near
/// −k_if / (1 + k_pf) and is stable while k_if < k_vf (1 + k_pf) (Routh).
///
/// **Stiff environments** (the course's caveat): sampled every T with this ζ = 1 design the
/// loop holds while ωn T ≲ 0.92 (measured on the Panda, `tests/hybrid_control.rs`), i.e.
/// k_e ≲ 0.85 m / ((1 + k_pf) T²): about 2.5e6 N/m for m ≈ 3 kg at 1 kHz with k_pf = 0,
/// four times that at 2 kHz; a stiffer contact needs a faster loop or k_pf = 0.
///
/// ```
/// use jointspace::control::HybridGains;
/// let g = HybridGains::for_environment(20.0, 1e4, 4.0, 1.0, 5.0).unwrap();
/// assert!((g.kvf[0] - 2.0 * (2.0 * 1e4 / 4.0f64).sqrt()).abs() < 1e-12); // ζ = 1
/// assert_eq!((g.kp[0], g.kv[0]), (400.0, 40.0));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HybridGains {
    /// Position stiffness per direction, 1/s² (≥ 0).
    pub kp: Vector6<f64>,
    /// Position damping per direction, 1/s (≥ 0).
    pub kv: Vector6<f64>,
    /// Force-error gain per direction (dimensionless, ≥ 0).
    pub kpf: Vector6<f64>,
    /// Active damping of the force directions, 1/s (≥ 0).
    pub kvf: Vector6<f64>,
    /// Force-integral gain, 1/s (≥ 0).
    pub kif: Vector6<f64>,
    /// λ of the damped Mₓ near a singularity (see [`super::CartesianGains::damping`]).
    pub damping: f64,
}

impl HybridGains {
    /// Critically damped position gains of natural frequency `wn` (rad/s) and the force gains
    /// `kpf`, `kvf`, `kif`, the same in every direction.
    pub fn new(wn: f64, kpf: f64, kvf: f64, kif: f64) -> Result<HybridGains> {
        positive("wn", wn, "rad/s")?;
        let gains = HybridGains {
            kp: Vector6::repeat(wn * wn),
            kv: Vector6::repeat(2.0 * wn),
            kpf: Vector6::repeat(kpf),
            kvf: Vector6::repeat(kvf),
            kif: Vector6::repeat(kif),
            damping: super::cartesian::DEFAULT_DAMPING,
        };
        gains.validate()?;
        Ok(gains)
    }

    /// Gains for an environment of stiffness k_e (N/m, > 0) against an apparent mass m (kg,
    /// > 0): the force loop critically damped, k_vf = 2 √((1 + k_pf) k_e / m).
    pub fn for_environment(wn: f64, stiffness: f64, mass: f64, kpf: f64, kif: f64) -> Result<HybridGains> {
        positive("stiffness", stiffness, "N/m")?;
        positive("mass", mass, "kg")?;
        nonnegative("kpf", kpf, "")?;
        HybridGains::new(wn, kpf, 2.0 * ((1.0 + kpf) * stiffness / mass).sqrt(), kif)
    }

    fn validate(&self) -> Result<()> {
        for (name, v) in [
            ("kp", &self.kp),
            ("kv", &self.kv),
            ("kpf", &self.kpf),
            ("kvf", &self.kvf),
            ("kif", &self.kif),
        ] {
            check_finite(name, v.as_slice())?;
            if let Some(k) = (0..6).find(|&k| v[k] < 0.0) {
                return Err(Error::invalid_argument(
                    name,
                    format!(
                        "direction {}: {name} = {} < 0 destabilises the loop; use {name} ≥ 0",
                        DIRECTION_NAMES[k], v[k]
                    ),
                ));
            }
        }
        if !(0.0..1.0).contains(&self.damping) {
            return Err(Error::invalid_argument(
                "damping",
                format!("λ = {} must lie in [0, 1)", self.damping),
            ));
        }
        Ok(())
    }
}

/// The hybrid position/force controller of Craig Fig. 11.12 on the Cartesian decoupling of
/// Fig. 11.11, for an arm of n ≥ 6 joints. With R = blockdiag(R_c, R_c) the constraint
/// frame's axes, every error, twist and wrench is expressed in {C}:
///
/// - position servo on the free directions: a_p = S (ẍ_d + K_v ė + K_p e), e from
///   [`pose_error`], ė = twist_d − J q̇;
/// - force servo on the constrained ones, with active damping a_f = −S' K_vf ẋ and
///   f_f = S' (F_d + K_pf (F_d − F_s) + K_if z), ż = S' (F_d − F_s) (z: 6 integrals, N·s);
/// - the contact decoupled from the motion directions: f_m = S F_s cancels the sensed wrench
///   along them (friction along a surface), and with Λ⁻¹_c = Rᵀ J M⁻¹ Jᵀ R the force
///   directions' residual S'(f_f − F_s) would still accelerate them by S Λ⁻¹_c S'(f_f − F_s),
///   which a_c = −S Λ⁻¹_c S'(f_f − F_s) cancels;
/// - F = Mₓ R (a_p + a_f + a_c) + R (f_f + f_m) + Vₓ + Gₓ (world), τ = Jᵀ F, plus for n > 6 the
///   null-space damping of [`super::CartesianComputedTorque`] and the null space's share
///   (I − Jᵀ J̄ᵀ) h of the bias h = V + G + F̂, which Jᵀ(Vₓ + Gₓ) leaves out (so the
///   self-motion does not sag under gravity).
///
/// The price of f_m is that sensor noise along the motion directions reaches the arm; a
/// filtered sensor ([`crate::drives::WrenchSensor`]) keeps it small.
///
/// The position directions then follow ë + K_v ė + K_p e = 0 whatever the force does, and
/// each force direction obeys m ẍ + m K_vf ẋ + (1 + K_pf) k_e x = (1 + K_pf) F_d + K_if z
/// against a stiffness k_e, m the apparent mass ((Λ⁻¹_c)_ff)⁻¹. F_d, F_s are wrenches the tool
/// exerts on the environment (world axes, moments about the tool origin), F_d from
/// `Reference::wrench`, F_s the sensed one.
///
/// ```
/// use jointspace::{control::*, model::zoo, Data, kinematics::forward_kinematics};
/// let arm = zoo::puma560().unwrap();
/// let task = TaskConstraints::new(&[0, 1, 3, 4, 5], &[2]).unwrap();
/// let gains = HybridGains::new(20.0, 1.0, 100.0, 5.0).unwrap();
/// let mut law = HybridPositionForce::new(arm.clone(), ConstraintFrame::Tool, task, gains).unwrap();
/// let q = [0.1, -0.5, 0.3, 0.2, 0.6, -0.1];
/// let mut data = Data::new(&arm);
/// forward_kinematics(&arm, &mut data, &q).unwrap();
/// let sensed = Sensed { q: &q, qd: &[0.0; 6], wrench: Some(nalgebra::Vector6::zeros()) };
/// let (mut tau, mut zdot) = ([0.0; 6], [0.0; 6]);
/// law.torque(0.0, &sensed, &Reference::at_rest(&q, data.tool_pose), &[0.0; 6], &mut tau, &mut zdot).unwrap();
/// assert!(zdot.iter().all(|z| *z == 0.0)); // no force error
/// ```
#[derive(Debug, Clone)]
pub struct HybridPositionForce {
    model: Model,
    ws: DynamicsWorkspace,
    frame: ConstraintFrame,
    task: TaskConstraints,
    gains: HybridGains,
    null_damping: f64,
    options: DynamicsOptions,
    /// M̂ q̇ and h (length n), scratch.
    m_qd: DVector<f64>,
    bias: DVector<f64>,
    report: SingularityReport,
}

impl HybridPositionForce {
    /// The controller with its own `model`, the constraint `frame`, the `task` (S, S') and
    /// `gains`. The null-space damping is the mean K_v of the position directions (or of all,
    /// if every direction is force-controlled).
    ///
    /// Errors for an arm of fewer than 6 joints (the six directions of {C} need a Jacobian of
    /// rank 6), a fixed frame that is not a proper pose, or bad gains.
    pub fn new(
        model: Model,
        frame: ConstraintFrame,
        task: TaskConstraints,
        gains: HybridGains,
    ) -> Result<HybridPositionForce> {
        gains.validate()?;
        frame.check()?;
        let n = model.dof();
        if n < 6 {
            return Err(Error::invalid_argument(
                "model",
                format!(
                    "hybrid control in the six directions of the constraint frame needs a Jacobian of rank 6, but '{}' has {n} joints; use an arm with at least 6 joints",
                    model.name()
                ),
            ));
        }
        let s = task.position();
        let count = s.iter().filter(|&&p| p).count();
        let null_damping = if count == 0 {
            gains.kv.mean()
        } else {
            (0..6).filter(|&k| s[k]).map(|k| gains.kv[k]).sum::<f64>() / count as f64
        };
        Ok(HybridPositionForce {
            ws: DynamicsWorkspace::new(&model),
            m_qd: DVector::zeros(n),
            bias: DVector::zeros(n),
            frame,
            task,
            gains,
            null_damping,
            options: DynamicsOptions {
                friction: true,
                armature: true,
                ..DynamicsOptions::default()
            },
            report: SingularityReport::default(),
            model,
        })
    }

    /// The same controller with null-space damping `k` (1/s, ≥ 0; used only when n > 6).
    pub fn with_null_damping(mut self, k: f64) -> Result<HybridPositionForce> {
        nonnegative("null_damping", k, "1/s")?;
        self.null_damping = k;
        Ok(self)
    }

    /// The task's selection.
    pub fn task(&self) -> &TaskConstraints {
        &self.task
    }
}

/// blockdiag(R, R) (6×6).
fn block_rotation(r: &Matrix3<f64>) -> Matrix6<f64> {
    let mut b = Matrix6::zeros();
    b.fixed_view_mut::<3, 3>(0, 0).copy_from(r);
    b.fixed_view_mut::<3, 3>(3, 3).copy_from(r);
    b
}

impl Controller for HybridPositionForce {
    fn name(&self) -> &'static str {
        "hybrid-position-force"
    }

    fn state_len(&self) -> usize {
        6
    }

    fn check(&self, model: &Model) -> Result<()> {
        check_same_arm("hybrid-position-force", &self.model, model)
    }

    fn reads_wrench(&self) -> bool {
        true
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
        check_io(n, 6, q, qd, reference, z, tau, zdot)?;
        check_cartesian_reference(reference)?;
        check_finite("reference.wrench", reference.wrench.as_slice())?;
        let sensed_wrench = sensed.wrench.ok_or_else(|| {
            Error::invalid_argument(
                "sensed.wrench",
                "hybrid position/force control reads the tool wrench; give the run a wrench sensor",
            )
        })?;
        check_finite("sensed.wrench", sensed_wrench.as_slice())?;
        let terms = task_terms(&self.model, &mut self.ws, q, qd, ALL_ROWS, &self.options)?;
        let ratio = ratio_of(terms.singular_values);
        let (mx, damped) = damped_inverse(&terms.inv_mx, 6, ratio, self.gains.damping, ALL_ROWS);
        self.report.record(t, ratio, damped);
        let tool = self.ws.data.tool_pose;
        let r = block_rotation(self.frame.rotation(&tool, &reference.pose).matrix());
        let rt = r.transpose();
        let jqd = j_times(&self.ws.jacobian, qd); // ẋ = J q̇ (world)
        let e = rt * pose_error(&tool, &reference.pose); // e in {C}
        let ed = rt * (reference.twist - jqd); // ė in {C}
        let (xd, acc) = (rt * jqd, rt * reference.acceleration);
        let (fd, fs) = (rt * reference.wrench, rt * sensed_wrench); // F_d, F_s in {C}
        let g = &self.gains;
        let s = self.task.position();
        let mut a = Vector6::zeros();
        let mut f_f = Vector6::zeros();
        for k in 0..6 {
            if s[k] {
                a[k] = acc[k] + g.kv[k] * ed[k] + g.kp[k] * e[k]; // a_p = ẍ_d + K_v ė + K_p e
                zdot[k] = 0.0;
            } else {
                a[k] = -g.kvf[k] * xd[k]; // a_f = −K_vf ẋ
                f_f[k] = fd[k] + g.kpf[k] * (fd[k] - fs[k]) + g.kif[k] * z[k]; // F_d + K_pf e_f + K_if ∫e_f
                zdot[k] = fd[k] - fs[k]; // ż = F_d − F_s
            }
        }
        // f_m = S F_s cancels the sensed contact (friction) along the motion directions, and
        // a_c = −S Λ⁻¹_c S' (f_f − F_s) its coupling into them from the force directions
        let mut contact_error = Vector6::zeros();
        for k in 0..6 {
            if s[k] {
                f_f[k] = fs[k]; // f_m
            } else {
                contact_error[k] = f_f[k] - fs[k];
            }
        }
        let coupling = rt * terms.inv_mx * r * contact_error;
        for k in (0..6).filter(|&k| s[k]) {
            a[k] -= coupling[k];
        }
        // F = Mₓ R a + R (f_f + f_m) + Vₓ + Gₓ, Vₓ + Gₓ = Mₓ (−J̇q̇ + J M⁻¹ (V + G))
        let f = mx * (r * a - terms.jdot_qd + terms.velocity + terms.gravity) + r * f_f;
        jt_times(&self.ws.jacobian, &f, tau); // τ = Jᵀ F
        if n > 6 {
            // the null space's share of h = V + G + F̂, which Jᵀ(Vₓ + Gₓ) leaves out
            for i in 0..n {
                self.bias[i] = self.ws.velocity[i] + self.ws.gravity[i];
            }
            add_null_space_torque(&self.ws, &mx, &self.bias, tau);
            let task = mx * jqd; // Mₓ J q̇
            add_null_damping(&self.ws, qd, &task, self.null_damping, &mut self.m_qd, tau);
        }
        Ok(())
    }

    fn boxed_clone(&self) -> Box<dyn Controller> {
        let mut copy = self.clone();
        copy.report = SingularityReport::default();
        Box::new(copy)
    }

    fn report(&self) -> Option<String> {
        self.report
            .sentence("hybrid-position-force", "the Jacobian", Some(self.gains.damping))
    }
}
