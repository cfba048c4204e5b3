//! Force control of a mass against an environment spring (Craig §11.4, Figs. 11.6–11.7).
//!
//! The plant is a mass m pressing on a spring k_e: f = m ẍ + k_e x + f_dist, and the force in
//! the spring is f_e = k_e x, so f = m k_e⁻¹ f̈_e + f_e + f_dist. With e_f = f_d − f_e the three
//! laws of [`ForceLaw`] are the course's steps from the model-based law to the practical one.

use nalgebra::{Matrix6xX, Vector6};

use super::joint::{check_io, check_same_arm};
use super::{Controller, Reference, Sensed};
use crate::data::Data;
use crate::error::{Error, Result, check_finite};
use crate::kinematics::{ReferenceFrame, jacobian};
use crate::model::Model;

/// Which of the course's force laws [`MassSpringForce`] applies (Craig §11.4; e_f = f_d − f_e,
/// ė_f = ḟ_d − k_e ẋ, f̈_d = 0).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ForceLaw {
    /// f = m k_e⁻¹ [k_vf ė_f + k_pf e_f] + f_e + f_dist, with the known part of f_dist: the
    /// error then obeys ë_f + k_vf ė_f + k_pf e_f = 0; an unknown f_dist leaves
    /// e_ss = f_dist / α (α = m k_pf / k_e).
    Model,
    /// f = m k_e⁻¹ [k_vf ė_f + k_pf e_f] + f_d (f_d in place of f_e + f_dist): e_ss = f_dist / (1 + α).
    Feedforward,
    /// f = m [k_pf k_e⁻¹ e_f − k_vf ẋ] + f_d (Fig. 11.7: the force rate from ẋ, no ḟ_d):
    /// e_ss = f_dist / (1 + α).
    Practical,
}

/// The force controller of a 1-DoF arm pressing on an environment of stiffness k_e (Craig
/// §11.4), in one of the three [`ForceLaw`]s.
///
/// x is the joint coordinate (m for a prismatic joint along the surface normal, the course's
/// case; rad for a revolute joint, k_e then in N·m/rad) and f the joint force. The sensed
/// force f_e is the generalised force Jᵀ w of the sensed wrench w (the wrench the tool
/// exerts on the environment, world axes, J the tool's 6×1 aligned Jacobian); f_d and ḟ_d
/// likewise from `Reference::wrench` and `wrench_rate`. ḟ_e is taken as k_e ẋ, not
/// differentiated from the noisy force. Gains: k_pf = ωn² (1/s²), k_vf = 2ζωn (1/s).
///
/// ```
/// use jointspace::control::{ForceLaw, MassSpringForce, Controller, Reference, Sensed};
/// use jointspace::{model::*, spatial::{Inertial, Pose}};
/// use nalgebra::{Vector3, Vector6};
/// let joint = Joint { name: "slide".into(), kind: JointKind::Prismatic, parent: None,
///     placement: Pose::identity(), link_frame: Pose::identity(), limits: Limits::default(), drive: Drive::default() };
/// let arm = ModelBuilder::new("mass").joint(joint, Inertial::point_mass(2.0, Vector3::zeros()))
///     .gravity(Vector3::zeros()).build().unwrap();
/// let mut law = MassSpringForce::new(arm, ForceLaw::Practical, 2.0, 1e3, 400.0, 16.0).unwrap();
/// assert!((law.steady_state_error(4.0) - 4.0 / 1.8).abs() < 1e-12); // α = 2·400/1000 = 0.8
/// let mut reference = Reference::at_rest(&[0.0], Pose::identity());
/// reference.wrench.z = 10.0; // press with 10 N along the joint axis
/// let sensed = Sensed { q: &[0.005], qd: &[0.0], wrench: Some(Vector6::new(0.0, 0.0, 5.0, 0.0, 0.0, 0.0)) };
/// let mut tau = [0.0];
/// law.torque(0.0, &sensed, &reference, &[], &mut tau, &mut []).unwrap();
/// assert!((tau[0] - (2.0 * 400.0 / 1e3 * 5.0 + 10.0)).abs() < 1e-12); // m k_pf k_e⁻¹ e_f + f_d
/// ```
#[derive(Debug, Clone)]
pub struct MassSpringForce {
    model: Model,
    data: Data,
    jacobian: Matrix6xX<f64>,
    law: ForceLaw,
    mass: f64,
    stiffness: f64,
    kpf: f64,
    kvf: f64,
    known_disturbance: f64,
}

