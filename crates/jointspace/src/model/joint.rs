//! Joints: kind, limits, drive parameters and the constant placement they move from.

use crate::spatial::Pose;

/// How a joint moves along its local z axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum JointKind {
    /// Rotation about local z by q (rad).
    Revolute,
    /// Translation along local z by q (m).
    Prismatic,
}

impl JointKind {
    /// `"revolute"` or `"prismatic"`.
    pub fn as_str(self) -> &'static str {
        match self {
            JointKind::Revolute => "revolute",
            JointKind::Prismatic => "prismatic",
        }
    }
}

/// Position, velocity and effort limits of a joint. Unlimited values are infinite.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Limits {
    /// Lowest position, rad or m.
    #[serde(with = "super::serial::unbounded")]
    pub lower: f64,
    /// Highest position, rad or m.
    #[serde(with = "super::serial::unbounded")]
    pub upper: f64,
    /// Largest |q̇|, rad/s or m/s.
    #[serde(with = "super::serial::unbounded")]
    pub velocity: f64,
    /// Largest |τ|, N·m or N.
    #[serde(with = "super::serial::unbounded")]
    pub effort: f64,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            lower: f64::NEG_INFINITY,
            upper: f64::INFINITY,
            velocity: f64::INFINITY,
            effort: f64::INFINITY,
        }
    }
}

impl Limits {
    /// Position limits `[lower, upper]` with unlimited velocity and effort.
    pub fn position(lower: f64, upper: f64) -> Self {
        Limits {
            lower,
            upper,
            ..Limits::default()
        }
    }

    /// Whether `q` lies inside `[lower, upper]`, with a tolerance `tol`.
    pub fn contains(&self, q: f64, tol: f64) -> bool {
        q >= self.lower - tol && q <= self.upper + tol
    }
}

/// Friction and drive-train parameters of a joint (Craig §6.9 and §9.x), joint side unless
/// marked motor side.
///
/// The torque friction takes, which a drive must add, is
/// τ_f(q̇) = (b + η² b_m) q̇ + c⁺ (q̇ > 0) or c⁻ (q̇ < 0), with b = `viscous`, b_m =
/// `motor_viscous`, c± = `coulomb_positive`/`coulomb_negative` (c⁻ ≤ 0), and the rotor adds
/// η² I_m to M's diagonal (η = `gear_ratio`, I_m = `rotor_inertia`).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Drive {
    /// Viscous friction at the joint, N·m·s/rad or N·s/m.
    pub viscous: f64,
    /// Coulomb friction while q̇ > 0, N·m or N (≥ 0).
    pub coulomb_positive: f64,
    /// Coulomb friction while q̇ < 0, N·m or N (≤ 0).
    pub coulomb_negative: f64,
    /// Motor rotor inertia, kg·m², motor side.
    pub rotor_inertia: f64,
    /// Gear ratio η (motor turns per joint turn; its sign is the motor's direction).
    pub gear_ratio: f64,
    /// Motor viscous damping, N·m·s/rad, motor side.
    pub motor_viscous: f64,
    /// The DC motor that drives the joint through the gear, `None` for an ideal torque source
    /// (the simulator then applies the commanded torque directly). Its rotor inertia and
    /// damping are the drive's `rotor_inertia` and `motor_viscous` when set by
    /// [`crate::Model::with_drives`].
    pub motor: Option<DcMotor>,
}

impl Default for Drive {
    fn default() -> Self {
        Drive {
            viscous: 0.0,
            coulomb_positive: 0.0,
            coulomb_negative: 0.0,
            rotor_inertia: 0.0,
            gear_ratio: 1.0,
            motor_viscous: 0.0,
            motor: None,
        }
    }
}

impl Drive {
    /// The inertia the drive adds to M's diagonal: η² I_m.
    pub fn reflected_inertia(&self) -> f64 {
        self.gear_ratio * self.gear_ratio * self.rotor_inertia
    }

    /// Effective viscous damping at the joint: b + η² b_m.
    pub fn effective_viscous(&self) -> f64 {
        self.viscous + self.gear_ratio * self.gear_ratio * self.motor_viscous
    }

    /// Whether the drive has any friction or rotor inertia.
    pub fn is_ideal(&self) -> bool {
        self.viscous == 0.0
            && self.coulomb_positive == 0.0
            && self.coulomb_negative == 0.0
            && self.rotor_inertia == 0.0
            && self.motor_viscous == 0.0
    }
}

