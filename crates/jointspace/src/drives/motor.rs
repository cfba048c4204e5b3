//! The DC motor's armature circuit and its current (torque) loop (Craig §9.9, Fig. 9.11):
//! L_a di/dt + r_a i = v − k_e θ̇_m, τ_m = k_m i.
//!
//! A torque-controlled joint asks its amplifier for the current i_des = τ_wanted / (η k_m)
//! (clamped at ±i_max); the amplifier senses i and sets the voltage
//! v = r_a i_des + k_e θ̇_m + K (i_des − i) (clamped at ±v_max), a feed-forward of the
//! circuit's steady state plus a proportional loop of gain K = ω_c L_a − r_a, so that the
//! unsaturated closed loop is L_a di/dt = (r_a + K)(i_des − i): the current error decays as
//! e^(−ω_c t).
//!
//! **Integration.** The circuit is linear in i with the time constant L_a / r_a, often far
//! below a plant step (1 mH / 1 Ω = 1 ms; 0.1 ms for many servo motors). An explicit method
//! is unstable there, so [`DcMotor::step_current`] advances i by the circuit's exact solution
//! over the step with v and θ̇_m held: i(t + h) = i_∞ + (i − i_∞) e^(−h r_a / L_a),
//! i_∞ = (v − k_e θ̇_m) / r_a — stable and exact for any h. With L_a = 0 the current is
//! quasi-static, i = (v − k_e θ̇_m) / r_a ([`DcMotor::quasi_static_current`]).

use crate::model::DcMotor;

impl DcMotor {
    /// τ_m = k_m i: the motor torque (N·m, motor side) of armature current `i` (A).
    #[inline]
    pub fn torque(&self, i: f64) -> f64 {
        self.km * i
    }

    /// k_e θ̇_m: the back EMF (V) at motor speed `motor_velocity` (rad/s).
    #[inline]
    pub fn back_emf(&self, motor_velocity: f64) -> f64 {
        self.ke * motor_velocity
    }

    /// di/dt = (v − r_a i − k_e θ̇_m) / L_a (A/s) at current `i` (A), voltage `v` (V) and motor
    /// speed `motor_velocity` (rad/s); infinite in magnitude when L_a = 0 and the circuit is
    /// not balanced.
    #[inline]
    pub fn current_derivative(&self, i: f64, v: f64, motor_velocity: f64) -> f64 {
        (v - self.ra * i - self.back_emf(motor_velocity)) / self.la
    }

    /// The current loop's proportional gain K = ω_c L_a − r_a (Ω), at least 0.
    #[inline]
    pub fn loop_gain(&self) -> f64 {
        (self.current_loop_bandwidth * self.la - self.ra).max(0.0)
    }

    /// The current (A) asked for a joint torque `joint_torque` (N·m or N) through a gear of
    /// ratio `gear_ratio` (τ = η k_m i): i_des = τ / (η k_m), clamped at ±i_max.
    #[inline]
    pub fn desired_current(&self, joint_torque: f64, gear_ratio: f64) -> f64 {
        (joint_torque / (gear_ratio * self.km)).clamp(-self.i_max, self.i_max)
    }

    /// The amplifier's voltage (V) for the wanted current `i_des` (A) at the sensed current
    /// `i` (A) and motor speed `motor_velocity` (rad/s):
    /// v = r_a i_des + k_e θ̇_m + K (i_des − i), clamped at ±v_max.
    #[inline]
    pub fn voltage_command(&self, i_des: f64, i: f64, motor_velocity: f64) -> f64 {
        let v = self.ra * i_des + self.back_emf(motor_velocity) + self.loop_gain() * (i_des - i);
        v.clamp(-self.v_max, self.v_max)
    }

    /// The steady current (A) of the circuit at voltage `v` (V) and motor speed
    /// `motor_velocity` (rad/s): i = (v − k_e θ̇_m) / r_a (L_a di/dt = 0).
    #[inline]
    pub fn quasi_static_current(&self, v: f64, motor_velocity: f64) -> f64 {
        (v - self.back_emf(motor_velocity)) / self.ra
    }

    /// The current (A) after `h` seconds from `i` (A) with the voltage `v` (V) and the motor
    /// speed `motor_velocity` (rad/s) held: the exact solution of the linear circuit,
    /// i_∞ + (i − i_∞) e^(−h r_a / L_a); the quasi-static current when L_a = 0.
    ///
    /// ```
    /// use jointspace::model::DcMotor;
    /// let m = DcMotor { la: 1e-4, ra: 2.0, ..DcMotor::default() };
    /// // a step of 1000 time constants lands on the steady state (explicit Euler would explode)
    /// let i = m.step_current(0.0, 10.0, 0.0, 0.05);
    /// assert!((i - 5.0).abs() < 1e-12);
    /// ```
    #[inline]
    pub fn step_current(&self, i: f64, v: f64, motor_velocity: f64, h: f64) -> f64 {
        let i_inf = self.quasi_static_current(v, motor_velocity);
        if self.la == 0.0 {
            return i_inf;
        }
        i_inf + (i - i_inf) * (-h * self.ra / self.la).exp()
    }

    /// The current (A) a resistive-only armature (L_a = 0) carries under the current loop:
    /// the unsaturated loop gives i = i_des exactly; a saturated voltage gives
    /// (±v_max − k_e θ̇_m) / r_a. The voltage (V) comes with it.
    #[inline]
    pub fn resistive_loop(&self, i_des: f64, motor_velocity: f64) -> (f64, f64) {
        let v = (self.ra * i_des + self.back_emf(motor_velocity)).clamp(-self.v_max, self.v_max);
        (self.quasi_static_current(v, motor_velocity), v)
    }

    /// The no-load speed (rad/s, motor side) at voltage `v` (V): v / k_e, where the back EMF
    /// balances the supply and no current flows.
    pub fn no_load_speed(&self, v: f64) -> f64 {
        v / self.ke
    }

    /// The stall torque (N·m, motor side) at voltage `v` (V): k_m v / r_a, the torque of the
    /// locked rotor (no back EMF).
    pub fn stall_torque(&self, v: f64) -> f64 {
        self.km * v / self.ra
    }
}
