//! `_core.Model`: a core [`Model`] with its IK solver facts and its own workspace, and the ways
//! to build one; its description (names, limits, DH table, frames).

use std::sync::Arc;

use jointspace::ik::IkSolver;
use jointspace::model::dh_from_axes::dh_of_model;
use jointspace::model::{DhConvention, DhRow, DhTable, JointKind, zoo};
use jointspace::spatial::{Inertial, Pose};
use jointspace::{Error, Model};
use numpy::{PyArrayDyn, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PySequence};

use crate::convert::{IntoPy, f64_array, new_array, read_pose, slice_mut, write_pose};
use crate::workspace::Workspace;

/// What `__reduce__` returns: the function that rebuilds a model and its arguments.
type Reduced<'py> = (Bound<'py, PyAny>, (String, Bound<'py, PyAny>));

/// A robot model, the facts its solvers computed once, and the workspace its algorithms write
/// into.
///
/// Python's `jointspace.Robot` subclasses it; build one with `Robot.from_dh`, the zoo in
/// `jointspace.models`, or `Robot.from_urdf`.
#[pyclass(subclass, name = "Model", module = "jointspace._core")]
pub struct PyModel {
    pub model: Arc<Model>,
    /// The IK facts of `model` (closed-form family, reach), shared by every batch worker.
    pub ik: Arc<IkSolver>,
    pub work: Workspace,
}

impl PyModel {
    /// Wraps a core model, computing its solver facts once.
    pub fn wrap(model: Model) -> PyModel {
        let work = Workspace::new(&model);
        PyModel {
            ik: Arc::new(IkSolver::new(&model)),
            model: Arc::new(model),
            work,
        }
    }
}

#[pymethods]
impl PyModel {
    /// A model sharing `other`'s (immutable) description, with a workspace of its own.
    #[new]
    fn new(other: PyRef<'_, PyModel>) -> PyModel {
        PyModel {
            model: Arc::clone(&other.model),
            ik: Arc::clone(&other.ik),
            work: Workspace::new(&other.model),
        }
    }

    /// The model as JSON: exact (numbers round-trip), what `pickle` and Dask send.
    fn to_json(&self) -> String {
        self.model.to_json()
    }

    /// Pickles by value: `model_from_json(self.to_json(), type(self))`.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Reduced<'py>> {
        let py = slf.py();
        let rebuild = py.import("jointspace._core")?.getattr("model_from_json")?;
        Ok((rebuild, (slf.borrow().model.to_json(), slf.get_type().into_any())))
    }

    /// Degrees of freedom n.
    #[getter]
    fn n(&self) -> usize {
        self.model.dof()
    }

    /// Model name.
    #[getter]
    fn name(&self) -> String {
        self.model.name().to_owned()
    }

    /// Where the parameters come from.
    #[getter]
    fn source(&self) -> String {
        self.model.source().to_owned()
    }

    /// Joint names, base to tip.
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.model.joints().iter().map(|j| j.name.clone()).collect()
    }

    /// Link names: the base first, then the link each joint moves (n + 1 names).
    #[getter]
    fn link_names(&self) -> Vec<String> {
        self.model.link_names().to_vec()
    }

    /// Joint kinds: "revolute" or "prismatic".
    #[getter]
    fn joint_kinds(&self) -> Vec<&'static str> {
        self.model.joints().iter().map(|j| j.kind.as_str()).collect()
    }

    /// Parent joint index of each joint (-1 for the base).
    #[getter]
    fn parents(&self) -> Vec<i64> {
        self.model
            .joints()
            .iter()
            .map(|j| j.parent.map_or(-1, |p| p as i64))
            .collect()
    }

    /// Joint position limits, shape (n, 2): [lower, upper] (rad or m; ±inf if unlimited).
    #[getter]
    fn qlim<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        let out = new_array(py, &[self.model.dof()], &[2]);
        let s = slice_mut(&out);
        for (i, j) in self.model.joints().iter().enumerate() {
            s[2 * i] = j.limits.lower;
            s[2 * i + 1] = j.limits.upper;
        }
        out
    }

    /// The intervals joint values are sampled from, shape (n, 2): the limits, with infinite ones
    /// replaced (see the core's `Joint::sample_range`).
    #[getter]
    fn sample_ranges<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        let out = new_array(py, &[self.model.dof()], &[2]);
        let s = slice_mut(&out);
        for (i, j) in self.model.joints().iter().enumerate() {
            (s[2 * i], s[2 * i + 1]) = j.sample_range();
        }
        out
    }

    /// Velocity limits (n,), rad/s or m/s.
    #[getter]
    fn velocity_limits(&self) -> Vec<f64> {
        self.model.joints().iter().map(|j| j.limits.velocity).collect()
    }

    /// Effort limits (n,), N·m or N.
    #[getter]
    fn effort_limits(&self) -> Vec<f64> {
        self.model.joints().iter().map(|j| j.limits.effort).collect()
    }

    /// World pose of the base frame {0}, (4, 4).
    #[getter]
    fn base<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        pose_array(py, self.model.base())
    }

    /// Pose of the tool frame in the last link frame {n}, (4, 4).
    #[getter]
    fn tool<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        pose_array(py, self.model.tool())
    }

    /// Gravitational acceleration in the world frame, m/s², (3,).
    #[getter]
    fn gravity_vector(&self) -> [f64; 3] {
        let g = self.model.gravity();
        [g.x, g.y, g.z]
    }

    /// Named configurations as (name, q) pairs.
    fn _configurations(&self) -> Vec<(String, Vec<f64>)> {
        self.model
            .configurations()
            .iter()
            .map(|c| (c.name.clone(), c.q.iter().copied().collect()))
            .collect()
    }

    /// The named configuration `name` (n,), rad or m; UnknownNameError lists the known names.
    fn configuration<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let q = self.model.configuration(name).py()?;
        let out = new_array(py, &[], &[q.len()]);
        slice_mut(&out).copy_from_slice(q.as_slice());
        Ok(out)
    }

    /// The DH table as printable text, or None when the model has none.
    fn _dh_text(&self) -> Option<String> {
        self.model.dh().map(|t| t.to_string())
    }

    /// The DH table derived from the joint axes at q = 0 in `convention`: (rows as dicts,
    /// base (4, 4), tool (4, 4), printable text).
    #[allow(clippy::type_complexity)]
    fn _dh_table<'py>(
        &self,
        py: Python<'py>,
        convention: &str,
    ) -> PyResult<(
        Vec<Bound<'py, PyDict>>,
        Bound<'py, PyArrayDyn<f64>>,
        Bound<'py, PyArrayDyn<f64>>,
        String,
    )> {
        let convention = DhConvention::parse(convention).py()?;
        let derived = dh_of_model(&self.model, convention).py()?;
        let mut rows = Vec::with_capacity(derived.table.rows.len());
        for row in &derived.table.rows {
            let d = PyDict::new(py);
            d.set_item("a", row.a)?;
            d.set_item("alpha", row.alpha)?;
            d.set_item("d", row.d)?;
            d.set_item("theta", row.theta)?;
            d.set_item("joint", row.kind.as_str())?;
            d.set_item("qlim", (row.limits.lower, row.limits.upper))?;
            d.set_item("m", row.inertial.mass)?;
            d.set_item("r", [row.inertial.com.x, row.inertial.com.y, row.inertial.com.z])?;
            let i = row.inertial.inertia;
            d.set_item(
                "I",
                [
                    [i[(0, 0)], i[(0, 1)], i[(0, 2)]],
                    [i[(1, 0)], i[(1, 1)], i[(1, 2)]],
                    [i[(2, 0)], i[(2, 1)], i[(2, 2)]],
                ],
            )?;
            rows.push(d);
        }
        Ok((
            rows,
            pose_array(py, &derived.base),
            pose_array(py, &derived.tool),
            derived.to_string(),
        ))
    }

    /// Names of the model's frames (every URDF link, tool points).
    #[getter]
    fn frame_names(&self) -> Vec<String> {
        self.model.frames().iter().map(|f| f.name.clone()).collect()
    }

    /// The DH convention ("standard"/"modified"), or None.
    #[getter]
    fn dh_convention(&self) -> Option<&'static str> {
        self.model.dh().map(|t| t.convention.as_str())
    }

    /// Per link: (mass, com (3,), inertia about the com (3×3 row-major)), in the link frame.
    fn _link_inertials(&self) -> Vec<(f64, [f64; 3], [f64; 9])> {
        (0..self.model.dof())
            .map(|i| {
                let b = self.model.link_inertial(i);
                let m = b.inertia;
                (
                    b.mass,
                    [b.com.x, b.com.y, b.com.z],
                    [
                        m[(0, 0)],
                        m[(0, 1)],
                        m[(0, 2)],
                        m[(1, 0)],
                        m[(1, 1)],
                        m[(1, 2)],
                        m[(2, 0)],
                        m[(2, 1)],
                        m[(2, 2)],
                    ],
                )
            })
            .collect()
    }

    /// A copy with another base pose (4×4, world ← frame {0}).
    fn _with_base(&self, base: &Bound<'_, PyAny>) -> PyResult<PyModel> {
        let pose = pose_arg(base, "base")?;
        Ok(PyModel::wrap((*self.model).clone().with_base(pose)))
    }

    /// A copy with another tool pose (4×4, link frame {n} ← tool).
    fn _with_tool(&self, tool: &Bound<'_, PyAny>) -> PyResult<PyModel> {
        let pose = pose_arg(tool, "tool")?;
        Ok(PyModel::wrap((*self.model).clone().with_tool(pose)))
    }

    /// A copy with another gravity vector (world frame, m/s²).
    fn _with_gravity(&self, gravity: [f64; 3]) -> PyResult<PyModel> {
        jointspace::error::check_finite("gravity", &gravity).py()?;
        Ok(PyModel::wrap((*self.model).clone().with_gravity(gravity.into())))
    }
}

