"""Gathering the numbers of a design report (course §10): workspace, dexterity, length sum,
payload, gravity envelope, IK solution counts and a demo trajectory's torques.

Everything here is plain numpy; the figures (:mod:`.figures`) and the page (:mod:`.html`) only
read what :func:`gather` returns.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

#: A progress callback: (step number from 1, number of steps, what is being done).
Progress = Callable[[int, int, str], None]

#: The steps :func:`gather` reports through its progress callback.
STEPS = (
    "sampling the workspace",
    "dexterous workspace (32 orientations per voxel)",
    "manipulability and condition maps",
    "payload and gravity torques over joint samples",
    "IK solution counts",
    "demo trajectory torques",
)


@dataclass
class Summary:
    """The headline numbers (SI units; volumes in m³, or m² for a planar arm)."""

    dof: int
    ik_family: str | None
    ik_family_reason: str | None
    length_sum: float
    length_sum_table: float
    structural_length_index: float
    reachable_volume: float
    volume_error: float
    planar: bool
    dexterous_volume_full: float
    dexterous_volume_half: float
    gci: float
    peak_payload: float
    has_effort_limits: bool
    reach: float
    samples: int
    voxel: float


@dataclass
class Slice:
    """A 2-D image over a plane: ``image`` (height, width) with ``extent`` (u_min, u_max,
    v_min, v_max) in m, the plane ``axis`` = ``value`` m, and the axis names of u and v."""

    image: np.ndarray
    extent: tuple[float, float, float, float]
    axis: str
    value: float
    u: str
    v: str


@dataclass
class ReportData:
    """Every number and array the report shows."""

    name: str
    summary: Summary
    dh_standard: Any
    dh_modified: Any
    joint_names: list[str]
    joint_kinds: list[str]
    qlim: np.ndarray
    velocity_limits: np.ndarray
    effort_limits: np.ndarray
    inertials: list[tuple[float, np.ndarray, np.ndarray]]
    q_pose: np.ndarray
    q_pose_name: str
    world_poses: np.ndarray
    tool_pose: np.ndarray
    sections: list[Slice]
    convergence: tuple[np.ndarray, np.ndarray]
    manipulability: Slice
    inverse_condition: Slice
    ik_counts: np.ndarray | None
    gravity_min: np.ndarray
    gravity_max: np.ndarray
    payload: np.ndarray
    trajectory: dict[str, Any]
    notes: list[str] = field(default_factory=list)


def _uv(axis: str, planar: bool) -> tuple[str, str]:
    if planar:
        return "x", "y"
    return {"x": ("y", "z"), "y": ("x", "z"), "z": ("x", "y")}[axis]


def configurations(robot: Any, count: int, seed: int) -> np.ndarray:
    """``count`` joint vectors drawn uniformly from ``robot.sample_ranges`` (the joint limits,
    finite ranges for unlimited joints)."""
    ranges = np.asarray(robot.sample_ranges)
    return np.random.default_rng(seed).uniform(ranges[:, 0], ranges[:, 1], size=(count, robot.n))


def _pose_configuration(robot: Any) -> tuple[str, np.ndarray]:
    """A named configuration to draw the arm in (qr, qn, ... before the all-zero qz)."""
    names = list(robot.configurations)
    for name in ("qr", "qn", "qs", "qz"):
        if name in names:
            return name, robot.configuration(name)
    if names:
        return names[0], robot.configuration(names[0])
    return "zeros", np.zeros(robot.n)


def _demo_ends(robot: Any) -> tuple[np.ndarray, np.ndarray]:
    """The demo move: from qz (or the middle of the ranges) to a point two thirds up every
    joint's range, clipped inside the limits."""
    ranges = np.asarray(robot.sample_ranges)
    mid = ranges.mean(axis=1)
    qa = robot.configuration("qz") if "qz" in robot.configurations else mid
    qa = np.clip(qa, ranges[:, 0], ranges[:, 1])
    qb = ranges[:, 0] + 0.7 * (ranges[:, 1] - ranges[:, 0])
    return np.asarray(qa, dtype=float), qb


def _dh_table(robot: Any, convention: str, notes: list[str]) -> Any:
    """The DH table in ``convention``, or None (with a note) when the model has none."""
    from ..exceptions import JointspaceError

    try:
        return robot.dh_table(convention)
    except JointspaceError as error:
        notes.append(f"No {convention} DH table: {error}")
        return None


