//! Gearing between a motor and its joint (Craig §9.9, Fig. 9.12): τ = η τ_m, θ̇ = θ̇_m / η.

use crate::error::{Error, Result};

/// A gear of ratio η (motor turns per joint turn; a negative η turns the joint the other
/// way). It raises the torque seen at the load by η and lowers the speed by η, so that the
/// rotor's inertia and damping appear η² times larger at the joint.
///
/// ```
/// use jointspace::drives::Gear;
/// let g = Gear::new(100.0).unwrap();
/// // Craig §9.9: τ = (I + η² I_m) θ̈ + (b + η² b_m) θ̇
/// assert!((g.effective_inertia(0.5, 1e-5) - 0.6).abs() < 1e-12);
/// assert!((g.motor_side_inertia(0.5, 1e-5) - 6e-5).abs() < 1e-15);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gear {
    /// η, dimensionless (finite, non-zero).
    pub ratio: f64,
}

impl Gear {
    /// A gear of ratio `ratio`; errors unless it is finite and non-zero.
    pub fn new(ratio: f64) -> Result<Gear> {
        if !(ratio.is_finite() && ratio != 0.0) {
            return Err(Error::invalid_argument(
                "ratio",
                format!("gear ratio {ratio} must be finite and non-zero"),
            ));
        }
        Ok(Gear { ratio })
    }

    /// τ = η τ_m: the joint torque (N·m) of motor torque `motor_torque` (N·m).
    #[inline]
    pub fn joint_torque(&self, motor_torque: f64) -> f64 {
        self.ratio * motor_torque
    }

    /// θ̇ = θ̇_m / η: the joint speed (rad/s) of motor speed `motor_velocity` (rad/s).
    #[inline]
    pub fn joint_velocity(&self, motor_velocity: f64) -> f64 {
        motor_velocity / self.ratio
    }

    /// θ̇_m = η θ̇: the motor speed (rad/s) of joint speed `joint_velocity`.
    #[inline]
    pub fn motor_velocity(&self, joint_velocity: f64) -> f64 {
        self.ratio * joint_velocity
    }

    /// I + η² I_m: the effective inertia (kg·m²) at the joint of a load `load_inertia` and a
    /// rotor `rotor_inertia` (kg·m², motor side).
    #[inline]
    pub fn effective_inertia(&self, load_inertia: f64, rotor_inertia: f64) -> f64 {
        load_inertia + self.ratio * self.ratio * rotor_inertia
    }

    /// b + η² b_m: the effective damping (N·m·s/rad) at the joint.
    #[inline]
    pub fn effective_damping(&self, load_damping: f64, rotor_damping: f64) -> f64 {
        load_damping + self.ratio * self.ratio * rotor_damping
    }

    /// I_m + I / η²: the inertia (kg·m²) the motor sees.
    #[inline]
    pub fn motor_side_inertia(&self, load_inertia: f64, rotor_inertia: f64) -> f64 {
        rotor_inertia + load_inertia / (self.ratio * self.ratio)
    }

    /// b_m + b / η²: the damping (N·m·s/rad) the motor sees.
    #[inline]
    pub fn motor_side_damping(&self, load_damping: f64, rotor_damping: f64) -> f64 {
        rotor_damping + load_damping / (self.ratio * self.ratio)
    }
}
