//! What a closed-loop run returns: its samples, row-major.

/// The logged samples of one run: K rows (the start, then every `log_every`-th plant step and
/// the last), each array row-major with the row length given.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SimLog {
    /// Number of joints n.
    pub dof: usize,
    /// Time, s: K.
    pub t: Vec<f64>,
    /// Joint positions q, rad or m: K × n.
    pub q: Vec<f64>,
    /// Joint velocities q̇: K × n.
    pub qd: Vec<f64>,
    /// Joint accelerations q̈ of the plant: K × n.
    pub qdd: Vec<f64>,
    /// Joint torques applied to the plant (after drives and limits), N·m or N: K × n.
    pub tau: Vec<f64>,
    /// Motor armature currents, A: K × n (zero for joints without a motor).
    pub current: Vec<f64>,
    /// Motor armature voltages, V: K × n (zero for joints without a motor).
    pub voltage: Vec<f64>,
    /// Tool pose ⁰T_tool as a homogeneous matrix, row-major: K × 16.
    pub pose: Vec<f64>,
    /// Joint reference q_d: K × n.
    pub q_ref: Vec<f64>,
    /// Tracking error e = q_d − q: K × n.
    pub error: Vec<f64>,
    /// Total mechanical energy of the plant, kinetic + potential, J: K.
    pub energy: Vec<f64>,
}
