//! Control laws for Python: `_core.Controller` and one subclass per law of the core's
//! `control` module, and Python objects with a `torque` method as controllers.

use std::sync::{Arc, Mutex, MutexGuard};

use jointspace::control::cartesian::DEFAULT_DAMPING;
use jointspace::control::{
    CartesianComputedTorque, CartesianGains, ComputedTorque, Controller, InverseJacobian, JointGains, Pd,
    PdGravity, Pid, Reference, Sensed, TransposeJacobian,
};
use jointspace::{Error, Model};
use nalgebra::Vector6;
use numpy::{PyArray1, PyArrayMethods};
use pyo3::PyClassInitializer;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert::{IntoPy, write_pose};
use crate::model::PyModel;

/// A control law τ = f(t, q, q̇, reference): the base class of every built-in controller.
#[pyclass(subclass, frozen, name = "Controller", module = "jointspace._core")]
pub struct PyController {
    law: Mutex<Box<dyn Controller>>,
}

impl PyController {
    pub(crate) fn new(law: impl Controller + 'static) -> PyController {
        PyController {
            law: Mutex::new(Box::new(law)),
        }
    }

    fn lock(&self) -> MutexGuard<'_, Box<dyn Controller>> {
        // A panic cannot happen while the law is locked (nothing runs under the lock but a
        // clone), so a poisoned lock still holds a whole law.
        self.law.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
    }

    /// A copy of the law with scratch space of its own, for one run.
    pub fn law(&self) -> Box<dyn Controller> {
        self.lock().boxed_clone()
    }
}

#[pymethods]
impl PyController {
    /// The law's short name, e.g. "computed-torque".
    #[getter]
    fn name(&self) -> &'static str {
        self.lock().name()
    }

    fn __repr__(&self) -> String {
        format!("<{} controller>", self.lock().name())
    }
}

/// `value` as n per-joint numbers: a scalar broadcast, or a sequence of n.
pub fn per_joint(value: &Bound<'_, PyAny>, n: usize, name: &str) -> PyResult<Vec<f64>> {
    if let Ok(x) = value.extract::<f64>() {
        return Ok(vec![x; n]);
    }
    let values: Vec<f64> = value.extract().map_err(|_| {
        pyo3::exceptions::PyTypeError::new_err(format!("{name} must be a number or {n} numbers"))
    })?;
    if values.len() != n {
        return Err(Error::dimension(name, values.len(), n)).py();
    }
    Ok(values)
}

/// Joint gains from Python: kp, kv (and ki with its anti-windup limit) per joint or broadcast.
fn gains(
    n: usize,
    kp: &Bound<'_, PyAny>,
    kv: &Bound<'_, PyAny>,
    integral: Option<(&Bound<'_, PyAny>, &Bound<'_, PyAny>)>,
) -> PyResult<JointGains> {
    let g = JointGains::new(&per_joint(kp, n, "kp")?, &per_joint(kv, n, "kv")?).py()?;
    match integral {
        Some((ki, limit)) => g
            .with_integral(&per_joint(ki, n, "ki")?, &per_joint(limit, n, "integral_limit")?)
            .py(),
        None => Ok(g),
    }
}

/// The anti-windup limit given, or none (∞).
fn unlimited<'py>(py: Python<'py>, limit: Option<Bound<'py, PyAny>>) -> PyResult<Bound<'py, PyAny>> {
    match limit {
        Some(limit) => Ok(limit),
        None => Ok(f64::INFINITY.into_pyobject(py)?.into_any()),
    }
}

/// The model of a Robot, copied for a model-based controller.
fn own_model(robot: &PyRef<'_, PyModel>) -> Model {
    (*robot.model).clone()
}

/// τ = Kp e + Kv ė, e = q_d − q (Craig §9.4's servo, no model).
#[pyclass(extends = PyController, frozen, name = "PD", module = "jointspace._core")]
pub struct PyPd;

#[pymethods]
impl PyPd {
    /// PD for `robot`'s joints; `kp` (1/s²·…), `kv`: a number or one per joint.
    #[new]
    fn new(
        robot: PyRef<'_, PyModel>,
        kp: &Bound<'_, PyAny>,
        kv: &Bound<'_, PyAny>,
    ) -> PyResult<PyClassInitializer<Self>> {
        let law = Pd::new(gains(robot.model.dof(), kp, kv, None)?).py()?;
        Ok(PyClassInitializer::from(PyController::new(law)).add_subclass(PyPd))
    }
}

