//! Cartesian straight-line motion (Craig §7.5–7.7): the tool moves on a line between poses,
//! its orientation about one fixed axis (axis-angle) or by quaternion slerp, time-scaled by a
//! cubic, quintic or LSPB profile; multi-segment paths through via poses with parabolic
//! blends; circles at a fixed orientation (a wiping or polishing task); and the conversion to joint space with the course's three geometric problems
//! detected (§7.7): unreachable intermediate points, high joint rates near singularities, and
//! start and goal in different solution branches.

use nalgebra::{DMatrix, DVector, Matrix3, Matrix6xX, Rotation3, Translation3, Vector3, Vector6};

use crate::analysis::TaskAxes;
use crate::error::{Error, Result, check_finite, check_vector, joint_label};
use crate::ik::{IkMethod, IkOptions, IkSolver, IkWorkspace};
use crate::kinematics::{ReferenceFrame, jacobian};
use crate::model::{JointKind, Model};
use crate::spatial::axis_angle::{rodrigues, rotation_log};
use crate::spatial::quaternion::{Quat, quat_from_rotation, quat_slerp, quat_to_rotation};
use crate::spatial::{Pose, skew};

use super::lspb::{BlendSync, lspb, lspb_via};
use super::piecewise::JointTrajectory;
use super::polynomial::{check_duration, cubic, quintic};
use super::sample::Samples;

/// How orientation moves along a straight line.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Orientation {
    /// Rotation about the single fixed axis k of R₀ᵀR₁ = Rot(k, θ): R(s) = R₀ Rot(k, sθ).
    AxisAngle,
    /// Quaternion spherical linear interpolation. It traces the same geodesic as
    /// [`Orientation::AxisAngle`] (both take the shorter way), computed through quaternions.
    Slerp,
}

impl Orientation {
    /// Parses `"axis_angle"` or `"slerp"`.
    pub fn parse(s: &str) -> Result<Self> {
        match s {
            "axis_angle" | "axis-angle" | "angle_axis" => Ok(Orientation::AxisAngle),
            "slerp" | "quaternion" => Ok(Orientation::Slerp),
            _ => Err(Error::unknown_name(
                "orientation interpolation",
                s,
                ["axis_angle", "slerp"],
            )),
        }
    }
}

/// The time scaling s(t) from 0 to 1 of a straight line.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TimeScaling {
    /// Rest-to-rest cubic (Craig eq. 7.6).
    Cubic,
    /// Rest-to-rest quintic (Craig eq. 7.19), zero acceleration at both ends.
    Quintic,
    /// LSPB with blend acceleration `acc` of s (1/s²; `None`: t_b = t_f/3).
    Lspb {
        /// Blend acceleration of s in 1/s², at least 4/t_f².
        acc: Option<f64>,
    },
}

impl TimeScaling {
    /// The scalar profile s(t), 0 → 1 over `tf`.
    fn profile(self, tf: f64) -> Result<JointTrajectory> {
        match self {
            TimeScaling::Cubic => cubic(&[0.0], &[1.0], tf, None, None),
            TimeScaling::Quintic => quintic(&[0.0], &[1.0], tf, None, None, None, None),
            TimeScaling::Lspb { acc } => lspb(&[0.0], &[1.0], tf, acc.as_ref().map(std::slice::from_ref)),
        }
    }
}

/// The state of the tool on a Cartesian path at one time, world frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CartesianState {
    /// Tool pose ⁰T(t).
    pub pose: Pose,
    /// Twist [v; ω] (m/s, rad/s): velocity of the tool origin and angular velocity, world axes.
    pub twist: Vector6<f64>,
    /// Its time derivative [a; ω̇] (m/s², rad/s²), world axes (on via paths ω̇ by a central
    /// difference of ω over 10⁻⁶ of the duration).
    pub acceleration: Vector6<f64>,
}

