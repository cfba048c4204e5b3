//! Drives and sensors for Python: `DCMotor`, `Gear`, and the sensors `Encoder`,
//! `Potentiometer`, `Tachometer` (subclasses of `Sensor`); a robot with drives attached.

use jointspace::drives::{EncoderSide, Gear, Sensor};
use jointspace::model::DcMotor;
use nalgebra::{Matrix3, Vector3};
use pyo3::PyClassInitializer;
use pyo3::prelude::*;

use crate::convert::IntoPy;
use crate::model::PyModel;

/// A DC torque motor (Craig §9.9): L di/dt + r i = v − k_e θ̇_m, τ_m = k_m i, with a current
/// loop that sets v so that the wanted current flows, and voltage and current limits.
#[pyclass(frozen, name = "DCMotor", module = "jointspace._core")]
pub struct PyDcMotor {
    pub motor: DcMotor,
}

#[pymethods]
impl PyDcMotor {
    /// `km` N·m/A, `ke` V·s/rad, `ra` Ω, `la` H, `rotor_inertia` kg·m² and `rotor_damping`
    /// N·m·s/rad (motor side), `v_max` V, `i_max` A, `current_loop_bandwidth` rad/s.
    #[new]
    #[pyo3(signature = (km, ke, ra, la = 0.0, rotor_inertia = 0.0, rotor_damping = 0.0,
        v_max = f64::INFINITY, i_max = f64::INFINITY, current_loop_bandwidth = 2000.0))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        km: f64,
        ke: f64,
        ra: f64,
        la: f64,
        rotor_inertia: f64,
        rotor_damping: f64,
        v_max: f64,
        i_max: f64,
        current_loop_bandwidth: f64,
    ) -> PyResult<Self> {
        let motor = DcMotor {
            km,
            ke,
            ra,
            la,
            rotor_inertia,
            rotor_damping,
            v_max,
            i_max,
            current_loop_bandwidth,
        };
        motor.check("motor").py()?;
        Ok(PyDcMotor { motor })
    }

    #[getter]
    fn km(&self) -> f64 {
        self.motor.km
    }
    #[getter]
    fn ke(&self) -> f64 {
        self.motor.ke
    }
    #[getter]
    fn ra(&self) -> f64 {
        self.motor.ra
    }
    #[getter]
    fn la(&self) -> f64 {
        self.motor.la
    }
    #[getter]
    fn rotor_inertia(&self) -> f64 {
        self.motor.rotor_inertia
    }
    #[getter]
    fn rotor_damping(&self) -> f64 {
        self.motor.rotor_damping
    }
    #[getter]
    fn v_max(&self) -> f64 {
        self.motor.v_max
    }
    #[getter]
    fn i_max(&self) -> f64 {
        self.motor.i_max
    }
    #[getter]
    fn current_loop_bandwidth(&self) -> f64 {
        self.motor.current_loop_bandwidth
    }

    /// No-load speed v / k_e at voltage `v`, rad/s (motor side).
    fn no_load_speed(&self, v: f64) -> f64 {
        self.motor.no_load_speed(v)
    }

    /// Stall torque k_m v / r_a at voltage `v`, N·m (motor side).
    fn stall_torque(&self, v: f64) -> f64 {
        self.motor.stall_torque(v)
    }

    fn __repr__(&self) -> String {
        let m = &self.motor;
        format!(
            "DCMotor(km={}, ke={}, ra={}, la={}, rotor_inertia={}, rotor_damping={}, v_max={}, i_max={})",
            m.km, m.ke, m.ra, m.la, m.rotor_inertia, m.rotor_damping, m.v_max, m.i_max
        )
    }
}

/// A gear of ratio η between motor and joint: τ = η τ_m, θ̇ = θ̇_m / η (Craig §9.9).
#[pyclass(frozen, name = "Gear", module = "jointspace._core")]
pub struct PyGear {
    pub gear: Gear,
}

#[pymethods]
impl PyGear {
    /// A gear of ratio `ratio` (motor turns per joint turn; its sign is the motor's direction).
    #[new]
    fn new(ratio: f64) -> PyResult<Self> {
        Ok(PyGear {
            gear: Gear::new(ratio).py()?,
        })
    }

    #[getter]
    fn ratio(&self) -> f64 {
        self.gear.ratio
    }

    /// I + η² I_m: the inertia seen at the joint (kg·m²).
    fn effective_inertia(&self, load_inertia: f64, rotor_inertia: f64) -> f64 {
        self.gear.effective_inertia(load_inertia, rotor_inertia)
    }

    /// b + η² b_m: the damping seen at the joint (N·m·s/rad).
    fn effective_damping(&self, load_damping: f64, rotor_damping: f64) -> f64 {
        self.gear.effective_damping(load_damping, rotor_damping)
    }

    /// I_m + I / η²: the inertia seen at the motor (kg·m²).
    fn motor_side_inertia(&self, load_inertia: f64, rotor_inertia: f64) -> f64 {
        self.gear.motor_side_inertia(load_inertia, rotor_inertia)
    }

    /// b_m + b / η²: the damping seen at the motor (N·m·s/rad).
    fn motor_side_damping(&self, load_damping: f64, rotor_damping: f64) -> f64 {
        self.gear.motor_side_damping(load_damping, rotor_damping)
    }

    fn __repr__(&self) -> String {
        format!("Gear(ratio={})", self.gear.ratio)
    }
}

