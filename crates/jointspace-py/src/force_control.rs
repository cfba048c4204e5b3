//! Force control for Python (Craig ch. 11): the mass-spring force laws, the task constraints
//! and hybrid position/force control, impedance and admittance.

use jointspace::Error;
use jointspace::control::{
    Admittance, CartesianGains, ConstraintFrame, DIRECTION_NAMES, ForceLaw, HybridGains, HybridPositionForce,
    Impedance, MassSpringForce, TaskConstraints,
};
use nalgebra::Vector6;
use pyo3::PyClassInitializer;
use pyo3::prelude::*;

use crate::control::{PyController, per_joint};
use crate::convert::{IntoPy, read_pose};
use crate::model::PyModel;

/// Six per-direction values: a number broadcast or six numbers.
fn six(value: &Bound<'_, PyAny>, name: &str) -> PyResult<Vector6<f64>> {
    per_joint(value, 6, name).map(|v| Vector6::from_column_slice(&v))
}

/// A direction of the constraint frame by name ("x" … "rz") or index (0–5).
fn direction(value: &Bound<'_, PyAny>) -> PyResult<usize> {
    if let Ok(k) = value.extract::<usize>() {
        return Ok(k);
    }
    let name: String = value.extract().map_err(|_| {
        pyo3::exceptions::PyTypeError::new_err("a direction is a name (x, y, z, rx, ry, rz) or an index 0–5")
    })?;
    DIRECTION_NAMES
        .iter()
        .position(|d| *d == name)
        .ok_or_else(|| Error::unknown_name("direction", &name, DIRECTION_NAMES))
        .py()
}

fn directions(values: &Bound<'_, PyAny>) -> PyResult<Vec<usize>> {
    if values.extract::<String>().is_ok() {
        return Ok(vec![direction(values)?]);
    }
    values.try_iter()?.map(|v| direction(&v?)).collect()
}

fn names(selected: [bool; 6]) -> Vec<&'static str> {
    (0..6)
        .filter(|&k| selected[k])
        .map(|k| DIRECTION_NAMES[k])
        .collect()
}

/// The constraint frame from "tool", "reference" or a 4×4 pose.
fn constraint_frame(value: &Bound<'_, PyAny>) -> PyResult<ConstraintFrame> {
    if let Ok(name) = value.extract::<String>() {
        return match name.as_str() {
            "tool" => Ok(ConstraintFrame::Tool),
            "reference" => Ok(ConstraintFrame::Reference),
            other => Err(Error::unknown_name(
                "constraint frame",
                other,
                ["tool", "reference"],
            ))
            .py(),
        };
    }
    let rows: Vec<Vec<f64>> = value.extract().map_err(|_| {
        pyo3::exceptions::PyTypeError::new_err(
            "frame must be \"tool\", \"reference\" or a 4×4 pose (the constraint frame in the world)",
        )
    })?;
    if rows.len() != 4 || rows.iter().any(|r| r.len() != 4) {
        return Err(Error::invalid_argument(
            "frame",
            "a constraint frame pose must be 4×4",
        ))
        .py();
    }
    let flat: Vec<f64> = rows.concat();
    let frame = ConstraintFrame::Fixed(read_pose(&flat, "frame").py()?);
    frame.check().py()?;
    Ok(frame)
}

/// The course's 1-DoF force control of a mass m against an environment spring k_e (Craig
/// §11.4, Figs. 11.6–11.7), in the laws "model", "feedforward" or "practical".
#[pyclass(extends = PyController, subclass, frozen, name = "MassSpringForce", module = "jointspace._core")]
pub struct PyMassSpringForce {
    law: MassSpringForce,
    #[pyo3(get)]
    m: f64,
    #[pyo3(get)]
    ke: f64,
    #[pyo3(get)]
    kpf: f64,
    #[pyo3(get)]
    kvf: f64,
    #[pyo3(get, name = "law")]
    law_name: String,
}