#[derive(Debug, Clone, PartialEq)]
enum Kind {
    Line {
        p0: Vector3<f64>,
        dp: Vector3<f64>,
        r0: Rotation3<f64>,
        q0: Quat,
        q1: Quat,
        phi: Vector3<f64>,
        orientation: Orientation,
        profile: JointTrajectory,
    },
    Via {
        r0: Rotation3<f64>,
        traj: JointTrajectory,
    },
    Circle {
        center: Vector3<f64>,
        x: Vector3<f64>,
        y: Vector3<f64>,
        radius: f64,
        /// 2π · turns, rad: the angle swept as s goes from 0 to 1.
        sweep: f64,
        rotation: Rotation3<f64>,
        profile: JointTrajectory,
    },
}

/// A Cartesian path of the tool: a straight line, straight segments through via poses, or a
/// circle.
#[derive(Debug, Clone, PartialEq)]
pub struct CartesianPath {
    kind: Kind,
}

/// φ = log(R₀ᵀ R) expressed as the equivalent rotation vector (θ + 2πk)·axis nearest `near`.
fn continuous_log(r: &Rotation3<f64>, near: &Vector3<f64>) -> Vector3<f64> {
    let phi = rotation_log(r);
    let theta = phi.norm();
    if theta < 1e-12 {
        return phi;
    }
    let axis = phi / theta;
    let tau = std::f64::consts::TAU;
    [-2.0, -1.0, 0.0, 1.0, 2.0]
        .iter()
        .map(|k| axis * (theta + k * tau))
        .min_by(|a, b| (a - near).norm().total_cmp(&(b - near).norm()))
        .unwrap_or(phi)
}

/// The left Jacobian of SO(3): J_l(φ) with Ė Eᵀ = [J_l(φ) φ̇]× for E = exp([φ]×).
fn left_jacobian(phi: &Vector3<f64>) -> Matrix3<f64> {
    let theta = phi.norm();
    let k = skew(phi);
    let (a, b) = if theta < 1e-6 {
        (0.5 - theta * theta / 24.0, 1.0 / 6.0 - theta * theta / 120.0)
    } else {
        (
            (1.0 - theta.cos()) / (theta * theta),
            (theta - theta.sin()) / (theta * theta * theta),
        )
    };
    Matrix3::identity() + k * a + k * k * b
}

fn check_pose(name: &str, pose: &Pose) -> Result<()> {
    check_finite(name, pose.to_homogeneous().as_slice())
}

impl CartesianPath {
    /// The straight line from `start` to `goal` (world tool poses) in `tf` s: position
    /// p(t) = p₀ + s(t)(p₁ − p₀), orientation R₀ Rot(k, s(t) θ) (or slerp), s by `scaling`.
    ///
    /// ```
    /// use jointspace::spatial::{transl, Pose};
    /// use jointspace::trajectory::{CartesianPath, Orientation, TimeScaling};
    /// let path = CartesianPath::line(&Pose::identity(), &transl(1.0, 0.0, 0.0), 2.0, TimeScaling::Quintic, Orientation::AxisAngle).unwrap();
    /// let mid = path.evaluate(1.0).unwrap();
    /// assert!((mid.pose.translation.vector.x - 0.5).abs() < 1e-15);
    /// ```
    pub fn line(
        start: &Pose,
        goal: &Pose,
        tf: f64,
        scaling: TimeScaling,
        orientation: Orientation,
    ) -> Result<Self> {
        check_pose("start", start)?;
        check_pose("goal", goal)?;
        check_duration("tf", tf)?;
        let r0 = start.rotation;
        let phi = rotation_log(&(r0.inverse() * goal.rotation)); // θk in the start frame
        let (q0, q1) = (quat_from_rotation(&r0), quat_from_rotation(&goal.rotation));
        let (p0, dp) = (
            start.translation.vector,
            goal.translation.vector - start.translation.vector,
        );
        Ok(CartesianPath {
            kind: Kind::Line {
                p0,
                dp,
                r0,
                q0,
                q1,
                phi,
                orientation,
                profile: scaling.profile(tf)?,
            },
        })
    }

