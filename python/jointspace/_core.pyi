"""Type stub of the compiled module ``jointspace._core`` (the PyO3 binding of the Rust core).

Checked against the binding with ``python -m mypy.stubtest jointspace._core``. Functions that
give a float for one configuration q (n,) and an array (...) for a batch (..., n) have two
overloads; arrays are float64 unless said otherwise.
"""

from collections.abc import Iterator, Mapping, Sequence
from pathlib import Path
from typing import Any, TypeAlias, TypedDict, overload

import numpy as np
from numpy.typing import ArrayLike, DTypeLike, NDArray
from typing_extensions import Self, disjoint_base, final

__all__ = [
    "ANGLE_SEQUENCES",
    "GIMBAL_LOCK_TOL",
    "PD",
    "PID",
    "SPATIAL_INPUT_TOL",
    "Admittance",
    "CartesianComputedTorque",
    "CartesianPath",
    "ComputedTorque",
    "Controller",
    "DCMotor",
    "DexterityMap",
    "Encoder",
    "Gear",
    "HybridPositionForce",
    "IKSolution",
    "IKSolutions",
    "Impedance",
    "InverseJacobianControl",
    "JointTrajectory",
    "LengthSum",
    "MassSpringForce",
    "Model",
    "PDGravity",
    "Plane",
    "Potentiometer",
    "Sensor",
    "Tachometer",
    "TaskConstraints",
    "TransposeJacobianControl",
    "Workspace",
    "WrenchSensor",
    "__version__",
    "axis_angle_to_rotation",
    "change_jacobian_frame",
    "check_rotation",
    "compose",
    "dh_convention",
    "euler_to_rotation",
    "invert",
    "is_rotation",
    "model_from_dh",
    "model_from_json",
    "model_from_urdf",
    "nearest_rotation",
    "quat_conjugate",
    "quat_from_axis_angle",
    "quat_from_rotation",
    "quat_multiply",
    "quat_slerp",
    "quat_to_axis_angle",
    "quat_to_rotation",
    "rot_axis",
    "rotation_to_axis_angle",
    "rotation_to_euler",
    "simulate",
    "simulate_batch",
    "skew",
    "traj_cartesian_circle",
    "traj_cartesian_line",
    "traj_cartesian_via",
    "traj_cubic",
    "traj_lspb",
    "traj_lspb_min_time",
    "traj_lspb_velocity",
    "traj_quintic",
    "traj_via",
    "transform_points",
    "transform_vectors",
    "transl",
    "vee",
    "zoo_entries",
    "zoo_model",
]

_F64: TypeAlias = NDArray[np.float64]
_Bool: TypeAlias = NDArray[np.bool_]
#: One configuration (n,): the overloads that return a float take it.
_Row: TypeAlias = Sequence[float] | np.ndarray[tuple[int], np.dtype[np.float64]]
#: A DH row: a mapping with a, alpha, d, theta, joint, qlim, m, r, I, or [a, alpha, d, theta(, joint)].
_DhRow: TypeAlias = Mapping[str, object] | Sequence[float | str]

__version__: str

class _PathProblem(TypedDict):
    kind: str
    joint: int | None
    start_time: float
    end_time: float
    peak_time: float
    peak: float
    message: str

class _JointPath(TypedDict):
    t: _F64
    q: _F64
    qd: _F64
    qdd: _F64
    residual: _F64
    manipulability: _F64
    problems: list[_PathProblem]