impl MassSpringForce {
    /// The `law` for the 1-DoF arm `model` with the controller's mass m (kg, > 0) and
    /// environment stiffness k_e (N/m, > 0), gains k_pf (1/s², ≥ 0) and k_vf (1/s, ≥ 0); no
    /// known disturbance.
    pub fn new(
        model: Model,
        law: ForceLaw,
        mass: f64,
        stiffness: f64,
        kpf: f64,
        kvf: f64,
    ) -> Result<MassSpringForce> {
        if model.dof() != 1 {
            return Err(Error::invalid_argument(
                "model",
                format!(
                    "the mass-spring force laws drive one joint, but '{}' has {}; use HybridPositionForce for an arm",
                    model.name(),
                    model.dof()
                ),
            ));
        }
        positive("mass", mass, "kg")?;
        positive("stiffness", stiffness, "N/m")?;
        nonnegative("kpf", kpf, "1/s²")?;
        nonnegative("kvf", kvf, "1/s")?;
        Ok(MassSpringForce {
            data: Data::new(&model),
            jacobian: Matrix6xX::zeros(1),
            model,
            law,
            mass,
            stiffness,
            kpf,
            kvf,
            known_disturbance: 0.0,
        })
    }

    /// The same law with a known disturbance f_dist (N, finite; plant f = m ẍ + k_e x + f_dist)
    /// that [`ForceLaw::Model`] adds to f (the other laws do not use it).
    pub fn with_known_disturbance(mut self, f_dist: f64) -> Result<MassSpringForce> {
        check_finite("f_dist", &[f_dist])?;
        self.known_disturbance = f_dist;
        Ok(self)
    }

    /// α = m k_pf / k_e, the effective force-feedback gain (dimensionless).
    pub fn alpha(&self) -> f64 {
        self.mass * self.kpf / self.stiffness
    }

    /// The course's steady-state force error e_ss = f_d − f_e (N) under a constant
    /// disturbance `f_dist` (N) on the plant f = m ẍ + k_e x + f_dist: (f_dist − f̂_dist) / α
    /// for [`ForceLaw::Model`] (f̂_dist the known disturbance; infinite for k_pf = 0 and
    /// f_dist ≠ f̂_dist), f_dist / (1 + α) for the other two.
    pub fn steady_state_error(&self, f_dist: f64) -> f64 {
        match self.law {
            ForceLaw::Model => {
                let unknown = f_dist - self.known_disturbance;
                if unknown == 0.0 {
                    0.0
                } else {
                    unknown / self.alpha()
                }
            }
            ForceLaw::Feedforward | ForceLaw::Practical => f_dist / (1.0 + self.alpha()),
        }
    }
}

impl Controller for MassSpringForce {
    fn name(&self) -> &'static str {
        "mass-spring-force"
    }

    fn check(&self, model: &Model) -> Result<()> {
        check_same_arm("mass-spring-force", &self.model, model)
    }

    fn reads_wrench(&self) -> bool {
        true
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
        check_io(1, 0, sensed.q, sensed.qd, reference, z, tau, zdot)?;
        let wrench = sensed.wrench.ok_or_else(|| {
            Error::invalid_argument(
                "sensed.wrench",
                "the mass-spring force laws read the tool wrench; give the run a wrench sensor",
            )
        })?;
        check_finite("sensed.wrench", wrench.as_slice())?;
        check_finite("reference.wrench", reference.wrench.as_slice())?;
        check_finite("reference.wrench_rate", reference.wrench_rate.as_slice())?;
        jacobian(
            &self.model,
            &mut self.data,
            sensed.q,
            ReferenceFrame::Aligned,
            &mut self.jacobian,
        )?;
        let column: Vector6<f64> = self.jacobian.column(0).into_owned();
        let f_e = column.dot(&wrench); // f_e = Jᵀ w
        let f_d = column.dot(&reference.wrench);
        let fd_rate = column.dot(&reference.wrench_rate);
        let (m, ke, xd) = (self.mass, self.stiffness, sensed.qd[0]);
        let e_f = f_d - f_e; // e_f = f_d − f_e
        let ed_f = fd_rate - ke * xd; // ė_f = ḟ_d − k_e ẋ
        let servo = m / ke * (self.kvf * ed_f + self.kpf * e_f); // m k_e⁻¹ [k_vf ė_f + k_pf e_f]
        tau[0] = match self.law {
            ForceLaw::Model => servo + f_e + self.known_disturbance, // + f_e + f_dist
            ForceLaw::Feedforward => servo + f_d,                    // + f_d
            ForceLaw::Practical => m * (self.kpf / ke * e_f - self.kvf * xd) + f_d, // Fig. 11.7
        };
        Ok(())
    }

    fn boxed_clone(&self) -> Box<dyn Controller> {
        Box::new(self.clone())
    }
}

/// Errors unless `value` is finite and > 0.
pub(crate) fn positive(name: &str, value: f64, unit: &str) -> Result<()> {
    if !(value.is_finite() && value > 0.0) {
        return Err(Error::invalid_argument(
            name,
            format!("{name} = {value} {unit} must be finite and > 0"),
        ));
    }
    Ok(())
}

/// Errors unless `value` is finite and ≥ 0.
pub(crate) fn nonnegative(name: &str, value: f64, unit: &str) -> Result<()> {
    if !(value.is_finite() && value >= 0.0) {
        return Err(Error::invalid_argument(
            name,
            format!("{name} = {value} {unit} must be finite and ≥ 0 (a negative gain destabilises the loop)"),
        ));
    }
    Ok(())
}
