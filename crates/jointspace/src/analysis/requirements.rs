//! Task requirements against a design (course §10, Craig §8.2): the task's degrees of freedom
//! against the arm's, the payload it holds, the tool speed its velocity limits allow and the
//! positioning resolution its encoders give.

use nalgebra::{Matrix3, Matrix6xX, SymmetricEigen, Vector3};
use rayon::prelude::*;

use super::TaskAxes;
use super::isotropy::task_singular_values;
use crate::data::Data;
use crate::drives::{EncoderSide, Sensor};
use crate::dynamics::{DynamicsWorkspace, gravity};
use crate::error::{Error, Result, check_finite, joint_label};
use crate::ik::numeric::Rng;
use crate::kinematics::{ReferenceFrame, jacobian};
use crate::model::Model;

/// The scratch space of the requirement measures for one model and one thread: kinematic
/// buffers, a 6×n Jacobian and the dynamics workspace (for G). Sized once.
#[derive(Debug, Clone)]
pub struct RequirementsWorkspace {
    data: Data,
    jacobian: Matrix6xX<f64>,
    dynamics: DynamicsWorkspace,
}

impl RequirementsWorkspace {
    /// Buffers for `model` (no algorithm runs).
    pub fn new(model: &Model) -> Self {
        RequirementsWorkspace {
            data: Data::new(model),
            jacobian: Matrix6xX::zeros(model.dof()),
            dynamics: DynamicsWorkspace::new(model),
        }
    }

    /// An error unless the workspace was made for a model with `model`'s joint count.
    fn check(&self, model: &Model) -> Result<()> {
        if self.jacobian.ncols() != model.dof() {
            return Err(Error::dimension(
                "workspace (joints)",
                self.jacobian.ncols(),
                model.dof(),
            ));
        }
        Ok(())
    }

    /// The aligned tool Jacobian at q into the workspace's buffer.
    fn jacobian_at(&mut self, model: &Model, q: &[f64]) -> Result<&Matrix6xX<f64>> {
        self.check(model)?;
        jacobian(
            model,
            &mut self.data,
            q,
            ReferenceFrame::Aligned,
            &mut self.jacobian,
        )?;
        Ok(&self.jacobian)
    }
}

/// The task's degrees of freedom against the arm's (see [`task_fit`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TaskFit {
    /// m: the task axes selected.
    pub task_dof: usize,
    /// n: the arm's joints.
    pub robot_dof: usize,
    /// n − m: > 0 redundant, 0 just enough, < 0 too few joints for the task.
    pub redundancy: i64,
    /// Configurations sampled.
    pub samples: usize,
    /// Samples where the task Jacobian had rank m.
    pub full_rank: usize,
    /// The smallest rank met over the samples.
    pub min_rank: usize,
}

/// Whether an arm fits a task given as task axes (a subset of [x y z rx ry rz], world axes
/// at the tool, e.g. `"vx vy vz wz"` for circuit assembly, `"vx vy vz"` for a 3-DoF haptic
/// positioner, course §10): m against n, the redundancy n − m, and the rank of the task rows
/// of the Jacobian at `samples` configurations drawn (seeded by `seed`) uniformly from the
/// joints' sample ranges, with relative rank tolerance `tol` (σ > tol · max(σ₁, 1); values
/// below 1e-7 count as 1e-7: the ranks come from the eigenvalues of J Jᵀ, which square the
/// condition number, so singular values below √ε σ₁ ≈ 1.5e-8 σ₁ are not resolved). Rank m at
/// almost every sample
/// means the arm can serve the task's axes independently; rank below m everywhere means
/// it cannot (a planar arm asked for z).
///
/// Errors: no samples, a tolerance that is not finite and > 0.
///
/// ```
/// use jointspace::{model::zoo, analysis::{task_fit, TaskAxes}};
/// let scara = zoo::scara().unwrap();
/// let fit = task_fit(&scara, TaskAxes::parse("vx vy vz wz").unwrap(), 100, 0, 1e-9).unwrap();
/// assert_eq!((fit.task_dof, fit.redundancy, fit.full_rank), (4, 0, 100));
/// ```
pub fn task_fit(model: &Model, axes: TaskAxes, samples: usize, seed: u64, tol: f64) -> Result<TaskFit> {
    if samples == 0 {
        return Err(Error::invalid_argument("samples", "need at least one sample"));
    }
    if !(tol.is_finite() && tol > 0.0) {
        return Err(Error::invalid_argument(
            "tol",
            format!("{tol} must be finite and > 0"),
        ));
    }
    let rows = axes.rows();
    let m = rows.iter().filter(|&&r| r).count();
    let n = model.dof();
    let ranges: Vec<(f64, f64)> = model.joints().iter().map(|j| j.sample_range()).collect();
    let mut rng = Rng::new(seed);
    let qs: Vec<f64> = (0..samples * n)
        .map(|k| {
            let (lo, hi) = ranges[k % n];
            lo + (hi - lo) * rng.uniform()
        })
        .collect();
    let ranks: Vec<usize> = qs
        .par_chunks(n)
        .map_init(
            || RequirementsWorkspace::new(model),
            |ws, q| match ws.jacobian_at(model, q) {
                Ok(j) => {
                    let (s, k) = task_singular_values(j, rows, 1.0);
                    let threshold = tol.max(1e-7) * s[0].max(1.0);
                    s[..k].iter().filter(|&&v| v > threshold).count()
                }
                Err(_) => 0,
            },
        )
        .collect();
    Ok(TaskFit {
        task_dof: m,
        robot_dof: n,
        redundancy: n as i64 - m as i64,
        samples,
        full_rank: ranks.iter().filter(|&&r| r == m).count(),
        min_rank: ranks.iter().copied().min().unwrap_or(0),
    })
}