/// A joint sensor, sampled at the controller's rate and held: the base class of `Encoder`,
/// `Potentiometer` and `Tachometer`.
#[pyclass(subclass, frozen, name = "Sensor", module = "jointspace._core")]
pub struct PySensor {
    pub sensor: Sensor,
}

impl PySensor {
    fn checked(sensor: Sensor) -> PyResult<PySensor> {
        sensor.check("sensor").py()?;
        Ok(PySensor { sensor })
    }
}

#[pymethods]
impl PySensor {
    fn __repr__(&self) -> String {
        match self.sensor {
            Sensor::Encoder { counts_per_rev, side } => {
                let side = if side == EncoderSide::Motor {
                    "motor"
                } else {
                    "joint"
                };
                format!("Encoder(counts_per_rev={counts_per_rev}, side={side:?})")
            }
            Sensor::Potentiometer {
                range,
                volts,
                adc_bits,
                noise,
            } => format!("Potentiometer(range={range:?}, volts={volts}, adc_bits={adc_bits}, noise={noise})"),
            Sensor::Tachometer { noise } => format!("Tachometer(noise={noise})"),
        }
    }
}

/// An incremental encoder: the shaft angle to the nearest of `counts_per_rev` counts per turn,
/// on the motor shaft (through the gear: η times finer at the joint) or on the joint.
#[pyclass(extends = PySensor, frozen, name = "Encoder", module = "jointspace._core")]
pub struct PyEncoder;

#[pymethods]
impl PyEncoder {
    #[new]
    #[pyo3(signature = (counts_per_rev, side = "motor"))]
    fn new(counts_per_rev: u32, side: &str) -> PyResult<PyClassInitializer<Self>> {
        let side = match side {
            "motor" => EncoderSide::Motor,
            "joint" => EncoderSide::Joint,
            other => {
                return Err(jointspace::Error::unknown_name(
                    "encoder side",
                    other,
                    ["motor", "joint"],
                ))
                .py();
            }
        };
        Ok(
            PyClassInitializer::from(PySensor::checked(Sensor::Encoder { counts_per_rev, side })?)
                .add_subclass(PyEncoder),
        )
    }
}

/// A potentiometer read by an ADC: the joint interval `range` (rad or m) spans 0..`volts`,
/// with `adc_bits` of resolution and Gaussian voltage noise of σ `noise` (V).
#[pyclass(extends = PySensor, frozen, name = "Potentiometer", module = "jointspace._core")]
pub struct PyPotentiometer;

#[pymethods]
impl PyPotentiometer {
    #[new]
    #[pyo3(signature = (range, volts = 5.0, adc_bits = 12, noise = 0.0))]
    fn new(range: (f64, f64), volts: f64, adc_bits: u32, noise: f64) -> PyResult<PyClassInitializer<Self>> {
        let sensor = Sensor::Potentiometer {
            range,
            volts,
            adc_bits,
            noise,
        };
        Ok(PyClassInitializer::from(PySensor::checked(sensor)?).add_subclass(PyPotentiometer))
    }
}

/// A tachometer: q̇ with Gaussian noise of σ `noise` (rad/s or m/s); q is then read exactly.
#[pyclass(extends = PySensor, frozen, name = "Tachometer", module = "jointspace._core")]
pub struct PyTachometer;

#[pymethods]
impl PyTachometer {
    #[new]
    #[pyo3(signature = (noise = 0.0))]
    fn new(noise: f64) -> PyResult<PyClassInitializer<Self>> {
        Ok(
            PyClassInitializer::from(PySensor::checked(Sensor::Tachometer { noise })?)
                .add_subclass(PyTachometer),
        )
    }
}

#[pymethods]
impl PyModel {
    /// A copy of the model with a DC motor and a gear ratio per joint: the dynamics' rotor
    /// inertia (η² I_m), motor damping and the simulator's motors are then the drives' own.
    fn _with_drives(&self, drives: Vec<(PyRef<'_, PyDcMotor>, f64)>) -> PyResult<PyModel> {
        let pairs: Vec<(DcMotor, f64)> = drives.iter().map(|(m, ratio)| (m.motor, *ratio)).collect();
        Ok(PyModel::wrap((*self.model).clone().with_drives(&pairs).py()?))
    }

    /// A copy with a rigid payload on the tool: `mass` kg, `com` (3,) in tool axes about the
    /// tool origin (m), `inertia` 3×3 about the payload's centre of mass in tool axes (kg·m²).
    fn _with_payload(&self, mass: f64, com: [f64; 3], inertia: [[f64; 3]; 3]) -> PyResult<PyModel> {
        let inertia = Matrix3::from_fn(|r, c| inertia[r][c]);
        let model = (*self.model)
            .clone()
            .with_payload(mass, Vector3::from(com), inertia)
            .py()?;
        Ok(PyModel::wrap(model))
    }

    /// A copy with every link's mass (and inertia) scaled by `factors` (one or one per link).
    fn _with_scaled_masses(&self, factors: Vec<f64>) -> PyResult<PyModel> {
        Ok(PyModel::wrap(
            (*self.model).clone().with_scaled_masses(&factors).py()?,
        ))
    }
}

/// Registers the drive and sensor classes.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyDcMotor>()?;
    m.add_class::<PyGear>()?;
    m.add_class::<PySensor>()?;
    m.add_class::<PyEncoder>()?;
    m.add_class::<PyPotentiometer>()?;
    m.add_class::<PyTachometer>()?;
    Ok(())
}
