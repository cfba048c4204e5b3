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
    /// Total mechanical energy of the plant, kinetic (links and rotors, ½ η² I_m q̇² each) +
    /// potential, J: K.
    pub energy: Vec<f64>,
    /// Joint velocity reference q̇_d: K × n.
    pub qd_ref: Vec<f64>,
    /// Joint acceleration reference q̈_d: K × n.
    pub qdd_ref: Vec<f64>,
    /// The controller's torque command before limits and drives (held value for a digital
    /// controller), N·m or N: K × n.
    pub tau_command: Vec<f64>,
    /// Length of the controller state z (its [`crate::control::Controller::state_len`]).
    pub state_len: usize,
    /// Controller state z: K × `state_len`.
    pub z: Vec<f64>,
    /// Number of contact points P ([`crate::sim::SimOptions::contact_points`]).
    pub points: usize,
    /// Force each contact point exerts on the surfaces (the course's f_e; summed over the
    /// planes it touches), world axes, N: K × 3P.
    pub contact_force: Vec<f64>,
    /// Whether each contact point touches a surface (1.0) or not (0.0): K × P.
    pub in_contact: Vec<f64>,
    /// The wrench sensor's reading (zero without one), N and N·m, world axes: K × 6.
    pub wrench: Vec<f64>,
    /// The commanded wrench F_d: K × 6.
    pub wrench_ref: Vec<f64>,
    /// What happened besides the samples: saturations (torque, current, voltage, velocity) with
    /// the first time each occurred, and what the controller reports.
    pub notes: Vec<String>,
}

impl SimLog {
    /// An empty log for `dof` joints, a controller state of `state_len` and `points` contact
    /// points, with room for
    /// `rows` samples (no reallocation while a run logs at most that many).
    pub fn with_capacity(dof: usize, state_len: usize, points: usize, rows: usize) -> SimLog {
        let per = |width: usize| Vec::with_capacity(rows * width);
        SimLog {
            dof,
            t: per(1),
            q: per(dof),
            qd: per(dof),
            qdd: per(dof),
            tau: per(dof),
            current: per(dof),
            voltage: per(dof),
            pose: per(16),
            q_ref: per(dof),
            error: per(dof),
            energy: per(1),
            qd_ref: per(dof),
            qdd_ref: per(dof),
            tau_command: per(dof),
            state_len,
            z: per(state_len),
            points,
            contact_force: per(3 * points),
            in_contact: per(points),
            wrench: per(6),
            wrench_ref: per(6),
            notes: Vec::new(),
        }
    }

    /// Number of samples K.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// Whether there are no samples.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    /// Row k of a K × n field, e.g. `log.row(&log.q, k)`.
    pub fn row<'a>(&self, field: &'a [f64], k: usize) -> &'a [f64] {
        let width = if self.t.is_empty() {
            0
        } else {
            field.len() / self.t.len()
        };
        &field[k * width..(k + 1) * width]
    }
}