/// The largest point mass at the tool that the joints hold at one configuration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Payload {
    /// Largest mass m, kg (≥ 0; infinite when no effort limit binds).
    pub mass: f64,
    /// The joint whose effort limit sets it (0-based), `None` when infinite.
    pub limiting_joint: Option<usize>,
    /// Whether the arm holds itself at all: |Gᵢ(q)| ≤ effort limit for every joint.
    pub self_supporting: bool,
}

/// The payload capacity at `q`: the largest point mass m at the tool origin such that every
/// joint's static torque |Gᵢ(q) + (J_vᵀ(q) (−m g))ᵢ| stays within its effort limit (Craig
/// §5.9 statics τ = Jᵀ F with the tool pushing up on the load by −m g, plus gravity G(q),
/// §6.5). Each joint gives a linear bound on m: with bᵢ = (J_vᵀ(−g))ᵢ, m ≤ (τmaxᵢ − Gᵢ)/bᵢ for
/// bᵢ > 0 and m ≤ (τmaxᵢ + Gᵢ)/(−bᵢ) for bᵢ < 0; the capacity is the smallest, or 0 if the arm
/// cannot hold itself. `gravity` (world, m/s²) defaults to the model's.
///
/// Errors: bad q or gravity, a workspace built for another model.
///
/// ```
/// use jointspace::{model::zoo, analysis::{payload_capacity, RequirementsWorkspace}};
/// let puma = zoo::puma560().unwrap();
/// let mut ws = RequirementsWorkspace::new(&puma);
/// let p = payload_capacity(&puma, &mut ws, &[0.0; 6], None).unwrap();
/// assert!(p.mass.is_infinite()); // the zoo Puma has no effort limits
/// ```
pub fn payload_capacity(
    model: &Model,
    ws: &mut RequirementsWorkspace,
    q: &[f64],
    gravity_world: Option<Vector3<f64>>,
) -> Result<Payload> {
    let g = gravity_world.unwrap_or(*model.gravity());
    check_finite("gravity", g.as_slice())?;
    ws.check(model)?;
    jacobian(model, &mut ws.data, q, ReferenceFrame::Aligned, &mut ws.jacobian)?;
    let j = &ws.jacobian;
    let tau_g = gravity(model, &mut ws.dynamics, q, Some(g))?;
    let mut best = Payload {
        mass: f64::INFINITY,
        limiting_joint: None,
        self_supporting: true,
    };
    for (i, joint) in model.joints().iter().enumerate() {
        // bᵢ = (J_vᵀ (−g))ᵢ
        let bi = -(j[(0, i)] * g.x + j[(1, i)] * g.y + j[(2, i)] * g.z);
        let (e, gi) = (joint.limits.effort, tau_g[i]);
        if gi.abs() > e {
            best.self_supporting = false;
        }
        let bound = if bi > 0.0 {
            (e - gi) / bi
        } else if bi < 0.0 {
            (e + gi) / -bi
        } else {
            f64::INFINITY
        };
        if bound.is_finite() && bound < best.mass {
            best.mass = bound;
            best.limiting_joint = Some(i);
        }
    }
    if !best.self_supporting {
        best.mass = 0.0;
    }
    best.mass = best.mass.max(0.0);
    Ok(best)
}

