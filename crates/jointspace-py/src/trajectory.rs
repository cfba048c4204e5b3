//! Trajectories for Python: joint-space trajectories (cubic, quintic, via points, LSPB),
//! their sampling and limit checks, Cartesian paths and their conversion to joint space.

use jointspace::Error;
use jointspace::analysis::TaskAxes;
use jointspace::trajectory::{
    self as traj, CartesianPath, CartesianPathOptions, JointTrajectory, Orientation, ProblemKind,
    TimeScaling, ViaMethod,
};
use numpy::{PyArrayDyn, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert::{IntoPy, f64_array, new_array, read_pose, slice_mut, write_pose};
use crate::model::PyModel;

/// A float64 array handed to Python.
type Array<'py> = Bound<'py, PyArrayDyn<f64>>;

/// The data of a float64 array-like as a vector, with its shape.
fn vector(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<(Vec<f64>, Vec<usize>)> {
    let a = f64_array(obj, name)?;
    let shape = a.shape().to_vec();
    // SAFETY: read while the GIL is held; copied out at once.
    let data = unsafe { a.as_slice()? }.to_vec();
    Ok((data, shape))
}

fn optional(obj: Option<&Bound<'_, PyAny>>, name: &str) -> PyResult<Option<Vec<f64>>> {
    obj.map(|o| vector(o, name).map(|v| v.0)).transpose()
}

/// A joint-space trajectory made by one of Craig's methods (ch. 7).
#[pyclass(name = "JointTrajectory", module = "jointspace._core", frozen)]
pub struct PyJointTrajectory {
    pub(crate) inner: JointTrajectory,
}

#[pymethods]
impl PyJointTrajectory {
    /// The method: "cubic", "quintic", "given", "heuristic", "spline", "lspb" or "lspb_pseudo".
    #[getter]
    fn method(&self) -> &'static str {
        self.inner.method().as_str()
    }

    /// Number of joints n.
    #[getter]
    fn n(&self) -> usize {
        self.inner.dof()
    }

    /// Knot times (s): start, via points, end.
    #[getter]
    fn knots(&self) -> Vec<f64> {
        self.inner.knots().to_vec()
    }

    /// End minus start time (s).
    #[getter]
    fn duration(&self) -> f64 {
        self.inner.duration()
    }

    /// Per joint, the breakpoints (s) of its polynomial segments.
    #[getter]
    fn breaks(&self) -> Vec<Vec<f64>> {
        self.inner.joints().iter().map(|j| j.breaks.clone()).collect()
    }

    /// Per joint, per segment, the coefficients of τ = t − t_k, lowest order first.
    #[getter]
    fn coefficients(&self) -> Vec<Vec<Vec<f64>>> {
        self.inner
            .joints()
            .iter()
            .map(|j| j.coefficients.clone())
            .collect()
    }

    /// LSPB: per joint, the blend duration at each knot (s); None for other methods.
    #[getter]
    fn blend_times(&self) -> Option<Vec<Vec<f64>>> {
        self.inner.blend_times().map(|b| b.to_vec())
    }

    /// q, q̇, q̈ and jerk at the times `t` (shape (m,)), each (m, n); GIL released.
    fn sample<'py>(
        &self,
        py: Python<'py>,
        t: &Bound<'py, PyAny>,
    ) -> PyResult<(Array<'py>, Array<'py>, Array<'py>, Array<'py>)> {
        let times = f64_array(t, "t")?;
        let times = times.readonly();
        let times = times.as_slice()?;
        let dims = [times.len(), self.inner.dof()];
        let arrays = [
            new_array(py, &[], &dims),
            new_array(py, &[], &dims),
            new_array(py, &[], &dims),
            new_array(py, &[], &dims),
        ];
        let [q, qd, qdd, jerk] = &arrays;
        let (q_s, qd_s, qdd_s, jerk_s) = (slice_mut(q), slice_mut(qd), slice_mut(qdd), slice_mut(jerk));
        py.detach(|| self.inner.sample_into(times, q_s, qd_s, qdd_s, jerk_s))
            .py()?;
        let [q, qd, qdd, jerk] = arrays;
        Ok((q, qd, qdd, jerk))
    }

    /// Limit violations as (joint, "velocity"|"acceleration", limit, peak, peak_time,
    /// first_time, last_time) tuples; `vmax`, `amax` of length n (inf = no limit) or None.
    #[pyo3(signature = (vmax = None, amax = None))]
    #[allow(clippy::type_complexity)]
    fn check_limits(
        &self,
        vmax: Option<&Bound<'_, PyAny>>,
        amax: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Vec<(usize, &'static str, f64, f64, f64, f64, f64)>> {
        let (vmax, amax) = (optional(vmax, "vmax")?, optional(amax, "amax")?);
        let v = traj::check_limits(&self.inner, vmax.as_deref(), amax.as_deref()).py()?;
        Ok(v.into_iter()
            .map(|v| {
                (
                    v.joint,
                    v.quantity.as_str(),
                    v.limit,
                    v.peak,
                    v.peak_time,
                    v.first_time,
                    v.last_time,
                )
            })
            .collect())
    }
}

fn wrap(t: jointspace::Result<JointTrajectory>) -> PyResult<PyJointTrajectory> {
    t.py().map(|inner| PyJointTrajectory { inner })
}

/// Cubic per joint (Craig eq. 7.3–7.11): q0, qf (n,), tf (s), optional end velocities.
#[pyfunction]
#[pyo3(signature = (q0, qf, tf, qd0 = None, qdf = None))]
pub fn traj_cubic(
    q0: Vec<f64>,
    qf: Vec<f64>,
    tf: f64,
    qd0: Option<Vec<f64>>,
    qdf: Option<Vec<f64>>,
) -> PyResult<PyJointTrajectory> {
    wrap(traj::cubic(&q0, &qf, tf, qd0.as_deref(), qdf.as_deref()))
}

/// Quintic per joint (Craig eq. 7.18–7.19) with optional end velocities and accelerations.
#[pyfunction]
#[pyo3(signature = (q0, qf, tf, qd0 = None, qdf = None, qdd0 = None, qddf = None))]
#[allow(clippy::too_many_arguments)]
pub fn traj_quintic(
    q0: Vec<f64>,
    qf: Vec<f64>,
    tf: f64,
    qd0: Option<Vec<f64>>,
    qdf: Option<Vec<f64>>,
    qdd0: Option<Vec<f64>>,
    qddf: Option<Vec<f64>>,
) -> PyResult<PyJointTrajectory> {
    wrap(traj::quintic(
        &q0,
        &qf,
        tf,
        qd0.as_deref(),
        qdf.as_deref(),
        qdd0.as_deref(),
        qddf.as_deref(),
    ))
}

/// Single-segment LSPB with blend accelerations `acc` (n,) or the default t_b = tf/3.
#[pyfunction]
#[pyo3(signature = (q0, qf, tf, acc = None))]
pub fn traj_lspb(q0: Vec<f64>, qf: Vec<f64>, tf: f64, acc: Option<Vec<f64>>) -> PyResult<PyJointTrajectory> {
    wrap(traj::lspb(&q0, &qf, tf, acc.as_deref()))
}

/// Single-segment LSPB cruising at `velocity` (n,).
#[pyfunction]
pub fn traj_lspb_velocity(
    q0: Vec<f64>,
    qf: Vec<f64>,
    tf: f64,
    velocity: Vec<f64>,
) -> PyResult<PyJointTrajectory> {
    wrap(traj::lspb_velocity(&q0, &qf, tf, &velocity))
}

/// Minimum-time LSPB under speed and acceleration limits (n,), joints synchronised.
#[pyfunction]
pub fn traj_lspb_min_time(
    q0: Vec<f64>,
    qf: Vec<f64>,
    vmax: Vec<f64>,
    amax: Vec<f64>,
) -> PyResult<PyJointTrajectory> {
    wrap(traj::lspb_min_time(&q0, &qf, &vmax, &amax))
}

/// Through `points` (m, n) at `times` (m,) by `method`; `velocities`, `acc` of shape (m, n).
#[pyfunction]
#[pyo3(signature = (points, times, method, velocities = None, acc = None))]
pub fn traj_via(
    points: &Bound<'_, PyAny>,
    times: Vec<f64>,
    method: &str,
    velocities: Option<&Bound<'_, PyAny>>,
    acc: Option<&Bound<'_, PyAny>>,
) -> PyResult<PyJointTrajectory> {
    let (p, shape) = vector(points, "points")?;
    if shape.len() != 2 {
        return Err(Error::invalid_argument(
            "points",
            format!("has shape {shape:?}, expected (m, n)"),
        ))
        .py();
    }
    let method = ViaMethod::parse(method).py()?;
    let (v, a) = (optional(velocities, "velocities")?, optional(acc, "acc")?);
    wrap(traj::via(
        &p,
        shape[1],
        &times,
        method,
        v.as_deref(),
        a.as_deref(),
    ))
}

/// A Cartesian path of the tool (Craig §7.5–7.7).
#[pyclass(name = "CartesianPath", module = "jointspace._core", frozen)]
pub struct PyCartesianPath {
    pub(crate) inner: CartesianPath,
}

#[pymethods]
impl PyCartesianPath {
    /// Knot times (s).
    #[getter]
    fn knots(&self) -> Vec<f64> {
        self.inner.knots().to_vec()
    }

    /// Duration (s).
    #[getter]
    fn duration(&self) -> f64 {
        self.inner.duration()
    }

    /// Poses (m, 4, 4), twists (m, 6) and their derivatives (m, 6), world frame, rows [v; ω].
    fn sample<'py>(
        &self,
        py: Python<'py>,
        t: &Bound<'py, PyAny>,
    ) -> PyResult<(Array<'py>, Array<'py>, Array<'py>)> {
        let (times, _) = vector(t, "t")?;
        let m = times.len();
        let (poses, twists, accs) = (
            new_array(py, &[m], &[4, 4]),
            new_array(py, &[m], &[6]),
            new_array(py, &[m], &[6]),
        );
        let (ps, ts, as_) = (slice_mut(&poses), slice_mut(&twists), slice_mut(&accs));
        for (i, &t) in times.iter().enumerate() {
            let s = self.inner.evaluate(t).py()?;
            write_pose(&s.pose, &mut ps[16 * i..]);
            ts[6 * i..6 * i + 6].copy_from_slice(s.twist.as_slice());
            as_[6 * i..6 * i + 6].copy_from_slice(s.acceleration.as_slice());
        }
        Ok((poses, twists, accs))
    }
}

