//! Fixed-step integrators for ẋ = f(t, x) (Craig §6.13 uses Euler; RK4 for accuracy).

use crate::error::{Error, Result};

/// The classical fourth-order Runge–Kutta method with its stage buffers, so stepping never
/// allocates: x(t+h) = x + h/6 (k₁ + 2k₂ + 2k₃ + k₄), local error O(h⁵), global O(h⁴).
///
/// ```
/// use jointspace::sim::integrator::Rk4;
/// // ẋ = −x from x = 1: after t = 1, x = e⁻¹.
/// let mut rk4 = Rk4::new(1);
/// let mut x = [1.0];
/// for k in 0..100 {
///     rk4.step(|_, x, dx| { dx[0] = -x[0]; Ok(()) }, k as f64 * 0.01, &mut x, 0.01).unwrap();
/// }
/// assert!((x[0] - (-1.0f64).exp()).abs() < 1e-9);
/// ```
#[derive(Debug, Clone)]
pub struct Rk4 {
    k1: Vec<f64>,
    k2: Vec<f64>,
    k3: Vec<f64>,
    k4: Vec<f64>,
    stage: Vec<f64>,
}

impl Rk4 {
    /// Buffers for states of dimension `dim`.
    pub fn new(dim: usize) -> Self {
        Rk4 {
            k1: vec![0.0; dim],
            k2: vec![0.0; dim],
            k3: vec![0.0; dim],
            k4: vec![0.0; dim],
            stage: vec![0.0; dim],
        }
    }

    /// Advances `x` (length `dim`) from time `t` by `h` (s) under `f(t, x, ẋ_out)`.
    pub fn step<F>(&mut self, mut f: F, t: f64, x: &mut [f64], h: f64) -> Result<()>
    where
        F: FnMut(f64, &[f64], &mut [f64]) -> Result<()>,
    {
        self.check(x, h)?;
        f(t, x, &mut self.k1)?;
        self.finish(f, t, x, h)
    }

    /// The same step when ẋ at (`t`, `x`) is already known (`slope`, length `dim`, e.g. from
    /// logging the state): one evaluation of `f` fewer, the same result.
    ///
    /// ```
    /// use jointspace::sim::integrator::Rk4;
    /// let f = |_: f64, x: &[f64], dx: &mut [f64]| { dx[0] = x[1]; dx[1] = -x[0]; Ok(()) };
    /// let (mut a, mut b) = ([1.0, 0.0], [1.0, 0.0]);
    /// Rk4::new(2).step(f, 0.0, &mut a, 0.1).unwrap();
    /// Rk4::new(2).step_with_slope(f, 0.0, &mut b, 0.1, &[0.0, -1.0]).unwrap();
    /// assert_eq!(a, b);
    /// ```
    pub fn step_with_slope<F>(&mut self, f: F, t: f64, x: &mut [f64], h: f64, slope: &[f64]) -> Result<()>
    where
        F: FnMut(f64, &[f64], &mut [f64]) -> Result<()>,
    {
        self.check(x, h)?;
        if slope.len() != self.k1.len() {
            return Err(Error::dimension("slope", slope.len(), self.k1.len()));
        }
        self.k1.copy_from_slice(slope);
        self.finish(f, t, x, h)
    }

    /// Errors unless `x` has the buffers' dimension and `h` is a finite positive step.
    fn check(&self, x: &[f64], h: f64) -> Result<()> {
        if x.len() != self.k1.len() {
            return Err(Error::dimension("x", x.len(), self.k1.len()));
        }
        if !(h.is_finite() && h > 0.0) {
            return Err(Error::invalid_argument(
                "h",
                format!("step {h} must be finite and > 0"),
            ));
        }
        Ok(())
    }

    /// Stages 2–4 and the update, with k₁ in place.
    fn finish<F>(&mut self, mut f: F, t: f64, x: &mut [f64], h: f64) -> Result<()>
    where
        F: FnMut(f64, &[f64], &mut [f64]) -> Result<()>,
    {
        axpy(&mut self.stage, x, 0.5 * h, &self.k1);
        f(t + 0.5 * h, &self.stage, &mut self.k2)?;
        axpy(&mut self.stage, x, 0.5 * h, &self.k2);
        f(t + 0.5 * h, &self.stage, &mut self.k3)?;
        axpy(&mut self.stage, x, h, &self.k3);
        f(t + h, &self.stage, &mut self.k4)?;
        for (i, xi) in x.iter_mut().enumerate() {
            *xi += h / 6.0 * (self.k1[i] + 2.0 * self.k2[i] + 2.0 * self.k3[i] + self.k4[i]);
        }
        Ok(())
    }
}

/// out = x + a k.
#[inline]
fn axpy(out: &mut [f64], x: &[f64], a: f64, k: &[f64]) {
    for ((o, &xi), &ki) in out.iter_mut().zip(x).zip(k) {
        *o = xi + a * ki;
    }
}

/// One explicit Euler step x ← x + h f(t, x), with `dx` as the derivative buffer (Craig eq. 6.101).
///
/// ```
/// let mut x = [1.0];
/// let mut dx = [0.0];
/// jointspace::sim::integrator::euler_step(|_, x, d| { d[0] = -x[0]; Ok(()) }, 0.0, &mut x, &mut dx, 0.1).unwrap();
/// assert!((x[0] - 0.9).abs() < 1e-15);
/// ```
pub fn euler_step<F>(mut f: F, t: f64, x: &mut [f64], dx: &mut [f64], h: f64) -> Result<()>
where
    F: FnMut(f64, &[f64], &mut [f64]) -> Result<()>,
{
    if dx.len() != x.len() {
        return Err(Error::dimension("dx", dx.len(), x.len()));
    }
    f(t, x, dx)?;
    for (xi, di) in x.iter_mut().zip(dx.iter()) {
        *xi += h * di;
    }
    Ok(())
}
