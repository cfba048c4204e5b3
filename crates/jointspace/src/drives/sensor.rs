//! The sensors a controller reads the joints through (Craig §9.x: encoders, potentiometers,
//! tachometers), sampled and held by a digital controller.
//!
//! Each [`Sensor`] maps the true joint state to what the controller sees: an encoder or a
//! potentiometer gives q, a tachometer gives q̇. A joint read by a position sensor alone has
//! its velocity estimated by the simulator (the backward difference of the sensed q over
//! the control period for a digital controller, exact for a continuous one).

use std::f64::consts::TAU;

use crate::error::{Error, Result};

/// Which shaft an encoder is mounted on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum EncoderSide {
    /// On the motor shaft, before the gear: its counts are η times finer at the joint.
    #[default]
    Motor,
    /// On the joint itself, after the gear.
    Joint,
}

/// A joint sensor.
///
/// ```
/// use jointspace::drives::{EncoderSide, Gaussian, Sensor};
/// let enc = Sensor::Encoder { counts_per_rev: 1000, side: EncoderSide::Joint };
/// let mut rng = Gaussian::new(0);
/// let q = enc.sense_position(0.0189, 0.0, 1.0, &mut rng).unwrap(); // 3.008 counts
/// assert!((q - 3.0 * std::f64::consts::TAU / 1000.0).abs() < 1e-15); // the nearest count
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Sensor {
    /// An incremental encoder: the shaft angle rounded to the nearest of `counts_per_rev`
    /// counts per turn (for a prismatic joint on its joint side: per 2π m of travel, i.e. a
    /// resolution of 2π / counts_per_rev m). Motor side, the count is of θ_m = η q, so the
    /// joint resolution is 2π / (counts_per_rev |η|). Error at most half a count.
    Encoder {
        /// Counts per shaft turn (> 0).
        counts_per_rev: u32,
        /// Motor or joint shaft.
        side: EncoderSide,
    },
    /// A potentiometer read by an ADC: the joint range [`range.0`, `range.1`] (rad or m) maps
    /// linearly to 0..`volts` (V); Gaussian noise of standard deviation `noise` (V) is added
    /// to the voltage, which is then clamped to [0, volts] and quantised to `adc_bits` bits
    /// (step volts / (2^bits − 1)), and mapped back to an angle.
    Potentiometer {
        /// The joint interval (rad or m) the wiper spans, lower < upper.
        range: (f64, f64),
        /// Full-scale voltage, V (> 0).
        volts: f64,
        /// ADC resolution, bits (1..=52).
        adc_bits: u32,
        /// Voltage noise standard deviation, V (≥ 0).
        noise: f64,
    },
    /// A tachometer: q̇ plus Gaussian noise of standard deviation `noise` (rad/s or m/s). The
    /// joint's q is then read exactly.
    Tachometer {
        /// Standard deviation, rad/s or m/s (≥ 0).
        noise: f64,
    },
}

impl Sensor {
    /// Checks the sensor's parameters; `label` names its joint in the error.
    pub fn check(&self, label: &str) -> Result<()> {
        let bad = |reason: String| Err(Error::invalid_argument("sensors", format!("{label}: {reason}")));
        match *self {
            Sensor::Encoder {
                counts_per_rev: 0, ..
            } => bad("an encoder needs counts_per_rev > 0".into()),
            Sensor::Potentiometer {
                range,
                volts,
                adc_bits,
                noise,
            } => {
                if !(range.0.is_finite() && range.1.is_finite() && range.0 < range.1) {
                    return bad(format!(
                        "potentiometer range ({}, {}) must be finite with lower < upper",
                        range.0, range.1
                    ));
                }
                if !(volts.is_finite() && volts > 0.0) {
                    return bad(format!("potentiometer volts {volts} must be finite and > 0"));
                }
                if !(1..=52).contains(&adc_bits) {
                    return bad(format!("potentiometer adc_bits {adc_bits} must be 1 to 52"));
                }
                if !(noise.is_finite() && noise >= 0.0) {
                    return bad(format!("potentiometer noise {noise} must be finite and ≥ 0"));
                }
                Ok(())
            }
            Sensor::Tachometer { noise } if !(noise.is_finite() && noise >= 0.0) => {
                bad(format!("tachometer noise {noise} must be finite and ≥ 0"))
            }
            _ => Ok(()),
        }
    }

    /// The joint position (rad or m) the sensor reports for the true `q` and `qd` of a joint
    /// geared by `gear_ratio` (η; used by a motor-side encoder), or `None` if it does not
    /// measure position (a tachometer). Noise draws from `rng`.
    pub fn sense_position(&self, q: f64, _qd: f64, gear_ratio: f64, rng: &mut Gaussian) -> Option<f64> {
        match *self {
            Sensor::Encoder { counts_per_rev, side } => {
                let count = TAU / f64::from(counts_per_rev);
                let eta = match side {
                    EncoderSide::Motor => gear_ratio,
                    EncoderSide::Joint => 1.0,
                };
                Some((eta * q / count).round() * count / eta) // θ_m = η q, rounded to a count
            }
            Sensor::Potentiometer {
                range: (lo, hi),
                volts,
                adc_bits,
                noise,
            } => {
                let v = (q - lo) / (hi - lo) * volts + noise * rng.sample();
                let levels = ((1u64 << adc_bits) - 1) as f64;
                let lsb = volts / levels;
                let code = (v.clamp(0.0, volts) / lsb).round();
                Some(lo + code * lsb / volts * (hi - lo))
            }
            Sensor::Tachometer { .. } => None,
        }
    }