    /// Straight segments through `poses` at strictly increasing `times` (s) with parabolic
    /// blends (LSPB, Craig §7.5): the position and the orientation's rotation vector φ(t)
    /// (R(t) = R₀ exp([φ]×), φ relative to the first pose, chosen continuous) follow Craig's
    /// via-point LSPB with a common blend duration per via pose, so that position moves on
    /// straight lines between blends. `acc_linear` (m/s²) bounds the blend acceleration of
    /// each position component and `acc_angular` (rad/s²) that of each φ component. Like all
    /// LSPB via paths it passes near, not through, interior via poses; between blends the
    /// orientation is linear in φ (a geodesic only on single-segment paths).
    pub fn via(poses: &[Pose], times: &[f64], acc_linear: f64, acc_angular: f64) -> Result<Self> {
        for (k, p) in poses.iter().enumerate() {
            check_pose(&format!("poses[{k}]"), p)?;
        }
        if poses.len() != times.len() {
            return Err(Error::dimension("times", times.len(), poses.len()));
        }
        for (name, a) in [("acc_linear", acc_linear), ("acc_angular", acc_angular)] {
            if !(a.is_finite() && a > 0.0) {
                return Err(Error::invalid_argument(
                    name,
                    format!("must be a positive finite acceleration, got {a}"),
                ));
            }
        }
        let r0 = poses.first().map_or(Rotation3::identity(), |p| p.rotation);
        let mut points = Vec::with_capacity(6 * poses.len());
        let mut prev = Vector3::zeros();
        for p in poses {
            let phi = continuous_log(&(r0.inverse() * p.rotation), &prev);
            points.extend(p.translation.vector.iter().chain(phi.iter()));
            prev = phi;
        }
        let acc: Vec<f64> = (0..poses.len())
            .flat_map(|_| {
                [
                    acc_linear,
                    acc_linear,
                    acc_linear,
                    acc_angular,
                    acc_angular,
                    acc_angular,
                ]
            })
            .collect();
        let traj = lspb_via(&points, 6, times, &acc, BlendSync::Common)?;
        Ok(CartesianPath {
            kind: Kind::Via { r0, traj },
        })
    }

    /// The circle of `radius` (m, > 0) about `center`'s origin in the plane of its x and y
    /// axes, run `turns` times (finite, ≠ 0; negative turns run clockwise about its z) in `tf`
    /// s with the orientation held at `center`'s rotation R_c: with φ(t) = 2π · turns · s(t),
    /// s by `scaling`,
    ///
    /// p = c + r (cos φ x̂ + sin φ ŷ), ṗ = r φ̇ (−sin φ x̂ + cos φ ŷ),
    /// p̈ = r φ̈ (−sin φ x̂ + cos φ ŷ) − r φ̇² (cos φ x̂ + sin φ ŷ), ω = ω̇ = 0,
    ///
    /// (x̂, ŷ the columns of R_c, world frame), starting and ending at c + r x̂ at rest.
    ///
    /// ```
    /// use jointspace::spatial::transl;
    /// use jointspace::trajectory::{CartesianPath, TimeScaling};
    /// let center = transl(0.5, 0.0, 0.3);
    /// let path = CartesianPath::circle(&center, 0.1, 4.0, 1.0, TimeScaling::Quintic).unwrap();
    /// let half = path.evaluate(2.0).unwrap().pose.translation.vector; // φ = π
    /// assert!((half - nalgebra::Vector3::new(0.4, 0.0, 0.3)).norm() < 1e-12);
    /// ```
    pub fn circle(center: &Pose, radius: f64, tf: f64, turns: f64, scaling: TimeScaling) -> Result<Self> {
        check_pose("center", center)?;
        if !(radius.is_finite() && radius > 0.0) {
            return Err(Error::invalid_argument(
                "radius",
                format!("{radius} m must be finite and > 0"),
            ));
        }
        check_duration("tf", tf)?;
        if !(turns.is_finite() && turns != 0.0) {
            return Err(Error::invalid_argument(
                "turns",
                format!("{turns} must be finite and non-zero (negative runs clockwise)"),
            ));
        }
        let rotation = center.rotation;
        Ok(CartesianPath {
            kind: Kind::Circle {
                center: center.translation.vector,
                x: rotation.matrix().column(0).into_owned(),
                y: rotation.matrix().column(1).into_owned(),
                radius,
                sweep: std::f64::consts::TAU * turns,
                rotation,
                profile: scaling.profile(tf)?,
            },
        })
    }

