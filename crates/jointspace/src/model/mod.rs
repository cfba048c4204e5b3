//! Robot models (Craig ch. 3): a kinematic tree of revolute and prismatic joints with links
//! that carry inertial parameters, built from DH tables, URDF or by hand.
//!
//! A [`Model`] is constant once built; the algorithms write into workspaces made from it. Nothing
//! here runs an algorithm: the facts an algorithm family needs of a model are computed once by
//! that family (the IK solver computes the closed-form family and the reach once).

pub mod builder;
pub mod dh;
pub mod dh_from_axes;
pub mod joint;
pub(crate) mod serial;
pub mod urdf;
pub mod visual;
pub mod zoo;

use nalgebra::{DVector, Matrix3, Vector3};

pub use builder::ModelBuilder;
pub use dh::{DhConvention, DhRow, DhTable};
pub use joint::{DcMotor, Drive, Joint, JointKind, Limits};
pub use urdf::UrdfOptions;
pub use visual::{Geometry, Visual};

use crate::error::{Error, Result, check_vector, joint_label};
use crate::spatial::inertia::parallel_axis;
use crate::spatial::{Inertial, Pose};

/// A named frame fixed to a link: a tool point, a sensor, a URDF link merged by a fixed joint.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Frame {
    /// Frame name.
    pub name: String,
    /// The joint whose frame it is fixed to, `None` for the base.
    pub joint: Option<usize>,
    /// Pose of the frame in that joint frame (the base frame for `None`).
    pub placement: Pose,
}

/// A named joint configuration such as `qz` (all zero) or `qr` (ready).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Configuration {
    /// Name, e.g. `"qr"`.
    pub name: String,
    /// Joint values, rad or m, length n.
    pub q: DVector<f64>,
}

/// A robot: joints 0..n−1 in a tree (parent index < own index), inertial parameters of the
/// link each joint moves, base and tool transforms, named configurations and frames.
///
/// Build one with [`ModelBuilder`], [`DhTable::to_model`] or the [`zoo`].
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Model {
    pub(crate) name: String,
    pub(crate) joints: Vec<Joint>,
    /// Inertial parameters of link i, in joint frame i.
    pub(crate) inertials: Vec<Inertial>,
    pub(crate) base: Pose,
    pub(crate) tool: Pose,
    /// ʲT_tool for the tip joint j: link frame and tool combined, precomputed (not stored in
    /// [`Model::to_json`]: recomputed on reading).
    #[serde(skip, default = "Pose::identity")]
    pub(crate) tip_from_joint: Pose,
    pub(crate) tip: usize,
    pub(crate) gravity: Vector3<f64>,
    pub(crate) configurations: Vec<Configuration>,
    pub(crate) frames: Vec<Frame>,
    pub(crate) visuals: Vec<Visual>,
    pub(crate) dh: Option<DhTable>,
    pub(crate) source: String,
    /// Names of the base and of the link each joint moves: n + 1 entries.
    pub(crate) link_names: Vec<String>,
}

impl Model {
    /// Model name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Degrees of freedom n.
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// The joints, index 0..n−1.
    pub fn joints(&self) -> &[Joint] {
        &self.joints
    }

    /// Inertial parameters of link i, in the link frame {i} the user gave them in.
    pub fn link_inertial(&self, i: usize) -> Inertial {
        self.inertials[i].expressed_in(&self.joints[i].link_frame.inverse())
    }

    /// Inertial parameters of every link, each in its joint frame (what the algorithms use).
    pub fn inertials(&self) -> &[Inertial] {
        &self.inertials
    }

    /// World pose of the base frame {0}.
    pub fn base(&self) -> &Pose {
        &self.base
    }

    /// Pose of the tool frame in the tip's link frame {n}.
    pub fn tool(&self) -> &Pose {
        &self.tool
    }

    /// Pose of the tool frame in the tip's joint frame (link frame and tool combined).
    pub fn tip_from_joint(&self) -> &Pose {
        &self.tip_from_joint
    }

    /// Index of the joint that carries the end effector (the last joint).
    pub fn tip(&self) -> usize {
        self.tip
    }

    /// Gravitational acceleration in the world frame, m/s² (default (0, 0, −9.81)).
    pub fn gravity(&self) -> &Vector3<f64> {
        &self.gravity
    }

    /// Named configurations.
    pub fn configurations(&self) -> &[Configuration] {
        &self.configurations
    }

    /// The configuration called `name`, or an error listing the known names.
    pub fn configuration(&self, name: &str) -> Result<&DVector<f64>> {
        self.configurations
            .iter()
            .find(|c| c.name == name)
            .map(|c| &c.q)
            .ok_or_else(|| {
                Error::unknown_name(
                    "configuration",
                    name,
                    self.configurations.iter().map(|c| c.name.as_str()),
                )
            })
    }

    /// Named frames fixed to links.
    pub fn frames(&self) -> &[Frame] {
        &self.frames
    }

