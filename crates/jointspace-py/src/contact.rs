//! The environment for Python: contact surfaces (`Plane`) and the tool's `WrenchSensor`.

use jointspace::drives::WrenchSensor;
use jointspace::sim::Plane;
use nalgebra::{Vector3, Vector6};
use pyo3::prelude::*;

use crate::convert::IntoPy;

/// A plane the arm presses on (Craig §11.2: the environment is a spring k_e): unilateral
/// spring-damper along the normal, viscous and Coulomb friction along the surface.
#[pyclass(frozen, name = "Plane", module = "jointspace._core")]
pub struct PyPlane {
    pub plane: Plane,
}

#[pymethods]
impl PyPlane {
    /// `point` (3,) m on the plane, `normal` (3,) out of the solid (normalised), `stiffness`
    /// k_e N/m, `damping` b_e N·s/m, `friction` the Coulomb coefficient μ, `viscous` b_t N·s/m.
    #[new]
    #[pyo3(signature = (point, normal, stiffness, damping = 0.0, friction = 0.0, viscous = 0.0))]
    fn new(
        point: [f64; 3],
        normal: [f64; 3],
        stiffness: f64,
        damping: f64,
        friction: f64,
        viscous: f64,
    ) -> PyResult<Self> {
        let plane = Plane::new(Vector3::from(point), Vector3::from(normal), stiffness, damping)
            .and_then(|p| p.with_friction(friction, viscous))
            .py()?;
        Ok(PyPlane { plane })
    }

    #[getter]
    fn point(&self) -> [f64; 3] {
        self.plane.point.into()
    }
    #[getter]
    fn normal(&self) -> [f64; 3] {
        self.plane.normal.into()
    }
    #[getter]
    fn stiffness(&self) -> f64 {
        self.plane.stiffness
    }
    #[getter]
    fn damping(&self) -> f64 {
        self.plane.damping
    }
    #[getter]
    fn friction(&self) -> f64 {
        self.plane.friction
    }
    #[getter]
    fn viscous(&self) -> f64 {
        self.plane.viscous
    }

    fn __repr__(&self) -> String {
        let p = &self.plane;
        format!(
            "Plane(point={:?}, normal={:?}, stiffness={}, damping={}, friction={}, viscous={})",
            p.point.as_slice(),
            p.normal.as_slice(),
            p.stiffness,
            p.damping,
            p.friction,
            p.viscous
        )
    }
}

/// A six-axis force/torque sensor at the tool: Gaussian noise and a first-order low-pass filter,
/// sampled at the controller's rate.
#[pyclass(frozen, name = "WrenchSensor", module = "jointspace._core")]
pub struct PyWrenchSensor {
    pub sensor: WrenchSensor,
}

#[pymethods]
impl PyWrenchSensor {
    /// `noise`: standard deviation, one number for every component or six for [f; n], N and
    /// N·m; `cutoff_hz`: the filter's cutoff (None: unfiltered).
    #[new]
    #[pyo3(signature = (noise = None, cutoff_hz = None))]
    fn new(noise: Option<&Bound<'_, PyAny>>, cutoff_hz: Option<f64>) -> PyResult<Self> {
        let noise = match noise {
            None => Vector6::zeros(),
            Some(value) => match value.extract::<f64>() {
                Ok(sigma) => Vector6::repeat(sigma),
                Err(_) => Vector6::from(value.extract::<[f64; 6]>().map_err(|_| {
                    pyo3::exceptions::PyTypeError::new_err(
                        "noise must be one standard deviation or six (for [fx, fy, fz, nx, ny, nz])",
                    )
                })?),
            },
        };
        let sensor = WrenchSensor::new(noise, cutoff_hz).py()?;
        Ok(PyWrenchSensor { sensor })
    }

    #[getter]
    fn noise(&self) -> [f64; 6] {
        self.sensor.noise.into()
    }
    #[getter]
    fn cutoff_hz(&self) -> Option<f64> {
        self.sensor.cutoff_hz
    }

    fn __repr__(&self) -> String {
        let cutoff = self
            .sensor
            .cutoff_hz
            .map_or_else(|| "None".to_owned(), |fc| fc.to_string());
        format!(
            "WrenchSensor(noise={:?}, cutoff_hz={cutoff})",
            self.sensor.noise.as_slice()
        )
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyPlane>()?;
    m.add_class::<PyWrenchSensor>()?;
    Ok(())
}