fn scaling(name: &str, acc: Option<f64>) -> jointspace::Result<TimeScaling> {
    match name {
        "cubic" => Ok(TimeScaling::Cubic),
        "quintic" => Ok(TimeScaling::Quintic),
        "lspb" => Ok(TimeScaling::Lspb { acc }),
        _ => Err(Error::unknown_name(
            "time scaling",
            name,
            ["cubic", "quintic", "lspb"],
        )),
    }
}

/// A straight line from pose `start` to `goal` ((4, 4)) in `tf` s, time-scaled by `scaling`
/// ("cubic", "quintic", "lspb" with blend acceleration `acc` of s in 1/s²), orientation by
/// "axis_angle" or "slerp".
#[pyfunction]
#[pyo3(signature = (start, goal, tf, scaling = "quintic", acc = None, orientation = "axis_angle"))]
pub fn traj_cartesian_line(
    start: Vec<f64>,
    goal: Vec<f64>,
    tf: f64,
    scaling: &str,
    acc: Option<f64>,
    orientation: &str,
) -> PyResult<PyCartesianPath> {
    let check = |m: &[f64], name: &str| {
        if m.len() == 16 {
            read_pose(m, name)
        } else {
            Err(Error::invalid_argument(
                name,
                format!("has {} values, expected a (4, 4) pose", m.len()),
            ))
        }
    };
    let (a, b) = (check(&start, "T0").py()?, check(&goal, "T1").py()?);
    let s = self::scaling(scaling, acc).py()?;
    let o = Orientation::parse(orientation).py()?;
    CartesianPath::line(&a, &b, tf, s, o)
        .py()
        .map(|inner| PyCartesianPath { inner })
}