def gather(
    robot: Any,
    samples: int = 20_000,
    seed: int = 0,
    joint_samples: int = 500,
    ik_samples: int = 200,
    progress: Progress | None = None,
) -> ReportData:
    """All of a report's data for ``robot``: a workspace from ``samples`` joint samples,
    payload and gravity over ``joint_samples``, IK counts over ``ik_samples`` poses."""
    from ..design.metrics import reach
    from ..trajectory import quintic

    def step(k: int) -> None:
        if progress is not None:
            progress(k + 1, len(STEPS), STEPS[k])

    notes: list[str] = []
    step(0)
    ws = robot.workspace(samples=samples, seed=seed)
    step(1)
    fractions = ws.dexterous(orientations=32, seed=seed)
    step(2)
    dmap = ws.dexterity_map()
    effort = np.asarray(robot.effort_limits, dtype=float)
    step(3)
    Q = configurations(robot, joint_samples, seed)
    payload = np.asarray(robot.payload_capacity(Q), dtype=float)
    tau_g = np.asarray(robot.gravity(Q), dtype=float)
    length = robot.length_sum()
    summary = Summary(
        dof=robot.n,
        ik_family=robot.ik_family,
        ik_family_reason=robot.ik_family_reason,
        length_sum=float(length.total),
        length_sum_table=float(length.table),
        structural_length_index=float(robot.structural_length_index(ws)),
        reachable_volume=float(ws.reachable_volume),
        volume_error=float(ws.volume_error),
        planar=bool(ws.planar),
        dexterous_volume_full=float(ws.dexterous_volume(fractions, 1.0)),
        dexterous_volume_half=float(ws.dexterous_volume(fractions, 0.5)),
        gci=float(dmap.gci),
        peak_payload=float(np.max(payload)),
        has_effort_limits=bool(np.isfinite(effort).any()),
        reach=reach(robot, joint_samples, seed),
        samples=int(ws.samples),
        voxel=float(ws.voxel),
    )

    # Cross-sections through the middle of the reachable points' bounding box.
    points = np.asarray(ws.points)
    centre = (points.min(axis=0) + points.max(axis=0)) / 2 if len(points) else np.zeros(3)
    axes = ["z"] if ws.planar else ["z", "x", "y"]
    sections = []
    for axis in axes:
        value = 0.0 if ws.planar else float(centre["xyz".index(axis)])
        image, extent = ws.slice(axis, value)
        sections.append(Slice(np.asarray(image), tuple(extent), axis, value, *_uv(axis, ws.planar)))
    main = sections[0]
    maps = []
    for quantity in ("manipulability", "inverse_condition"):
        image, extent = dmap.slice(main.axis, main.value, quantity=quantity, statistic="mean")
        maps.append(Slice(np.asarray(image), tuple(extent), main.axis, main.value, main.u, main.v))

    step(4)
    ik_counts = None
    if robot.ik_family is not None:
        poses = robot.fk(configurations(robot, ik_samples, seed + 1))
        ik_counts = np.array([len(robot.ik_all(T).q) for T in poses], dtype=int)
    else:
        reason = robot.ik_family_reason or "no closed form is known for this arm"
        notes.append(f"No closed-form inverse kinematics: {reason}. No IK solution counts.")

    step(5)
    qa, qb = _demo_ends(robot)
    tf = 2.0
    t = np.linspace(0.0, tf, 201)
    q, qd, qdd = quintic(qa, qb, tf).sample(t)
    tau = np.asarray(robot.inverse_dynamics(q, qd, qdd), dtype=float)
    trajectory = dict(t=t, q=q, qd=qd, qdd=qdd, tau=tau, q_a=qa, q_b=qb, tf=tf)

    pose_name, q_pose = _pose_configuration(robot)
    return ReportData(
        name=robot.name,
        summary=summary,
        dh_standard=_dh_table(robot, "standard", notes),
        dh_modified=_dh_table(robot, "modified", notes),
        joint_names=list(robot.joint_names),
        joint_kinds=list(robot.joint_kinds),
        qlim=np.asarray(robot.qlim, dtype=float),
        velocity_limits=np.asarray(robot.velocity_limits, dtype=float),
        effort_limits=effort,
        inertials=list(robot.link_inertials()),
        q_pose=q_pose,
        q_pose_name=pose_name,
        world_poses=np.asarray(robot.fk_all(q_pose)),
        tool_pose=np.asarray(robot.fk(q_pose)),
        sections=sections,
        convergence=tuple(np.asarray(a, dtype=float) for a in ws.convergence()),
        manipulability=maps[0],
        inverse_condition=maps[1],
        ik_counts=ik_counts,
        gravity_min=tau_g.min(axis=0),
        gravity_max=tau_g.max(axis=0),
        payload=payload,
        trajectory=trajectory,
        notes=notes,
    )