/// A pose as a new (4, 4) array.
pub fn pose_array<'py>(py: Python<'py>, pose: &Pose) -> Bound<'py, PyArrayDyn<f64>> {
    let out = new_array(py, &[], &[4, 4]);
    write_pose(pose, slice_mut(&out));
    out
}

/// A (4, 4) pose argument, checked.
pub fn pose_arg(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Pose> {
    let array = f64_array(obj, name)?.readonly();
    if array.shape() != [4, 4] {
        return Err(crate::convert::to_py_err(Error::invalid_argument(
            name,
            format!("has shape {:?}, expected (4, 4)", array.shape()),
        )));
    }
    read_pose(array.as_slice()?, name).py()
}

/// The zoo robot called `name`.
#[pyfunction]
pub fn zoo_model(name: &str) -> PyResult<PyModel> {
    zoo::by_name(name).map(PyModel::wrap).py()
}

/// The canonical name ("standard" or "modified") of a DH convention name or alias ("sdh",
/// "mdh", "craig" …); UnknownNameError for anything else.
#[pyfunction]
pub fn dh_convention(name: &str) -> PyResult<&'static str> {
    DhConvention::parse(name).map(DhConvention::as_str).py()
}

/// The zoo's (name, description) pairs.
#[pyfunction]
pub fn zoo_entries() -> Vec<(&'static str, &'static str)> {
    zoo::ENTRIES.iter().map(|e| (e.name, e.description)).collect()
}