    /// The frame called `name`, or an error listing the frame names.
    pub fn frame(&self, name: &str) -> Result<&Frame> {
        self.frames
            .iter()
            .find(|f| f.name == name)
            .ok_or_else(|| Error::unknown_name("frame", name, self.frames.iter().map(|f| f.name.as_str())))
    }

    /// Visual shapes fixed to links (from URDF), for visualisation.
    pub fn visuals(&self) -> &[Visual] {
        &self.visuals
    }

    /// The DH table the model was built from, if any.
    pub fn dh(&self) -> Option<&DhTable> {
        self.dh.as_ref()
    }

    /// Names of the links: entry 0 is the base, entry i the link joint i moves (n + 1 names).
    pub fn link_names(&self) -> &[String] {
        &self.link_names
    }

    /// Where the parameters come from (a citation).
    pub fn source(&self) -> &str {
        &self.source
    }

    /// Index of the joint called `name`, or an error listing the joint names.
    pub fn joint_index(&self, name: &str) -> Result<usize> {
        self.joints
            .iter()
            .position(|j| j.name == name)
            .ok_or_else(|| Error::unknown_name("joint", name, self.joints.iter().map(|j| j.name.as_str())))
    }

    /// Whether joint `j` lies on the path from the base to joint `i` (j is i or an ancestor).
    pub fn supports(&self, j: usize, i: usize) -> bool {
        let mut k = Some(i);
        while let Some(idx) = k {
            if idx == j {
                return true;
            }
            if idx < j {
                return false;
            }
            k = self.joints[idx].parent;
        }
        false
    }

    /// ʷXᵢ(0): the world frame of every joint at q = 0, from the placements alone
    /// (ʷXᵢ(0) = ʷXₚ(0) · placementᵢ, the base frame for a root), length n. What the closed-form
    /// classification and the DH derivation read the axes from; runs no algorithm.
    ///
    /// ```
    /// let arm = jointspace::model::zoo::planar_2r(1.0, 0.5).unwrap();
    /// let frames = arm.joint_frames_at_zero();
    /// assert!((frames[1].translation.vector.x - 1.0).abs() < 1e-15);
    /// ```
    pub fn joint_frames_at_zero(&self) -> Vec<Pose> {
        let mut frames: Vec<Pose> = Vec::with_capacity(self.dof());
        for j in &self.joints {
            let parent = j.parent.map_or(self.base, |p| frames[p]);
            frames.push(parent * j.placement);
        }
        frames
    }

    /// Checks that `q` has length n and finite entries; `name` names it in the error.
    pub fn check_q(&self, name: &str, q: &[f64]) -> Result<()> {
        check_vector(name, q, self.dof())
    }

    /// Checks every joint value of `q` against its position limits, with tolerance `tol`.
    pub fn check_limits(&self, q: &[f64], tol: f64) -> Result<()> {
        self.check_q("q", q)?;
        for (i, (j, &v)) in self.joints.iter().zip(q).enumerate() {
            if !j.limits.contains(v, tol) {
                return Err(Error::OutOfRange {
                    name: format!("{} value", joint_label(i, &j.name)),
                    value: v,
                    lower: j.limits.lower,
                    upper: j.limits.upper,
                });
            }
        }
        Ok(())
    }

    /// A copy with another base pose (world ← frame {0}).
    pub fn with_base(mut self, base: Pose) -> Model {
        self.base = base;
        self
    }

    /// A copy with another tool pose (link frame {n} ← tool).
    pub fn with_tool(mut self, tool: Pose) -> Model {
        self.tool = tool;
        self.tip_from_joint = self.joints[self.tip].link_frame * tool;
        self
    }

    /// A copy whose joints are driven by DC motors through gears: `drives[i]` = (motor, gear
    /// ratio η) of joint i, length n. Each joint's `rotor_inertia` becomes the motor's I_m, its
    /// `motor_viscous` the motor's b_m, its `gear_ratio` η and its `motor` the motor, so that
    /// the dynamics' armature (η² I_m on M's diagonal) and friction ((b + η² b_m) q̇) are then
    /// the drives' own (Craig §9.9: effective inertia I + η² I_m, damping b + η² b_m). The
    /// joint-side friction (`viscous`, Coulomb) is kept.
    ///
    /// Errors: a length other than n, a motor parameter out of range ([`DcMotor::check`]),
    /// a gear ratio that is zero or not finite.
    ///
    /// ```
    /// use jointspace::model::{zoo, DcMotor};
    /// let arm = zoo::planar_2r(1.0, 1.0).unwrap();
    /// let motor = DcMotor::default();
    /// let driven = arm.with_drives(&[(motor, 100.0), (motor, 50.0)]).unwrap();
    /// assert!((driven.joints()[0].drive.reflected_inertia() - 100.0 * 100.0 * motor.rotor_inertia).abs() < 1e-15);
    /// assert!(driven.clone().with_drives(&[(motor, 0.0), (motor, 1.0)]).is_err());
    /// ```
    pub fn with_drives(mut self, drives: &[(DcMotor, f64)]) -> Result<Model> {
        if drives.len() != self.dof() {
            return Err(Error::dimension("drives", drives.len(), self.dof()));
        }
        for (i, (motor, ratio)) in drives.iter().enumerate() {
            let label = joint_label(i, &self.joints[i].name);
            motor.check(&format!("{label} motor"))?;
            if !(ratio.is_finite() && *ratio != 0.0) {
                return Err(Error::invalid_model(format!(
                    "{label}: gear ratio {ratio} must be finite and non-zero (its sign is the motor's direction)"
                )));
            }
        }
        for (joint, (motor, ratio)) in self.joints.iter_mut().zip(drives) {
            let d = &mut joint.drive;
            d.rotor_inertia = motor.rotor_inertia;
            d.motor_viscous = motor.rotor_damping;
            d.gear_ratio = *ratio;
            d.motor = Some(*motor);
        }
        Ok(self)
    }

