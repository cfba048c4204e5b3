//! The environment a tool touches: planar surfaces modelled as springs and dampers (Craig
//! §11.2: the environment is a spring k_e and f_e = k_e x while in contact), unilateral, with
//! viscous and Coulomb friction along the surface.

use std::ops::SubAssign;

use nalgebra::{Point3, Vector3, Vector6};

use crate::data::Data;
use crate::error::{Error, Result};
use crate::model::{JointKind, Model};

/// A plane the arm can press on: the half-space behind it is solid.
///
/// While a contact point is δ = (p₀ − p)·n > 0 behind the plane, moving at v, the surface
/// pushes it with the normal force f_n = max(0, k_e δ − b_e v·n) along n (never pulling) and
/// the friction −b_t v_t − μ f_n v_t / √(|v_t|² + v_ε²) along the surface (v_t = v − (v·n) n;
/// v_ε = [`COULOMB_SMOOTHING`], a smooth Coulomb law the integrator can follow).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plane {
    /// A point p₀ on the plane, world frame, m.
    pub point: Vector3<f64>,
    /// The unit normal n, pointing out of the solid into free space.
    pub normal: Vector3<f64>,
    /// k_e, N/m (> 0).
    pub stiffness: f64,
    /// b_e, N·s/m (≥ 0), acting on the normal velocity.
    pub damping: f64,
    /// Coulomb friction coefficient μ (≥ 0).
    pub friction: f64,
    /// Viscous friction along the surface b_t, N·s/m (≥ 0).
    pub viscous: f64,
}

/// v_ε of the smooth Coulomb law, m/s: below it friction grows linearly with slip speed.
pub const COULOMB_SMOOTHING: f64 = 1e-4;

impl Plane {
    /// A frictionless plane through `point` with outward `normal` (any length > 0; it is
    /// normalised), stiffness k_e (N/m, > 0) and damping b_e (N·s/m, ≥ 0).
    ///
    /// ```
    /// use jointspace::sim::Plane;
    /// use nalgebra::Vector3;
    /// let floor = Plane::new(Vector3::zeros(), Vector3::new(0.0, 0.0, 2.0), 1e4, 0.0).unwrap();
    /// let f = floor.force(&Vector3::new(0.0, 0.0, -0.001), &Vector3::zeros()).unwrap();
    /// assert!((f.z - 10.0).abs() < 1e-12); // f_e = k_e x
    /// ```
    pub fn new(point: Vector3<f64>, normal: Vector3<f64>, stiffness: f64, damping: f64) -> Result<Plane> {
        let length = normal.norm();
        let plane = Plane {
            point,
            normal: if length > 1e-12 { normal / length } else { normal },
            stiffness,
            damping,
            friction: 0.0,
            viscous: 0.0,
        };
        plane.check("plane")?;
        Ok(plane)
    }

    /// The same plane with Coulomb coefficient μ (≥ 0) and viscous friction b_t (N·s/m, ≥ 0)
    /// along the surface.
    ///
    /// ```
    /// use jointspace::sim::Plane;
    /// use nalgebra::Vector3;
    /// let table = Plane::new(Vector3::zeros(), Vector3::z(), 1e4, 10.0).unwrap();
    /// assert!(table.with_friction(0.3, 2.0).is_ok());
    /// assert!(table.with_friction(-0.3, 0.0).is_err());
    /// ```
    pub fn with_friction(mut self, coulomb: f64, viscous: f64) -> Result<Plane> {
        self.friction = coulomb;
        self.viscous = viscous;
        self.check("plane")?;
        Ok(self)
    }

