//! A six-axis force/torque sensor at the tool: the true wrench plus Gaussian noise, through a
//! first-order low-pass filter (the analogue anti-alias stage of a real sensor), sampled at the
//! controller's rate.

use std::f64::consts::TAU;

use nalgebra::Vector6;

use super::sensor::Gaussian;
use crate::error::{Error, Result};

/// A wrench sensor: reading y with T_f ẏ = u + noise − y, T_f = 1 / (2π f_c).
///
/// Its input u is the wrench the tool exerts on the environment ([f; n], N and N·m, world
/// axes, moment about the tool origin): the contacts at the tool point and the tool-wrench
/// disturbances, what a sensor between the wrist and the tool carries.
///
/// ```
/// use jointspace::drives::{Gaussian, WrenchSensor};
/// use nalgebra::Vector6;
/// let sensor = WrenchSensor::new(Vector6::zeros(), Some(10.0)).unwrap();
/// let (mut y, mut rng) = (Vector6::zeros(), Gaussian::new(0));
/// let step = Vector6::new(0.0, 0.0, 1.0, 0.0, 0.0, 0.0);
/// let dt = 1e-3;
/// for _ in 0..16 { sensor.sample(&mut y, &step, dt, &mut rng); } // one time constant ≈ 15.9 ms
/// assert!((y.z - (1.0 - (-16.0 * dt * std::f64::consts::TAU * 10.0).exp())).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WrenchSensor {
    /// Noise standard deviation per component, N and N·m (≥ 0).
    pub noise: Vector6<f64>,
    /// Filter cutoff f_c, Hz (> 0); `None`: no filter.
    pub cutoff_hz: Option<f64>,
}

impl WrenchSensor {
    /// A sensor with per-component noise (N, N·m, ≥ 0) and an optional cutoff (Hz, > 0).
    ///
    /// ```
    /// use jointspace::drives::WrenchSensor;
    /// use nalgebra::Vector6;
    /// assert!(WrenchSensor::new(Vector6::repeat(0.1), Some(100.0)).is_ok());
    /// assert!(WrenchSensor::new(Vector6::repeat(-0.1), None).is_err());
    /// ```
    pub fn new(noise: Vector6<f64>, cutoff_hz: Option<f64>) -> Result<WrenchSensor> {
        let sensor = WrenchSensor { noise, cutoff_hz };
        sensor.check()?;
        Ok(sensor)
    }

    /// Checks the noise and cutoff (the fields are public, so the simulator checks again).
    ///
    /// ```
    /// use jointspace::drives::WrenchSensor;
    /// use nalgebra::Vector6;
    /// let sensor = WrenchSensor { noise: Vector6::zeros(), cutoff_hz: Some(f64::NAN) };
    /// assert!(sensor.check().unwrap_err().to_string().contains("cutoff"));
    /// ```
    pub fn check(&self) -> Result<()> {
        if self.noise.iter().any(|s| !(s.is_finite() && *s >= 0.0)) {
            return Err(Error::invalid_argument(
                "wrench_sensor",
                format!(
                    "noise standard deviations {:?} must be finite and ≥ 0 (N, N·m)",
                    self.noise.as_slice()
                ),
            ));
        }
        if let Some(fc) = self.cutoff_hz
            && !(fc.is_finite() && fc > 0.0)
        {
            return Err(Error::invalid_argument(
                "wrench_sensor",
                format!("cutoff {fc} Hz must be finite and > 0 (None for no filter)"),
            ));
        }
        Ok(())
    }

    /// Advances the reading `y` over a sample period `dt` (s) with the true wrench `u`: the
    /// exact discretisation of the filter with its input held over the period,
    /// y ← y + (1 − e^(−2π f_c dt)) (u + noise − y); without a filter, y ← u + noise.
    pub fn sample(&self, y: &mut Vector6<f64>, u: &Vector6<f64>, dt: f64, rng: &mut Gaussian) {
        let gain = match self.cutoff_hz {
            Some(fc) => -(-TAU * fc * dt).exp_m1(),
            None => 1.0,
        };
        let noisy = self.noisy(u, rng);
        *y += gain * (noisy - *y);
    }

    /// The filter's input u + noise for the true wrench `u`: one Gaussian draw per component
    /// scaled by its standard deviation (N, N·m).
    ///
    /// ```
    /// use jointspace::drives::{Gaussian, WrenchSensor};
    /// use nalgebra::Vector6;
    /// let exact = WrenchSensor::new(Vector6::zeros(), None).unwrap();
    /// let u = Vector6::new(1.0, 2.0, 3.0, 0.0, 0.0, 0.0);
    /// assert_eq!(exact.noisy(&u, &mut Gaussian::new(3)), u);
    /// ```
    pub fn noisy(&self, u: &Vector6<f64>, rng: &mut Gaussian) -> Vector6<f64> {
        let mut out = *u;
        for (value, sigma) in out.iter_mut().zip(self.noise.iter()) {
            *value += sigma * rng.sample();
        }
        out
    }

    /// ẏ of the continuous filter at reading `y` and noisy input `u` (per second); without a
    /// filter the reading is the input and has no state.
    ///
    /// ```
    /// use jointspace::drives::WrenchSensor;
    /// use nalgebra::Vector6;
    /// let sensor = WrenchSensor::new(Vector6::zeros(), Some(1.0)).unwrap();
    /// let rate = sensor.rate(&Vector6::zeros(), &Vector6::repeat(1.0)).unwrap();
    /// assert!((rate.x - std::f64::consts::TAU).abs() < 1e-15); // ẏ = 2π f_c (u − y)
    /// ```
    pub fn rate(&self, y: &Vector6<f64>, u: &Vector6<f64>) -> Option<Vector6<f64>> {
        self.cutoff_hz.map(|fc| TAU * fc * (u - y))
    }
}