#[pymethods]
impl PyMassSpringForce {
    /// For the 1-DoF `robot`: mass `m` kg and stiffness `ke` N/m as the controller knows them,
    /// gains `kpf` (1/s²) and `kvf` (1/s); `f_dist`: a disturbance (N) the model law knows.
    #[new]
    #[pyo3(signature = (robot, m, ke, kpf, kvf, law = "model", f_dist = 0.0))]
    fn new(
        robot: PyRef<'_, PyModel>,
        m: f64,
        ke: f64,
        kpf: f64,
        kvf: f64,
        law: &str,
        f_dist: f64,
    ) -> PyResult<PyClassInitializer<Self>> {
        let kind = match law {
            "model" => ForceLaw::Model,
            "feedforward" => ForceLaw::Feedforward,
            "practical" => ForceLaw::Practical,
            other => {
                return Err(Error::unknown_name(
                    "law",
                    other,
                    ["model", "feedforward", "practical"],
                ))
                .py();
            }
        };
        let core = MassSpringForce::new((*robot.model).clone(), kind, m, ke, kpf, kvf)
            .and_then(|l| l.with_known_disturbance(f_dist))
            .py()?;
        let this = PyMassSpringForce {
            law: core.clone(),
            m,
            ke,
            kpf,
            kvf,
            law_name: law.to_owned(),
        };
        Ok(PyClassInitializer::from(PyController::new(core)).add_subclass(this))
    }

    /// α = m k_pf / k_e, the effective force-feedback gain.
    #[getter]
    fn alpha(&self) -> f64 {
        self.law.alpha()
    }

    /// The course's steady-state force error e_f = f_d − f_e (N) under a constant `f_dist` (N)
    /// on the plant f = m ẍ + k_e x + f_dist: f_dist/α (model law), f_dist/(1 + α) (the others).
    fn steady_state_error(&self, f_dist: f64) -> f64 {
        self.law.steady_state_error(f_dist)
    }
}

/// The task of hybrid control (Craig §11.3): a constraint frame and, in its six directions
/// [x y z rx ry rz], the position-controlled and the force-controlled ones.
#[pyclass(frozen, name = "TaskConstraints", module = "jointspace._core")]
pub struct PyTaskConstraints {
    pub task: TaskConstraints,
    pub frame: ConstraintFrame,
}

#[pymethods]
impl PyTaskConstraints {
    /// `position`, `force`: direction names ("x" … "rz") or indices 0–5, complementary;
    /// `frame`: "tool", "reference" (moving with the path) or a fixed 4×4 world pose.
    #[new]
    #[pyo3(signature = (position, force, frame = None))]
    fn new(
        position: &Bound<'_, PyAny>,
        force: &Bound<'_, PyAny>,
        frame: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let task = TaskConstraints::new(&directions(position)?, &directions(force)?).py()?;
        let frame = match frame {
            None => ConstraintFrame::Tool,
            Some(f) => constraint_frame(f)?,
        };
        Ok(PyTaskConstraints { task, frame })
    }

    /// The position-controlled directions (the environment exerts no force there).
    #[getter]
    fn position(&self) -> Vec<&'static str> {
        names(self.task.position())
    }

    /// The force-controlled directions (the environment blocks motion there).
    #[getter]
    fn force(&self) -> Vec<&'static str> {
        names(self.task.force())
    }

    /// S: True on the position-controlled directions, (6,).
    #[getter]
    fn selection(&self) -> [bool; 6] {
        self.task.position()
    }

    /// The natural constraints: zero velocity along the force directions, zero force along the
    /// position directions.
    fn natural(&self) -> Vec<String> {
        let mut out: Vec<String> = self.force().iter().map(|d| format!("v_{d} = 0")).collect();
        out.extend(self.position().iter().map(|d| format!("f_{d} = 0")));
        out
    }

    /// The artificial constraints the task commands: the path along the position directions,
    /// the force command along the force directions.
    fn artificial(&self) -> Vec<String> {
        let mut out: Vec<String> = self
            .position()
            .iter()
            .map(|d| format!("v_{d} = v_{d},d"))
            .collect();
        out.extend(self.force().iter().map(|d| format!("f_{d} = f_{d},d")));
        out
    }

    fn __repr__(&self) -> String {
        let frame = match self.frame {
            ConstraintFrame::Tool => "\"tool\"".to_owned(),
            ConstraintFrame::Reference => "\"reference\"".to_owned(),
            ConstraintFrame::Fixed(_) => "<fixed pose>".to_owned(),
        };
        format!(
            "TaskConstraints(position={:?}, force={:?}, frame={frame})",
            self.position(),
            self.force()
        )
    }
}

/// Raibert–Craig hybrid position/force control (Craig Fig. 11.12) on the Cartesian decoupling
/// of Fig. 11.11: position servo on the free directions, force servo on the constrained ones.
#[pyclass(extends = PyController, frozen, name = "HybridPositionForce", module = "jointspace._core")]
pub struct PyHybridPositionForce;

