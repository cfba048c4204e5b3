//! Conversions between Python objects and core types, and core errors to Python exceptions.

use jointspace::Error;
use numpy::ndarray::IxDyn;
use numpy::{Element, PyArrayDyn, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyModule, PyType};

/// The class in `jointspace.exceptions` that each core [`Error`] variant raises.
///
/// The map goes by variant, never by message text; `JointspaceError` is the root, every class
/// a `ValueError` (see `python/jointspace/exceptions.py`).
fn exception_name(error: &Error) -> &'static str {
    match error {
        Error::Dimension { .. } => "ShapeError",
        Error::NonFinite { .. } => "NonFiniteError",
        Error::OutOfRange { .. } => "OutOfRangeError",
        Error::UnknownName { .. } => "UnknownNameError",
        Error::InvalidModel { .. } => "ModelError",
        Error::NotARotation { .. } => "NotARotationError",
        Error::Urdf { .. } => "UrdfError",
        Error::Singular { .. } => "SingularError",
        Error::InvalidArgument { .. } => "JointspaceError",
        // `Error` is `#[non_exhaustive]`: a variant added to the core raises the root class
        // until it gets its own line here.
        _ => "JointspaceError",
    }
}

/// A core [`Error`] as the matching `jointspace.exceptions` exception.
pub fn to_py_err(error: Error) -> PyErr {
    exception(exception_name(&error), error.to_string())
}

/// A core [`Error`] as its exception, the message prefixed by `context` (e.g. "case 3").
pub fn to_py_err_in(error: Error, context: &str) -> PyErr {
    exception(exception_name(&error), format!("{context}: {error}"))
}

/// The module `jointspace.exceptions`, imported once.
static EXCEPTIONS: PyOnceLock<Py<PyModule>> = PyOnceLock::new();

/// The `jointspace.exceptions` exception `class` (e.g. `"ShapeError"`) with `message`.
pub fn exception(class: &str, message: String) -> PyErr {
    Python::attach(|py| {
        let module = EXCEPTIONS.get_or_try_init(py, || py.import("jointspace.exceptions").map(Bound::unbind));
        let class = module.and_then(|m| m.bind(py).getattr(class));
        match class.and_then(|c| c.cast_into::<PyType>().map_err(PyErr::from)) {
            Ok(class) => PyErr::from_type(class, message),
            Err(import_error) => import_error,
        }
    })
}

/// `Result<T, Error>` → `PyResult<T>`.
pub trait IntoPy<T> {
    /// Maps the error to its Python exception.
    fn py(self) -> PyResult<T>;
}

impl<T> IntoPy<T> for Result<T, Error> {
    fn py(self) -> PyResult<T> {
        self.map_err(to_py_err)
    }
}

static NUMPY_ASCONTIGUOUS: PyOnceLock<Py<PyAny>> = PyOnceLock::new();

/// `obj` as a C-contiguous float64 array: itself when it already is one, else converted by
/// `numpy.ascontiguousarray(obj, dtype=float64)` (lists, ints, float32, Fortran order, strides).
pub fn f64_array<'py>(obj: &Bound<'py, PyAny>, name: &str) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    if let Ok(array) = obj.cast::<PyArrayDyn<f64>>()
        && array.is_c_contiguous()
    {
        return Ok(array.clone());
    }
    let py = obj.py();
    let convert = NUMPY_ASCONTIGUOUS.get_or_try_init(py, || {
        py.import("numpy")?
            .getattr("ascontiguousarray")
            .map(Bound::unbind)
    })?;
    let converted = convert
        .bind(py)
        .call1((obj, "float64"))
        .map_err(|e| PyTypeError::new_err(format!("{name} must be an array of numbers: {e}")))?;
    converted.cast_into::<PyArrayDyn<f64>>().map_err(PyErr::from)
}

/// A new uninitialised float64 array of shape `batch + tail`, and its data as a mutable slice.
///
/// Every element must be written before the array is returned to Python.
pub fn new_array<'py>(py: Python<'py>, batch: &[usize], tail: &[usize]) -> Bound<'py, PyArrayDyn<f64>> {
    new_array_of(py, batch, tail)
}

/// A new uninitialised array of element type `T` and shape `batch + tail`.
///
/// Every element must be written before the array is returned to Python.
pub fn new_array_of<'py, T: Element>(
    py: Python<'py>,
    batch: &[usize],
    tail: &[usize],
) -> Bound<'py, PyArrayDyn<T>> {
    // The shape on the stack for the usual ≤ 8 dimensions (ndarray keeps ≤ 4 inline).
    let rank = batch.len() + tail.len();
    let mut stack = [0usize; 8];
    let dims = if rank <= stack.len() {
        stack[..batch.len()].copy_from_slice(batch);
        stack[batch.len()..rank].copy_from_slice(tail);
        IxDyn(&stack[..rank])
    } else {
        IxDyn(&[batch, tail].concat())
    };
    // SAFETY: callers fill every element before handing the array out.
    unsafe { PyArrayDyn::<T>::new(py, dims, false) }
}

/// The data of a freshly created array, C order.
// A mutable view from a shared handle is sound here only because the array is new and not yet
// visible to Python; every caller passes an array it just made with `new_array`.
#[allow(clippy::mut_from_ref)]
pub fn slice_mut<'a>(array: &'a Bound<'_, PyArrayDyn<f64>>) -> &'a mut [f64] {
    slice_mut_of(array)
}

/// The data of a freshly created array of element type `T` (see [`slice_mut`]).
#[allow(clippy::mut_from_ref)]
pub fn slice_mut_of<'a, T: Element>(array: &'a Bound<'_, PyArrayDyn<T>>) -> &'a mut [T] {
    // SAFETY: the array was just created by `new_array_of`, is C-contiguous and not shared yet.
    unsafe { array.as_slice_mut().expect("new arrays are contiguous") }
}

/// Writes a pose as a row-major 4×4 homogeneous matrix into `out[..16]`.
#[inline]
pub fn write_pose(pose: &jointspace::spatial::Pose, out: &mut [f64]) {
    let r = pose.rotation.matrix();
    let t = &pose.translation.vector;
    out[..16].copy_from_slice(&[
        r[(0, 0)],
        r[(0, 1)],
        r[(0, 2)],
        t.x,
        r[(1, 0)],
        r[(1, 1)],
        r[(1, 2)],
        t.y,
        r[(2, 0)],
        r[(2, 1)],
        r[(2, 2)],
        t.z,
        0.0,
        0.0,
        0.0,
        1.0,
    ]);
}

/// A pose from a row-major 4×4 matrix argument `name`, checked to 1e-6 (loose enough for
/// float32 input) by [`jointspace::spatial::transform::pose_from_matrix`].
pub fn read_pose(m: &[f64], name: &str) -> Result<jointspace::spatial::Pose, Error> {
    jointspace::error::check_finite(name, &m[..16])?;
    jointspace::spatial::transform::pose_from_matrix(&nalgebra::Matrix4::from_row_slice(&m[..16]), 1e-6)
        .map_err(|e| match e {
            Error::NotARotation { reason } => Error::NotARotation {
                reason: format!("{name}: {reason}"),
            },
            other => Error::invalid_argument(name, other.to_string()),
        })
}