@disjoint_base
class Model:
    """A robot model and its own workspace; ``jointspace.Robot`` subclasses it."""

    def __new__(cls, other: Model) -> Self: ...
    def workspace(self, samples: int = 1_000_000, voxel: float | None = None, seed: int = 0) -> Workspace: ...
    def length_sum(self) -> LengthSum: ...
    def structural_length_index(self, workspace: Workspace) -> float: ...
    def isotropic_configuration(
        self, axes: str = "translation", length: float = 1.0, starts: int = 8, seed: int = 0
    ) -> tuple[np.ndarray, float]: ...
    def classify_singularity(
        self, q: Sequence[float], axes: str = "all"
    ) -> tuple[str, np.ndarray, bool, bool]: ...
    def payload_capacity(self, q: Any) -> Any: ...
    def max_tool_speed(self, q: Any, direction: Sequence[float]) -> Any: ...
    def positioning_resolution(
        self, q: Sequence[float], sensors: Sequence[Sensor]
    ) -> tuple[np.ndarray, float, float]: ...
    def task_fit(self, axes: str, samples: int = 1000, seed: int = 0) -> tuple[int, int, int, int]: ...
    def to_json(self) -> str: ...
    def __reduce__(self) -> tuple[Any, tuple[str, Any]]: ...
    @property
    def n(self) -> int: ...
    @property
    def name(self) -> str: ...
    @property
    def source(self) -> str: ...
    @property
    def joint_names(self) -> list[str]: ...
    @property
    def joint_kinds(self) -> list[str]: ...
    @property
    def link_names(self) -> list[str]: ...
    @property
    def frame_names(self) -> list[str]: ...
    @property
    def parents(self) -> list[int]: ...
    @property
    def qlim(self) -> _F64: ...
    @property
    def sample_ranges(self) -> _F64: ...
    @property
    def velocity_limits(self) -> list[float]: ...
    @property
    def effort_limits(self) -> list[float]: ...
    @property
    def base(self) -> _F64: ...
    @property
    def tool(self) -> _F64: ...
    @property
    def gravity_vector(self) -> tuple[float, float, float]: ...
    @property
    def dh_convention(self) -> str | None: ...
    def configuration(self, name: str) -> _F64: ...
    def _configurations(self) -> list[tuple[str, list[float]]]: ...
    def _dh_text(self) -> str | None: ...
    def _link_inertials(self) -> list[tuple[float, list[float], list[float]]]: ...
    def _with_base(self, base: ArrayLike) -> Model: ...
    def _with_tool(self, tool: ArrayLike) -> Model: ...
    def _with_gravity(self, gravity: tuple[float, float, float]) -> Model: ...
    def _frame_pose(self, q: ArrayLike, name: str) -> _F64: ...
    def _dh_table(self, convention: str) -> tuple[list[dict[str, object]], _F64, _F64, str]: ...
    def _visuals(self) -> list[tuple[str, str, str, Path | None, _F64, int]]: ...
    def _joint_frames(self) -> list[tuple[int, str, list[float], float, list[float], list[float]]]: ...
    # --- kinematics (Craig ch. 3, 5) ---
    def fk(self, q: ArrayLike) -> _F64: ...
    def fk_all(self, q: ArrayLike) -> _F64: ...
    def link_transforms(self, q: ArrayLike) -> _F64: ...
    def jacobian(self, q: ArrayLike, frame: str = "aligned") -> _F64: ...
    def jacobian_numeric(
        self, q: ArrayLike, frame: str = "aligned", method: str = "central", step: float = 1e-6
    ) -> _F64: ...
    def jacobian_propagated(self, q: ArrayLike) -> _F64: ...
    def link_velocities(self, q: ArrayLike, qd: ArrayLike) -> _F64: ...
    def force_propagation(self, q: ArrayLike, wrench: ArrayLike) -> _F64: ...
    def joint_torques(self, q: ArrayLike, wrench: ArrayLike, frame: str = "local") -> _F64: ...
    @overload
    def manipulability(self, q: _Row, axes: str = "all") -> float: ...
    @overload
    def manipulability(self, q: ArrayLike, axes: str = "all") -> float | _F64: ...
    def _dexterity(
        self, q: Sequence[float], axes: str = "all", tol: float = 1e-9
    ) -> tuple[_F64, int, float, float, float, float | None, _F64, _F64]: ...
    # --- dynamics (Craig ch. 6) ---
    def inverse_dynamics(
        self,
        q: ArrayLike,
        qd: ArrayLike,
        qdd: ArrayLike,
        *,
        gravity: Sequence[float] | None = None,
        wrench: Sequence[float] | None = None,
        friction: bool = False,
        armature: bool = False,
    ) -> _F64: ...
    def link_dynamics(
        self,
        q: ArrayLike,
        qd: ArrayLike,
        qdd: ArrayLike,
        *,
        gravity: Sequence[float] | None = None,
        wrench: Sequence[float] | None = None,
    ) -> _F64: ...
    def mass_matrix(self, q: ArrayLike, *, armature: bool = False) -> _F64: ...
    def gravity(self, q: ArrayLike, *, gravity: Sequence[float] | None = None) -> _F64: ...
    def velocity_torques(self, q: ArrayLike, qd: ArrayLike) -> _F64: ...
    def coriolis_matrix(self, q: ArrayLike, qd: ArrayLike) -> _F64: ...
    def _mbcg(self, q: ArrayLike) -> tuple[_F64, _F64, _F64, _F64]: ...
    def friction(self, qd: ArrayLike) -> _F64: ...
    def forward_dynamics(
        self,
        q: ArrayLike,
        qd: ArrayLike,
        tau: ArrayLike,
        *,
        method: str = "aba",
        gravity: Sequence[float] | None = None,
        wrench: Sequence[float] | None = None,
        friction: bool = False,
        armature: bool = False,
    ) -> _F64: ...
    @overload
    def kinetic_energy(self, q: _Row, qd: _Row) -> float: ...
    @overload
    def kinetic_energy(self, q: ArrayLike, qd: ArrayLike) -> float | _F64: ...
    @overload
    def potential_energy(self, q: _Row, *, gravity: Sequence[float] | None = None) -> float: ...
    @overload
    def potential_energy(self, q: ArrayLike, *, gravity: Sequence[float] | None = None) -> float | _F64: ...
    def lagrange_torques(
        self, q: ArrayLike, qd: ArrayLike, qdd: ArrayLike, *, gravity: Sequence[float] | None = None
    ) -> _F64: ...
    def _cartesian_dynamics(
        self,
        q: ArrayLike,
        qd: ArrayLike,
        *,
        gravity: Sequence[float] | None = None,
        armature: bool = False,
        mask: Sequence[bool] | None = None,
    ) -> tuple[_F64, _F64, _F64]: ...
    # --- drives and model variants (Craig §9.9) ---
    def _with_drives(self, drives: Sequence[tuple[DCMotor, float]]) -> Model: ...
    def _with_payload(
        self, mass: float, com: tuple[float, float, float], inertia: Sequence[Sequence[float]]
    ) -> Model: ...
    def _with_scaled_masses(self, factors: Sequence[float]) -> Model: ...
    def static_torques(
        self, q: ArrayLike, wrench: ArrayLike, *, gravity: Sequence[float] | None = None
    ) -> _F64: ...
    # --- inverse kinematics (Craig ch. 4) ---
    def ik(
        self,
        T: ArrayLike,
        q0: ArrayLike | None = None,
        *,
        method: str = "auto",
        tol: float = 1e-10,
        tol_orientation: float | None = None,
        max_iterations: int | None = None,
        max_restarts: int = 100,
        seed: int = 0,
        mask: str | Sequence[bool] | None = None,
        nullspace_gain: float = 0.0,
    ) -> IKSolution: ...
    def ik_all(
        self,
        T: ArrayLike,
        q0: ArrayLike | None = None,
        *,
        tol: float = 1e-10,
        tol_orientation: float | None = None,
    ) -> IKSolutions: ...
    def ik_path(
        self,
        Ts: ArrayLike,
        q0: ArrayLike | None = None,
        *,
        method: str = "auto",
        tol: float = 1e-10,
        tol_orientation: float | None = None,
        max_iterations: int | None = None,
        max_restarts: int = 100,
        seed: int = 0,
        mask: str | Sequence[bool] | None = None,
        nullspace_gain: float = 0.0,
    ) -> IKSolution: ...
    def _ik_family(self) -> tuple[str | None, str | None]: ...
    # --- trajectories (Craig ch. 7) ---
    def _cartesian_to_joint(
        self,
        path: CartesianPath,
        times: Sequence[float],
        q_start: Sequence[float],
        axes: str = "all",
        tolerance: float = 1e-12,
        reach_tolerance: float = 1e-6,
        max_iterations: int = 100,
        velocity_limits: Sequence[float] | None = None,
        min_manipulability: float = 1e-3,
        q_goal: Sequence[float] | None = None,
    ) -> _JointPath: ...