/// The tool origin around a circle of `radius` (m) about the origin of `center` ((4, 4)), in
/// the plane of its x and y axes, from center + radius·x̂, `turns` times in `tf` s time-scaled
/// by `scaling`, the orientation held at `center`'s.
#[pyfunction]
#[pyo3(signature = (center, radius, tf, turns = 1.0, scaling = "quintic", acc = None))]
pub fn traj_cartesian_circle(
    center: Vec<f64>,
    radius: f64,
    tf: f64,
    turns: f64,
    scaling: &str,
    acc: Option<f64>,
) -> PyResult<PyCartesianPath> {
    if center.len() != 16 {
        return Err(Error::invalid_argument(
            "center",
            format!("has {} values, expected a (4, 4) pose", center.len()),
        ))
        .py();
    }
    let c = read_pose(&center, "center").py()?;
    let s = self::scaling(scaling, acc).py()?;
    CartesianPath::circle(&c, radius, tf, turns, s)
        .py()
        .map(|inner| PyCartesianPath { inner })
}

/// Straight segments through `poses` (m, 4, 4) at `times` with parabolic blends.
#[pyfunction]
pub fn traj_cartesian_via(
    poses: &Bound<'_, PyAny>,
    times: Vec<f64>,
    acc_linear: f64,
    acc_angular: f64,
) -> PyResult<PyCartesianPath> {
    let (p, shape) = vector(poses, "poses")?;
    if shape.len() != 3 || shape[1] != 4 || shape[2] != 4 {
        return Err(Error::invalid_argument(
            "poses",
            format!("has shape {shape:?}, expected (m, 4, 4)"),
        ))
        .py();
    }
    let poses = p
        .chunks_exact(16)
        .enumerate()
        .map(|(k, m)| read_pose(m, &format!("poses[{k}]")))
        .collect::<Result<Vec<_>, _>>()
        .py()?;
    CartesianPath::via(&poses, &times, acc_linear, acc_angular)
        .py()
        .map(|inner| PyCartesianPath { inner })
}

