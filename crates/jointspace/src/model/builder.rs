//! [`ModelBuilder`]: assembles and validates a [`Model`].

use nalgebra::{DVector, Vector3};

use super::{Configuration, DhTable, Frame, Joint, Model, Visual};
use crate::error::{Error, Result, joint_label};
use crate::spatial::{Inertial, Pose};

/// Collects joints, links and metadata, then checks everything once in [`ModelBuilder::build`].
///
/// ```
/// use jointspace::model::{ModelBuilder, Joint, JointKind, Limits, Drive};
/// use jointspace::spatial::{Inertial, Pose, transl};
/// let joint = |name: &str, parent, x| Joint {
///     name: name.into(), kind: JointKind::Revolute, parent, placement: transl(x, 0.0, 0.0),
///     link_frame: Pose::identity(), limits: Limits::default(), drive: Drive::default(),
/// };
/// let model = ModelBuilder::new("2R")
///     .joint(joint("j1", None, 0.0), Inertial::ZERO)
///     .joint(joint("j2", Some(0), 1.0), Inertial::ZERO)
///     .build()
///     .unwrap();
/// assert_eq!(model.dof(), 2);
/// ```
#[derive(Debug, Clone)]
pub struct ModelBuilder {
    name: String,
    joints: Vec<Joint>,
    link_inertials: Vec<Inertial>,
    base: Pose,
    tool: Pose,
    gravity: Vector3<f64>,
    configurations: Vec<(String, Vec<f64>)>,
    frames: Vec<Frame>,
    visuals: Vec<Visual>,
    dh: Option<DhTable>,
    source: String,
    tip: Option<usize>,
    link_names: Option<Vec<String>>,
}

impl ModelBuilder {
    /// An empty model called `name`, gravity (0, 0, −9.81) m/s².
    pub fn new(name: &str) -> Self {
        ModelBuilder {
            name: name.to_owned(),
            joints: Vec::new(),
            link_inertials: Vec::new(),
            base: Pose::identity(),
            tool: Pose::identity(),
            gravity: Vector3::new(0.0, 0.0, -9.81),
            configurations: Vec::new(),
            frames: Vec::new(),
            visuals: Vec::new(),
            dh: None,
            source: String::new(),
            tip: None,
            link_names: None,
        }
    }

    /// Adds a joint and the inertial parameters of the link it moves, given in the link
    /// frame {i} (`joint.link_frame` in the joint frame).
    pub fn joint(mut self, joint: Joint, link_inertial: Inertial) -> Self {
        self.joints.push(joint);
        self.link_inertials.push(link_inertial);
        self
    }

    /// Sets the world pose of the base frame {0}.
    pub fn base(mut self, base: Pose) -> Self {
        self.base = base;
        self
    }

    /// Makes joint `index` (0-based) the one that carries the tool, for a tree whose tip is not
    /// the last joint (default: the last joint).
    pub fn tip_joint(mut self, index: usize) -> Self {
        self.tip = Some(index);
        self
    }

    /// Sets the tool pose in the last link frame {n}.
    pub fn tool(mut self, tool: Pose) -> Self {
        self.tool = tool;
        self
    }

    /// Sets gravity, world frame, m/s².
    pub fn gravity(mut self, gravity: Vector3<f64>) -> Self {
        self.gravity = gravity;
        self
    }

    /// Adds a named configuration.
    pub fn configuration(mut self, name: &str, q: &[f64]) -> Self {
        self.configurations.push((name.to_owned(), q.to_vec()));
        self
    }

    /// Adds a named frame fixed to a joint's frame.
    pub fn frame(mut self, frame: Frame) -> Self {
        self.frames.push(frame);
        self
    }

    /// Adds a visual shape fixed to a joint's frame.
    pub fn visual(mut self, visual: Visual) -> Self {
        self.visuals.push(visual);
        self
    }

    /// Keeps the DH table the model comes from, for printing and analytic IK.
    pub fn dh(mut self, table: DhTable) -> Self {
        self.dh = Some(table);
        self
    }

    /// Names the base and the links (n + 1 names; default `base`, `link1` … `linkn`).
    pub fn link_names(mut self, names: Vec<String>) -> Self {
        self.link_names = Some(names);
        self
    }

    /// Sets the citation of the parameters.
    pub fn source(mut self, source: &str) -> Self {
        self.source = source.to_owned();
        self
    }