    /// Errors, naming the plane `name` (e.g. `surfaces[2]`) and the field, unless the point and
    /// normal are finite, the normal is a unit vector (|n| within 10⁻⁹ of 1; [`Plane::new`]
    /// normalises), k_e > 0 and b_e, μ, b_t ≥ 0, all finite.
    ///
    /// ```
    /// use jointspace::sim::Plane;
    /// use nalgebra::Vector3;
    /// let mut floor = Plane::new(Vector3::zeros(), Vector3::z(), 1e4, 0.0).unwrap();
    /// floor.normal = Vector3::new(0.0, 0.0, 2.0);
    /// let err = floor.check("surfaces[0]").unwrap_err().to_string();
    /// assert!(err.contains("surfaces[0]") && err.contains("unit"));
    /// ```
    pub fn check(&self, name: &str) -> Result<()> {
        crate::error::check_finite(&format!("{name} point"), self.point.as_slice())?;
        crate::error::check_finite(&format!("{name} normal"), self.normal.as_slice())?;
        let length = self.normal.norm();
        if !(length > 1e-12) {
            return Err(Error::invalid_argument(
                name,
                "the normal is zero; give the direction out of the surface",
            ));
        }
        if (length - 1.0).abs() > 1e-9 {
            return Err(Error::invalid_argument(
                name,
                format!(
                    "the normal has length {length}; it must be a unit vector (Plane::new normalises it)"
                ),
            ));
        }
        if !(self.stiffness.is_finite() && self.stiffness > 0.0) {
            return Err(Error::invalid_argument(
                name,
                format!(
                    "stiffness k_e = {} N/m; give the environment's stiffness (finite, > 0)",
                    self.stiffness
                ),
            ));
        }
        nonnegative(name, "damping b_e", self.damping, " N·s/m")?;
        nonnegative(name, "Coulomb friction μ", self.friction, "")?;
        nonnegative(name, "viscous friction b_t", self.viscous, " N·s/m")
    }

    /// Penetration δ = (p₀ − p)·n of the point `p` (m; > 0 behind the surface).
    ///
    /// ```
    /// use jointspace::sim::Plane;
    /// use nalgebra::Vector3;
    /// let wall = Plane::new(Vector3::new(1.0, 0.0, 0.0), -Vector3::x(), 1e4, 0.0).unwrap();
    /// assert!((wall.penetration(&Vector3::new(1.002, 0.5, 0.0)) - 0.002).abs() < 1e-15);
    /// ```
    pub fn penetration(&self, p: &Vector3<f64>) -> f64 {
        (self.point - p).dot(&self.normal)
    }

    /// The force the surface exerts on a point at `p` moving at `v` (world frame, N), `None`
    /// when the point is not in contact (δ ≤ 0, or pulling away fast enough that the
    /// spring-damper would pull).
    ///
    /// ```
    /// use jointspace::sim::Plane;
    /// use nalgebra::Vector3;
    /// let floor = Plane::new(Vector3::zeros(), Vector3::z(), 1e4, 100.0).unwrap();
    /// let inside = Vector3::new(0.0, 0.0, -0.001); // δ = 1 mm: k δ = 10 N
    /// assert!(floor.force(&inside, &Vector3::new(0.0, 0.0, 0.05)).is_some()); // 10 − 5 N
    /// assert!(floor.force(&inside, &Vector3::new(0.0, 0.0, 0.2)).is_none()); // would pull
    /// ```
    pub fn force(&self, p: &Vector3<f64>, v: &Vector3<f64>) -> Option<Vector3<f64>> {
        let depth = self.penetration(p);
        if depth <= 0.0 {
            return None;
        }
        let vn = v.dot(&self.normal);
        let normal_force = self.stiffness * depth - self.damping * vn; // f_n = k_e δ − b_e v·n
        if normal_force <= 0.0 {
            return None;
        }
        let slip = v - vn * self.normal;
        let speed = (slip.norm_squared() + COULOMB_SMOOTHING * COULOMB_SMOOTHING).sqrt();
        let friction = -self.viscous * slip - self.friction * normal_force / speed * slip;
        Some(normal_force * self.normal + friction)
    }
}

/// Where on the arm contact is looked for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ContactPoint {
    /// The tool frame's origin (the arm's tip).
    Tool,
    /// The origin of named frame k (an index into [`crate::Model::frames`]).
    Frame(usize),
}

impl ContactPoint {
    /// The joint whose frame carries the point (`None`: the base) and its world position, from
    /// forward kinematics already in `data`.
    fn locate(&self, model: &Model, data: &Data) -> (Option<usize>, Vector3<f64>) {
        match *self {
            ContactPoint::Tool => (Some(model.tip()), data.tool_pose.translation.vector),
            ContactPoint::Frame(k) => {
                let frame = &model.frames()[k];
                let origin = Point3::from(frame.placement.translation.vector);
                match frame.joint {
                    Some(j) => (Some(j), data.joint_world[j].transform_point(&origin).coords),
                    None => (None, model.base().transform_point(&origin).coords),
                }
            }
        }
    }

