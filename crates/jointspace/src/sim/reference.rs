//! The reference of a closed-loop run at one time: a setpoint, a joint trajectory or a
//! Cartesian path, with both its joint and its tool description filled (see
//! [`crate::control::Reference`]).
//!
//! - **Joint references** (setpoint, trajectory): q_d, q̇_d, q̈_d from the source; the tool
//!   pose by forward kinematics of q_d, its twist J q̇_d and its acceleration J q̈_d + J̇ q̇_d
//!   (Craig eq. 5.64 differentiated), with J̇ q̇ the tool's classical acceleration at q̈ = 0
//!   from the Newton–Euler outward pass (gravity off), exact.
//! - **Cartesian paths**: the pose, twist and acceleration from the path; q_d by
//!   [`IkSolver::solve`] warm-started from the previous q_d (no random restarts, so the branch
//!   is kept), q̇_d from the least-squares solution of J q̇ = ẋ and q̈_d from J q̈ = ẍ − J̇ q̇ on
//!   the task rows of `SimOptions::ik.mask`.

use nalgebra::{Matrix6, Matrix6xX, Vector3, Vector6};

use super::options::{ReferenceSource, SimOptions};
use crate::control::Reference;
use crate::data::Data;
use crate::dynamics::{DynamicsOptions, DynamicsWorkspace, link_dynamics};
use crate::error::{Error, Result};
use crate::ik::{IkOptions, IkSolver, IkWorkspace};
use crate::kinematics::{ReferenceFrame, jacobian};
use crate::model::Model;
use crate::spatial::Pose;

/// The inverse-kinematics state of a Cartesian reference.
struct CartesianIk {
    solver: IkSolver,
    work: IkWorkspace,
    options: IkOptions,
}

/// Evaluates a [`ReferenceSource`] into one [`Reference`] with buffers sized at the start.
pub(crate) struct ReferenceEval {
    /// The reference at the last time asked.
    pub(crate) current: Reference,
    /// That time (NaN before the first call), so equal stage times reuse it.
    t_last: f64,
    data: Data,
    ws: DynamicsWorkspace,
    jacobian: Matrix6xX<f64>,
    jerk: Vec<f64>,
    zeros: Vec<f64>,
    ik: Option<CartesianIk>,
    /// The previous q_d of a Cartesian reference: the next IK's seed.
    seed: Vec<f64>,
    mask: [bool; 6],
    /// The commanded wrench F_d(t).
    wrench: super::options::WrenchProfile,
    /// Whether the tool fields are wanted (the controller reads them); without, a joint
    /// reference skips its forward kinematics.
    tool: bool,
}

impl ReferenceEval {
    /// Buffers for `model`; checks the source's size. `q_seed` (length n) seeds the first IK of
    /// a Cartesian path; `tool` says whether the tool fields of a joint reference are wanted.
    pub(crate) fn new(
        model: &Model,
        source: &ReferenceSource,
        q_seed: &[f64],
        options: &SimOptions,
        tool: bool,
    ) -> Result<Self> {
        let n = model.dof();
        match source {
            ReferenceSource::Setpoint(q) => model.check_q("reference setpoint", q.as_slice())?,
            ReferenceSource::Joint(traj) if traj.dof() != n => {
                return Err(Error::dimension("reference trajectory (joints)", traj.dof(), n));
            }
            _ => {}
        }
        let ik = match source {
            ReferenceSource::Cartesian(_) => Some(CartesianIk {
                solver: IkSolver::new(model),
                work: IkWorkspace::new(model),
                options: options.ik.clone(),
            }),
            _ => None,
        };
        Ok(ReferenceEval {
            current: Reference::at_rest(&vec![0.0; n], Pose::identity()),
            t_last: f64::NAN,
            data: Data::new(model),
            ws: DynamicsWorkspace::new(model),
            jacobian: Matrix6xX::zeros(n),
            jerk: vec![0.0; n],
            zeros: vec![0.0; n],
            ik,
            seed: q_seed.to_vec(),
            mask: options.ik.mask,
            wrench: options.wrench_reference.clone(),
            tool,
        })
    }