/// τ = Kp e + Kv ė + Ki ∫e, the integral clamped at ±integral_limit (anti-windup).
#[pyclass(extends = PyController, frozen, name = "PID", module = "jointspace._core")]
pub struct PyPid;

#[pymethods]
impl PyPid {
    /// PID for `robot`'s joints; every gain a number or one per joint.
    #[new]
    #[pyo3(signature = (robot, kp, kv, ki, integral_limit = None))]
    fn new(
        robot: PyRef<'_, PyModel>,
        kp: &Bound<'_, PyAny>,
        kv: &Bound<'_, PyAny>,
        ki: &Bound<'_, PyAny>,
        integral_limit: Option<Bound<'_, PyAny>>,
    ) -> PyResult<PyClassInitializer<Self>> {
        let limit = unlimited(robot.py(), integral_limit)?;
        let law = Pid::new(gains(robot.model.dof(), kp, kv, Some((ki, &limit)))?).py()?;
        Ok(PyClassInitializer::from(PyController::new(law)).add_subclass(PyPid))
    }
}

/// τ = Kp e + Kv ė + Ĝ(q), gravity from the controller's own copy of `robot`.
#[pyclass(extends = PyController, frozen, name = "PDGravity", module = "jointspace._core")]
pub struct PyPdGravity;

#[pymethods]
impl PyPdGravity {
    /// PD plus the gravity torques of `robot` (the controller's model, which may differ from
    /// the plant).
    #[new]
    fn new(
        robot: PyRef<'_, PyModel>,
        kp: &Bound<'_, PyAny>,
        kv: &Bound<'_, PyAny>,
    ) -> PyResult<PyClassInitializer<Self>> {
        let g = gains(robot.model.dof(), kp, kv, None)?;
        let law = PdGravity::new(own_model(&robot), g).py()?;
        Ok(PyClassInitializer::from(PyController::new(law)).add_subclass(PyPdGravity))
    }
}

/// τ = M̂ τ′ + V̂ + Ĝ + F̂, τ′ = q̈_d + Kv ė + Kp e (+ Ki ∫e) (Craig Fig. 10.5).
#[pyclass(extends = PyController, frozen, name = "ComputedTorque", module = "jointspace._core")]
pub struct PyComputedTorque;

#[pymethods]
impl PyComputedTorque {
    /// Computed torque with `robot` as the controller's model (a payload or scaled masses make
    /// the mismatch cases); the error obeys ë + kv ė + kp e = 0 when the model is exact.
    #[new]
    #[pyo3(signature = (robot, kp, kv, ki = None, integral_limit = None))]
    fn new(
        robot: PyRef<'_, PyModel>,
        kp: &Bound<'_, PyAny>,
        kv: &Bound<'_, PyAny>,
        ki: Option<Bound<'_, PyAny>>,
        integral_limit: Option<Bound<'_, PyAny>>,
    ) -> PyResult<PyClassInitializer<Self>> {
        let limit = unlimited(robot.py(), integral_limit)?;
        let integral = ki.as_ref().map(|k| (k, &limit));
        let g = gains(robot.model.dof(), kp, kv, integral)?;
        let law = ComputedTorque::new(own_model(&robot), g).py()?;
        Ok(PyClassInitializer::from(PyController::new(law)).add_subclass(PyComputedTorque))
    }
}

/// Six task-row gains (rows [x, y, z, ωx, ωy, ωz]), a scalar broadcast.
pub(crate) fn task_gains(
    kp: &Bound<'_, PyAny>,
    kv: &Bound<'_, PyAny>,
) -> PyResult<(Vector6<f64>, Vector6<f64>)> {
    let row =
        |v: &Bound<'_, PyAny>, name: &str| per_joint(v, 6, name).map(|g| Vector6::from_column_slice(&g));
    Ok((row(kp, "kp")?, row(kv, "kv")?))
}

/// The task mask given, or all six rows.
fn mask_or_all(mask: Option<[bool; 6]>) -> [bool; 6] {
    mask.unwrap_or([true; 6])
}

/// Cartesian gains with their mask and damping.
fn cartesian_gains(
    kp: &Bound<'_, PyAny>,
    kv: &Bound<'_, PyAny>,
    mask: Option<[bool; 6]>,
    damping: f64,
) -> PyResult<CartesianGains> {
    let (kp, kv) = task_gains(kp, kv)?;
    CartesianGains::new(kp, kv)
        .and_then(|g| g.with_mask(mask_or_all(mask)))
        .and_then(|g| g.with_damping(damping))
        .py()
}