    fn timeline(&self) -> &JointTrajectory {
        match &self.kind {
            Kind::Line { profile, .. } | Kind::Circle { profile, .. } => profile,
            Kind::Via { traj, .. } => traj,
        }
    }

    /// Knot times (s): start, via poses, end.
    pub fn knots(&self) -> &[f64] {
        self.timeline().knots()
    }

    /// Start time (s).
    pub fn start(&self) -> f64 {
        self.timeline().start()
    }

    /// End time (s).
    pub fn end(&self) -> f64 {
        self.timeline().end()
    }

    /// Duration (s).
    pub fn duration(&self) -> f64 {
        self.timeline().duration()
    }

    /// The tool's pose and twist at time `t` (s), world frame.
    pub fn evaluate(&self, t: f64) -> Result<CartesianState> {
        let (mut x, mut xd, mut xdd, mut jerk) = ([0.0; 6], [0.0; 6], [0.0; 6], [0.0; 6]);
        match &self.kind {
            Kind::Line {
                p0,
                dp,
                r0,
                q0,
                q1,
                phi,
                orientation,
                profile,
            } => {
                profile.evaluate_into(t, &mut x[..1], &mut xd[..1], &mut xdd[..1], &mut jerk[..1])?;
                let (s, sd) = (x[0], xd[0]);
                let rotation = match orientation {
                    Orientation::AxisAngle => r0 * rodrigues(phi, s * phi.norm()), // R₀ Rot(k, sθ)
                    Orientation::Slerp => quat_to_rotation(&quat_slerp(q0, q1, s)?)?,
                };
                let twist =
                    Vector6::from_iterator(dp.iter().map(|d| d * sd).chain((r0 * phi * sd).iter().copied())); // ṗ = ṡΔp, ω = ṡ R₀ θk
                let acceleration = Vector6::from_iterator(
                    dp.iter()
                        .map(|d| d * xdd[0])
                        .chain((r0 * phi * xdd[0]).iter().copied()),
                ); // p̈ = s̈Δp, ω̇ = s̈ R₀ θk
                Ok(CartesianState {
                    pose: Pose::from_parts(Translation3::from(p0 + dp * s), rotation),
                    twist,
                    acceleration,
                })
            }
            Kind::Via { r0, traj } => {
                traj.evaluate_into(t, &mut x, &mut xd, &mut xdd, &mut jerk)?;
                let phi = Vector3::new(x[3], x[4], x[5]);
                let phid = Vector3::new(xd[3], xd[4], xd[5]);
                let rotation = r0 * rodrigues(&phi, phi.norm());
                let omega = r0 * (left_jacobian(&phi) * phid); // ω = R₀ J_l(φ) φ̇
                let twist = Vector6::new(xd[0], xd[1], xd[2], omega.x, omega.y, omega.z);
                let omega_at = |t: f64| -> Result<Vector3<f64>> {
                    let (mut x, mut xd, mut xdd, mut jerk) = ([0.0; 6], [0.0; 6], [0.0; 6], [0.0; 6]);
                    traj.evaluate_into(t, &mut x, &mut xd, &mut xdd, &mut jerk)?;
                    let phi = Vector3::new(x[3], x[4], x[5]);
                    Ok(r0 * (left_jacobian(&phi) * Vector3::new(xd[3], xd[4], xd[5])))
                };
                let h = 1e-6 * traj.duration();
                let (a, b) = ((t - h).max(traj.start()), (t + h).min(traj.end()));
                let alpha = (omega_at(b)? - omega_at(a)?) / (b - a);
                let acceleration = Vector6::new(xdd[0], xdd[1], xdd[2], alpha.x, alpha.y, alpha.z);
                Ok(CartesianState {
                    pose: Pose::from_parts(Translation3::new(x[0], x[1], x[2]), rotation),
                    twist,
                    acceleration,
                })
            }
            Kind::Circle {
                center,
                x: ex,
                y: ey,
                radius,
                sweep,
                rotation,
                profile,
            } => {
                profile.evaluate_into(t, &mut x[..1], &mut xd[..1], &mut xdd[..1], &mut jerk[..1])?;
                let (phi, phid, phidd) = (sweep * x[0], sweep * xd[0], sweep * xdd[0]); // φ = 2π turns s
                let radial = ex * phi.cos() + ey * phi.sin();
                let tangent = ey * phi.cos() - ex * phi.sin();
                let v = tangent * (radius * phid); // ṗ = r φ̇ t̂
                let a = tangent * (radius * phidd) - radial * (radius * phid * phid); // p̈ = r φ̈ t̂ − r φ̇² r̂
                Ok(CartesianState {
                    pose: Pose::from_parts(Translation3::from(center + radial * *radius), *rotation),
                    twist: Vector6::new(v.x, v.y, v.z, 0.0, 0.0, 0.0),
                    acceleration: Vector6::new(a.x, a.y, a.z, 0.0, 0.0, 0.0),
                })
            }
        }
    }
}