fn kind_name(k: ProblemKind) -> (&'static str, Option<usize>) {
    match k {
        ProblemKind::Unreachable => ("unreachable", None),
        ProblemKind::JointRate { joint } => ("joint_rate", Some(joint)),
        ProblemKind::NearSingular => ("near_singular", None),
        ProblemKind::BranchMismatch => ("branch_mismatch", None),
    }
}

#[pymethods]
impl PyModel {
    /// The Cartesian `path` converted to joint space at `times` by IK seeded by the previous
    /// sample (the first by `q_start`), with the course's geometric problems: a dict of `q`,
    /// `qd`, `qdd` (m, n), `residual`, `manipulability` (m,), and `problems` (list of dicts).
    #[pyo3(signature = (path, times, q_start, axes = "all", tolerance = 1e-12, reach_tolerance = 1e-6, max_iterations = 100, velocity_limits = None, min_manipulability = 1e-3, q_goal = None))]
    #[allow(clippy::too_many_arguments)]
    fn _cartesian_to_joint<'py>(
        &mut self,
        py: Python<'py>,
        path: PyRef<'_, PyCartesianPath>,
        times: Vec<f64>,
        q_start: Vec<f64>,
        axes: &str,
        tolerance: f64,
        reach_tolerance: f64,
        max_iterations: usize,
        velocity_limits: Option<Vec<f64>>,
        min_manipulability: f64,
        q_goal: Option<Vec<f64>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let opts = CartesianPathOptions {
            axes: TaskAxes::parse(axes).py()?,
            tolerance,
            reach_tolerance,
            max_iterations,
            velocity_limits,
            min_manipulability,
            q_goal,
        };
        let PyModel { model, ik, work } = self;
        let out =
            traj::cartesian_to_joint(model, ik, &mut work.ik, &path.inner, &times, &q_start, &opts).py()?;
        let n = model.dof();
        let dict = PyDict::new(py);
        let array = |values: &[f64], dims: &[usize]| {
            let a = new_array(py, &[], dims);
            slice_mut(&a).copy_from_slice(values);
            a
        };
        let m = times.len();
        dict.set_item("t", array(&times, &[m]))?;
        dict.set_item("q", array(&out.samples.q, &[m, n]))?;
        dict.set_item("qd", array(&out.samples.qd, &[m, n]))?;
        dict.set_item("qdd", array(&out.samples.qdd, &[m, n]))?;
        dict.set_item("residual", array(&out.residual, &[m]))?;
        dict.set_item("manipulability", array(&out.manipulability, &[m]))?;
        let problems = out
            .problems
            .iter()
            .map(|p| {
                let d = PyDict::new(py);
                let (kind, joint) = kind_name(p.kind);
                d.set_item("kind", kind)?;
                d.set_item("joint", joint)?;
                d.set_item("start_time", p.start_time)?;
                d.set_item("end_time", p.end_time)?;
                d.set_item("peak_time", p.peak_time)?;
                d.set_item("peak", p.peak)?;
                d.set_item("message", &p.message)?;
                Ok(d)
            })
            .collect::<PyResult<Vec<_>>>()?;
        dict.set_item("problems", problems)?;
        Ok(dict)
    }
}

/// Registers the classes and functions of this file.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyJointTrajectory>()?;
    m.add_class::<PyCartesianPath>()?;
    m.add_function(wrap_pyfunction!(traj_cubic, m)?)?;
    m.add_function(wrap_pyfunction!(traj_quintic, m)?)?;
    m.add_function(wrap_pyfunction!(traj_lspb, m)?)?;
    m.add_function(wrap_pyfunction!(traj_lspb_velocity, m)?)?;
    m.add_function(wrap_pyfunction!(traj_lspb_min_time, m)?)?;
    m.add_function(wrap_pyfunction!(traj_via, m)?)?;
    m.add_function(wrap_pyfunction!(traj_cartesian_line, m)?)?;
    m.add_function(wrap_pyfunction!(traj_cartesian_via, m)?)?;
    m.add_function(wrap_pyfunction!(traj_cartesian_circle, m)?)?;
    Ok(())
}