def change_jacobian_frame(jacobian: ArrayLike, tool: ArrayLike, from_frame: str, to_frame: str) -> _F64: ...
def zoo_model(name: str) -> Model: ...
def model_from_json(text: str, cls: Any = None) -> Any: ...
def zoo_entries() -> list[tuple[str, str]]: ...
def model_from_dh(
    rows: Sequence[_DhRow],
    convention: str,
    base: ArrayLike | None = None,
    tool: ArrayLike | None = None,
    name: str | None = None,
) -> Model: ...
def dh_convention(name: str) -> str: ...
def model_from_urdf(
    source: str, base: str | None = None, tip: str | None = None, package_dirs: Sequence[str] | None = None
) -> Model: ...

# --- IK result records (crates/jointspace-py/src/ik_result.rs) ---

@final
class IKSolution:
    """One pose's solution (scalar fields) or a batch's (fields with the batch shape)."""

    def __new__(cls, q: ArrayLike, report: Sequence[float]) -> Self: ...
    @property
    def q(self) -> _F64: ...
    @property
    def success(self) -> bool | _Bool: ...
    @property
    def iterations(self) -> int | NDArray[np.int64]: ...
    @property
    def restarts(self) -> int | NDArray[np.int64]: ...
    @property
    def position_error(self) -> float | _F64: ...
    @property
    def orientation_error(self) -> float | _F64: ...
    @property
    def reason(self) -> str | NDArray[np.object_]: ...
    @property
    def singular(self) -> bool | _Bool: ...
    def __len__(self) -> int: ...