    /// The reference at time `t` (s); a second call at the same `t` returns the first's.
    pub(crate) fn at(&mut self, model: &Model, source: &ReferenceSource, t: f64) -> Result<&Reference> {
        if t == self.t_last {
            return Ok(&self.current);
        }
        match source {
            // a setpoint never changes: computed once
            ReferenceSource::Setpoint(_) if !self.t_last.is_nan() => {}
            ReferenceSource::Setpoint(q) => {
                let r = &mut self.current;
                r.q.copy_from(q);
                r.qd.fill(0.0);
                r.qdd.fill(0.0);
                self.tool_from_joints(model)?;
            }
            ReferenceSource::Joint(traj) => {
                let (start, end) = (traj.start(), traj.end());
                let r = &mut self.current;
                traj.evaluate_into(
                    t.clamp(start, end),
                    r.q.as_mut_slice(),
                    r.qd.as_mut_slice(),
                    r.qdd.as_mut_slice(),
                    &mut self.jerk,
                )?;
                if t > end || t < start {
                    // held at rest outside the trajectory's interval
                    r.qd.fill(0.0);
                    r.qdd.fill(0.0);
                }
                self.tool_from_joints(model)?;
            }
            ReferenceSource::Cartesian(path) => self.joints_from_tool(model, path, t)?,
        }
        (self.current.wrench, self.current.wrench_rate) = self.wrench.at(t);
        self.t_last = t;
        Ok(&self.current)
    }

    /// Pose, twist and acceleration of the tool from q_d, q̇_d, q̈_d.
    fn tool_from_joints(&mut self, model: &Model) -> Result<()> {
        if !self.tool {
            return Ok(());
        }
        let r = &mut self.current;
        jacobian(
            model,
            &mut self.data,
            r.q.as_slice(),
            ReferenceFrame::Aligned,
            &mut self.jacobian,
        )?;
        r.pose = self.data.tool_pose;
        let jdot_qd = jdot_qd(
            model,
            &mut self.ws,
            &self.data,
            r.q.as_slice(),
            r.qd.as_slice(),
            &self.zeros,
        )?;
        r.twist = &self.jacobian * &r.qd;
        r.acceleration = &self.jacobian * &r.qdd + jdot_qd;
        Ok(())
    }

    /// q_d by IK, q̇_d and q̈_d by least squares, from the path at `t`.
    fn joints_from_tool(
        &mut self,
        model: &Model,
        path: &crate::trajectory::CartesianPath,
        t: f64,
    ) -> Result<()> {
        let (start, end) = (path.start(), path.end());
        let mut state = path.evaluate(t.clamp(start, end))?;
        if t > end || t < start {
            state.twist = Vector6::zeros();
            state.acceleration = Vector6::zeros();
        }
        let Some(ik) = self.ik.as_mut() else {
            return Err(Error::invalid_argument(
                "reference",
                "internal: no IK for a Cartesian path",
            ));
        };
        let r = &mut self.current;
        let report = ik.solver.solve(
            model,
            &mut ik.work,
            &state.pose,
            Some(&self.seed),
            &ik.options,
            r.q.as_mut_slice(),
        )?;
        if !report.success {
            return Err(Error::invalid_argument(
                "reference",
                format!(
                    "the Cartesian path is not reached at t = {t:.6} s (IK position error {:.3e} m, orientation error {:.3e} rad, {:?}): \
                     it leaves the workspace or passes a singularity; shorten the path, start nearer it (SimOptions::q0) or set the IK mask",
                    report.position_error, report.orientation_error, report.reason
                ),
            ));
        }
        self.seed.copy_from_slice(r.q.as_slice());
        jacobian(
            model,
            &mut self.data,
            r.q.as_slice(),
            ReferenceFrame::Aligned,
            &mut self.jacobian,
        )?;
        least_squares(&self.jacobian, &self.mask, &state.twist, r.qd.as_mut_slice())
            .map_err(|e| at_time(e, t))?;
        let jdot_qd = jdot_qd(
            model,
            &mut self.ws,
            &self.data,
            r.q.as_slice(),
            r.qd.as_slice(),
            &self.zeros,
        )?;
        least_squares(
            &self.jacobian,
            &self.mask,
            &(state.acceleration - jdot_qd),
            r.qdd.as_mut_slice(),
        )
        .map_err(|e| at_time(e, t))?;
        r.pose = state.pose;
        r.twist = state.twist;
        r.acceleration = state.acceleration;
        Ok(())
    }
}