/// Settings of [`cartesian_to_joint`].
#[derive(Debug, Clone, PartialEq)]
pub struct CartesianPathOptions {
    /// Which pose components to track (rows of the aligned Jacobian); e.g. `vx vy` for a
    /// planar 2R arm. Default all six.
    pub axes: TaskAxes,
    /// Position (m) and orientation (rad) error over the tracked rows at which the numeric
    /// IK stops at a sample (closed-form solutions are accepted within `reach_tolerance`).
    pub tolerance: f64,
    /// Pose error above which a sample counts as unreachable (outside the workspace).
    pub reach_tolerance: f64,
    /// Damped-least-squares iterations per sample (numeric IK only).
    pub max_iterations: usize,
    /// Per-joint speed limits (rad/s or m/s); `None`: the model's joint velocity limits.
    pub velocity_limits: Option<Vec<f64>>,
    /// Yoshikawa manipulability of the tracked rows below which a sample is "near a
    /// singularity" (units of the task Jacobian; 0 turns the check off).
    pub min_manipulability: f64,
    /// The joint configuration the user wants at the goal; if tracking from the start ends
    /// in another IK branch, a [`ProblemKind::BranchMismatch`] is reported.
    pub q_goal: Option<Vec<f64>>,
}

impl Default for CartesianPathOptions {
    fn default() -> Self {
        CartesianPathOptions {
            axes: TaskAxes::All,
            tolerance: 1e-12,
            reach_tolerance: 1e-6,
            max_iterations: 100,
            velocity_limits: None,
            min_manipulability: 1e-3,
            q_goal: None,
        }
    }
}

/// Which of the course's geometric problems (Craig §7.7) a path has.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ProblemKind {
    /// Intermediate points outside the workspace: IK fails (peak = largest pose error).
    Unreachable,
    /// A joint rate over its limit, typically near a singularity (peak = the rate).
    JointRate {
        /// The joint (0-based).
        joint: usize,
    },
    /// Manipulability below [`CartesianPathOptions::min_manipulability`] (peak = the smallest w).
    NearSingular,
    /// The path ends in another IK solution branch than `q_goal` (peak = largest joint
    /// difference, modulo 2π for revolute joints).
    BranchMismatch,
}

/// One problem over one time interval.
#[derive(Debug, Clone, PartialEq)]
pub struct PathProblem {
    /// What is wrong.
    pub kind: ProblemKind,
    /// First sample time it occurs at (s).
    pub start_time: f64,
    /// Last sample time it occurs at (s).
    pub end_time: f64,
    /// Sample time of the worst value (s).
    pub peak_time: f64,
    /// The worst value (see [`ProblemKind`]).
    pub peak: f64,
    /// A sentence for the user.
    pub message: String,
}

/// A Cartesian path converted to joint space, with its problems.
#[derive(Debug, Clone, PartialEq)]
pub struct JointPath {
    /// q, q̇ (from J⁺ times the path twist) and q̈ (finite differences of q̇ over the sample
    /// times) at each sample; jerk is left zero. q̇ is NaN at unreachable samples (and q̈
    /// next to them): q there is the IK's best attempt (the last reached sample where the
    /// closed form has no solution or the target is beyond the arm's reach).
    pub samples: Samples,
    /// Pose error after IK at each sample: the 2-norm of the position (m) and orientation
    /// (rad) errors over the tracked rows.
    pub residual: Vec<f64>,
    /// Yoshikawa manipulability of the tracked rows at each sample.
    pub manipulability: Vec<f64>,
    /// Detected problems, ordered by start time.
    pub problems: Vec<PathProblem>,
}