@final
class IKSolutions:
    """Every closed-form solution of one pose: ``q`` (k, n), per-solution residuals (k,)."""

    def __new__(cls, q: ArrayLike, report: Sequence[float], code: int) -> Self: ...
    @property
    def q(self) -> _F64: ...
    @property
    def singular(self) -> _Bool: ...
    @property
    def position_error(self) -> _F64: ...
    @property
    def orientation_error(self) -> _F64: ...
    @property
    def reason(self) -> str: ...
    def __len__(self) -> int: ...
    def __getitem__(self, key: int | slice | NDArray[np.integer[Any]] | _Bool, /) -> _F64: ...
    def __iter__(self) -> Iterator[_F64]: ...
    def __array__(self, dtype: DTypeLike | None = None, copy: bool | None = None) -> NDArray[Any]: ...

# --- trajectories (crates/jointspace-py/src/trajectory.rs) ---

@final
class JointTrajectory:
    """A joint-space trajectory: per joint a piecewise polynomial (Craig ch. 7)."""

    @property
    def method(self) -> str: ...
    @property
    def n(self) -> int: ...
    @property
    def knots(self) -> list[float]: ...
    @property
    def duration(self) -> float: ...
    @property
    def breaks(self) -> list[list[float]]: ...
    @property
    def coefficients(self) -> list[list[list[float]]]: ...
    @property
    def blend_times(self) -> list[list[float]] | None: ...
    def sample(self, t: ArrayLike) -> tuple[_F64, _F64, _F64, _F64]: ...
    def check_limits(
        self, vmax: Sequence[float] | None = None, amax: Sequence[float] | None = None
    ) -> list[tuple[int, str, float, float, float, float, float]]: ...

@final
class CartesianPath:
    """A Cartesian path of the tool: a straight line or straight segments through via poses."""

    @property
    def knots(self) -> list[float]: ...
    @property
    def duration(self) -> float: ...
    def sample(self, t: ArrayLike) -> tuple[_F64, _F64, _F64]: ...