fn at_time(e: Error, t: f64) -> Error {
    match e {
        Error::Singular { reason } => Error::Singular {
            reason: format!("Cartesian reference at t = {t:.6} s: {reason}"),
        },
        other => other,
    }
}

/// J̇ q̇: the tool's classical acceleration [a; α] (world axes at the tool origin) at (`q`,
/// `qd`) with q̈ = 0 and no gravity, from the Newton–Euler outward pass: the tip joint
/// frame's v̇ and ω̇ moved to the tool point p, a = v̇ + ω̇ × p + ω × (ω × p) (Craig eq. 6.47
/// form), rotated to world axes. `data` must hold the forward kinematics of `q`.
pub(crate) fn jdot_qd(
    model: &Model,
    ws: &mut DynamicsWorkspace,
    data: &Data,
    q: &[f64],
    qd: &[f64],
    zeros: &[f64],
) -> Result<Vector6<f64>> {
    let options = DynamicsOptions {
        gravity: Some(Vector3::zeros()),
        ..DynamicsOptions::default()
    };
    let links = link_dynamics(model, ws, q, qd, zeros, &options)?;
    let tip = model.tip();
    let p = model.tip_from_joint().translation.vector;
    let (w, wd) = (links.omega[tip], links.omega_dot[tip]);
    let a = links.acceleration[tip] + wd.cross(&p) + w.cross(&w.cross(&p));
    let r = data.joint_world[tip].rotation;
    let (a, wd) = (r * a, r * wd);
    Ok(Vector6::new(a.x, a.y, a.z, wd.x, wd.y, wd.z))
}

/// The least-squares solution `out` (length n) of J_r x = b_r on the rows of `j` (6×n) that
/// `mask` selects: (J_rᵀ J_r)⁻¹ J_rᵀ b_r when there are at least as many rows as joints, the
/// minimum-norm J_rᵀ (J_r J_rᵀ)⁻¹ b_r otherwise. At most 6×6 systems, solved on the stack.
/// Errors with [`Error::Singular`] when J_r does not have full rank.
pub(crate) fn least_squares(
    j: &Matrix6xX<f64>,
    mask: &[bool; 6],
    b: &Vector6<f64>,
    out: &mut [f64],
) -> Result<()> {
    let n = j.ncols();
    let mut rows = [0usize; 6];
    let mut r = 0;
    for (k, &on) in mask.iter().enumerate() {
        if on {
            rows[r] = k;
            r += 1;
        }
    }
    let rows = &rows[..r];
    let mut a = Matrix6::<f64>::identity();
    let mut rhs = Vector6::<f64>::zeros();
    let tall = r >= n;
    if tall {
        // A = J_rᵀ J_r (n×n), rhs = J_rᵀ b_r
        for c1 in 0..n {
            for c2 in 0..n {
                a[(c1, c2)] = rows.iter().map(|&k| j[(k, c1)] * j[(k, c2)]).sum();
            }
            rhs[c1] = rows.iter().map(|&k| j[(k, c1)] * b[k]).sum();
        }
    } else {
        // A = J_r J_rᵀ (r×r), rhs = b_r
        for (p1, &k1) in rows.iter().enumerate() {
            for (p2, &k2) in rows.iter().enumerate() {
                a[(p1, p2)] = (0..n).map(|c| j[(k1, c)] * j[(k2, c)]).sum();
            }
            rhs[p1] = b[k1];
        }
    }
    let scale = a.diagonal().max().max(f64::MIN_POSITIVE);
    let chol = a.cholesky().filter(|c| {
        let d = c.l_dirty().diagonal();
        d.iter().all(|&v| v * v > 1e-12 * scale)
    });
    let Some(chol) = chol else {
        return Err(Error::Singular {
            reason: "the Jacobian's task rows lose rank: q̇ = J⁺ ẋ is undefined".into(),
        });
    };
    let y = chol.solve(&rhs);
    if tall {
        out.copy_from_slice(&y.as_slice()[..n]);
    } else {
        for (c, o) in out.iter_mut().enumerate() {
            *o = rows.iter().enumerate().map(|(p, &k)| j[(k, c)] * y[p]).sum();
        }
    }
    Ok(())
}