/// Craig Fig. 10.12: the Cartesian error δx through the (damped) inverse Jacobian into joint
/// servos, τ = Kp J⁺δx + Kv J⁺δẋ (+ Ĝ).
#[pyclass(extends = PyController, frozen, name = "InverseJacobianControl", module = "jointspace._core")]
pub struct PyInverseJacobian;

#[pymethods]
impl PyInverseJacobian {
    /// Joint-servo gains `kp`, `kv` (a number or one per joint); `mask`: the task rows;
    /// `damping` λ of the inverse near a singularity; `gravity`: add Ĝ(q) of `robot`.
    #[new]
    #[pyo3(signature = (robot, kp, kv, *, mask = None, damping = DEFAULT_DAMPING, gravity = true))]
    fn new(
        robot: PyRef<'_, PyModel>,
        kp: &Bound<'_, PyAny>,
        kv: &Bound<'_, PyAny>,
        mask: Option<[bool; 6]>,
        damping: f64,
        gravity: bool,
    ) -> PyResult<PyClassInitializer<Self>> {
        let servo = gains(robot.model.dof(), kp, kv, None)?;
        let law = InverseJacobian::new(own_model(&robot), servo, mask_or_all(mask))
            .and_then(|l| l.with_damping(damping))
            .py()?
            .with_gravity_compensation(gravity);
        Ok(PyClassInitializer::from(PyController::new(law)).add_subclass(PyInverseJacobian))
    }
}

/// Craig Fig. 10.13: τ = Jᵀ F with F = Kp δx + Kv δẋ (+ Ĝ); no inverse, so it works at a
/// singular Jacobian.
#[pyclass(extends = PyController, frozen, name = "TransposeJacobianControl", module = "jointspace._core")]
pub struct PyTransposeJacobian;

#[pymethods]
impl PyTransposeJacobian {
    /// Cartesian gains `kp`, `kv` (N/m and N·m/rad; a number or six); `mask`: the task rows;
    /// `gravity`: add Ĝ(q) of `robot`.
    #[new]
    #[pyo3(signature = (robot, kp, kv, *, mask = None, gravity = true))]
    fn new(
        robot: PyRef<'_, PyModel>,
        kp: &Bound<'_, PyAny>,
        kv: &Bound<'_, PyAny>,
        mask: Option<[bool; 6]>,
        gravity: bool,
    ) -> PyResult<PyClassInitializer<Self>> {
        let g = cartesian_gains(kp, kv, mask, DEFAULT_DAMPING)?;
        let law = TransposeJacobian::new(own_model(&robot), g)
            .py()?
            .with_gravity_compensation(gravity);
        Ok(PyClassInitializer::from(PyController::new(law)).add_subclass(PyTransposeJacobian))
    }
}

/// Craig Figs. 10.14–10.15: F = Mₓ(ẍ_d + Kv δẋ + Kp δx) + Vₓ + Gₓ, τ = Jᵀ F; the error of each
/// task row obeys ë + kv ė + kp e = 0 with the exact model.
#[pyclass(extends = PyController, frozen, name = "CartesianComputedTorque", module = "jointspace._core")]
pub struct PyCartesianComputedTorque;

#[pymethods]
impl PyCartesianComputedTorque {
    /// Servo gains `kp`, `kv` per task row (a number or six, per unit mass); `mask`: the task
    /// rows; `damping` λ near a singularity; `null_damping` (1/s) of a redundant arm's
    /// self-motion (default the mean task kv).
    #[new]
    #[pyo3(signature = (robot, kp, kv, *, mask = None, damping = DEFAULT_DAMPING, null_damping = None))]
    fn new(
        robot: PyRef<'_, PyModel>,
        kp: &Bound<'_, PyAny>,
        kv: &Bound<'_, PyAny>,
        mask: Option<[bool; 6]>,
        damping: f64,
        null_damping: Option<f64>,
    ) -> PyResult<PyClassInitializer<Self>> {
        let g = cartesian_gains(kp, kv, mask, damping)?;
        let mut law = CartesianComputedTorque::new(own_model(&robot), g).py()?;
        if let Some(k) = null_damping {
            law = law.with_null_damping(k).py()?;
        }
        Ok(PyClassInitializer::from(PyController::new(law)).add_subclass(PyCartesianComputedTorque))
    }
}

/// A Python object with `torque(t, q, qd, ref) -> tau` as a controller (slow: a Python call
/// per evaluation, with the GIL held for the whole run); one with a true `reads_wrench`
/// attribute gets the sensed wrench too: `torque(t, q, qd, ref, wrench)`.
pub struct PythonController {
    object: Py<PyAny>,
    n: usize,
    reads_wrench: bool,
    /// The exception the object raised, re-raised when the run stops.
    pub raised: Arc<Mutex<Option<PyErr>>>,
}

