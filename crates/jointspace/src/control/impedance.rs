//! Impedance and admittance control (Hogan 1985; Khatib 1987 for the operational-space form):
//! the tool made to behave as a mass-spring-damper M_d ë + B_d ė + K_d e = F_ext about its
//! reference, e = x − x_d, F_ext the environment's wrench on the tool (world axes at the tool,
//! [f; n]).
//!
//! Both work on all six task rows (world axes at the tool origin; the rotational error is the
//! rotation vector of R R_dᵀ) and need an arm of at least 6 joints. M_d, B_d and K_d are
//! diagonal (kg, kg·m²; N·s/m, N·m·s/rad; N/m, N·m/rad per row).

use nalgebra::{DVector, Rotation3, Translation3, Vector3, Vector6};

use super::cartesian::{
    add_null_space_torque, check_cartesian_reference, damped_inverse, j_times, jt_times, pose_error, ratio_of,
};
use super::joint::{check_io, check_same_arm};
use super::{CartesianComputedTorque, CartesianGains, Controller, Reference, Sensed, SingularityReport};
use crate::dynamics::cartesian::{ALL_ROWS, TASK_ROW_NAMES, task_terms};
use crate::dynamics::{DynamicsOptions, DynamicsWorkspace};
use crate::error::{Error, Result, check_finite};
use crate::model::Model;
use crate::spatial::Pose;

/// Errors unless every entry of `v` is finite and > 0 (`strict`) or ≥ 0.
fn check_diagonal(name: &str, v: &Vector6<f64>, strict: bool, unit: &str) -> Result<()> {
    check_finite(name, v.as_slice())?;
    if let Some(k) = (0..6).find(|&k| v[k] < 0.0 || (strict && v[k] == 0.0)) {
        let bound = if strict { "> 0" } else { "≥ 0" };
        return Err(Error::invalid_argument(
            name,
            format!(
                "task row {}: {name} = {} must be {bound} ({unit})",
                TASK_ROW_NAMES[k], v[k]
            ),
        ));
    }
    Ok(())
}

/// Errors unless the arm has the six joints a six-row task needs.
fn check_six(law: &str, model: &Model) -> Result<()> {
    if model.dof() < 6 {
        return Err(Error::invalid_argument(
            "model",
            format!(
                "{law} on the six task rows needs a Jacobian of rank 6, but '{}' has {} joints; use an arm with at least 6 joints",
                model.name(),
                model.dof()
            ),
        ));
    }
    Ok(())
}

/// The sensed wrench, or an error telling the user to add a sensor.
fn sensed_wrench(law: &str, sensed: &Sensed<'_>) -> Result<Vector6<f64>> {
    let w = sensed.wrench.ok_or_else(|| {
        Error::invalid_argument(
            "sensed.wrench",
            format!("{law} reads the tool wrench; give the run a wrench sensor"),
        )
    })?;
    check_finite("sensed.wrench", w.as_slice())?;
    Ok(w)
}

/// Impedance control with the arm's dynamics compensated. With the task dynamics
/// Λẍ + μ + p = F + F_ext (F_ext = −F_s, F_s the sensed wrench the tool exerts on the
/// environment):
///
/// - a = ẍ_d + M_d⁻¹ (F_ext − B_d (ẋ − ẋ_d) − K_d (x − x_d)),
/// - F = Λ a + μ + p − F_ext, τ = Jᵀ F,
///
/// gives M_d ë + B_d ė + K_d e = F_ext. By default M_d = Λ(q), the arm's own task inertia:
/// F_ext then cancels, F = Λ ẍ_d − B_d ė − K_d e + μ + p, and no wrench sensor is needed
/// ([`Impedance::with_inertia`] sets a diagonal M_d, which reads the sensor). On a redundant
/// arm the posture term τ += (I − Jᵀ J̄ᵀ)(h + K_n (q_d − q) − D_n q̇), J̄ = M⁻¹ Jᵀ Λ
/// (dynamically consistent; h = V + G + F̂, the part of the arm's bias Jᵀ(μ + p) misses), acts
/// in the null space only.
///
/// ```
/// use jointspace::{control::*, model::zoo, Data, kinematics::forward_kinematics};
/// use nalgebra::Vector6;
/// let arm = zoo::puma560().unwrap();
/// let mut law = Impedance::new(arm.clone(), Vector6::repeat(50.0), Vector6::repeat(500.0)).unwrap();
/// assert!(!law.reads_wrench()); // M_d = Λ(q)
/// let q = [0.1, -0.5, 0.3, 0.2, 0.6, -0.1];
/// let mut data = Data::new(&arm);
/// forward_kinematics(&arm, &mut data, &q).unwrap();
/// let mut tau = [0.0; 6];
/// law.torque(0.0, &Sensed::joints(&q, &[0.0; 6]), &Reference::at_rest(&q, data.tool_pose), &[], &mut tau, &mut []).unwrap();
/// let g = jointspace::dynamics::gravity(&arm, &mut jointspace::dynamics::DynamicsWorkspace::new(&arm), &q, None).unwrap().clone();
/// assert!((nalgebra::DVector::from_column_slice(&tau) - g).amax() < 1e-8); // at rest on x_d: τ = G
/// ```
#[derive(Debug, Clone)]
pub struct Impedance {
    model: Model,
    ws: DynamicsWorkspace,
    inertia: Option<Vector6<f64>>,
    bd: Vector6<f64>,
    kd: Vector6<f64>,
    kn: f64,
    dn: f64,
    damping: f64,
    options: DynamicsOptions,
    /// K_n (q_d − q) − D_n q̇ (length n), scratch.
    posture: DVector<f64>,
    report: SingularityReport,
}