/// [`payload_capacity`] at every configuration of `qs` (row-major, k × n), in parallel with
/// one workspace per worker: the payload map over a set of samples.
///
/// Errors: a length of `qs` that is not a multiple of n, a bad configuration or gravity.
///
/// ```
/// use jointspace::{model::zoo, analysis::payload_map};
/// let arm = zoo::planar_2r(1.0, 1.0).unwrap();
/// assert_eq!(payload_map(&arm, &[0.0, 0.0, 0.1, 0.2], None).unwrap().len(), 2);
/// ```
pub fn payload_map(model: &Model, qs: &[f64], gravity_world: Option<Vector3<f64>>) -> Result<Vec<Payload>> {
    let n = model.dof();
    if !qs.len().is_multiple_of(n) {
        return Err(Error::invalid_argument(
            "qs",
            format!(
                "has length {}, not a multiple of n = {n} (rows of joint vectors)",
                qs.len()
            ),
        ));
    }
    qs.par_chunks(n)
        .map_init(
            || RequirementsWorkspace::new(model),
            |ws, q| payload_capacity(model, ws, q, gravity_world),
        )
        .collect()
}

/// The largest tool speed along a direction at one configuration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ToolSpeed {
    /// Largest |v| along the direction, m/s (0 if the direction is lost at a singularity,
    /// infinite with no velocity limits).
    pub speed: f64,
    /// The joint whose velocity limit sets it (0-based), `None` if none does.
    pub limiting_joint: Option<usize>,
    /// Whether the direction is outside the range of J_v (a lost direction).
    pub lost: bool,
}

/// The largest tool-origin speed along the world direction `direction` (normalised here) that
/// the joint velocity limits allow at `q`: q̇ = J_v⁺ u for unit u, v = minᵢ q̇maxᵢ / |q̇ᵢ| (Craig
/// §5.7, q̇ = J⁻¹ v). J_v⁺ is the pseudo-inverse of the three linear rows (from the
/// eigen-decomposition of J_v J_vᵀ, eigenvalues below 1e-12 · max(λ₁, 1) dropped): for a
/// redundant arm it picks the minimum-norm joint rates, so the speed is a lower bound there.
/// At a singularity a direction with a component outside the range of J_v (relative residual
/// above 1e-9) cannot be followed at all: speed 0 and `lost`; directions still in the range
/// are followed with J_v⁺ and their speed stays finite.
///
/// Errors: bad q, a zero or non-finite direction, a workspace built for another model.
///
/// ```
/// use jointspace::{model::zoo, analysis::{max_tool_speed, RequirementsWorkspace}};
/// let arm = zoo::planar_2r(1.0, 1.0).unwrap();
/// let mut ws = RequirementsWorkspace::new(&arm);
/// let s = max_tool_speed(&arm, &mut ws, &[0.0, 0.0], [1.0, 0.0, 0.0]).unwrap();
/// assert!(s.lost && s.speed == 0.0); // radial at full stretch
/// ```
pub fn max_tool_speed(
    model: &Model,
    ws: &mut RequirementsWorkspace,
    q: &[f64],
    direction: [f64; 3],
) -> Result<ToolSpeed> {
    check_finite("direction", &direction)?;
    let u = Vector3::from(direction);
    let norm = u.norm();
    if norm == 0.0 {
        return Err(Error::invalid_argument(
            "direction",
            "must not be the zero vector",
        ));
    }
    let u = u / norm;
    let j = ws.jacobian_at(model, q)?;
    let jv = j.fixed_rows::<3>(0);
    let eig = SymmetricEigen::new(jv * jv.transpose());
    let top = eig.eigenvalues.max().max(1.0);
    let mut pinv = Matrix3::zeros(); // (J_v J_vᵀ)⁺
    let mut projector = Matrix3::zeros();
    for k in 0..3 {
        let lambda = eig.eigenvalues[k];
        if lambda > 1e-12 * top {
            let e = eig.eigenvectors.column(k);
            pinv += e * e.transpose() / lambda;
            projector += e * e.transpose();
        }
    }
    if (u - projector * u).norm() > 1e-9 {
        return Ok(ToolSpeed {
            speed: 0.0,
            limiting_joint: None,
            lost: true,
        });
    }
    let w = pinv * u; // q̇ = J_v⁺ u = J_vᵀ (J_v J_vᵀ)⁺ u
    let mut out = ToolSpeed {
        speed: f64::INFINITY,
        limiting_joint: None,
        lost: false,
    };
    for (i, joint) in model.joints().iter().enumerate() {
        let qd = jv.column(i).dot(&w);
        let bound = joint.limits.velocity / qd.abs();
        if bound < out.speed {
            out.speed = bound;
            out.limiting_joint = Some(i);
        }
    }
    Ok(out)
}

