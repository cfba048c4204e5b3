"""Trajectory generation (Craig ch. 7): cubic and quintic polynomials, paths through via
points (cubics with given, heuristic or spline velocities; linear segments with parabolic
blends, near or through the via points), Cartesian straight lines and via paths, limit checks.

Every joint-space function returns a :class:`Trajectory` whose joints all share one duration::

    from jointspace import trajectory as tj
    tr = tj.cubic([0, 0], [1.0, -0.5], tf=2.0)
    q, qd, qdd = tr.sample(1.0)            # (n,) each; an array of m times gives (m, n)
    tr.check_limits(vmax=1.0)               # [] or the violations: joint, when, peak
    tr.sampled(200).plot("cubic.png")       # position, velocity, acceleration against time

``q0``/``qf`` may be scalars (one joint: samples come back as scalars or (m,) arrays) or
joint vectors. Units: SI and radians.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from . import _core

__all__ = [
    "CartesianTrajectory",
    "JointPath",
    "LimitViolation",
    "PathProblem",
    "SampledTrajectory",
    "Trajectory",
    "cartesian",
    "cartesian_circle",
    "cartesian_via",
    "cubic",
    "lspb",
    "lspb_min_time",
    "quintic",
    "via",
]

ArrayLike = float | Sequence[float] | np.ndarray

_TITLES = {
    "cubic": "cubic polynomial",
    "quintic": "quintic polynomial",
    "given": "cubics through via points, given velocities",
    "heuristic": "cubics through via points, heuristic velocities",
    "spline": "cubic spline through via points (continuous acceleration)",
    "lspb": "linear segments with parabolic blends",
    "lspb_pseudo": "LSPB through pseudo via points (passes through the via points)",
}


@dataclass(frozen=True)
class LimitViolation:
    """A joint over a velocity or acceleration limit: the peak (signed) and when."""

    joint: int
    quantity: str
    limit: float
    peak: float
    peak_time: float
    first_time: float
    last_time: float

    def __str__(self) -> str:
        return (
            f"joint {self.joint} {self.quantity} exceeds its limit "
            f"{self.limit:g} (first at t = {self.first_time:.4f} s, "
            f"last at t = {self.last_time:.4f} s), peak {self.peak:.6g} at t = {self.peak_time:.4f} s"
        )


def _per_joint(value: ArrayLike | None, n: int, name: str) -> list | None:
    """``value`` broadcast to n joints (a scalar applies to every joint)."""
    if value is None:
        return None
    v = np.asarray(value, dtype=float)
    if v.ndim == 0:
        return [float(v)] * n
    if v.shape != (n,):
        from .exceptions import ShapeError

        raise ShapeError(f"{name} has shape {v.shape}, expected a scalar or ({n},)")
    return v.tolist()


def _ends(q0: ArrayLike, qf: ArrayLike) -> tuple[list, list, bool]:
    a, b = np.asarray(q0, dtype=float), np.asarray(qf, dtype=float)
    scalar = a.ndim == 0 and b.ndim == 0
    return np.atleast_1d(a).tolist(), np.atleast_1d(b).tolist(), scalar


class Trajectory:
    """A joint-space trajectory: per joint a piecewise polynomial, all joints over one time span.

    Attributes: ``method``, ``n``, ``knots`` (start, via and end times, s), ``duration``,
    ``start``, ``end``. :meth:`sample` evaluates q, q̇, q̈ (:meth:`sample_jerk` adds the jerk)
    at any times; :meth:`sampled` makes a :class:`SampledTrajectory` for plotting.
    """

    def __init__(self, core: Any, scalar: bool = False, points: np.ndarray | None = None):
        self._core = core
        self._scalar = scalar
        self._points = points  # (m, n) positions the user asked for at the knots

    method = property(lambda self: self._core.method, doc="The method that made it.")
    n = property(lambda self: self._core.n, doc="Number of joints.")
    duration = property(lambda self: self._core.duration, doc="Duration (s).")
    knots = property(lambda self: np.asarray(self._core.knots), doc="Knot times (s): start, via points, end.")
    start = property(lambda self: float(self._core.knots[0]), doc="Start time (s).")
    end = property(lambda self: float(self._core.knots[-1]), doc="End time (s).")

    @property
    def coefficients(self) -> np.ndarray | list:
        """Polynomial coefficients per segment, lowest order first, in the local time
        τ = t − t_k of segment k (breakpoints t_k in :attr:`breaks`): an array (segments,
        order + 1) per joint — the array itself for a scalar trajectory, else a list over joints
        (LSPB joints have their own breakpoints). Coefficients of lower-degree segments are
        zero-padded."""
        out = []
        for joint in self._core.coefficients:
            width = max(len(c) for c in joint)
            out.append(np.array([list(c) + [0.0] * (width - len(c)) for c in joint]))
        return out[0] if self._scalar else out

    @property
    def breaks(self) -> np.ndarray | list:
        """Breakpoints (s) of the polynomial segments, per joint (see :attr:`coefficients`)."""
        out = [np.asarray(b) for b in self._core.breaks]
        return out[0] if self._scalar else out

    @property
    def blend_time(self) -> float | np.ndarray | None:
        """LSPB blend durations (s): one segment gives t_b per joint (a float for a scalar
        trajectory); via points give (n, m) — t_1 … t_m of Craig eq. 7.24–7.32, (m,) for a
        scalar trajectory (for
        ``lspb_pseudo``, at the start, the two pseudo points around each via point, and the
        end). None for polynomial methods."""
        b = self._core.blend_times
        if b is None:
            return None
        b = np.asarray(b)
        if len(self._core.knots) == 2:
            b = b[:, 0]
        if not self._scalar:
            return b
        return float(b[0]) if b.ndim == 1 else b[0]

    def _shape(self, arrays: tuple, shape: tuple) -> tuple:
        """(m, n) core outputs as ``shape + (n,)`` (``shape`` for a scalar trajectory)."""
        tail = () if self._scalar else (self.n,)
        return tuple(a.reshape(shape + tail) for a in arrays)

    def sample(self, t: ArrayLike) -> tuple:
        """``(q, qd, qdd)`` at time(s) ``t`` (s, within [start, end]): each (n,) for a scalar
        time, ``t.shape + (n,)`` for an array of times (scalars / ``t.shape`` for a one-joint
        trajectory made from scalars)."""
        return self.sample_jerk(t)[:3]

    def sample_jerk(self, t: ArrayLike) -> tuple:
        """``(q, qd, qdd, jerk)`` at time(s) ``t``, shaped as in :meth:`sample`."""
        times = np.asarray(t, dtype=float)
        return self._shape(self._core.sample(times.ravel()), times.shape)

    def check_limits(self, vmax: ArrayLike | None = None, amax: ArrayLike | None = None) -> list:
        """Every place a joint exceeds ``vmax`` (rad/s or m/s) or ``amax`` (rad/s² or m/s²):
        scalars or (n,) arrays, ``inf`` for no limit. Returns a list of
        :class:`LimitViolation` (empty when within limits), peaks found exactly per segment."""
        v = _per_joint(vmax, self.n, "vmax")
        a = _per_joint(amax, self.n, "amax")
        return [LimitViolation(*row) for row in self._core.check_limits(v, a)]

    def sampled(
        self,
        num: int | ArrayLike = 300,
        *,
        vmax: ArrayLike | None = None,
        amax: ArrayLike | None = None,
    ) -> SampledTrajectory:
        """A :class:`SampledTrajectory` at ``num`` evenly spaced times (with the knots added) or
        at the given times; ``vmax``/``amax`` are drawn by its plot."""
        if np.ndim(num) == 0:
            # Evenly spaced times plus every breakpoint and its two sides, so steps in q̈ plot sharp.
            breaks = np.concatenate([np.asarray(b) for b in self._core.breaks])
            eps = 1e-9 * max(self.duration, 1.0)
            t = np.union1d(
                np.linspace(self.start, self.end, int(num)),
                np.concatenate([breaks - eps, breaks, breaks + eps]),
            )
            t = t[(t >= self.start) & (t <= self.end)]
        else:
            t = np.asarray(num, dtype=float)
        q, qd, qdd, jerk = self.sample_jerk(t)
        return SampledTrajectory(
            t=t,
            q=q,
            qd=qd,
            qdd=qdd,
            jerk=jerk,
            knots=self.knots,
            title=_TITLES.get(self.method, self.method),
            vmax=vmax,
            amax=amax,
            knot_values=self._points,
        )

    def __repr__(self) -> str:
        return (
            f"Trajectory(method={self.method!r}, n={self.n}, duration={self.duration:g}, "
            f"knots={len(self._core.knots)})"
        )


@dataclass
class SampledTrajectory:
    """A trajectory evaluated at times ``t`` (m,): ``q``, ``qd``, ``qdd`` (and ``jerk``), each
    (m, n) or (m,). ``knots`` are marked and ``vmax``/``amax`` drawn by :meth:`plot`."""

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    jerk: np.ndarray | None = None
    knots: np.ndarray = field(default_factory=lambda: np.zeros(0))
    title: str = ""
    vmax: ArrayLike | None = None
    amax: ArrayLike | None = None
    spans: list = field(default_factory=list)
    knot_values: np.ndarray | None = None

    def plot(self, path: str | None = None, *, labels: Sequence[str] | None = None, figsize=(8, 7.5)) -> Any:
        """Position, velocity and acceleration against time, one line per joint, knots marked
        (dotted lines, dots on the position), limits drawn dashed, problem spans shaded.

        Uses matplotlib's object API only (no pyplot state), so it works headless; saves a PNG
        to ``path`` when given. Returns the Figure.
        """
        from .plot.trajectory import plot_sampled

        return plot_sampled(self, path=path, labels=labels, figsize=figsize)


def cubic(q0: ArrayLike, qf: ArrayLike, tf: float, qd0: ArrayLike = 0, qdf: ArrayLike = 0) -> Trajectory:
    """Cubic per joint from ``q0`` to ``qf`` in ``tf`` s with start/end velocities ``qd0``,
    ``qdf`` (Craig eq. 7.3–7.11; rest to rest: a0 = θ0, a1 = 0, a2 = 3(θf − θ0)/tf²,
    a3 = −2(θf − θ0)/tf³)."""
    a, b, scalar = _ends(q0, qf)
    n = len(a)
    return Trajectory(
        _core.traj_cubic(a, b, float(tf), _per_joint(qd0, n, "qd0"), _per_joint(qdf, n, "qdf")),
        scalar,
        np.array([a, b]),
    )


def quintic(
    q0: ArrayLike,
    qf: ArrayLike,
    tf: float,
    qd0: ArrayLike = 0,
    qdf: ArrayLike = 0,
    qdd0: ArrayLike = 0,
    qddf: ArrayLike = 0,
) -> Trajectory:
    """Quintic per joint with given positions, velocities and accelerations at both ends
    (Craig eq. 7.18–7.19)."""
    a, b, scalar = _ends(q0, qf)
    n = len(a)
    args = [
        _per_joint(v, n, name) for v, name in ((qd0, "qd0"), (qdf, "qdf"), (qdd0, "qdd0"), (qddf, "qddf"))
    ]
    return Trajectory(_core.traj_quintic(a, b, float(tf), *args), scalar, np.array([a, b]))


def lspb(
    q0: ArrayLike,
    qf: ArrayLike,
    tf: float | None = None,
    acc: ArrayLike | None = None,
    *,
    velocity: ArrayLike | None = None,
    vmax: ArrayLike | None = None,
    amax: ArrayLike | None = None,
) -> Trajectory:
    """Linear segment with parabolic blends (Craig eq. 7.20–7.23), in one of three forms:

    * ``lspb(q0, qf, tf, acc)``: blend acceleration magnitude ``acc`` (scalar or (n,)); blend
      time t_b = tf/2 − √(acc² tf² − 4 acc |θf − θ0|)/(2 acc). Raises when
      acc < 4|θf − θ0|/tf², naming the joint and the minimum. ``acc=None``: t_b = tf/3.
    * ``lspb(q0, qf, tf, velocity=v)``: cruise speed v, which must lie in
      (|h|/tf, 2|h|/tf].
    * ``lspb(q0, qf, vmax=v, amax=a)``: the minimum time under the limits, all joints
      synchronised to the slowest (see :func:`lspb_min_time`).
    """
    a, b, scalar = _ends(q0, qf)
    n = len(a)
    if tf is None:
        if vmax is None or amax is None:
            from .exceptions import JointspaceError

            raise JointspaceError("lspb: give tf, or both vmax and amax for the minimum-time form")
        return lspb_min_time(q0, qf, vmax, amax)
    if velocity is not None:
        return Trajectory(
            _core.traj_lspb_velocity(a, b, float(tf), _per_joint(velocity, n, "velocity")),
            scalar,
            np.array([a, b]),
        )
    return Trajectory(_core.traj_lspb(a, b, float(tf), _per_joint(acc, n, "acc")), scalar, np.array([a, b]))


def lspb_min_time(q0: ArrayLike, qf: ArrayLike, vmax: ArrayLike, amax: ArrayLike) -> Trajectory:
    """The fastest LSPB under speed limits ``vmax`` and acceleration limits ``amax``
    (scalars or (n,)): T = max over joints of |h|/v + v/a (2√(|h|/a) when v is never reached);
    every joint then blends at its acceleration limit over T."""
    a, b, scalar = _ends(q0, qf)
    n = len(a)
    return Trajectory(
        _core.traj_lspb_min_time(a, b, _per_joint(vmax, n, "vmax"), _per_joint(amax, n, "amax")),
        scalar,
        np.array([a, b]),
    )


def _per_point(value: ArrayLike | None, m: int, n: int, name: str) -> np.ndarray | None:
    """A scalar, (n,) or (m, n) value as an (m, n) array."""
    if value is None:
        return None
    v = np.asarray(value, dtype=float)
    if v.ndim == 1 and n == 1 and v.shape == (m,):
        v = v[:, None]
    try:
        return np.ascontiguousarray(np.broadcast_to(v, (m, n)))
    except ValueError:
        from .exceptions import ShapeError

        raise ShapeError(f"{name} has shape {v.shape}, expected a scalar, ({n},) or ({m}, {n})") from None


def via(
    points: ArrayLike,
    times: ArrayLike,
    method: str = "heuristic",
    velocities: ArrayLike | None = None,
    acc: ArrayLike | None = None,
) -> Trajectory:
    """A path through ``points`` ((m, n), or (m,) for one joint) at ``times`` (m,), Craig §7.3:

    * ``"given"``: cubics with the via velocities ``velocities`` ((m, n), required);
    * ``"heuristic"``: cubics, via velocity zero where the slope changes sign, else the mean
      of the neighbouring slopes; end velocities from ``velocities``' first/last rows, else 0;
    * ``"spline"``: cubics with continuous acceleration (the clamped cubic spline);
    * ``"lspb"``: linear segments with parabolic blends, blend accelerations ``acc`` (scalar,
      (n,) or (m, n)); the path passes **near, not through**, interior via points
      (Craig eq. 7.24–7.32);
    * ``"lspb_pseudo"``: LSPB through two pseudo via points around each via point, so the
      path passes **through** it.

    Positions and velocities are continuous at every knot (accelerations too for "spline").
    """
    p = np.asarray(points, dtype=float)
    scalar = p.ndim == 1
    p = np.ascontiguousarray(p[:, None] if scalar else p)
    m, n = p.shape if p.ndim == 2 else (len(p), 0)
    t = np.asarray(times, dtype=float).ravel().tolist()
    v = _per_point(velocities, m, n, "velocities")
    a = _per_point(acc, m, n, "acc")
    return Trajectory(_core.traj_via(p, t, method, v, a), scalar, p)


@dataclass(frozen=True)
class PathProblem:
    """One of the course's geometric problems of a Cartesian path (Craig §7.7) over a time span:
    ``kind`` is "unreachable" (IK fails: outside the workspace), "joint_rate" (``joint`` over
    its speed limit, near a singularity), "near_singular" (manipulability below the threshold)
    or "branch_mismatch" (start and goal in different IK branches); ``peak`` is the worst value
    (pose error, rate, manipulability, joint difference) at ``peak_time``."""

    kind: str
    joint: int | None
    start_time: float
    end_time: float
    peak_time: float
    peak: float
    message: str

    def __str__(self) -> str:
        return self.message


@dataclass
class JointPath(SampledTrajectory):
    """A Cartesian path converted to joint space: the samples, the IK ``residual`` and
    ``manipulability`` per sample, and the ``problems`` found (empty when the path is fine)."""

    residual: np.ndarray | None = None
    manipulability: np.ndarray | None = None
    problems: list = field(default_factory=list)

    @property
    def ok(self) -> bool:
        """Whether no problem was found."""
        return not self.problems


def _pose(T: ArrayLike, name: str) -> list:
    a = np.asarray(T, dtype=float)
    if a.shape != (4, 4):
        from .exceptions import ShapeError

        raise ShapeError(f"{name} has shape {a.shape}, expected (4, 4)")
    return a.ravel().tolist()


class CartesianTrajectory:
    """A Cartesian path of the tool (Craig §7.5–7.7): :meth:`sample` gives poses, twists and
    their derivatives (world frame, rows [v; ω]); :meth:`to_joint` converts it to joint space
    by inverse kinematics at each sample and reports the course's geometric problems."""

    def __init__(self, core: Any):
        self._core = core

    duration = property(lambda self: self._core.duration, doc="Duration (s).")
    knots = property(lambda self: np.asarray(self._core.knots), doc="Knot times (s).")
    start = property(lambda self: float(self._core.knots[0]), doc="Start time (s).")
    end = property(lambda self: float(self._core.knots[-1]), doc="End time (s).")

    def sample(self, t: ArrayLike) -> tuple:
        """``(T, twist, acceleration)`` at time(s) ``t``: (4, 4), (6,), (6,) for a scalar time,
        ``t.shape + (4, 4)``, ``t.shape + (6,)``, ``t.shape + (6,)`` for an array of times."""
        times = np.asarray(t, dtype=float)
        T, v, a = self._core.sample(times.ravel())
        return T.reshape((*times.shape, 4, 4)), v.reshape((*times.shape, 6)), a.reshape((*times.shape, 6))

    def to_joint(
        self,
        robot: Any,
        q0: ArrayLike,
        t: int | ArrayLike = 200,
        *,
        axes: str = "all",
        vmax: ArrayLike | None = None,
        min_manipulability: float = 1e-3,
        q_goal: ArrayLike | None = None,
        tolerance: float = 1e-12,
        reach_tolerance: float = 1e-6,
        max_iterations: int = 100,
    ) -> JointPath:
        """Joint values along the path for ``robot`` at ``t`` (a count of evenly spaced samples
        or the times), IK at each sample seeded by the previous (the first by ``q0``).

        ``axes``: the tracked pose components ("all", "trans", or e.g. "vx vy" for a planar
        arm); ``vmax``: joint speed limits (default the robot's); ``q_goal``: the configuration
        wanted at the goal (a different branch is reported). Problems come back in
        ``.problems``, not as exceptions. q̇ = J⁺ẋ; q̈ by finite differences of q̇.
        The IK is the closed form (the solution nearest the previous sample) when the robot
        has one and all six axes are tracked, else damped least squares seeded by the previous
        sample.
        """
        times = np.linspace(self.start, self.end, int(t)) if np.ndim(t) == 0 else np.asarray(t, dtype=float)
        n = robot.n
        v = _per_joint(vmax, n, "vmax")
        goal = None if q_goal is None else np.asarray(q_goal, dtype=float).tolist()
        d = robot._cartesian_to_joint(
            self._core,
            times.tolist(),
            np.asarray(q0, dtype=float).tolist(),
            axes,
            tolerance,
            reach_tolerance,
            max_iterations,
            v,
            min_manipulability,
            goal,
        )
        problems = [PathProblem(**p) for p in d["problems"]]
        limits = v if v is not None else [x if np.isfinite(x) else np.inf for x in robot.velocity_limits]
        spans = [(p.start_time, p.end_time, p.kind) for p in problems]
        return JointPath(
            t=d["t"],
            q=d["q"],
            qd=d["qd"],
            qdd=d["qdd"],
            knots=self.knots,
            title=f"Cartesian path, {robot.name}",
            vmax=limits,
            spans=spans,
            residual=d["residual"],
            manipulability=d["manipulability"],
            problems=problems,
        )

    def __repr__(self) -> str:
        return f"CartesianTrajectory(duration={self.duration:g}, knots={len(self._core.knots)})"