impl Impedance {
    /// Impedance with M_d = Λ(q) and the diagonal damping B_d and stiffness K_d (≥ 0) for the
    /// controller's own `model` (n ≥ 6); no posture term.
    pub fn new(model: Model, bd: Vector6<f64>, kd: Vector6<f64>) -> Result<Impedance> {
        check_six("impedance control", &model)?;
        check_diagonal("bd", &bd, false, "N·s/m, N·m·s/rad")?;
        check_diagonal("kd", &kd, false, "N/m, N·m/rad")?;
        let n = model.dof();
        Ok(Impedance {
            ws: DynamicsWorkspace::new(&model),
            inertia: None,
            bd,
            kd,
            kn: 0.0,
            dn: 0.0,
            damping: super::cartesian::DEFAULT_DAMPING,
            options: DynamicsOptions {
                friction: true,
                armature: true,
                ..DynamicsOptions::default()
            },
            posture: DVector::zeros(n),
            report: SingularityReport::default(),
            model,
        })
    }

    /// The same law with a diagonal target inertia M_d (> 0): it then reads the wrench sensor.
    pub fn with_inertia(mut self, md: Vector6<f64>) -> Result<Impedance> {
        check_diagonal("md", &md, true, "kg, kg·m²")?;
        self.inertia = Some(md);
        Ok(self)
    }

    /// The same law with the null-space posture gains K_n (N·m/rad) and D_n (N·m·s/rad), ≥ 0,
    /// pulling a redundant arm's self-motion to the reference q_d (unused when n = 6).
    pub fn with_posture(mut self, kn: f64, dn: f64) -> Result<Impedance> {
        super::force::nonnegative("kn", kn, "N·m/rad")?;
        super::force::nonnegative("dn", dn, "N·m·s/rad")?;
        (self.kn, self.dn) = (kn, dn);
        Ok(self)
    }
}

impl Controller for Impedance {
    fn name(&self) -> &'static str {
        "impedance"
    }

    fn check(&self, model: &Model) -> Result<()> {
        check_same_arm("impedance", &self.model, model)
    }

    fn reads_wrench(&self) -> bool {
        self.inertia.is_some()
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
        let terms = task_terms(&self.model, &mut self.ws, q, qd, ALL_ROWS, &self.options)?;
        let ratio = ratio_of(terms.singular_values);
        let (lambda, damped) = damped_inverse(&terms.inv_mx, 6, ratio, self.damping, ALL_ROWS);
        self.report.record(t, ratio, damped);
        let jqd = j_times(&self.ws.jacobian, qd);
        let e = -pose_error(&self.ws.data.tool_pose, &reference.pose); // e = x − x_d
        let ed = jqd - reference.twist; // ė = ẋ − ẋ_d
        let spring = self.bd.component_mul(&ed) + self.kd.component_mul(&e); // B_d ė + K_d e
        // μ + p = Λ (−J̇q̇ + J M⁻¹ (V + G))
        let bias = lambda * (terms.velocity + terms.gravity - terms.jdot_qd);
        let f = match self.inertia {
            // M_d = Λ: F = Λ ẍ_d − B_d ė − K_d e + μ + p
            None => lambda * reference.acceleration - spring + bias,
            Some(md) => {
                let f_ext = -sensed_wrench("impedance control with a given M_d", sensed)?;
                let a = reference.acceleration + (f_ext - spring).component_div(&md);
                lambda * a + bias - f_ext // F = Λ a + μ + p − F_ext
            }
        };
        jt_times(&self.ws.jacobian, &f, tau); // τ = Jᵀ F
        if n > 6 {
            // v = h + K_n (q_d − q) − D_n q̇ (h = V + G + F̂ of the null space, which Jᵀ(μ + p)
            // leaves out); τ += (I − Jᵀ J̄ᵀ) v
            for i in 0..n {
                self.posture[i] =
                    self.ws.velocity[i] + self.ws.gravity[i] + self.kn * (reference.q[i] - q[i])
                        - self.dn * qd[i];
            }
            add_null_space_torque(&self.ws, &lambda, &self.posture, tau);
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
            .sentence("impedance", "the Jacobian", Some(self.damping))
    }
}