/// A permanent-magnet DC motor with its current (torque) amplifier, motor side (Craig §9.9,
/// Fig. 9.11): the armature circuit L_a di/dt + r_a i = v − k_e θ̇_m and the torque τ_m = k_m i.
/// Its behaviour (the circuit, the current loop, saturation) is in `drives/motor.rs`.
///
/// ```
/// use jointspace::model::DcMotor;
/// let m = DcMotor { km: 0.05, ke: 0.05, ra: 1.0, v_max: 24.0, ..DcMotor::default() };
/// assert!((m.no_load_speed(24.0) - 480.0).abs() < 1e-12); // v / k_e, rad/s
/// assert!((m.stall_torque(24.0) - 1.2).abs() < 1e-12); // k_m v / r_a, N·m
/// ```
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct DcMotor {
    /// Torque constant k_m, N·m/A (τ_m = k_m i).
    pub km: f64,
    /// Back-EMF constant k_e, V·s/rad (equal to k_m in SI units for an ideal motor).
    pub ke: f64,
    /// Armature resistance r_a, Ω (> 0).
    pub ra: f64,
    /// Armature inductance L_a, H (≥ 0; 0 makes the current follow the voltage at once).
    pub la: f64,
    /// Rotor inertia I_m, kg·m², motor side.
    pub rotor_inertia: f64,
    /// Rotor bearing damping b_m, N·m·s/rad, motor side.
    pub rotor_damping: f64,
    /// Largest |v| the amplifier gives, V (> 0; infinite for none).
    #[serde(with = "super::serial::unbounded")]
    pub v_max: f64,
    /// Largest |i| the current loop asks for, A (> 0; infinite for none).
    #[serde(with = "super::serial::unbounded")]
    pub i_max: f64,
    /// Bandwidth ω_c of the current loop, rad/s (> 0): the loop's proportional gain is
    /// K = ω_c L_a − r_a (at least 0), so that the unsaturated current error decays as
    /// e^(−ω_c t).
    pub current_loop_bandwidth: f64,
}

impl Default for DcMotor {
    /// A small servo motor: k_m = k_e = 0.05, r_a = 1 Ω, L_a = 1 mH, I_m = 1e-5 kg·m², no
    /// damping, 48 V, 20 A, a 2000 rad/s current loop (illustrative values, not a datasheet).
    fn default() -> Self {
        DcMotor {
            km: 0.05,
            ke: 0.05,
            ra: 1.0,
            la: 1e-3,
            rotor_inertia: 1e-5,
            rotor_damping: 0.0,
            v_max: 48.0,
            i_max: 20.0,
            current_loop_bandwidth: 2000.0,
        }
    }
}

impl DcMotor {
    /// Checks the parameters: k_m, k_e, r_a, v_max, i_max and the bandwidth > 0, L_a, I_m and
    /// b_m ≥ 0, all finite except v_max and i_max (which may be infinite). `label` names the
    /// motor in the error (e.g. "joint 2 'shoulder' motor").
    pub fn check(&self, label: &str) -> crate::error::Result<()> {
        let positive = [
            ("km", self.km),
            ("ke", self.ke),
            ("ra", self.ra),
            ("current_loop_bandwidth", self.current_loop_bandwidth),
        ];
        for (name, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(crate::error::Error::invalid_model(format!(
                    "{label}: {name} = {v} must be finite and > 0"
                )));
            }
        }
        for (name, v) in [("v_max", self.v_max), ("i_max", self.i_max)] {
            if !(v > 0.0) {
                return Err(crate::error::Error::invalid_model(format!(
                    "{label}: {name} = {v} must be > 0 (infinite for no limit)"
                )));
            }
        }
        let non_negative = [
            ("la", self.la),
            ("rotor_inertia", self.rotor_inertia),
            ("rotor_damping", self.rotor_damping),
        ];
        for (name, v) in non_negative {
            if !(v.is_finite() && v >= 0.0) {
                return Err(crate::error::Error::invalid_model(format!(
                    "{label}: {name} = {v} must be finite and ≥ 0"
                )));
            }
        }
        Ok(())
    }
}

/// One joint of a [`crate::Model`].
///
/// Joint frame i sits at `placement` in its parent's joint frame (the base frame {0} for a
/// root joint) and moves about or along its own z axis:
/// ᵖT_i(q) = placement · Rz(q) or placement · Tz(q) (DESIGN doctrine 3).
/// `link_frame` places the user's link frame {i} (a DH frame, a URDF link) in the joint
/// frame; it is the identity for modified DH and for URDF joints whose axis is z.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Joint {
    /// Joint name, unique in the model.
    pub name: String,
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// Index of the parent joint, `None` for a joint attached to the base.
    pub parent: Option<usize>,
    /// Constant pose of the joint frame (at q = 0) in the parent's joint frame.
    pub placement: Pose,
    /// Pose of the link frame {i} in the joint frame.
    pub link_frame: Pose,
    /// Position, velocity and effort limits.
    pub limits: Limits,
    /// Friction and drive-train parameters.
    pub drive: Drive,
}

impl Joint {
    /// The interval a joint value is drawn from when sampling (random IK restarts, workspace
    /// point clouds): its position limits, with an infinite limit replaced so that the interval
    /// spans 2π rad (revolute) or 2 m (prismatic), [−π, π] or [−1, 1] m when both are infinite;
    /// clipped to ±1000.
    ///
    /// ```
    /// use jointspace::model::zoo;
    /// let arm = zoo::planar_2r(1.0, 1.0).unwrap(); // unlimited revolute joints
    /// assert_eq!(arm.joints()[0].sample_range(), (-std::f64::consts::PI, std::f64::consts::PI));
    /// ```
    pub fn sample_range(&self) -> (f64, f64) {
        let span = match self.kind {
            JointKind::Revolute => std::f64::consts::PI,
            JointKind::Prismatic => 1.0,
        };
        let lower = if self.limits.lower.is_finite() {
            self.limits.lower
        } else {
            -span.max(-self.limits.upper)
        };
        let upper = if self.limits.upper.is_finite() {
            self.limits.upper
        } else {
            span.max(lower + 2.0 * span)
        };
        (lower.max(-1e3), upper.min(1e3).max(lower))
    }
}