    /// The joint velocity the sensor reports for the true `qd`, or `None` if it measures no
    /// velocity (an encoder or a potentiometer).
    pub fn sense_velocity(&self, qd: f64, rng: &mut Gaussian) -> Option<f64> {
        match *self {
            Sensor::Tachometer { noise } => Some(qd + noise * rng.sample()),
            _ => None,
        }
    }

    /// Whether the sensor gives q̇ (a tachometer).
    pub fn measures_velocity(&self) -> bool {
        matches!(self, Sensor::Tachometer { .. })
    }
}

/// A seeded source of standard normal samples: SplitMix64 (Steele, Lea and Flood 2014) for
/// uniform 64-bit words and the Box–Muller transform for the normal deviates. Small, fast,
/// reproducible across platforms (the same seed gives the same sequence); not for
/// cryptography.
///
/// ```
/// let mut g = jointspace::drives::Gaussian::new(42);
/// let n = 20_000;
/// let xs: Vec<f64> = (0..n).map(|_| g.sample()).collect();
/// let mean = xs.iter().sum::<f64>() / n as f64;
/// let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
/// assert!(mean.abs() < 0.03 && (var - 1.0).abs() < 0.05);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Gaussian {
    state: u64,
    spare: Option<f64>,
}

impl Gaussian {
    /// The generator for `seed`.
    pub fn new(seed: u64) -> Gaussian {
        Gaussian {
            state: seed,
            spare: None,
        }
    }

    /// The next 64-bit word (SplitMix64).
    fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in (0, 1].
    fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) + 1) as f64 / (1u64 << 53) as f64
    }

    /// One standard normal sample (mean 0, variance 1).
    pub fn sample(&mut self) -> f64 {
        if let Some(z) = self.spare.take() {
            return z;
        }
        // Box–Muller: r = √(−2 ln u₁), θ = 2π u₂ give two independent deviates.
        let (u1, u2) = (self.uniform(), self.uniform());
        let r = (-2.0 * u1.ln()).sqrt();
        let (s, c) = (TAU * u2).sin_cos();
        self.spare = Some(r * s);
        r * c
    }
}

/// A sample-and-hold with an optional delay of whole samples: each [`SampleHold::push`]
/// stores a new sample of `width` values and returns the one taken `delay` pushes earlier
/// (the first sample until that many exist), held until the next push. The ring buffer is
/// sized at construction; pushing never allocates.
///
/// ```
/// use jointspace::drives::SampleHold;
/// let mut hold = SampleHold::new(1, 2); // a delay of two samples
/// assert_eq!(hold.push(&[1.0]), &[1.0]);
/// assert_eq!(hold.push(&[2.0]), &[1.0]);
/// assert_eq!(hold.push(&[3.0]), &[1.0]);
/// assert_eq!(hold.push(&[4.0]), &[2.0]);
/// assert_eq!(hold.output(), &[2.0]);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct SampleHold {
    width: usize,
    delay: usize,
    /// (delay + 1) samples, oldest at `head` once full.
    ring: Vec<f64>,
    /// Index of the slot the next sample goes into.
    head: usize,
    /// Samples pushed so far, saturating at delay + 1.
    count: usize,
    /// The held output.
    out: Vec<f64>,
}

impl SampleHold {
    /// A hold for samples of `width` values, delayed by `delay` samples.
    pub fn new(width: usize, delay: usize) -> SampleHold {
        SampleHold {
            width,
            delay,
            ring: vec![0.0; width * (delay + 1)],
            head: 0,
            count: 0,
            out: vec![0.0; width],
        }
    }

    /// The delay in samples.
    pub fn delay(&self) -> usize {
        self.delay
    }

    /// Stores `sample` (length `width`; longer input is cut, shorter leaves the rest as it
    /// was) and returns the held output: the sample `delay` pushes ago.
    pub fn push(&mut self, sample: &[f64]) -> &[f64] {
        let w = self.width;
        let slots = self.delay + 1;
        let len = w.min(sample.len());
        self.ring[self.head * w..self.head * w + len].copy_from_slice(&sample[..len]);
        self.head = (self.head + 1) % slots;
        self.count = (self.count + 1).min(slots);
        // once full the oldest is at head; before, it is slot 0 (the first sample)
        let oldest = if self.count == slots { self.head } else { 0 };
        self.out.copy_from_slice(&self.ring[oldest * w..(oldest + 1) * w]);
        &self.out
    }

    /// The held output of the last push (zeros before the first).
    pub fn output(&self) -> &[f64] {
        &self.out
    }
}
