//! The IK result records `jointspace.IKSolution` and `jointspace.IKSolutions`, made here so that
//! a solve crosses the Python boundary once: q is a plain attribute, the other fields are read
//! from one report array on access.

use jointspace::ik::Reason;
use numpy::{Element, PyArray1, PyArrayDyn, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyString;
use pyo3::IntoPyObjectExt;

/// Values in a report row: success, iterations, restarts, position error, orientation error,
/// reason code, singular.
pub const REPORT_LEN: usize = 7;

/// The reason message of a packed reason code.
fn reason_message(code: f64) -> &'static str {
    Reason::ALL.get(code as usize).map_or("unknown", |r| r.message())
}

/// Solution(s) of an inverse-kinematics problem: scalars for one pose, arrays with the batch
/// shape for a batch of poses (`q`: (n,) or (..., n), rad or m; the best found when
/// unsuccessful).
///
/// `success` is true only when both residuals are under the tolerances *and* q is inside the
/// joint limits. `reason` says why the solve ended ("converged", "closed-form solution,
/// verified by forward kinematics", "target out of reach", ...).
#[pyclass(name = "IKSolution", module = "jointspace", frozen)]
pub struct PyIkSolution {
    /// Joint values (n,) or (..., n), rad or m.
    #[pyo3(get)]
    q: Py<PyArrayDyn<f64>>,
    /// Report rows (REPORT_LEN,) or (..., REPORT_LEN).
    report: Py<PyArrayDyn<f64>>,
}

impl PyIkSolution {
    pub fn new(q: Bound<'_, PyArrayDyn<f64>>, report: Bound<'_, PyArrayDyn<f64>>) -> Self {
        PyIkSolution { q: q.unbind(), report: report.unbind() }
    }

    /// Field `k` of the report: `scalar(v)` for one pose, else an array of `element(v)` with
    /// the batch shape.
    fn field<'py, S, E>(&self, py: Python<'py>, k: usize, scalar: impl Fn(f64) -> S, element: impl Fn(f64) -> E) -> PyResult<Py<PyAny>>
    where
        S: IntoPyObject<'py>,
        E: Element,
    {
        let report = self.report.bind(py);
        // SAFETY: the report was filled by the binding and is never handed out, so nothing
        // else writes it.
        let values = unsafe { report.as_slice()? };
        if report.ndim() == 1 {
            return scalar(values[k]).into_py_any(py);
        }
        let batch = &report.shape()[..report.ndim() - 1];
        let column: Vec<E> = values.chunks_exact(REPORT_LEN).map(|row| element(row[k])).collect();
        Ok(PyArray1::from_vec(py, column).reshape(batch)?.into_any().unbind())
    }

    fn single(&self, py: Python<'_>) -> bool {
        self.q.bind(py).ndim() == 1
    }
}

#[pymethods]
impl PyIkSolution {
    /// Residuals under tolerance and q inside the limits (bool, or a bool array).
    #[getter]
    fn success(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        self.field(py, 0, |v| v > 0.5, |v| v > 0.5)
    }

    /// Iterations over all starts (0 for a closed form).
    #[getter]
    fn iterations(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        self.field(py, 1, |v| v as i64, |v| v as i64)
    }

    /// Random restarts used.
    #[getter]
    fn restarts(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        self.field(py, 2, |v| v as i64, |v| v as i64)
    }

    /// Position residual, m.
    #[getter]
    fn position_error(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        self.field(py, 3, |v| v, |v| v)
    }

    /// Orientation residual (the angle of R_target^T R), rad.
    #[getter]
    fn orientation_error(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        self.field(py, 4, |v| v, |v| v)
    }

    /// Why the solve ended (a string, or an object array of strings for a batch).
    #[getter]
    fn reason(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        self.field(py, 5, reason_message, |v| PyString::new(py, reason_message(v)).into_any().unbind())
    }

    /// A closed-form solution on a singularity (one member of a continuous family).
    #[getter]
    fn singular(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        self.field(py, 6, |v| v > 0.5, |v| v > 0.5)
    }

