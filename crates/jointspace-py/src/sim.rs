//! Closed-loop simulation for Python: one run (`simulate`) or many in parallel
//! (`simulate_batch`), each returning its log as a dict of numpy arrays.

use std::sync::Arc;

use jointspace::control::Controller;
use jointspace::ik::IkOptions;
use jointspace::sim::{
    self, ContactPoint, Disturbance, DisturbanceKind, Integrator, ReferenceSource, SimCase, SimLog,
    SimOptions, WrenchProfile,
};
use jointspace::{Error, Model};
use nalgebra::{DVector, Vector6};
use numpy::{PyArray1, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::contact::{PyPlane, PyWrenchSensor};
use crate::control::{PyController, PythonController};
use crate::convert::{IntoPy, to_py_err_in};
use crate::drives::PySensor;
use crate::model::PyModel;
use crate::trajectory::{PyCartesianPath, PyJointTrajectory};

/// The reference a Python object is: a joint trajectory, a Cartesian path or a setpoint (n,).
fn reference(obj: &Bound<'_, PyAny>) -> PyResult<ReferenceSource> {
    if let Ok(t) = obj.cast::<PyJointTrajectory>() {
        return Ok(ReferenceSource::Joint(t.get().inner.clone()));
    }
    if let Ok(p) = obj.cast::<PyCartesianPath>() {
        return Ok(ReferenceSource::Cartesian(p.get().inner.clone()));
    }
    let q: Vec<f64> = obj.extract().map_err(|_| {
        pyo3::exceptions::PyTypeError::new_err(
            "reference must be a joint trajectory, a Cartesian path or a setpoint q (n numbers)",
        )
    })?;
    Ok(ReferenceSource::Setpoint(DVector::from_vec(q)))
}

/// A disturbance from its Python spec `(kind, values, timing, start)`.
fn disturbance(spec: (String, Vec<f64>, String, f64)) -> PyResult<Disturbance> {
    let (kind, values, timing, start) = spec;
    let timing = match timing.as_str() {
        "constant" => DisturbanceKind::Constant,
        "step" => DisturbanceKind::Step { start },
        "noise" => DisturbanceKind::Noise,
        other => {
            return Err(Error::unknown_name(
                "disturbance timing",
                other,
                ["constant", "step", "noise"],
            ))
            .py();
        }
    };
    match kind.as_str() {
        "torque" => Ok(Disturbance::JointTorque {
            value: DVector::from_vec(values),
            kind: timing,
        }),
        "wrench" if values.len() == 6 => Ok(Disturbance::ToolWrench {
            value: Vector6::from_column_slice(&values),
            kind: timing,
        }),
        "wrench" => Err(Error::dimension("wrench disturbance", values.len(), 6)).py(),
        other => Err(Error::unknown_name("disturbance", other, ["torque", "wrench"])).py(),
    }
}

/// A contact point by name: `"tool"` or a named frame of `model`.
fn contact_point(model: &Model, name: &str) -> PyResult<ContactPoint> {
    if name == "tool" {
        return Ok(ContactPoint::Tool);
    }
    model.frame(name).py()?;
    let k = model
        .frames()
        .iter()
        .position(|f| f.name == name)
        .unwrap_or_default();
    Ok(ContactPoint::Frame(k))
}

/// The commanded wrench from its Python spec: `(times, wrenches)` knots.
fn wrench_profile(spec: Option<(Vec<f64>, Vec<[f64; 6]>)>) -> PyResult<WrenchProfile> {
    match spec {
        None => Ok(WrenchProfile::default()),
        Some((times, wrenches)) => {
            WrenchProfile::piecewise_linear(times, wrenches.into_iter().map(Vector6::from).collect()).py()
        }
    }
}

/// The run options for `model` from the dict `jointspace.sim` builds.
fn options(
    model: &Model,
    d: &Bound<'_, PyDict>,
    q0: Option<Vec<f64>>,
    qd0: Option<Vec<f64>>,
) -> PyResult<SimOptions> {
    let get = |key: &str| -> PyResult<Bound<'_, PyAny>> {
        d.get_item(key)?
            .ok_or_else(|| pyo3::exceptions::PyKeyError::new_err(key.to_owned()))
    };
    let integrator = match get("integrator")?.extract::<String>()?.as_str() {
        "rk4" => Integrator::Rk4,
        "semi-implicit-euler" => Integrator::SemiImplicitEuler,
        other => {
            return Err(Error::unknown_name(
                "integrator",
                other,
                ["rk4", "semi-implicit-euler"],
            ))
            .py();
        }
    };
    let sensors = get("sensors")?
        .cast::<PyList>()?
        .iter()
        .map(|s| {
            if s.is_none() {
                Ok(None)
            } else {
                let sensor = s.cast::<PySensor>().map_err(|_| {
                    pyo3::exceptions::PyTypeError::new_err(
                        "each sensor must be an Encoder, a Potentiometer, a Tachometer or None",
                    )
                })?;
                Ok(Some(sensor.get().sensor))
            }
        })
        .collect::<PyResult<Vec<_>>>()?;
    let disturbances = get("disturbances")?
        .extract::<Vec<(String, Vec<f64>, String, f64)>>()?
        .into_iter()
        .map(disturbance)
        .collect::<PyResult<Vec<_>>>()?;
    let defaults = SimOptions::default();
    Ok(SimOptions {
        tf: get("tf")?.extract()?,
        dt: get("dt")?.extract()?,
        control_dt: get("control_dt")?.extract()?,
        integrator,
        q0: q0.map(DVector::from_vec),
        qd0: qd0.map(DVector::from_vec),
        sensors,
        sensor_delay: get("sensor_delay")?.extract()?,
        disturbances,
        limit_torque: get("limit_torque")?.extract()?,
        limit_velocity: get("limit_velocity")?.extract()?,
        log_every: get("log_every")?.extract()?,
        seed: get("seed")?.extract()?,
        ik: IkOptions {
            mask: get("mask")?
                .extract::<Option<[bool; 6]>>()?
                .unwrap_or(defaults.ik.mask),
            ..defaults.ik
        },
        surfaces: get("surfaces")?
            .extract::<Vec<PyRef<'_, PyPlane>>>()?
            .iter()
            .map(|p| p.plane)
            .collect(),
        contact_points: get("contact_points")?
            .extract::<Vec<String>>()?
            .iter()
            .map(|name| contact_point(model, name))
            .collect::<PyResult<_>>()?,
        wrench_sensor: get("wrench_sensor")?
            .extract::<Option<PyRef<'_, PyWrenchSensor>>>()?
            .map(|s| s.sensor),
        wrench_reference: wrench_profile(get("wrench_reference")?.extract()?)?,
    })
}