    /// Errors unless the point exists on `model`.
    ///
    /// ```
    /// use jointspace::{model::zoo, sim::ContactPoint};
    /// let arm = zoo::planar_2r(1.0, 1.0).unwrap();
    /// assert!(ContactPoint::Tool.check(&arm).is_ok());
    /// assert!(ContactPoint::Frame(arm.frames().len()).check(&arm).is_err());
    /// ```
    pub fn check(&self, model: &Model) -> Result<()> {
        match *self {
            ContactPoint::Tool => Ok(()),
            ContactPoint::Frame(k) if k < model.frames().len() => Ok(()),
            ContactPoint::Frame(k) => Err(Error::invalid_argument(
                "contact_points",
                format!(
                    "frame index {k}, but the model has {} named frames",
                    model.frames().len()
                ),
            )),
        }
    }
}

/// The contact state of an arm at one instant, sized once for its contact points.
#[derive(Debug, Clone)]
pub(crate) struct ArmContacts {
    /// Force each point exerts on the surfaces (world, N), summed over the planes.
    pub(crate) on_surfaces: Vec<Vector3<f64>>,
    /// Whether each point touches a surface.
    pub(crate) touching: Vec<bool>,
    /// The wrench the tool exerts on the environment through its contacts, world axes, moment
    /// about the tool origin (what a wrench sensor at the tool carries).
    pub(crate) tool_wrench: Vector6<f64>,
}

impl ArmContacts {
    pub(crate) fn new(points: usize) -> ArmContacts {
        ArmContacts {
            on_surfaces: vec![Vector3::zeros(); points],
            touching: vec![false; points],
            tool_wrench: Vector6::zeros(),
        }
    }

    /// Evaluates every point against every surface at joint speeds `qd`, with forward
    /// kinematics already in `data`, and adds the surfaces' generalised forces Jₚᵀ f (f the
    /// force on the arm at point p, Jₚ its world-aligned point Jacobian) to `tau` (length n).
    pub(crate) fn evaluate(
        &mut self,
        model: &Model,
        data: &Data,
        qd: &[f64],
        points: &[ContactPoint],
        surfaces: &[Plane],
        tau: &mut [f64],
    ) {
        self.tool_wrench = Vector6::zeros();
        for (k, point) in points.iter().enumerate() {
            let (joint, p) = point.locate(model, data);
            let v = point_velocity(model, data, joint, &p, qd);
            let mut on_arm = Vector3::zeros();
            let mut touching = false;
            for surface in surfaces {
                if let Some(f) = surface.force(&p, &v) {
                    on_arm += f;
                    touching = true;
                }
            }
            self.on_surfaces[k] = -on_arm;
            self.touching[k] = touching;
            if touching {
                add_point_torques(model, data, joint, &p, &on_arm, tau);
                if *point == ContactPoint::Tool {
                    self.tool_wrench.fixed_rows_mut::<3>(0).sub_assign(&on_arm);
                }
            }
        }
    }
}

/// Column k of the world-aligned point Jacobian of `p` on the chain of `joint`: zₖ × (p − oₖ)
/// for a revolute joint, zₖ for a prismatic one (Craig eq. 5.108 form).
fn point_column(model: &Model, data: &Data, k: usize, p: &Vector3<f64>) -> Vector3<f64> {
    let x = &data.joint_world[k];
    let z: Vector3<f64> = x.rotation.matrix().column(2).into_owned();
    match model.joints()[k].kind {
        JointKind::Revolute => z.cross(&(p - x.translation.vector)),
        JointKind::Prismatic => z,
    }
}

/// v = Jₚ q̇ of the point `p` carried by `joint` (zero on the base).
fn point_velocity(
    model: &Model,
    data: &Data,
    joint: Option<usize>,
    p: &Vector3<f64>,
    qd: &[f64],
) -> Vector3<f64> {
    let mut v = Vector3::zeros();
    let mut next = joint;
    while let Some(k) = next {
        v += point_column(model, data, k, p) * qd[k];
        next = model.joints()[k].parent;
    }
    v
}

/// τ += Jₚᵀ f for a force `f` (world, N) at the point `p` carried by `joint`.
fn add_point_torques(
    model: &Model,
    data: &Data,
    joint: Option<usize>,
    p: &Vector3<f64>,
    f: &Vector3<f64>,
    tau: &mut [f64],
) {
    let mut next = joint;
    while let Some(k) = next {
        tau[k] += point_column(model, data, k, p).dot(f);
        next = model.joints()[k].parent;
    }
}

/// An error naming the plane `name` and its `field` unless `value` is finite and ≥ 0.
fn nonnegative(name: &str, field: &str, value: f64, unit: &str) -> Result<()> {
    if !(value.is_finite() && value >= 0.0) {
        return Err(Error::invalid_argument(
            name,
            format!("{field} = {value}{unit} must be finite and ≥ 0"),
        ));
    }
    Ok(())
}