    fn __len__(&self, py: Python<'_>) -> PyResult<usize> {
        if self.single(py) {
            return Err(pyo3::exceptions::PyTypeError::new_err("a single IK solution has no length"));
        }
        Ok(self.q.bind(py).shape()[0])
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        let report = self.report.bind(py);
        // SAFETY: as in `field`.
        let values = unsafe { report.as_slice()? };
        if !self.single(py) {
            let batch: Vec<String> = report.shape()[..report.ndim() - 1].iter().map(usize::to_string).collect();
            let batch = if batch.len() == 1 { format!("{},", batch[0]) } else { batch.join(", ") };
            let solved = values.chunks_exact(REPORT_LEN).filter(|row| row[0] > 0.5).count();
            let total = values.len() / REPORT_LEN;
            return Ok(format!("IKSolution(batch ({batch}), {solved} of {total} succeeded)"));
        }
        let q = self.q.bind(py);
        // SAFETY: as in `field`; q is never written after the solve.
        let q: Vec<String> = unsafe { q.as_slice()? }.iter().map(|v| format!("{}", (v * 1e6).round() / 1e6)).collect();
        let success = if values[0] > 0.5 { "True" } else { "False" };
        Ok(format!(
            "IKSolution(success={success}, q=[{}], iterations={}, restarts={}, position_error={:.3e}, orientation_error={:.3e}, reason='{}')",
            q.join(", "),
            values[1],
            values[2],
            values[3],
            values[4],
            reason_message(values[5])
        ))
    }
}

/// Every closed-form solution of one pose, inside the joint limits, nearest `q0` first.
///
/// `q`: (k, n); `singular`, `position_error`, `orientation_error`: (k,); `reason`: why there
/// are none when k = 0 (out of reach, or outside the joint limits). Indexing and iteration go
/// over the rows of `q`.
#[pyclass(name = "IKSolutions", module = "jointspace", frozen)]
pub struct PyIkSolutions {
    /// Solutions (k, n), rad or m.
    #[pyo3(get)]
    q: Py<PyArrayDyn<f64>>,
    /// Per solution: [singular, position_error, orientation_error] (k, 3).
    report: Py<PyArrayDyn<f64>>,
    code: usize,
}

impl PyIkSolutions {
    pub fn new(q: Bound<'_, PyArrayDyn<f64>>, report: Bound<'_, PyArrayDyn<f64>>, code: usize) -> Self {
        PyIkSolutions { q: q.unbind(), report: report.unbind(), code }
    }

    /// Column `k` of the per-solution report as a (k,) array of `element(v)`.
    fn column<'py, E: Element>(&self, py: Python<'py>, k: usize, element: impl Fn(f64) -> E) -> PyResult<Bound<'py, PyArray1<E>>> {
        // SAFETY: the report was filled by the binding and is never handed out.
        let values = unsafe { self.report.bind(py).as_slice()? };
        Ok(PyArray1::from_vec(py, values.chunks_exact(3).map(|row| element(row[k])).collect()))
    }
}

#[pymethods]
impl PyIkSolutions {
    /// Per solution: on a singularity (k,).
    #[getter]
    fn singular<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<bool>>> {
        self.column(py, 0, |v| v > 0.5)
    }

    /// Per solution: position residual (k,), m.
    #[getter]
    fn position_error<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        self.column(py, 1, |v| v)
    }

    /// Per solution: orientation residual (k,), rad.
    #[getter]
    fn orientation_error<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        self.column(py, 2, |v| v)
    }

    /// A closed form was found, or why not.
    #[getter]
    fn reason(&self) -> &'static str {
        reason_message(self.code as f64)
    }

    fn __len__(&self, py: Python<'_>) -> usize {
        self.q.bind(py).shape()[0]
    }

    fn __getitem__<'py>(&self, py: Python<'py>, k: Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        self.q.bind(py).as_any().get_item(k)
    }

    fn __iter__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.q.bind(py).as_any().try_iter().map(Bound::into_any)
    }

    fn __repr__(&self, py: Python<'_>) -> String {
        format!("IKSolutions({} solutions, reason='{}')", self.__len__(py), self.reason())
    }
}