#[pymethods]
impl PyHybridPositionForce {
    /// For `robot` (n ≥ 6) and `task` (a TaskConstraints): position gains `kp` (1/s²), `kv`
    /// (1/s), force gains `kpf` (dimensionless), `kvf` (active damping, 1/s), `kif` (1/s) —
    /// each a number or six; `null_damping` (1/s) for a redundant arm's self-motion.
    #[new]
    #[pyo3(signature = (robot, task, kp, kv, kpf, kvf, kif = None, null_damping = None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        robot: PyRef<'_, PyModel>,
        task: PyRef<'_, PyTaskConstraints>,
        kp: &Bound<'_, PyAny>,
        kv: &Bound<'_, PyAny>,
        kpf: &Bound<'_, PyAny>,
        kvf: &Bound<'_, PyAny>,
        kif: Option<&Bound<'_, PyAny>>,
        null_damping: Option<f64>,
    ) -> PyResult<PyClassInitializer<Self>> {
        let mut gains = HybridGains::new(1.0, 0.0, 0.0, 0.0).py()?;
        gains.kp = six(kp, "kp")?;
        gains.kv = six(kv, "kv")?;
        gains.kpf = six(kpf, "kpf")?;
        gains.kvf = six(kvf, "kvf")?;
        if let Some(kif) = kif {
            gains.kif = six(kif, "kif")?;
        }
        let mut law = HybridPositionForce::new((*robot.model).clone(), task.frame, task.task, gains).py()?;
        if let Some(k) = null_damping {
            law = law.with_null_damping(k).py()?;
        }
        Ok(PyClassInitializer::from(PyController::new(law)).add_subclass(PyHybridPositionForce))
    }
}

/// Cartesian impedance M_d ë + B_d ė + K_d e = F_ext with the arm's dynamics compensated; by
/// default M_d is the arm's own task inertia, and then no wrench sensor is needed.
#[pyclass(extends = PyController, frozen, name = "Impedance", module = "jointspace._core")]
pub struct PyImpedance;

#[pymethods]
impl PyImpedance {
    /// For `robot` (n ≥ 6): stiffness `kd` (N/m, N·m/rad) and damping `bd` (N·s/m,
    /// N·m·s/rad), a number or six; `md` (kg, kg·m²) a target inertia (reads the sensor);
    /// `posture` = (K_n, D_n), the null-space pull of a redundant arm to q_d.
    #[new]
    #[pyo3(signature = (robot, kd, bd, md = None, posture = None))]
    fn new(
        robot: PyRef<'_, PyModel>,
        kd: &Bound<'_, PyAny>,
        bd: &Bound<'_, PyAny>,
        md: Option<&Bound<'_, PyAny>>,
        posture: Option<(f64, f64)>,
    ) -> PyResult<PyClassInitializer<Self>> {
        let mut law = Impedance::new((*robot.model).clone(), six(bd, "bd")?, six(kd, "kd")?).py()?;
        if let Some(md) = md {
            law = law.with_inertia(six(md, "md")?).py()?;
        }
        if let Some((kn, dn)) = posture {
            law = law.with_posture(kn, dn).py()?;
        }
        Ok(PyClassInitializer::from(PyController::new(law)).add_subclass(PyImpedance))
    }
}

/// Admittance: M_d δ̈ + B_d δ̇ + K_d δ = F_ext displaces the reference, tracked by an inner
/// Cartesian computed-torque loop.
#[pyclass(extends = PyController, frozen, name = "Admittance", module = "jointspace._core")]
pub struct PyAdmittance;

#[pymethods]
impl PyAdmittance {
    /// For `robot` (n ≥ 6): `md` (> 0), `bd`, `kd` (a number or six); the inner loop's
    /// unit-mass gains `kp` (1/s²), `kv` (1/s).
    #[new]
    #[pyo3(signature = (robot, md, bd, kd, kp, kv))]
    fn new(
        robot: PyRef<'_, PyModel>,
        md: &Bound<'_, PyAny>,
        bd: &Bound<'_, PyAny>,
        kd: &Bound<'_, PyAny>,
        kp: &Bound<'_, PyAny>,
        kv: &Bound<'_, PyAny>,
    ) -> PyResult<PyClassInitializer<Self>> {
        let inner = CartesianGains::new(six(kp, "kp")?, six(kv, "kv")?).py()?;
        let law = Admittance::new(
            (*robot.model).clone(),
            six(md, "md")?,
            six(bd, "bd")?,
            six(kd, "kd")?,
            inner,
        )
        .py()?;
        Ok(PyClassInitializer::from(PyController::new(law)).add_subclass(PyAdmittance))
    }
}

/// Registers the force-control classes.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyMassSpringForce>()?;
    m.add_class::<PyTaskConstraints>()?;
    m.add_class::<PyHybridPositionForce>()?;
    m.add_class::<PyImpedance>()?;
    m.add_class::<PyAdmittance>()?;
    Ok(())
}