/// A log as a dict of arrays: `t` (K,), per-joint arrays (K, n), `pose` (K, 16), `energy`
/// (K,), `notes` (list of str).
fn log_dict<'py>(py: Python<'py>, log: SimLog) -> PyResult<Bound<'py, PyDict>> {
    let k = log.t.len();
    let n = log.dof;
    let d = PyDict::new(py);
    let rows = |values: Vec<f64>, width: usize| PyArray1::from_vec(py, values).reshape([k, width]);
    d.set_item("t", PyArray1::from_vec(py, log.t))?;
    d.set_item("energy", PyArray1::from_vec(py, log.energy))?;
    d.set_item("pose", rows(log.pose, 16)?)?;
    for (name, values) in [
        ("q", log.q),
        ("qd", log.qd),
        ("qdd", log.qdd),
        ("tau", log.tau),
        ("tau_command", log.tau_command),
        ("current", log.current),
        ("voltage", log.voltage),
        ("q_ref", log.q_ref),
        ("qd_ref", log.qd_ref),
        ("qdd_ref", log.qdd_ref),
        ("error", log.error),
    ] {
        d.set_item(name, rows(values, n)?)?;
    }
    d.set_item("z", rows(log.z, log.state_len)?)?;
    d.set_item("contact_force", rows(log.contact_force, 3 * log.points)?)?;
    d.set_item("in_contact", rows(log.in_contact, log.points)?)?;
    d.set_item("wrench", rows(log.wrench, 6)?)?;
    d.set_item("wrench_ref", rows(log.wrench_ref, 6)?)?;
    d.set_item("notes", log.notes)?;
    Ok(d)
}