/// The IK settings of a conversion: the closed form (every solution, the one nearest the
/// previous sample taken, as [`IkSolver::ik_path`] does) when the model has one and the whole pose is
/// tracked, accepted within `reach_tolerance`; else damped least squares on the tracked rows
/// from the previous sample, to `tolerance`, without random restarts (a restart would jump
/// to another branch).
fn ik_options(solver: &IkSolver, mask: [bool; 6], opts: &CartesianPathOptions) -> IkOptions {
    let closed_form = solver.has_closed_form() && mask.iter().all(|&m| m);
    let (method, tol) = if closed_form {
        // position and angle each ≤ tol/√2, so that their 2-norm is within reach_tolerance
        (
            IkMethod::Analytic,
            opts.reach_tolerance * std::f64::consts::FRAC_1_SQRT_2,
        )
    } else {
        (IkMethod::Dls, opts.tolerance)
    };
    IkOptions {
        method,
        tol_position: tol,
        tol_orientation: tol,
        max_iterations: Some(opts.max_iterations),
        max_restarts: 0,
        mask,
        ..IkOptions::default()
    }
}

/// Converts `path` to joint space at `times` (s, increasing) by inverse kinematics at each
/// sample, seeded by the previous one (the first by `q_start`, length n), and reports the
/// course's three geometric problems with the times they occur (Craig §7.7):
///
/// 1. intermediate points unreachable ([`ProblemKind::Unreachable`]: pose error above
///    `reach_tolerance` after IK);
/// 2. high joint rates near a singularity ([`ProblemKind::JointRate`]: |q̇_j| = |(J⁺ ẋ)_j|
///    over the joint's limit; [`ProblemKind::NearSingular`]: manipulability below
///    `min_manipulability`), both checked only where the pose was reached;
/// 3. start and goal in different solution branches ([`ProblemKind::BranchMismatch`]: the
///    tracked path ends away from `q_goal`).
///
/// The IK is the crate's [`IkSolver::solve`] (`solver` built for `model`, `work` its scratch
/// space): the closed-form solution nearest the previous reached
/// sample when the model has a closed form and all six rows are tracked, else damped least
/// squares on the tracked rows seeded by it (no random restarts, so the branch is kept).
/// Closed-form solutions outside the joint limits are dropped (a sample with none inside
/// counts as unreachable). Problems are results, not errors.
///
/// ```
/// use jointspace::{model::zoo, Data, kinematics::forward_kinematics, analysis::TaskAxes};
/// use jointspace::ik::{IkSolver, IkWorkspace};
/// use jointspace::trajectory::{cartesian_to_joint, CartesianPathOptions, CartesianPath, Orientation, TimeScaling};
/// let arm = zoo::planar_2r(1.0, 1.0).unwrap();
/// let (solver, mut work) = (IkSolver::new(&arm), IkWorkspace::new(&arm));
/// let mut data = Data::new(&arm);
/// forward_kinematics(&arm, &mut data, &[0.3, 1.2]).unwrap();
/// let start = data.tool_pose;
/// let goal = jointspace::spatial::transl(0.0, 0.4, 0.0) * start;
/// let path = CartesianPath::line(&start, &goal, 1.0, TimeScaling::Cubic, Orientation::AxisAngle).unwrap();
/// let opts = CartesianPathOptions { axes: TaskAxes::parse("vx vy").unwrap(), ..Default::default() };
/// let times: Vec<f64> = (0..=50).map(|i| i as f64 / 50.0).collect();
/// let out = cartesian_to_joint(&arm, &solver, &mut work, &path, &times, &[0.3, 1.2], &opts).unwrap();
/// assert!(out.problems.is_empty() && out.residual.iter().all(|&r| r < 1e-9));
/// ```
pub fn cartesian_to_joint(
    model: &Model,
    solver: &IkSolver,
    work: &mut IkWorkspace,
    path: &CartesianPath,
    times: &[f64],
    q_start: &[f64],
    opts: &CartesianPathOptions,
) -> Result<JointPath> {
    let n = model.dof();
    model.check_q("q_start", q_start)?;
    check_finite("times", times)?;
    if let Some(k) = (1..times.len()).find(|&k| !(times[k] > times[k - 1])) {
        return Err(Error::invalid_argument(
            "times",
            format!(
                "must increase strictly; times[{k}] = {} follows {}",
                times[k],
                times[k - 1]
            ),
        ));
    }
    let rows: Vec<usize> = opts
        .axes
        .rows()
        .iter()
        .enumerate()
        .filter(|(_, s)| **s)
        .map(|(i, _)| i)
        .collect();
    let limits: Vec<f64> = match &opts.velocity_limits {
        Some(v) => {
            check_vector("velocity_limits", v, n)?;
            v.clone()
        }
        None => model.joints().iter().map(|j| j.limits.velocity).collect(),
    };
    if let Some(goal) = &opts.q_goal {
        model.check_q("q_goal", goal)?;
    }
    let m = times.len();
    let mut samples = Samples::zeros(times.to_vec(), n);
    let (mut residual, mut manipulability) = (vec![0.0; m], vec![0.0; m]);
    let ik_opts = ik_options(solver, opts.axes.rows(), opts);
    let mut full = Matrix6xX::zeros(n);
    // `previous`: the seed and reference of each sample, the last one reached (as ik_path).
    let (mut previous, mut q) = (q_start.to_vec(), vec![0.0; n]);
    for (i, &t) in times.iter().enumerate() {
        let state = path.evaluate(t)?;
        let report = solver.solve(model, work, &state.pose, Some(&previous), &ik_opts, &mut q)?;
        residual[i] = report.position_error.hypot(report.orientation_error);
        if residual[i] <= opts.reach_tolerance {
            previous.copy_from_slice(&q);
        }
        samples.q[i * n..(i + 1) * n].copy_from_slice(&q);
        // q̇ = J⁺ ẋ on the tracked rows; w = Π σᵢ.
        jacobian(model, &mut work.data, &q, ReferenceFrame::Aligned, &mut full)?;
        let j = DMatrix::from_fn(rows.len(), n, |r, c| full[(rows[r], c)]);
        let xd = DVector::from_fn(rows.len(), |r, _| state.twist[rows[r]]);
        let svd = j.svd(true, true);
        let sigma_max = svd.singular_values.max();
        manipulability[i] = svd.singular_values.iter().take(rows.len().min(n)).product();
        let qd = svd
            .solve(&xd, 1e-12 * sigma_max.max(1e-300))
            .map_err(|e| Error::Singular {
                reason: e.to_string(),
            })?;
        samples.qd[i * n..(i + 1) * n].copy_from_slice(qd.as_slice());
    }
    // Where the pose is not reached, q̇ = J⁺ẋ means nothing: NaN, and so q̈ beside it.
    for i in (0..m).filter(|&i| residual[i] > opts.reach_tolerance) {
        samples.qd[i * n..(i + 1) * n].fill(f64::NAN);
    }
    differentiate(times, &samples.qd, n, &mut samples.qdd);
    let mut problems = Vec::new();
    let flagged = |f: &dyn Fn(usize) -> Option<f64>| -> Vec<(usize, usize, usize, f64)> { runs(m, f) };
    for (s, e, p, v) in flagged(&|i| (residual[i] > opts.reach_tolerance).then_some(residual[i])) {
        problems.push(problem(ProblemKind::Unreachable, times, s, e, p, v, format!("pose unreachable (IK error up to {v:.3e}) from t = {:.4} s to t = {:.4} s: the line leaves the workspace", times[s], times[e])));
    }
    // Rates and manipulability mean nothing where the pose was not reached.
    let reached = |i: usize| residual[i] <= opts.reach_tolerance;
    for j in 0..n {
        let limit = limits[j];
        if limit.is_infinite() {
            continue;
        }
        for (s, e, p, v) in flagged(&|i| {
            (reached(i) && samples.qd[i * n + j].abs() > limit).then_some(samples.qd[i * n + j].abs())
        }) {
            problems.push(problem(ProblemKind::JointRate { joint: j }, times, s, e, p, v, format!("{} rate {v:.4} exceeds its limit {limit} from t = {:.4} s to t = {:.4} s (peak at t = {:.4} s): near a singularity", joint_label(j, &model.joints()[j].name), times[s], times[e], times[p])));
        }
    }
    if opts.min_manipulability > 0.0 {
        for (s, e, p, v) in flagged(&|i| {
            (reached(i) && manipulability[i] < opts.min_manipulability).then_some(-manipulability[i])
        }) {
            problems.push(problem(ProblemKind::NearSingular, times, s, e, p, -v, format!("manipulability {:.3e} below {} from t = {:.4} s to t = {:.4} s (lowest at t = {:.4} s): near a singularity", -v, opts.min_manipulability, times[s], times[e], times[p])));
        }
    }
    if let (Some(goal), true) = (&opts.q_goal, m > 0) {
        let end = &samples.q[(m - 1) * n..];
        let (mut worst, mut joint) = (0.0, 0);
        for (k, (a, b)) in end.iter().zip(goal).enumerate() {
            let mut d = (a - b).abs();
            if model.joints()[k].kind == JointKind::Revolute {
                d = (a - b).rem_euclid(std::f64::consts::TAU);
                d = d.min(std::f64::consts::TAU - d);
            }
            if d > worst {
                (worst, joint) = (d, k);
            }
        }
        if worst > opts.reach_tolerance.sqrt() {
            problems.push(problem(ProblemKind::BranchMismatch, times, m - 1, m - 1, m - 1, worst, format!("the path tracked from q_start ends {worst:.4} away from q_goal at {} (t = {:.4} s): start and goal lie in different solution branches, which a straight line cannot join without passing a singularity", joint_label(joint, &model.joints()[joint].name), times[m - 1])));
        }
    }
    problems.sort_by(|a, b| a.start_time.total_cmp(&b.start_time));
    Ok(JointPath {
        samples,
        residual,
        manipulability,
        problems,
    })
}

