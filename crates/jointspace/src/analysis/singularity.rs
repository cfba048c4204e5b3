//! Workspace-boundary and interior singularities (Craig §5.8): a singular configuration whose
//! lost direction the tool can take only one way lies on the workspace boundary (the arm
//! stretched out or folded back); one whose lost direction it can take both ways, by other
//! configurations, lies inside the workspace (two or more joint axes lined up).

use nalgebra::{Translation3, Vector3};

use super::{TaskAxes, dexterity};
use crate::error::{Error, Result};
use crate::ik::{IkOptions, IkSolver, IkWorkspace};
use crate::model::Model;
use crate::spatial::Pose;
use crate::spatial::axis_angle::rotation_from_rotation_vector;

/// Where a configuration's singularity lies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SingularityKind {
    /// The task Jacobian has full rank: no singularity.
    Regular,
    /// On the workspace boundary: a lost direction can be taken one way at most.
    Boundary,
    /// Inside the workspace: every lost direction can be taken both ways.
    Interior,
}

impl SingularityKind {
    /// `"regular"`, `"boundary"` or `"interior"`.
    pub fn as_str(self) -> &'static str {
        match self {
            SingularityKind::Regular => "regular",
            SingularityKind::Boundary => "boundary",
            SingularityKind::Interior => "interior",
        }
    }
}

/// Options of [`classify_singularity`].
#[derive(Debug, Clone, PartialEq)]
pub struct SingularityOptions {
    /// Task rows of the aligned tool Jacobian (default all six).
    pub axes: TaskAxes,
    /// Relative rank tolerance of the task Jacobian (default 1e-9, see [`dexterity`]).
    pub rank_tol: f64,
    /// Length of the probe step ε along a lost direction (default 1e-4): m for its linear
    /// part, rad for its angular part.
    pub step: f64,
    /// The inverse kinematics the probes are solved with (default: [`IkOptions::default`];
    /// its `mask` is replaced by `axes`).
    pub ik: IkOptions,
}

impl Default for SingularityOptions {
    fn default() -> Self {
        SingularityOptions {
            axes: TaskAxes::All,
            rank_tol: 1e-9,
            step: 1e-4,
            ik: IkOptions::default(),
        }
    }
}

/// What [`classify_singularity`] found.
#[derive(Debug, Clone, PartialEq)]
pub struct SingularityClass {
    /// Boundary, interior or regular.
    pub kind: SingularityKind,
    /// The lost task direction the verdict rests on, 6 entries [v; ω] in world axes at the
    /// tool (zero on rows outside the task; all zero when regular): the first one-way
    /// direction for a boundary singularity, else the first lost direction.
    pub direction: [f64; 6],
    /// Whether the pose moved by +ε along `direction` is reachable.
    pub plus: bool,
    /// Whether the pose moved by −ε along `direction` is reachable.
    pub minus: bool,
}

/// Classifies the singularity at `q` as on the workspace boundary or in its interior
/// (Craig §5.8).
///
/// For each lost direction u = [u_v; u_ω] of the task Jacobian (the left singular vectors of
/// the zero singular values, [`dexterity`]), the tool pose T(q) is moved by ±ε along it (the
/// position by ±ε u_v, the orientation by the rotation ±ε u_ω in world axes) and the two
/// poses are given to inverse kinematics, closed form where the arm has one, joint limits
/// respected: both reachable for every lost direction means an interior singularity; either
/// unreachable for some direction, a boundary singularity. The test is of the workspace of
/// the arm with its limits, so a pose at a joint limit can count as boundary; a numeric
/// solver that fails on a reachable pose would also say boundary, so prefer arms with closed
/// forms or generous `ik.max_restarts`.
///
/// Errors: bad q, options, or a solver and workspace built for another model.
///
/// ```
/// use jointspace::{ik::{IkSolver, IkWorkspace}, model::zoo};
/// use jointspace::analysis::{classify_singularity, SingularityKind, SingularityOptions};
/// let puma = zoo::puma560().unwrap();
/// let (solver, mut work) = (IkSolver::new(&puma), IkWorkspace::new(&puma));
/// let q = [0.3, -0.5, 0.4, 0.2, 0.0, 0.1]; // θ₅ = 0: axes 4 and 6 in line
/// let c = classify_singularity(&puma, &solver, &mut work, &q, &SingularityOptions::default()).unwrap();
/// assert_eq!(c.kind, SingularityKind::Interior);
/// ```
pub fn classify_singularity(
    model: &Model,
    solver: &IkSolver,
    work: &mut IkWorkspace,
    q: &[f64],
    options: &SingularityOptions,
) -> Result<SingularityClass> {
    if !(options.step.is_finite() && options.step > 0.0) {
        return Err(Error::invalid_argument(
            "step",
            format!("probe step {} must be finite and > 0", options.step),
        ));
    }
    let rows = options.axes.rows();
    let mut data = crate::Data::new(model);
    let d = dexterity(model, &mut data, q, options.axes, options.rank_tol)?;
    let tool = data.tool_pose;
    let mut class = SingularityClass {
        kind: SingularityKind::Regular,
        direction: [0.0; 6],
        plus: true,
        minus: true,
    };
    if !d.is_singular() {
        return Ok(class);
    }
    let ik = IkOptions {
        mask: rows,
        ..options.ik.clone()
    };
    let mut q_out = vec![0.0; model.dof()];
    for (c, lost) in d.lost_directions.column_iter().enumerate() {
        // the task-space column back on the six rows
        let mut u = [0.0; 6];
        let mut k = 0;
        for (r, &on) in rows.iter().enumerate() {
            if on {
                u[r] = lost[k];
                k += 1;
            }
        }
        let mut reach = |sign: f64| -> Result<bool> {
            let e = sign * options.step;
            let p = tool.translation.vector + e * Vector3::new(u[0], u[1], u[2]);
            let r = rotation_from_rotation_vector(&(e * Vector3::new(u[3], u[4], u[5]))) * tool.rotation;
            let target = Pose::from_parts(Translation3::from(p), r);
            let report = solver.solve(model, work, &target, Some(q), &ik, &mut q_out)?;
            Ok(report.success)
        };
        let (plus, minus) = (reach(1.0)?, reach(-1.0)?);
        if c == 0 || !(plus && minus) {
            class.direction = u;
            class.plus = plus;
            class.minus = minus;
        }
        if !(plus && minus) {
            class.kind = SingularityKind::Boundary;
            return Ok(class);
        }
    }
    class.kind = SingularityKind::Interior;
    Ok(class)
}