/// The law of a Python controller object: a copy of a built-in one, or a Python object
/// wrapped (then `python` is set: the run must hold the GIL).
fn law(obj: &Bound<'_, PyAny>, n: usize) -> PyResult<(Box<dyn Controller>, Option<PythonController>)> {
    if let Ok(c) = obj.cast::<PyController>() {
        return Ok((c.get().law(), None));
    }
    let wrapped = PythonController::new(obj, n)?;
    Ok((wrapped.boxed_clone(), Some(wrapped)))
}

/// One closed-loop run of `model` under `controller` following `reference`; see
/// `jointspace.sim.simulate`.
#[pyfunction]
#[pyo3(signature = (model, controller, reference, q0, qd0, options))]
pub fn simulate<'py>(
    py: Python<'py>,
    model: PyRef<'py, PyModel>,
    controller: &Bound<'py, PyAny>,
    reference: &Bound<'py, PyAny>,
    q0: Option<Vec<f64>>,
    qd0: Option<Vec<f64>>,
    options: &Bound<'py, PyDict>,
) -> PyResult<Bound<'py, PyDict>> {
    let plant = Arc::clone(&model.model);
    let (mut law, python) = law(controller, plant.dof())?;
    let source = self::reference(reference)?;
    let opts = self::options(&plant, options, q0, qd0)?;
    let result = match &python {
        Some(_) => sim::simulate(&plant, law.as_mut(), &source, &opts),
        None => py.detach(|| sim::simulate(&plant, law.as_mut(), &source, &opts)),
    };
    if let Some(raised) = python.and_then(|p| p.raised.lock().ok().and_then(|mut r| r.take())) {
        return Err(raised);
    }
    log_dict(py, result.py()?)
}

/// One case of a batch from Python: (model, controller, reference, q0, qd0).
type Case<'py> = (
    PyRef<'py, PyModel>,
    Bound<'py, PyAny>,
    Bound<'py, PyAny>,
    Option<Vec<f64>>,
    Option<Vec<f64>>,
);

/// Many runs in parallel (GIL released): `cases` is a list of (model, controller,
/// reference, q0, qd0) sharing `options`. Built-in controllers only.
#[pyfunction]
pub fn simulate_batch<'py>(
    py: Python<'py>,
    cases: Vec<Case<'py>>,
    options: &Bound<'py, PyDict>,
) -> PyResult<Vec<Bound<'py, PyDict>>> {
    let mut batch = Vec::with_capacity(cases.len());
    for (k, (model, controller, reference, q0, qd0)) in cases.into_iter().enumerate() {
        let controller = controller.cast::<PyController>().map_err(|_| {
            pyo3::exceptions::PyTypeError::new_err(format!(
                "case {k}: simulate_batch runs built-in controllers only (jointspace.control); \
                 run a Python controller with simulate"
            ))
        })?;
        batch.push(SimCase {
            plant: Arc::clone(&model.model),
            controller: controller.get().law(),
            reference: self::reference(&reference)?,
            options: self::options(&model.model, options, q0, qd0)?,
        });
    }
    let results = py.detach(|| sim::simulate_batch(batch));
    results
        .into_iter()
        .enumerate()
        .map(|(k, result)| log_dict(py, result.map_err(|e| to_py_err_in(e, &format!("case {k}")))?))
        .collect()
}