impl PythonController {
    /// Wraps `object` for an n-joint plant.
    pub fn new(object: &Bound<'_, PyAny>, n: usize) -> PyResult<PythonController> {
        if !object.hasattr("torque")? {
            return Err(pyo3::exceptions::PyTypeError::new_err(format!(
                "a controller must be a jointspace.control controller or have a method torque(t, q, qd, ref) -> tau; got {}",
                object.get_type().name()?
            )));
        }
        let reads_wrench = match object.getattr_opt("reads_wrench")? {
            Some(flag) => flag.is_truthy()?,
            None => false,
        };
        Ok(PythonController {
            object: object.clone().unbind(),
            n,
            reads_wrench,
            raised: Arc::new(Mutex::new(None)),
        })
    }

    fn call(
        &self,
        py: Python<'_>,
        t: f64,
        sensed: &Sensed<'_>,
        r: &Reference,
        tau: &mut [f64],
    ) -> PyResult<()> {
        let reference = PyDict::new(py);
        reference.set_item("q", PyArray1::from_slice(py, r.q.as_slice()))?;
        reference.set_item("qd", PyArray1::from_slice(py, r.qd.as_slice()))?;
        reference.set_item("qdd", PyArray1::from_slice(py, r.qdd.as_slice()))?;
        let pose = numpy::PyArray2::<f64>::zeros(py, [4, 4], false);
        write_pose(&r.pose, unsafe { pose.as_slice_mut()? });
        reference.set_item("pose", pose)?;
        reference.set_item("twist", PyArray1::from_slice(py, r.twist.as_slice()))?;
        reference.set_item(
            "acceleration",
            PyArray1::from_slice(py, r.acceleration.as_slice()),
        )?;
        reference.set_item("wrench", PyArray1::from_slice(py, r.wrench.as_slice()))?;
        reference.set_item("wrench_rate", PyArray1::from_slice(py, r.wrench_rate.as_slice()))?;
        let (q, qd) = (
            PyArray1::from_slice(py, sensed.q),
            PyArray1::from_slice(py, sensed.qd),
        );
        let object = self.object.bind(py);
        let out = match (self.reads_wrench, sensed.wrench) {
            (true, Some(w)) => object.call_method1(
                "torque",
                (t, q, qd, reference, PyArray1::from_slice(py, w.as_slice())),
            )?,
            _ => object.call_method1("torque", (t, q, qd, reference))?,
        };
        let values: Vec<f64> = out.extract().map_err(|_| {
            pyo3::exceptions::PyTypeError::new_err(format!(
                "controller.torque must return {} numbers",
                self.n
            ))
        })?;
        if values.len() != self.n {
            return Err(Error::dimension("controller.torque(...)", values.len(), self.n)).py();
        }
        tau.copy_from_slice(&values);
        Ok(())
    }
}

impl Controller for PythonController {
    fn name(&self) -> &'static str {
        "python"
    }

    fn check(&self, model: &Model) -> jointspace::Result<()> {
        if model.dof() != self.n {
            return Err(Error::dimension("controller joints", self.n, model.dof()));
        }
        Ok(())
    }

    fn torque(
        &mut self,
        t: f64,
        sensed: &Sensed<'_>,
        reference: &Reference,
        _z: &[f64],
        tau: &mut [f64],
        _zdot: &mut [f64],
    ) -> jointspace::Result<()> {
        Python::attach(|py| self.call(py, t, sensed, reference, tau)).map_err(|error| {
            let message = format!("the Python controller raised {error}");
            if let Ok(mut slot) = self.raised.lock() {
                slot.get_or_insert(error);
            }
            Error::invalid_argument("controller", message)
        })
    }

    fn reads_wrench(&self) -> bool {
        self.reads_wrench
    }

    fn boxed_clone(&self) -> Box<dyn Controller> {
        Box::new(PythonController {
            object: Python::attach(|py| self.object.clone_ref(py)),
            n: self.n,
            reads_wrench: self.reads_wrench,
            raised: Arc::clone(&self.raised),
        })
    }
}

/// Registers the controller classes.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyController>()?;
    m.add_class::<PyPd>()?;
    m.add_class::<PyPid>()?;
    m.add_class::<PyPdGravity>()?;
    m.add_class::<PyComputedTorque>()?;
    m.add_class::<PyInverseJacobian>()?;
    m.add_class::<PyTransposeJacobian>()?;
    m.add_class::<PyCartesianComputedTorque>()?;
    Ok(())
}