const ROW_KEYS: [&str; 9] = ["a", "alpha", "d", "theta", "joint", "qlim", "m", "r", "I"];

/// A model from DH rows (mappings with a, alpha, d, theta, joint, qlim, m, r, I, or sequences
/// [a, alpha, d, theta] / [a, alpha, d, theta, joint]).
#[pyfunction]
#[pyo3(signature = (rows, convention, base=None, tool=None, name=None))]
pub fn model_from_dh(
    rows: &Bound<'_, PyAny>,
    convention: &str,
    base: Option<&Bound<'_, PyAny>>,
    tool: Option<&Bound<'_, PyAny>>,
    name: Option<String>,
) -> PyResult<PyModel> {
    let convention = DhConvention::parse(convention).py()?;
    let rows = rows.cast::<PySequence>().map_err(|_| {
        crate::convert::to_py_err(Error::invalid_argument("rows", "must be a sequence of DH rows"))
    })?;
    let mut parsed = Vec::new();
    for (i, row) in rows.try_iter()?.enumerate() {
        parsed.push(parse_row(&row?, i)?);
    }
    let mut builder = DhTable::new(convention, parsed)
        .builder(name.as_deref().unwrap_or("robot"))
        .py()?;
    if let Some(base) = base {
        builder = builder.base(pose_arg(base, "base")?);
    }
    if let Some(tool) = tool {
        builder = builder.tool(pose_arg(tool, "tool")?);
    }
    builder.build().map(PyModel::wrap).py()
}

fn row_error(i: usize, reason: impl Into<String>) -> PyErr {
    crate::convert::to_py_err(Error::invalid_model(format!(
        "DH row {}: {}",
        i + 1,
        reason.into()
    )))
}

fn parse_kind(value: &Bound<'_, PyAny>, i: usize) -> PyResult<JointKind> {
    let s: String = value
        .extract()
        .map_err(|_| row_error(i, "joint must be \"revolute\" or \"prismatic\""))?;
    match s.to_ascii_lowercase().as_str() {
        "revolute" | "r" => Ok(JointKind::Revolute),
        "prismatic" | "p" => Ok(JointKind::Prismatic),
        other => Err(row_error(
            i,
            format!("joint '{other}' is neither \"revolute\" nor \"prismatic\""),
        )),
    }
}

fn number(value: &Bound<'_, PyAny>, i: usize, key: &str) -> PyResult<f64> {
    value
        .extract::<f64>()
        .map_err(|_| row_error(i, format!("{key} must be a number")))
}

