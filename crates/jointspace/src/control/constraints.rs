//! The task of hybrid position/force control (Craig §11.3): a constraint frame {C} and, in
//! its six directions [x y z rx ry rz], which are position-controlled and which
//! force-controlled.
//!
//! Natural constraints are what the environment imposes: along a direction where it blocks
//! motion (the normal of a surface) the velocity is fixed and the force is free, so the task
//! sets an artificial force constraint there; along a direction where it exerts no force (a
//! frictionless slide) the force is fixed (zero) and the task sets an artificial position
//! constraint. The selection S is 1 on the position-controlled directions and S' = I − S on
//! the force-controlled ones.

use nalgebra::Rotation3;

use crate::error::{Error, Result};
use crate::spatial::Pose;

/// The names of the six constraint-frame directions: translations along and rotations about
/// the axes of {C}.
pub const DIRECTION_NAMES: [&str; 6] = ["x", "y", "z", "rx", "ry", "rz"];

/// Where the constraint frame's axes are (only its rotation R_c = ⁰R_C is used: the task's
/// moments and rotations are about the tool origin, as every wrench and twist of the crate).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ConstraintFrame {
    /// A frame fixed in the world, e.g. on the surface with z along its normal; must be a
    /// proper pose ([`check_constraint_frame`]).
    Fixed(Pose),
    /// The tool frame's axes at each instant.
    Tool,
    /// The axes of the reference pose at each instant (the task frame moving along the path).
    Reference,
}

impl ConstraintFrame {
    /// Errors unless a fixed frame is a proper pose.
    pub fn check(&self) -> Result<()> {
        match self {
            ConstraintFrame::Fixed(pose) => check_constraint_frame(pose),
            ConstraintFrame::Tool | ConstraintFrame::Reference => Ok(()),
        }
    }

    /// R_c at one instant, from the tool's pose and the reference pose (world).
    pub fn rotation(&self, tool: &Pose, reference: &Pose) -> Rotation3<f64> {
        match self {
            ConstraintFrame::Fixed(pose) => pose.rotation,
            ConstraintFrame::Tool => tool.rotation,
            ConstraintFrame::Reference => reference.rotation,
        }
    }
}

/// Errors unless `pose` is a proper rigid pose: finite, its rotation orthonormal (‖RᵀR − I‖
/// < 1e-9) with det R = +1.
///
/// ```
/// use jointspace::control::check_constraint_frame;
/// use jointspace::spatial::Pose;
/// use nalgebra::{Matrix3, Rotation3, Translation3};
/// assert!(check_constraint_frame(&Pose::identity()).is_ok());
/// let mirror = Rotation3::from_matrix_unchecked(Matrix3::from_diagonal(&[1.0, 1.0, -1.0].into()));
/// let err = check_constraint_frame(&Pose::from_parts(Translation3::identity(), mirror)).unwrap_err();
/// assert!(err.to_string().contains("det"));
/// ```
pub fn check_constraint_frame(pose: &Pose) -> Result<()> {
    crate::error::check_finite("constraint frame", pose.to_homogeneous().as_slice())?;
    let r = pose.rotation.matrix();
    let off = (r.transpose() * r - nalgebra::Matrix3::identity()).norm();
    if off > 1e-9 {
        return Err(Error::NotARotation {
            reason: format!(
                "the constraint frame's rotation is not orthonormal (‖RᵀR − I‖ = {off:.3e}); give {{C}} as a rigid pose, e.g. from Rotation3::face_towards or rotation_from_axes"
            ),
        });
    }
    let det = r.determinant();
    if det < 0.0 {
        return Err(Error::NotARotation {
            reason: format!(
                "the constraint frame's rotation has det = {det:.3} (a reflection); order its axes right-handed (z = x × y)"
            ),
        });
    }
    Ok(())
}

/// Which directions of {C} are position-controlled (S) and which force-controlled (S').
///
/// ```
/// use jointspace::control::TaskConstraints;
/// // Pressing on a surface whose normal is z of {C}: force along z, position elsewhere.
/// let task = TaskConstraints::new(&[0, 1, 3, 4, 5], &[2]).unwrap();
/// assert_eq!(task.position(), [true, true, false, true, true, true]);
/// assert!(TaskConstraints::new(&[0, 1, 2], &[2, 3, 4, 5]).is_err()); // z in both
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TaskConstraints {
    position: [bool; 6],
}

impl TaskConstraints {
    /// The task with the directions `position` under position control (where the environment
    /// constrains force: free directions) and `force` under force control (where it constrains
    /// motion), indices 0–5 into [x y z rx ry rz]. Errors unless the two sets are disjoint,
    /// inside the six directions and together cover all six.
    pub fn new(position: &[usize], force: &[usize]) -> Result<TaskConstraints> {
        let mut owner: [Option<&str>; 6] = [None; 6];
        for (set, indices) in [("position", position), ("force", force)] {
            for &k in indices {
                if k > 5 {
                    return Err(Error::invalid_argument(
                        set,
                        format!(
                            "direction index {k} is outside the six directions of the constraint frame; use 0–5 for [x y z rx ry rz]"
                        ),
                    ));
                }
                if let Some(other) = owner[k] {
                    return Err(Error::invalid_argument(
                        set,
                        format!(
                            "direction {} ({k}) is listed under {other} control and again under {set}; each direction is either position- or force-controlled",
                            DIRECTION_NAMES[k]
                        ),
                    ));
                }
                owner[k] = Some(set);
            }
        }
        if let Some(k) = owner.iter().position(Option::is_none) {
            return Err(Error::invalid_argument(
                "position",
                format!(
                    "direction {} ({k}) is in neither set; the position and force directions must together cover all six [x y z rx ry rz]",
                    DIRECTION_NAMES[k]
                ),
            ));
        }
        Ok(TaskConstraints {
            position: owner.map(|o| o == Some("position")),
        })
    }

    /// The task from the selection S directly: true where a direction is position-controlled.
    pub fn from_selection(position: [bool; 6]) -> TaskConstraints {
        TaskConstraints { position }
    }

    /// S: true on the position-controlled directions.
    pub fn position(&self) -> [bool; 6] {
        self.position
    }

    /// S' = I − S: true on the force-controlled directions.
    pub fn force(&self) -> [bool; 6] {
        self.position.map(|s| !s)
    }
}