def traj_cubic(
    q0: Sequence[float],
    qf: Sequence[float],
    tf: float,
    qd0: Sequence[float] | None = None,
    qdf: Sequence[float] | None = None,
) -> JointTrajectory: ...
def traj_quintic(
    q0: Sequence[float],
    qf: Sequence[float],
    tf: float,
    qd0: Sequence[float] | None = None,
    qdf: Sequence[float] | None = None,
    qdd0: Sequence[float] | None = None,
    qddf: Sequence[float] | None = None,
) -> JointTrajectory: ...
def traj_lspb(
    q0: Sequence[float], qf: Sequence[float], tf: float, acc: Sequence[float] | None = None
) -> JointTrajectory: ...
def traj_lspb_velocity(
    q0: Sequence[float], qf: Sequence[float], tf: float, velocity: Sequence[float]
) -> JointTrajectory: ...
def traj_lspb_min_time(
    q0: Sequence[float], qf: Sequence[float], vmax: Sequence[float], amax: Sequence[float]
) -> JointTrajectory: ...
def traj_via(
    points: ArrayLike,
    times: Sequence[float],
    method: str,
    velocities: ArrayLike | None = None,
    acc: ArrayLike | None = None,
) -> JointTrajectory: ...
def traj_cartesian_line(
    start: Sequence[float],
    goal: Sequence[float],
    tf: float,
    scaling: str = "quintic",
    acc: float | None = None,
    orientation: str = "axis_angle",
) -> CartesianPath: ...
def traj_cartesian_circle(
    center: Sequence[float],
    radius: float,
    tf: float,
    turns: float = 1.0,
    scaling: str = "quintic",
    acc: float | None = None,
) -> CartesianPath: ...
def traj_cartesian_via(
    poses: ArrayLike, times: Sequence[float], acc_linear: float, acc_angular: float
) -> CartesianPath: ...

# --- spatial descriptions (crates/jointspace-py/src/spatial.rs): inputs (..., item) ---

SPATIAL_INPUT_TOL: float
GIMBAL_LOCK_TOL: float
ANGLE_SEQUENCES: list[str]

def rot_axis(theta: ArrayLike, axis: int) -> _F64: ...
def is_rotation(r: ArrayLike, tol: float) -> _Bool: ...
def check_rotation(r: ArrayLike, tol: float) -> None: ...
def nearest_rotation(m: ArrayLike) -> _F64: ...
def euler_to_rotation(angles: ArrayLike, seq: str) -> _F64: ...
def rotation_to_euler(r: ArrayLike, seq: str) -> tuple[_F64, _Bool]: ...
def axis_angle_to_rotation(k: ArrayLike, theta: ArrayLike) -> _F64: ...
def rotation_to_axis_angle(r: ArrayLike) -> _F64: ...
def quat_from_rotation(r: ArrayLike) -> _F64: ...
def quat_to_rotation(q: ArrayLike) -> _F64: ...
def quat_multiply(p: ArrayLike, q: ArrayLike) -> _F64: ...
def quat_conjugate(q: ArrayLike) -> _F64: ...
def quat_slerp(q0: ArrayLike, q1: ArrayLike, t: ArrayLike) -> _F64: ...
def quat_from_axis_angle(k: ArrayLike, theta: ArrayLike) -> _F64: ...
def quat_to_axis_angle(q: ArrayLike) -> _F64: ...
def transl(p: ArrayLike) -> _F64: ...
def compose(a: ArrayLike, b: ArrayLike) -> _F64: ...
def invert(t: ArrayLike) -> _F64: ...
def transform_points(t: ArrayLike, p: ArrayLike) -> _F64: ...
def transform_vectors(t: ArrayLike, v: ArrayLike) -> _F64: ...
def skew(k: ArrayLike) -> _F64: ...
def vee(s: ArrayLike) -> _F64: ...

# --- control laws (Craig ch. 9-10) ---
@disjoint_base
class Controller:
    @property
    def name(self) -> str: ...

@final
class PD(Controller):
    def __new__(cls, robot: Model, kp: float | Sequence[float], kv: float | Sequence[float]) -> Self: ...

@final
class PID(Controller):
    def __new__(
        cls,
        robot: Model,
        kp: float | Sequence[float],
        kv: float | Sequence[float],
        ki: float | Sequence[float],
        integral_limit: float | Sequence[float] | None = None,
    ) -> Self: ...

@final
class PDGravity(Controller):
    def __new__(cls, robot: Model, kp: float | Sequence[float], kv: float | Sequence[float]) -> Self: ...