fn parse_row(row: &Bound<'_, PyAny>, i: usize) -> PyResult<DhRow> {
    if let Ok(dict) = row.cast::<PyDict>() {
        return parse_mapping(dict, i);
    }
    let seq = row
        .cast::<PySequence>()
        .map_err(|_| row_error(i, "must be a mapping or a sequence [a, alpha, d, theta(, joint)]"))?;
    let len = seq.len()?;
    if len != 4 && len != 5 {
        return Err(row_error(
            i,
            format!("has {len} entries, expected 4 [a, alpha, d, theta] or 5 [a, alpha, d, theta, joint]"),
        ));
    }
    let v: Vec<f64> = (0..4)
        .map(|k| number(&seq.get_item(k)?, i, ROW_KEYS[k]))
        .collect::<PyResult<_>>()?;
    let kind = if len == 5 {
        parse_kind(&seq.get_item(4)?, i)?
    } else {
        JointKind::Revolute
    };
    Ok(DhRow {
        kind,
        ..DhRow::revolute(v[0], v[1], v[2], v[3])
    })
}

fn parse_mapping(dict: &Bound<'_, PyDict>, i: usize) -> PyResult<DhRow> {
    for key in dict.keys() {
        let key: String = key.extract().map_err(|_| row_error(i, "keys must be strings"))?;
        if !ROW_KEYS.contains(&key.as_str()) {
            return Err(row_error(
                i,
                format!("unknown key '{key}' (known: {})", ROW_KEYS.join(", ")),
            ));
        }
    }
    let get = |key: &str| dict.get_item(key);
    let num = |key: &str| -> PyResult<f64> { get(key)?.map_or(Ok(0.0), |v| number(&v, i, key)) };
    let kind = match get("joint")? {
        Some(v) => parse_kind(&v, i)?,
        None => JointKind::Revolute,
    };
    let mut row = DhRow {
        kind,
        ..DhRow::revolute(num("a")?, num("alpha")?, num("d")?, num("theta")?)
    };
    if let Some(qlim) = get("qlim")? {
        let lim: Vec<f64> = qlim
            .extract()
            .map_err(|_| row_error(i, "qlim must be (lower, upper)"))?;
        if lim.len() != 2 {
            return Err(row_error(
                i,
                format!("qlim has {} entries, expected 2 (lower, upper)", lim.len()),
            ));
        }
        row = row.limits(lim[0], lim[1]);
    }
    let mass = num("m")?;
    let com: [f64; 3] = match get("r")? {
        Some(v) => v
            .extract()
            .map_err(|_| row_error(i, "r must be a centre of mass (x, y, z)"))?,
        None => [0.0; 3],
    };
    let inertia = match get("I")? {
        Some(v) => parse_inertia(&v, i)?,
        None => [0.0; 9],
    };
    row.inertial = Inertial {
        mass,
        com: com.into(),
        inertia: nalgebra::Matrix3::from_row_slice(&inertia),
    };
    Ok(row)
}

/// A 3×3 inertia, a 6-vector (Ixx, Iyy, Izz, Ixy, Iyz, Ixz) as RTB takes it, or 3 principal moments.
fn parse_inertia(value: &Bound<'_, PyAny>, i: usize) -> PyResult<[f64; 9]> {
    let array = f64_array(value, "I")?.readonly();
    let v = array.as_slice()?;
    match (array.shape(), v) {
        ([3, 3], _) => Ok(v.try_into().map_err(|_| row_error(i, "I must be 3×3"))?),
        ([6], &[xx, yy, zz, xy, yz, xz]) => Ok([xx, xy, xz, xy, yy, yz, xz, yz, zz]),
        ([3], &[xx, yy, zz]) => Ok([xx, 0.0, 0.0, 0.0, yy, 0.0, 0.0, 0.0, zz]),
        (shape, _) => Err(row_error(
            i,
            format!("I has shape {shape:?}, expected (3, 3), (6,) [Ixx, Iyy, Izz, Ixy, Iyz, Ixz] or (3,)"),
        )),
    }
}

/// A model from the JSON of `Model.to_json()` (checked as a new model is), as an instance of
/// `cls` (a subclass such as `jointspace.Robot`; default `_core.Model`).
#[pyfunction]
#[pyo3(signature = (text, cls = None))]
pub fn model_from_json<'py>(
    py: Python<'py>,
    text: &str,
    cls: Option<Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let model = Bound::new(py, PyModel::wrap(Model::from_json(text).py()?))?.into_any();
    match cls {
        Some(cls) if !cls.is(model.get_type()) => cls.call1((model,)),
        _ => Ok(model),
    }
}
