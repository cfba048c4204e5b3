"""Closed-loop simulation of a robot, its controller, drives and sensors (Craig ch. 9–10).

``simulate(robot, controller, reference, tf)`` runs in Rust: forward dynamics (ABA) with the
drives' friction and rotor inertia as the plant, RK4 or semi-implicit Euler, the controller
continuous (evaluated at every integrator stage, as the course's analysis assumes) or digital
(every ``control_dt``, its torque held), the sensors sampled and held. It returns a
:class:`SimResult` of logged arrays with step metrics and a plot.

A controller is one of ``jointspace.control``'s (``PD``, ``PID``, ``PDGravity``,
``ComputedTorque``, ``InverseJacobianControl``, ``TransposeJacobianControl``,
``CartesianComputedTorque``, and the force controllers) or any object with
``torque(t, q, qd, ref) -> tau``; ``ref`` is a dict of the reference's ``q``, ``qd``, ``qdd``
(n,), ``pose`` (4, 4), ``twist``, ``acceleration``, ``wrench`` and ``wrench_rate`` (6,). An
object with ``reads_wrench = True`` is called ``torque(t, q, qd, ref, wrench)`` with the wrench
sensor's reading. A Python controller runs the loop with the GIL held and costs a Python call
per evaluation: expect it to be about 100 times slower than a built-in one.

The environment (Craig §11.2): ``surfaces`` are :class:`Plane` s, unilateral springs and
dampers with friction; contact is looked for at the tool point and at any named frames in
``contact_points``. A :class:`WrenchSensor` at the tool gives force controllers their reading,
noisy and filtered. Every force here is the one the arm exerts on the environment (the
course's f_e), world axes, moments about the tool origin; ``wrench_reference`` commands it.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from . import _core
from .control.metrics import step_info
from .exceptions import JointspaceError, ShapeError

Plane = _core.Plane
WrenchSensor = _core.WrenchSensor

__all__ = ["Disturbance", "Plane", "SimResult", "WrenchSensor", "simulate", "simulate_batch"]

_INTEGRATORS = ("rk4", "semi-implicit-euler")


@dataclass(frozen=True)
class Disturbance:
    """An external load on the plant (the course's f_dist).

    ``kind``: ``"torque"`` (joint torques, N·m or N, shape (n,)) or ``"wrench"`` (a wrench
    [f; n] in N and N·m that the environment exerts on the tool, world axes at the tool origin,
    shape (6,)). ``timing``: ``"constant"``, ``"step"`` (on from ``start`` s) or ``"noise"``
    (Gaussian, ``value`` the standard deviation per component, drawn once per plant step).
    """

    kind: str
    value: np.ndarray
    timing: str = "constant"
    start: float = 0.0

    @classmethod
    def torque(cls, value: ArrayLike, *, start: float | None = None, noise: bool = False) -> Disturbance:
        """Joint torques ``value`` (n,): constant, from ``start`` (s) on, or noise of that σ."""
        return cls("torque", np.asarray(value, dtype=float), *_timing(start, noise))

    @classmethod
    def wrench(cls, value: ArrayLike, *, start: float | None = None, noise: bool = False) -> Disturbance:
        """A tool wrench ``value`` [f; n] (6,), world axes: constant, a step or noise."""
        return cls("wrench", np.asarray(value, dtype=float), *_timing(start, noise))

    def _spec(self) -> tuple[str, list[float], str, float]:
        return (self.kind, [float(v) for v in np.ravel(self.value)], self.timing, float(self.start))


def _timing(start: float | None, noise: bool) -> tuple[str, float]:
    if noise and start is not None:
        raise JointspaceError("a disturbance is either a step (start=...) or noise (noise=True), not both")
    if noise:
        return ("noise", 0.0)
    return ("constant", 0.0) if start is None else ("step", float(start))


@dataclass
class SimResult:
    """The logged samples of one closed-loop run: K rows, every ``log_every``-th plant step.

    ``t`` (K,) s; ``q``, ``qd``, ``qdd`` (K, n) of the plant; ``tau`` (K, n) the torques applied
    (after drives and limits); ``current`` and ``voltage`` (K, n) of the motors (zero without
    one); ``x`` (K, 4, 4) the tool pose; ``q_ref`` (K, n) the joint reference; ``error`` (K, n)
    = q_ref − q; ``energy`` (K,) kinetic + potential, J; ``notes``: what the controller
    reported (e.g. how near a singularity it came).

    Contact: ``contact_force`` (K, P, 3) the force each of the P contact points
    (``contact_points``, the tool first by default) exerts on the surfaces, world axes, N;
    ``in_contact`` (K, P) bool; ``wrench`` (K, 6) the wrench sensor's reading (zero without
    one); ``wrench_ref`` (K, 6) the commanded wrench.
    """

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    tau: np.ndarray
    current: np.ndarray
    voltage: np.ndarray
    x: np.ndarray
    q_ref: np.ndarray
    error: np.ndarray
    energy: np.ndarray
    contact_force: np.ndarray
    in_contact: np.ndarray
    wrench: np.ndarray
    wrench_ref: np.ndarray
    notes: list[str] = field(default_factory=list)
    contact_points: list[str] = field(default_factory=list)
    joint_names: list[str] = field(default_factory=list)
    title: str = ""

    @classmethod
    def _from_core(
        cls, log: dict[str, Any], joint_names: list[str], title: str, contact_points: list[str]
    ) -> SimResult:
        arrays = {
            name: np.asarray(log[name]) for name in ("t", "q", "qd", "qdd", "tau", "current", "voltage")
        }
        return cls(
            **arrays,
            x=np.asarray(log["pose"]).reshape(-1, 4, 4),
            q_ref=np.asarray(log["q_ref"]),
            error=np.asarray(log["error"]),
            energy=np.asarray(log["energy"]),
            contact_force=np.asarray(log["contact_force"]).reshape(len(log["t"]), -1, 3),
            in_contact=np.asarray(log["in_contact"]) > 0.5,
            wrench=np.asarray(log["wrench"]),
            wrench_ref=np.asarray(log["wrench_ref"]),
            notes=list(log["notes"]),
            contact_points=contact_points,
            joint_names=joint_names,
            title=title,
        )

    @property
    def n(self) -> int:
        """Number of joints."""
        return int(self.q.shape[1])

    @property
    def max_error(self) -> np.ndarray:
        """Largest |q_ref − q| of each joint over the run, (n,)."""
        return np.abs(self.error).max(axis=0)

    def step_info(self, joint: int | None = None) -> list[dict[str, float]] | dict[str, float]:
        """python-control's step metrics of each joint's move (rise time 10–90 %, settling into
        2 %, overshoot in %, peak, steady state), measured from q at the start towards the final
        reference: one dict per joint, or the dict of ``joint`` (0-based). A joint that does not
        move gets NaN times."""
        moves = self.q - self.q[0]
        finals = self.q_ref[-1] - self.q[0]
        info = [step_info(self.t, moves[:, j], finals[j]) for j in range(self.n)]
        return info if joint is None else info[joint]

    @property
    def touched(self) -> bool:
        """Whether any contact point touched a surface during the run."""
        return bool(self.in_contact.any())

    def plot(self, path: str | Path | None = None, **kwargs: Any) -> Any:
        """Tracking error, torques and motor currents against t, and with contact the contact
        force, the sensed wrench and the command (``jointspace.plot.sim``)."""
        from .plot.sim import plot_sim

        return plot_sim(self, path, **kwargs)


def _reference(robot: _core.Model, reference: Any) -> Any:
    """The core object a reference is: a trajectory, a Cartesian path or a setpoint (n,)."""
    core = getattr(reference, "_core", None)
    if isinstance(core, (_core.JointTrajectory, _core.CartesianPath)):
        return core
    if isinstance(reference, (_core.JointTrajectory, _core.CartesianPath)):
        return reference
    if isinstance(reference, str):
        return np.asarray(robot.configuration(reference), dtype=float)
    if hasattr(reference, "sample"):
        raise JointspaceError(
            f"a {type(reference).__name__} cannot be simulated against: pass a trajectory of "
            "jointspace.trajectory (joint or Cartesian), a configuration name or a setpoint q (n,)"
        )
    setpoint = np.asarray(reference, dtype=float)
    if setpoint.shape != (robot.n,):
        raise ShapeError(f"a setpoint reference must have shape ({robot.n},), got {setpoint.shape}")
    return setpoint


def _options(
    robot: _core.Model,
    tf: float,
    dt: float,
    control_dt: float | None,
    integrator: str,
    sensors: Sequence[Any] | None,
    sensor_delay: float,
    disturbances: Sequence[Disturbance],
    limit_torque: bool,
    limit_velocity: bool,
    log_every: int,
    seed: int,
    mask: Sequence[bool] | None,
    surfaces: Sequence[Any] = (),
    contact_points: Sequence[str] | None = None,
    wrench_sensor: Any = None,
    wrench_reference: Any = None,
) -> dict[str, Any]:
    if integrator not in _INTEGRATORS:
        raise JointspaceError(f"integrator must be one of {', '.join(_INTEGRATORS)}, got {integrator!r}")
    if sensors is not None and len(sensors) != robot.n:
        raise ShapeError(f"sensors must list one sensor (or None) per joint: {robot.n}, got {len(sensors)}")
    return {
        "tf": float(tf),
        "dt": float(dt),
        "control_dt": None if control_dt is None else float(control_dt),
        "integrator": integrator,
        "sensors": list(sensors) if sensors is not None else [],
        "sensor_delay": float(sensor_delay),
        "disturbances": [d._spec() for d in disturbances],
        "limit_torque": bool(limit_torque),
        "limit_velocity": bool(limit_velocity),
        "log_every": int(log_every),
        "seed": int(seed),
        "mask": None if mask is None else [bool(m) for m in mask],
        "surfaces": list(surfaces),
        "contact_points": _contact_points(contact_points),
        "wrench_sensor": wrench_sensor,
        "wrench_reference": _wrench_reference(wrench_reference),
    }


def _contact_points(points: Sequence[str] | None) -> list[str]:
    """The contact points by name: ``"tool"`` and named frames; the tool alone by default."""
    if points is None:
        return ["tool"]
    if isinstance(points, str):
        return [points]
    return [str(p) for p in points]


def _wrench_reference(spec: Any) -> tuple[list[float], list[list[float]]] | None:
    """``None`` (zero), a constant wrench (6,), or knots ``(times (k,), wrenches (k, 6))``,
    linear in between and held outside."""
    if spec is None:
        return None
    if isinstance(spec, tuple) and len(spec) == 2:
        times = np.atleast_1d(np.asarray(spec[0], dtype=float))
        wrenches = np.asarray(spec[1], dtype=float)
        if wrenches.shape != (times.size, 6):
            raise ShapeError(
                f"wrench_reference knots: {times.size} times need wrenches of shape ({times.size}, 6), "
                f"got {wrenches.shape}"
            )
        return [float(t) for t in times], wrenches.tolist()
    wrench = np.asarray(spec, dtype=float)
    if wrench.shape != (6,):
        raise ShapeError(
            f"wrench_reference must be a wrench [fx, fy, fz, nx, ny, nz] of shape (6,) or knots "
            f"(times, wrenches), got shape {wrench.shape}"
        )
    return [0.0], [wrench.tolist()]


def _title(robot: _core.Model, controller: Any) -> str:
    return f"{robot.name}: {getattr(controller, 'name', type(controller).__name__)}"


def simulate(
    robot: _core.Model,
    controller: Any,
    reference: Any,
    tf: float,
    *,
    dt: float = 1e-3,
    control_dt: float | None = None,
    integrator: str = "rk4",
    q0: ArrayLike | None = None,
    qd0: ArrayLike | None = None,
    sensors: Sequence[Any] | None = None,
    sensor_delay: float = 0.0,
    disturbances: Sequence[Disturbance] = (),
    limit_torque: bool = False,
    limit_velocity: bool = False,
    log_every: int = 1,
    seed: int = 0,
    mask: Sequence[bool] | None = None,
    surfaces: Sequence[Any] = (),
    contact_points: Sequence[str] | None = None,
    wrench_sensor: Any = None,
    wrench_reference: Any = None,
) -> SimResult:
    """Simulates ``robot`` (the plant) under ``controller`` following ``reference`` for ``tf`` s.

    ``reference``: a joint trajectory or a Cartesian trajectory of ``jointspace.trajectory``
    (held at its end after its end), a configuration name (``"qr"``) or a setpoint q (n,).
    ``dt``: plant step (s). ``control_dt``: None for a continuous controller, or its period
    (a multiple of ``dt``) for a digital one with zero-order hold. ``integrator``: ``"rk4"`` or
    ``"semi-implicit-euler"``. ``q0``, ``qd0``: the start (default: the reference's start, at
    rest). ``sensors``: one ``Encoder``/``Potentiometer``/``Tachometer`` (or None, exact) per
    joint, sampled at the control rate and delayed by ``sensor_delay`` s. ``disturbances``: a
    sequence of :class:`Disturbance`. ``limit_torque``/``limit_velocity`` clamp to the joint
    limits. ``log_every``: log every k-th step. ``seed``: of every noise source. ``mask``: for a
    Cartesian reference, the task rows [x, y, z, ωx, ωy, ωz] its joint reference follows (see
    ``control.task_mask``; default all six). ``surfaces``: :class:`Plane` s the arm can touch;
    ``contact_points``: where contact is looked for, ``"tool"`` and named frames (default the
    tool). ``wrench_sensor``: a :class:`WrenchSensor` at the tool (force controllers need one).
    ``wrench_reference``: the wrench the tool is to exert on the environment (world axes), a
    constant (6,) or knots ``(times, wrenches)``.
    """
    options = _options(
        robot,
        tf,
        dt,
        control_dt,
        integrator,
        sensors,
        sensor_delay,
        disturbances,
        limit_torque,
        limit_velocity,
        log_every,
        seed,
        mask,
        surfaces,
        contact_points,
        wrench_sensor,
        wrench_reference,
    )
    log = _core.simulate(robot, controller, _reference(robot, reference), _vector(q0), _vector(qd0), options)
    return SimResult._from_core(
        log, list(robot.joint_names), _title(robot, controller), options["contact_points"]
    )


def simulate_batch(
    robot: _core.Model | Sequence[_core.Model],
    controller: Any,
    reference: Any,
    tf: float,
    *,
    q0: ArrayLike | None = None,
    qd0: ArrayLike | None = None,
    **options: Any,
) -> list[SimResult]:
    """Many runs at once, in parallel in Rust with the GIL released (like ``mujoco.rollout``).

    Any of ``robot`` (plants, e.g. payload variants), ``controller`` (e.g. gain variants),
    ``q0`` and ``qd0`` (shape (k, n)) may be a batch of k; the others are shared. The other
    keyword arguments are those of :func:`simulate`. Built-in controllers only.
    """
    robots = list(robot) if isinstance(robot, Sequence) else None
    controllers = list(controller) if isinstance(controller, Sequence) else None
    q0s = None if q0 is None else np.atleast_2d(np.asarray(q0, dtype=float))
    qd0s = None if qd0 is None else np.atleast_2d(np.asarray(qd0, dtype=float))
    sizes = {len(x) for x in (robots, controllers, q0s, qd0s) if x is not None}
    if len(sizes) > 1:
        raise ShapeError(f"the batched arguments have different lengths: {sorted(sizes)}")
    k = sizes.pop() if sizes else 1
    plants = robots or [robot] * k
    laws = controllers or [controller] * k
    first = plants[0]
    opts = _options(
        first,
        tf,
        options.pop("dt", 1e-3),
        options.pop("control_dt", None),
        options.pop("integrator", "rk4"),
        options.pop("sensors", None),
        options.pop("sensor_delay", 0.0),
        options.pop("disturbances", ()),
        options.pop("limit_torque", False),
        options.pop("limit_velocity", False),
        options.pop("log_every", 1),
        options.pop("seed", 0),
        options.pop("mask", None),
        options.pop("surfaces", ()),
        options.pop("contact_points", None),
        options.pop("wrench_sensor", None),
        options.pop("wrench_reference", None),
    )
    if options:
        raise TypeError(f"simulate_batch got unexpected keyword arguments: {', '.join(sorted(options))}")
    cases = [
        (
            plant,
            law,
            _reference(plant, reference),
            None if q0s is None else q0s[i],
            None if qd0s is None else qd0s[i],
        )
        for i, (plant, law) in enumerate(zip(plants, laws, strict=True))
    ]
    logs = _core.simulate_batch(cases, opts)
    return [
        SimResult._from_core(log, list(plant.joint_names), _title(plant, law), opts["contact_points"])
        for log, plant, law in zip(logs, plants, laws, strict=True)
    ]


def _vector(value: ArrayLike | None) -> np.ndarray | None:
    return None if value is None else np.asarray(value, dtype=float)