@final
class ComputedTorque(Controller):
    def __new__(
        cls,
        robot: Model,
        kp: float | Sequence[float],
        kv: float | Sequence[float],
        ki: float | Sequence[float] | None = None,
        integral_limit: float | Sequence[float] | None = None,
    ) -> Self: ...

@final
class InverseJacobianControl(Controller):
    def __new__(
        cls,
        robot: Model,
        kp: float | Sequence[float],
        kv: float | Sequence[float],
        *,
        mask: Sequence[bool] | None = None,
        damping: float = ...,
        gravity: bool = True,
    ) -> Self: ...

@final
class TransposeJacobianControl(Controller):
    def __new__(
        cls,
        robot: Model,
        kp: float | Sequence[float],
        kv: float | Sequence[float],
        *,
        mask: Sequence[bool] | None = None,
        gravity: bool = True,
    ) -> Self: ...

@final
class CartesianComputedTorque(Controller):
    def __new__(
        cls,
        robot: Model,
        kp: float | Sequence[float],
        kv: float | Sequence[float],
        *,
        mask: Sequence[bool] | None = None,
        damping: float = ...,
        null_damping: float | None = None,
    ) -> Self: ...

# --- drives and sensors (Craig §9.9, ch. 10) ---
@final
class DCMotor:
    def __new__(
        cls,
        km: float,
        ke: float,
        ra: float,
        la: float = 0.0,
        rotor_inertia: float = 0.0,
        rotor_damping: float = 0.0,
        v_max: float = ...,
        i_max: float = ...,
        current_loop_bandwidth: float = 2000.0,
    ) -> Self: ...
    @property
    def km(self) -> float: ...
    @property
    def ke(self) -> float: ...
    @property
    def ra(self) -> float: ...
    @property
    def la(self) -> float: ...
    @property
    def rotor_inertia(self) -> float: ...
    @property
    def rotor_damping(self) -> float: ...
    @property
    def v_max(self) -> float: ...
    @property
    def i_max(self) -> float: ...
    @property
    def current_loop_bandwidth(self) -> float: ...
    def no_load_speed(self, v: float) -> float: ...
    def stall_torque(self, v: float) -> float: ...

@final
class Gear:
    def __new__(cls, ratio: float) -> Self: ...
    @property
    def ratio(self) -> float: ...
    def effective_inertia(self, load_inertia: float, rotor_inertia: float) -> float: ...
    def effective_damping(self, load_damping: float, rotor_damping: float) -> float: ...
    def motor_side_inertia(self, load_inertia: float, rotor_inertia: float) -> float: ...
    def motor_side_damping(self, load_damping: float, rotor_damping: float) -> float: ...

@disjoint_base
class Sensor: ...

@final
class Encoder(Sensor):
    def __new__(cls, counts_per_rev: int, side: str = "motor") -> Self: ...

@final
class Potentiometer(Sensor):
    def __new__(
        cls, range: tuple[float, float], volts: float = 5.0, adc_bits: int = 12, noise: float = 0.0
    ) -> Self: ...

@final
class Tachometer(Sensor):
    def __new__(cls, noise: float = 0.0) -> Self: ...

# --- force control (Craig ch. 11) ---
@disjoint_base
class MassSpringForce(Controller):
    def __new__(
        cls,
        robot: Model,
        m: float,
        ke: float,
        kpf: float,
        kvf: float,
        law: str = "model",
        f_dist: float = 0.0,
    ) -> Self: ...
    @property
    def m(self) -> float: ...
    @property
    def ke(self) -> float: ...
    @property
    def kpf(self) -> float: ...
    @property
    def kvf(self) -> float: ...
    @property
    def law(self) -> str: ...
    @property
    def alpha(self) -> float: ...
    def steady_state_error(self, f_dist: float) -> float: ...

@final
class TaskConstraints:
    def __new__(cls, position: Any, force: Any, frame: Any = None) -> Self: ...
    @property
    def position(self) -> list[str]: ...
    @property
    def force(self) -> list[str]: ...
    @property
    def selection(self) -> list[bool]: ...
    def natural(self) -> list[str]: ...
    def artificial(self) -> list[str]: ...