/// The positioning resolution at one configuration (see [`positioning_resolution`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Resolution {
    /// Joint resolution δqᵢ, rad or m, length n.
    pub joint: Vec<f64>,
    /// Worst-case tool resolution per task row [x y z rx ry rz]: δxᵣ = Σⱼ |Jᵣⱼ| δqⱼ, m and rad.
    pub axes: [f64; 6],
    /// ‖(δx, δy, δz)‖, m.
    pub position: f64,
    /// ‖(δrx, δry, δrz)‖, rad.
    pub orientation: f64,
}

/// The positioning resolution at `q` from the joint sensors `sensors` (one per joint) through
/// the aligned tool Jacobian (Craig §8.8 accuracy and precision, §9.x encoders): an encoder of
/// N counts per turn resolves δq = 2π/N on the joint side and 2π/(N |η|) on the motor side
/// (η = `joint.drive.gear_ratio`); a potentiometer resolves its range over 2^bits − 1 ADC
/// steps. The tool's worst case per row is δxᵣ = Σⱼ |Jᵣⱼ| δqⱼ (every joint off by a step in the
/// unluckiest sign).
///
/// Errors: `sensors` not of length n, a tachometer (it measures no position), a sensor that
/// fails [`Sensor::check`], bad q, a workspace built for another model.
///
/// ```
/// use jointspace::{model::zoo, analysis::{positioning_resolution, RequirementsWorkspace}};
/// use jointspace::drives::{EncoderSide, Sensor};
/// let arm = zoo::planar_2r(1.0, 1.0).unwrap();
/// let mut ws = RequirementsWorkspace::new(&arm);
/// let enc = Sensor::Encoder { counts_per_rev: 1000, side: EncoderSide::Joint };
/// let r = positioning_resolution(&arm, &mut ws, &[0.0, 0.0], &[enc, enc]).unwrap();
/// let dq = std::f64::consts::TAU / 1000.0;
/// assert!((r.axes[1] - 3.0 * dq).abs() < 1e-15); // δy = (l₁ + l₂) δq₁ + l₂ δq₂
/// ```
pub fn positioning_resolution(
    model: &Model,
    ws: &mut RequirementsWorkspace,
    q: &[f64],
    sensors: &[Sensor],
) -> Result<Resolution> {
    let n = model.dof();
    if sensors.len() != n {
        return Err(Error::dimension("sensors", sensors.len(), n));
    }
    let mut joint = Vec::with_capacity(n);
    for (i, (s, j)) in sensors.iter().zip(model.joints()).enumerate() {
        let label = joint_label(i, &j.name);
        s.check(&label)?;
        joint.push(match *s {
            Sensor::Encoder { counts_per_rev, side } => {
                let turns = match side {
                    EncoderSide::Motor => j.drive.gear_ratio.abs(),
                    EncoderSide::Joint => 1.0,
                };
                if !(turns.is_finite() && turns > 0.0) {
                    return Err(Error::invalid_model(format!(
                        "{label}: gear ratio {} must be finite and non-zero for a motor-side encoder",
                        j.drive.gear_ratio
                    )));
                }
                std::f64::consts::TAU / (counts_per_rev as f64 * turns)
            }
            Sensor::Potentiometer { range, adc_bits, .. } => {
                (range.1 - range.0) / ((2f64).powi(adc_bits as i32) - 1.0)
            }
            Sensor::Tachometer { .. } => {
                return Err(Error::invalid_argument(
                    "sensors",
                    format!("{label} has a tachometer, which measures no position; give an encoder or a potentiometer"),
                ));
            }
        });
    }
    let j = ws.jacobian_at(model, q)?;
    let mut axes = [0.0; 6];
    for (r, a) in axes.iter_mut().enumerate() {
        *a = (0..n).map(|c| j[(r, c)].abs() * joint[c]).sum();
    }
    let norm = |v: &[f64]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
    Ok(Resolution {
        position: norm(&axes[..3]),
        orientation: norm(&axes[3..]),
        joint,
        axes,
    })
}