    /// Checks the tree, names, limits, inertias and configurations, and builds the model.
    pub fn build(self) -> Result<Model> {
        let n = self.joints.len();
        if n == 0 {
            return Err(Error::invalid_model(format!(
                "model '{}' has no joints",
                self.name
            )));
        }
        for (i, joint) in self.joints.iter().enumerate() {
            validate_joint(i, joint, &self.joints[..i])?;
            validate_inertial(i, joint, &self.link_inertials[i])?;
        }
        check_pose_finite("base", &self.base)?;
        check_pose_finite("tool", &self.tool)?;
        if self.gravity.iter().any(|g| !g.is_finite()) {
            return Err(Error::invalid_model("gravity has a non-finite component"));
        }
        let mut configurations = Vec::with_capacity(self.configurations.len() + 1);
        if !self.configurations.iter().any(|(name, _)| name == "qz") {
            configurations.push(Configuration {
                name: "qz".into(),
                q: DVector::zeros(n),
            });
        }
        for (name, q) in self.configurations {
            crate::error::check_vector(&format!("configuration '{name}'"), &q, n)?;
            configurations.push(Configuration {
                name,
                q: DVector::from_vec(q),
            });
        }
        for frame in &self.frames {
            if frame.joint.is_some_and(|j| j >= n) {
                return Err(Error::invalid_model(format!(
                    "frame '{}' is fixed to joint {} of {n}",
                    frame.name,
                    frame.joint.unwrap_or(0) + 1
                )));
            }
            check_pose_finite(&format!("frame '{}'", frame.name), &frame.placement)?;
        }
        let link_names = match self.link_names {
            Some(names) if names.len() != n + 1 => {
                return Err(Error::invalid_model(format!(
                    "{} link names given for {n} joints; expected n + 1 = {} (the base first)",
                    names.len(),
                    n + 1
                )));
            }
            Some(names) => names,
            None => std::iter::once("base".to_owned())
                .chain((1..=n).map(|i| format!("link{i}")))
                .collect(),
        };
        let inertials = self
            .joints
            .iter()
            .zip(&self.link_inertials)
            .map(|(j, inertial)| inertial.expressed_in(&j.link_frame))
            .collect();
        let tip = self.tip.unwrap_or(n - 1);
        if tip >= n {
            return Err(Error::invalid_model(format!(
                "tip joint {} of a model with {n} joints",
                tip + 1
            )));
        }
        let tip_from_joint = self.joints[tip].link_frame * self.tool;
        Ok(Model {
            name: self.name,
            joints: self.joints,
            inertials,
            base: self.base,
            tool: self.tool,
            tip_from_joint,
            tip,
            gravity: self.gravity,
            configurations,
            frames: self.frames,
            visuals: self.visuals,
            dh: self.dh,
            source: self.source,
            link_names,
        })
    }
}

pub(crate) fn validate_joint(i: usize, joint: &Joint, earlier: &[Joint]) -> Result<()> {
    let label = joint_label(i, &joint.name);
    if let Some(p) = joint.parent
        && p >= i
    {
        return Err(Error::invalid_model(format!(
            "{label} has parent joint {}, but a parent must come before its child",
            p + 1
        )));
    }
    if earlier.iter().any(|j| j.name == joint.name) {
        return Err(Error::invalid_model(format!("{label}: the name is used twice")));
    }
    let l = &joint.limits;
    if l.lower.is_nan() || l.upper.is_nan() || l.velocity.is_nan() || l.effort.is_nan() {
        return Err(Error::invalid_model(format!("{label} has a NaN limit")));
    }
    if l.lower > l.upper {
        return Err(Error::invalid_model(format!(
            "{label}: lower limit {} is above upper limit {}",
            l.lower, l.upper
        )));
    }
    if l.velocity < 0.0 || l.effort < 0.0 {
        return Err(Error::invalid_model(format!(
            "{label}: velocity and effort limits must be ≥ 0"
        )));
    }
    let d = &joint.drive;
    if [
        d.viscous,
        d.coulomb_positive,
        d.coulomb_negative,
        d.rotor_inertia,
        d.gear_ratio,
        d.motor_viscous,
    ]
    .iter()
    .any(|v| !v.is_finite())
    {
        return Err(Error::invalid_model(format!(
            "{label} has a non-finite friction or drive parameter"
        )));
    }
    check_pose_finite(&label, &joint.placement)?;
    check_pose_finite(&label, &joint.link_frame)
}

pub(crate) fn validate_inertial(i: usize, joint: &Joint, inertial: &Inertial) -> Result<()> {
    let label = format!("link {} (of {})", i + 1, joint_label(i, &joint.name));
    if !inertial.mass.is_finite() || inertial.mass < 0.0 {
        return Err(Error::invalid_model(format!(
            "{label}: mass {} must be finite and ≥ 0",
            inertial.mass
        )));
    }
    if inertial
        .com
        .iter()
        .chain(inertial.inertia.iter())
        .any(|v| !v.is_finite())
    {
        return Err(Error::invalid_model(format!(
            "{label}: centre of mass and inertia must be finite"
        )));
    }
    let asym = (inertial.inertia - inertial.inertia.transpose()).abs().max();
    if asym > 1e-9 * inertial.inertia.abs().max().max(1.0) {
        return Err(Error::invalid_model(format!(
            "{label}: inertia tensor is not symmetric (asymmetry {asym:.3e})"
        )));
    }
    Ok(())
}

pub(crate) fn check_pose_finite(label: &str, pose: &Pose) -> Result<()> {
    if pose
        .rotation
        .matrix()
        .iter()
        .chain(pose.translation.vector.iter())
        .any(|v| !v.is_finite())
    {
        return Err(Error::invalid_model(format!(
            "{label}: transform has a non-finite entry"
        )));
    }
    Ok(())
}