/// Admittance control around an inner position loop: the sensed wrench drives a compliant
/// displacement δ (6: translation, rotation vector; world axes at the tool) through
/// M_d δ̈ + B_d δ̇ + K_d δ = F_ext (F_ext = −F_s, the environment's wrench on the tool), the
/// controller state z = [δ; δ̇] (12) with ż = [δ̇; M_d⁻¹ (F_ext − B_d δ̇ − K_d δ)]. The compliant
/// reference x_c is x_d displaced by δ (p_c = p_d + δ_p, R_c = exp(δ_r×) R_d, twist and
/// acceleration + δ̇, δ̈), tracked by a [`CartesianComputedTorque`] inner loop, to whose torque
/// Jᵀ F_s is added so that the contact does not deflect the inner loop: at rest
/// x − x_d = δ = K_d⁻¹ F_ext.
///
/// ```
/// use jointspace::{control::*, model::zoo};
/// use nalgebra::Vector6;
/// let arm = zoo::puma560().unwrap();
/// let inner = CartesianGains::critical(30.0).unwrap();
/// let law = Admittance::new(arm, Vector6::repeat(2.0), Vector6::repeat(80.0), Vector6::repeat(400.0), inner).unwrap();
/// assert_eq!((law.state_len(), law.reads_wrench()), (12, true));
/// ```
#[derive(Debug, Clone)]
pub struct Admittance {
    inner: CartesianComputedTorque,
    md: Vector6<f64>,
    bd: Vector6<f64>,
    kd: Vector6<f64>,
    compliant: Reference,
    contact: Vec<f64>,
}

impl Admittance {
    /// Admittance with the diagonal M_d (> 0), B_d, K_d (≥ 0) and the inner Cartesian
    /// computed-torque gains `inner` (all six rows) for the controller's own `model` (n ≥ 6).
    pub fn new(
        model: Model,
        md: Vector6<f64>,
        bd: Vector6<f64>,
        kd: Vector6<f64>,
        inner: CartesianGains,
    ) -> Result<Admittance> {
        check_six("admittance control", &model)?;
        check_diagonal("md", &md, true, "kg, kg·m²")?;
        check_diagonal("bd", &bd, false, "N·s/m, N·m·s/rad")?;
        check_diagonal("kd", &kd, false, "N/m, N·m/rad")?;
        if inner.mask != ALL_ROWS {
            return Err(Error::invalid_argument(
                "inner.mask",
                "admittance control displaces all six task rows; give inner gains on all six",
            ));
        }
        let n = model.dof();
        let compliant = Reference::at_rest(&vec![0.0; n], Pose::identity());
        Ok(Admittance {
            inner: CartesianComputedTorque::new(model, inner)?,
            md,
            bd,
            kd,
            compliant,
            contact: vec![0.0; n],
        })
    }

    /// The compliant reference x_c of the last call.
    pub fn compliant_reference(&self) -> &Reference {
        &self.compliant
    }
}

impl Controller for Admittance {
    fn name(&self) -> &'static str {
        "admittance"
    }

    fn state_len(&self) -> usize {
        12
    }

    fn check(&self, model: &Model) -> Result<()> {
        self.inner.check(model)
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
        let n = self.contact.len();
        check_io(n, 12, sensed.q, sensed.qd, reference, z, tau, zdot)?;
        check_cartesian_reference(reference)?;
        let f_s = sensed_wrench("admittance control", sensed)?;
        let delta = Vector6::from_column_slice(&z[..6]);
        let delta_rate = Vector6::from_column_slice(&z[6..]);
        // δ̈ = M_d⁻¹ (F_ext − B_d δ̇ − K_d δ), F_ext = −F_s
        let delta_acc = (-f_s - self.bd.component_mul(&delta_rate) - self.kd.component_mul(&delta))
            .component_div(&self.md);
        zdot[..6].copy_from_slice(delta_rate.as_slice());
        zdot[6..].copy_from_slice(delta_acc.as_slice());
        // x_c: p_d + δ_p, exp([δ_r]×) R_d; twist_d + δ̇, ẍ_d + δ̈
        let c = &mut self.compliant;
        c.q.copy_from(&reference.q);
        c.qd.copy_from(&reference.qd);
        c.qdd.copy_from(&reference.qdd);
        let shift = Vector3::new(delta[0], delta[1], delta[2]);
        let turn = Rotation3::new(Vector3::new(delta[3], delta[4], delta[5]));
        c.pose = Pose::from_parts(
            Translation3::from(reference.pose.translation.vector + shift),
            turn * reference.pose.rotation,
        );
        c.twist = reference.twist + delta_rate;
        c.acceleration = reference.acceleration + delta_acc;
        c.wrench = reference.wrench;
        c.wrench_rate = reference.wrench_rate;
        let joints = Sensed::joints(sensed.q, sensed.qd);
        self.inner
            .torque(t, &joints, &self.compliant, &[], tau, &mut [])?;
        jt_times(self.inner.jacobian(), &f_s, &mut self.contact); // Jᵀ F_s: the contact's load
        for (tau, c) in tau.iter_mut().zip(&self.contact) {
            *tau += c;
        }
        Ok(())
    }

    fn boxed_clone(&self) -> Box<dyn Controller> {
        let mut copy = self.clone();
        copy.inner.clear_report();
        Box::new(copy)
    }

    fn report(&self) -> Option<String> {
        self.inner.report()
    }
}