    /// A copy carrying a rigid payload on the tool: `mass` (kg) with its centre of mass `com`
    /// (m, tool frame) and its inertia tensor `inertia` (kg·m², about that centre, tool axes),
    /// added to the tip link's inertial parameters. The combined body has mass m = m₁ + m₂,
    /// centre c = (m₁c₁ + m₂c₂)/m and tensor Σ (ᶜIₖ + mₖ(dₖᵀdₖ 1 − dₖdₖᵀ)), dₖ = cₖ − c
    /// (the parallel-axis theorem, Craig eq. 6.25), all in the tip's joint frame.
    ///
    /// Errors: a negative or non-finite mass, a non-finite centre, a tensor that is not a
    /// rigid body's ([`Inertial::check_physical`]).
    ///
    /// ```
    /// use jointspace::model::zoo;
    /// use nalgebra::{Matrix3, Vector3};
    /// let arm = zoo::planar_2r(1.0, 1.0).unwrap(); // 1 kg at the tip
    /// let loaded = arm.with_payload(2.0, Vector3::zeros(), Matrix3::zeros()).unwrap();
    /// let tip = loaded.link_inertial(1);
    /// assert!((tip.mass - 3.0).abs() < 1e-15 && (tip.com.x - 1.0).abs() < 1e-15);
    /// ```
    pub fn with_payload(mut self, mass: f64, com: Vector3<f64>, inertia: Matrix3<f64>) -> Result<Model> {
        let payload = Inertial { mass, com, inertia };
        payload.check_physical().map_err(|e| match e {
            Error::InvalidModel { reason } => Error::invalid_model(format!("payload: {reason}")),
            other => other,
        })?;
        let tip = self.tip;
        let in_joint = payload.expressed_in(&self.tip_from_joint);
        self.inertials[tip] = combine(&self.inertials[tip], &in_joint);
        Ok(self)
    }

    /// A copy with every link's mass and inertia tensor scaled (centres of mass kept, as for a
    /// denser material): `factors` of length 1 (every link) or n (link i by `factors[i]`),
    /// each finite and ≥ 0. For a model-error study: a controller built on the nominal model
    /// against a plant with heavier links.
    ///
    /// ```
    /// let arm = jointspace::model::zoo::planar_2r(1.0, 1.0).unwrap();
    /// let heavy = arm.with_scaled_masses(&[1.5]).unwrap();
    /// assert!((heavy.link_inertial(1).mass - 1.5).abs() < 1e-15);
    /// assert!(heavy.with_scaled_masses(&[1.0, -1.0]).is_err());
    /// ```
    pub fn with_scaled_masses(mut self, factors: &[f64]) -> Result<Model> {
        let n = self.dof();
        if factors.len() != 1 && factors.len() != n {
            return Err(Error::invalid_argument(
                "factors",
                format!("has length {}, expected 1 (every link) or n = {n}", factors.len()),
            ));
        }
        for (k, &f) in factors.iter().enumerate() {
            if !(f.is_finite() && f >= 0.0) {
                return Err(Error::invalid_argument(
                    "factors",
                    format!("factor {f} (entry {k}) must be finite and ≥ 0"),
                ));
            }
        }
        for (i, body) in self.inertials.iter_mut().enumerate() {
            let f = if factors.len() == 1 {
                factors[0]
            } else {
                factors[i]
            };
            body.mass *= f;
            body.inertia *= f;
        }
        Ok(self)
    }

    /// A copy with another gravity vector (world frame, m/s²).
    pub fn with_gravity(mut self, gravity: Vector3<f64>) -> Model {
        self.gravity = gravity;
        self
    }
}

/// Two rigid bodies given in one frame as one: total mass, mass-weighted centre, and the
/// tensors moved to the common centre by the parallel-axis theorem (Craig eq. 6.25).
fn combine(a: &Inertial, b: &Inertial) -> Inertial {
    let mass = a.mass + b.mass;
    if mass <= 0.0 {
        return Inertial {
            mass: 0.0,
            com: a.com,
            inertia: a.inertia + b.inertia,
        };
    }
    let com = (a.com * a.mass + b.com * b.mass) / mass;
    let inertia =
        parallel_axis(&a.inertia, a.mass, &(a.com - com)) + parallel_axis(&b.inertia, b.mass, &(b.com - com));
    Inertial { mass, com, inertia }
}