fn problem(
    kind: ProblemKind,
    times: &[f64],
    s: usize,
    e: usize,
    p: usize,
    peak: f64,
    message: String,
) -> PathProblem {
    PathProblem {
        kind,
        start_time: times[s],
        end_time: times[e],
        peak_time: times[p],
        peak,
        message,
    }
}

/// Contiguous runs of samples where `f` is `Some(value)`: (first, last, index of the largest
/// value, largest value).
fn runs(m: usize, f: &dyn Fn(usize) -> Option<f64>) -> Vec<(usize, usize, usize, f64)> {
    let mut out: Vec<(usize, usize, usize, f64)> = Vec::new();
    let mut open = false;
    for i in 0..m {
        match f(i) {
            Some(v) => {
                if open {
                    let last = out.len() - 1;
                    let run = &mut out[last];
                    run.1 = i;
                    if v > run.3 {
                        (run.2, run.3) = (i, v);
                    }
                } else {
                    out.push((i, i, i, v));
                    open = true;
                }
            }
            None => open = false,
        }
    }
    out
}

/// q̈ by finite differences of q̇ (m × n) over non-uniform times: second-order central
/// differences inside, one-sided at the ends.
fn differentiate(t: &[f64], qd: &[f64], n: usize, qdd: &mut [f64]) {
    let m = t.len();
    if m < 2 {
        return;
    }
    for i in 0..m {
        for j in 0..n {
            let v = |k: usize| qd[k * n + j];
            qdd[i * n + j] = if i == 0 {
                (v(1) - v(0)) / (t[1] - t[0])
            } else if i == m - 1 {
                (v(m - 1) - v(m - 2)) / (t[m - 1] - t[m - 2])
            } else {
                let (h0, h1) = (t[i] - t[i - 1], t[i + 1] - t[i]);
                // f'(tᵢ) ≈ [h₀² f(tᵢ₊₁) + (h₁² − h₀²) f(tᵢ) − h₁² f(tᵢ₋₁)] / (h₀ h₁ (h₀ + h₁))
                (h0 * h0 * v(i + 1) + (h1 * h1 - h0 * h0) * v(i) - h1 * h1 * v(i - 1)) / (h0 * h1 * (h0 + h1))
            };
        }
    }
}
