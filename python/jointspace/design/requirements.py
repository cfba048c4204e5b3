"""A robot against a task's requirements (course §10): the task's degrees of freedom, the
payload it must carry, the tool speed it needs and the positioning resolution of its sensors."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from .metrics import _configurations

#: The task axes of the course's examples, in ``TaskAxes`` names (world axes at the tool).
TASKS = {
    "circuit assembly": "vx vy vz wz",  # x, y, z and yaw
    "haptic positioning": "vx vy vz",  # 3-DoF positioning
    "spatial": "all",
}


@dataclass(frozen=True)
class Requirements:
    """How a robot meets a task. ``task_dof``/``robot_dof``/``redundancy`` = n − m;
    ``full_rank_fraction``: of the sampled configurations where the task rows of J have rank m;
    ``payload``: the required mass (kg) and ``payload_fraction`` of the samples that hold it;
    ``speed``: the required tool speed (m/s) along ``direction`` and ``speed_fraction`` of the
    samples that reach it; ``resolution``: the worst position resolution (m) over the samples
    with the sensors given (None without)."""

    task_dof: int
    robot_dof: int
    redundancy: int
    full_rank_fraction: float
    payload: float
    payload_fraction: float
    speed: float
    direction: tuple[float, float, float]
    speed_fraction: float
    resolution: float | None

    def __str__(self) -> str:
        lines = [
            f"task DOF {self.task_dof} of the robot's {self.robot_dof} (redundancy {self.redundancy}); "
            f"the task rows have full rank at {100 * self.full_rank_fraction:.1f} % of the configurations",
            f"payload {self.payload:g} kg held at {100 * self.payload_fraction:.1f} %",
            f"tool speed {self.speed:g} m/s along {self.direction} reached at "
            f"{100 * self.speed_fraction:.1f} %",
        ]
        if self.resolution is not None:
            lines.append(f"worst position resolution {self.resolution * 1e6:.1f} µm")
        return "\n".join(lines)


def requirements(
    robot: Any,
    task: str = "spatial",
    *,
    payload: float = 0.0,
    speed: float = 0.0,
    direction: Sequence[float] = (1.0, 0.0, 0.0),
    sensors: Sequence[Any] | None = None,
    samples: int = 2000,
    seed: int = 0,
) -> Requirements:
    """How ``robot`` meets a task: ``task`` is a name of :data:`TASKS` or task axes
    (``"vx vy vz wz"``); ``payload`` (kg) at the tool; ``speed`` (m/s) along the world
    ``direction``; ``sensors`` (one ``Encoder``/``Potentiometer`` per joint) for the
    resolution; over ``samples`` seeded configurations within the joint limits."""
    axes = TASKS.get(task, task)
    m, redundancy, full_rank, _ = robot.task_fit(axes, samples=samples, seed=seed)
    q = _configurations(robot, samples, seed)
    holds = np.asarray(robot.payload_capacity(q)) >= payload
    reaches = np.asarray(robot.max_tool_speed(q, [float(d) for d in direction])) >= speed
    resolution = None
    if sensors is not None:
        resolution = max(
            robot.positioning_resolution(row, list(sensors))[1] for row in q[: min(samples, 200)]
        )
    return Requirements(
        task_dof=m,
        robot_dof=robot.n,
        redundancy=redundancy,
        full_rank_fraction=full_rank / samples,
        payload=float(payload),
        payload_fraction=float(holds.mean()),
        speed=float(speed),
        direction=tuple(float(d) for d in direction),
        speed_fraction=float(reaches.mean()),
        resolution=resolution,
    )