@final
class HybridPositionForce(Controller):
    def __new__(
        cls,
        robot: Model,
        task: TaskConstraints,
        kp: float | Sequence[float],
        kv: float | Sequence[float],
        kpf: float | Sequence[float],
        kvf: float | Sequence[float],
        kif: float | Sequence[float] | None = None,
        null_damping: float | None = None,
    ) -> Self: ...

@final
class Impedance(Controller):
    def __new__(
        cls,
        robot: Model,
        kd: float | Sequence[float],
        bd: float | Sequence[float],
        md: float | Sequence[float] | None = None,
        posture: tuple[float, float] | None = None,
    ) -> Self: ...

@final
class Admittance(Controller):
    def __new__(
        cls,
        robot: Model,
        md: float | Sequence[float],
        bd: float | Sequence[float],
        kd: float | Sequence[float],
        kp: float | Sequence[float],
        kv: float | Sequence[float],
    ) -> Self: ...

# --- the environment ---
@final
class Plane:
    def __new__(
        cls,
        point: Sequence[float],
        normal: Sequence[float],
        stiffness: float,
        damping: float = 0.0,
        friction: float = 0.0,
        viscous: float = 0.0,
    ) -> Self: ...
    @property
    def point(self) -> list[float]: ...
    @property
    def normal(self) -> list[float]: ...
    @property
    def stiffness(self) -> float: ...
    @property
    def damping(self) -> float: ...
    @property
    def friction(self) -> float: ...
    @property
    def viscous(self) -> float: ...

@final
class WrenchSensor:
    def __new__(
        cls, noise: float | Sequence[float] | None = None, cutoff_hz: float | None = None
    ) -> Self: ...
    @property
    def noise(self) -> list[float]: ...
    @property
    def cutoff_hz(self) -> float | None: ...

# --- design analysis (Craig §8.5, course §10) ---
@final
class Workspace:
    @property
    def reachable_volume(self) -> float: ...
    @property
    def volume_error(self) -> float: ...
    @property
    def samples(self) -> int: ...
    @property
    def voxel(self) -> float: ...
    @property
    def planar(self) -> bool: ...
    @property
    def boundary(self) -> np.ndarray: ...
    @property
    def points(self) -> np.ndarray: ...
    def convergence(self) -> tuple[np.ndarray, np.ndarray]: ...
    def slice(
        self, axis: str = "z", value: float = 0.0
    ) -> tuple[np.ndarray, tuple[float, float, float, float]]: ...
    def dexterous(self, orientations: int = 64, seed: int = 0) -> np.ndarray: ...
    def dexterous_volume(self, fractions: Sequence[float], fraction: float = 1.0) -> float: ...
    def dexterity_map(self, length: float | None = None) -> DexterityMap: ...

@final
class DexterityMap:
    @property
    def gci(self) -> float: ...
    def slice(
        self, axis: str = "z", value: float = 0.0, quantity: str = "manipulability", statistic: str = "mean"
    ) -> tuple[np.ndarray, tuple[float, float, float, float]]: ...
    def values(self, quantity: str = "manipulability", statistic: str = "mean") -> np.ndarray: ...
    def average(self, quantity: str = "manipulability", statistic: str = "mean") -> float: ...
    def well_conditioned_fraction(self, threshold: float, statistic: str = "mean") -> float: ...

@final
class LengthSum:
    @property
    def terms(self) -> list[float]: ...
    @property
    def table(self) -> float: ...
    @property
    def tool(self) -> float: ...
    @property
    def total(self) -> float: ...

# --- closed-loop simulation ---
def simulate(
    model: Model,
    controller: Any,
    reference: Any,
    q0: Sequence[float] | None,
    qd0: Sequence[float] | None,
    options: Mapping[str, Any],
) -> dict[str, Any]: ...
def simulate_batch(
    cases: Sequence[tuple[Model, Any, Any, Sequence[float] | None, Sequence[float] | None]],
    options: Mapping[str, Any],
) -> list[dict[str, Any]]: ...