def cartesian(
    T0: ArrayLike,
    T1: ArrayLike,
    tf: float,
    *,
    scaling: str = "quintic",
    acc: float | None = None,
    orientation: str = "axis_angle",
) -> CartesianTrajectory:
    """Straight-line motion of the tool from pose ``T0`` to ``T1`` ((4, 4)) in ``tf`` s:
    position along the line, orientation about the single axis of T0⁻¹T1 (``"axis_angle"``)
    or by quaternion ``"slerp"`` (the same geodesic), both time-scaled by ``scaling``
    ("cubic", "quintic", or "lspb" with blend acceleration ``acc`` of the path parameter,
    1/s²)."""
    return CartesianTrajectory(
        _core.traj_cartesian_line(_pose(T0, "T0"), _pose(T1, "T1"), float(tf), scaling, acc, orientation)
    )


def cartesian_circle(
    center: ArrayLike,
    radius: float,
    tf: float,
    *,
    turns: float = 1.0,
    scaling: str = "quintic",
    acc: float | None = None,
) -> CartesianTrajectory:
    """The tool origin ``turns`` times around a circle of ``radius`` (m) about the origin of the
    pose ``center`` ((4, 4)), in the plane of its x and y axes, starting at center + radius·x
    and running counter-clockwise about its z (negative ``turns``: clockwise), in ``tf`` s
    time-scaled by ``scaling`` as :func:`cartesian`; the orientation is held at ``center``'s.
    Pose, twist and acceleration are exact (no via-point blends)."""
    return CartesianTrajectory(
        _core.traj_cartesian_circle(
            _pose(center, "center"), float(radius), float(tf), float(turns), scaling, acc
        )
    )


def cartesian_via(
    poses: ArrayLike, times: ArrayLike, *, acc_linear: float = 1.0, acc_angular: float = 2.0
) -> CartesianTrajectory:
    """Straight segments through ``poses`` ((m, 4, 4)) at ``times`` with parabolic blends
    (Craig §7.5): position and rotation vector by the via-point LSPB with one blend duration
    per via pose for all components, blend accelerations at most ``acc_linear`` (m/s²) per
    position component and ``acc_angular`` (rad/s²) per rotation-vector component. Passes
    near, not through, the interior via poses."""
    p = np.ascontiguousarray(np.asarray(poses, dtype=float))
    return CartesianTrajectory(
        _core.traj_cartesian_via(
            p, np.asarray(times, dtype=float).ravel().tolist(), float(acc_linear), float(acc_angular)
        )
    )
