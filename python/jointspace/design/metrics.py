"""The figures of merit a design sweep can rank by (course §10): each a function of a robot
returning one number, deterministic for a given seed so that a sweep gives the same table
wherever it runs."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

#: A metric: (robot, samples, seed) -> float.
Metric = Callable[[Any, int, int], float]


def _configurations(robot: Any, samples: int, seed: int) -> np.ndarray:
    """Joint vectors drawn uniformly from ``robot.sample_ranges`` (the joint limits)."""
    ranges = robot.sample_ranges
    return np.random.default_rng(seed).uniform(ranges[:, 0], ranges[:, 1], size=(samples, robot.n))


def mean_manipulability(robot: Any, samples: int, seed: int) -> float:
    """Yoshikawa's w = √det(J Jᵀ) of the position rows (a planar arm's: x, y), averaged over
    uniform joint samples."""
    axes = "vx vy" if _planar(robot) else "translation"
    return float(np.mean(robot.manipulability(_configurations(robot, samples, seed), axes=axes)))


def _planar(robot: Any) -> bool:
    """Whether every tool position of a small sample lies in one horizontal plane (z constant)."""
    z = robot.fk(_configurations(robot, 64, 0))[:, 2, 3]
    return bool(np.ptp(z) < 1e-9)


def reach(robot: Any, samples: int, seed: int) -> float:
    """The largest distance from the base origin to the tool over uniform joint samples, m."""
    base = robot.base[:3, 3]
    tips = robot.fk(_configurations(robot, samples, seed))[:, :3, 3]
    return float(np.linalg.norm(tips - base, axis=1).max())


def reachable_volume(robot: Any, samples: int, seed: int) -> float:
    """The reachable workspace's volume (m³; m² for a planar arm) from ``samples`` joint samples
    on the default voxel grid (``robot.workspace``)."""
    return float(robot.workspace(samples=samples, seed=seed).reachable_volume)


def length_sum(robot: Any, samples: int, seed: int) -> float:
    """The course's length sum L to the tool point (``robot.length_sum().total``), m."""
    return float(robot.length_sum().total)


def structural_length_index(robot: Any, samples: int, seed: int) -> float:
    """Q_L = L / ∛W (planar: L / √A); smaller is better."""
    return float(robot.structural_length_index(robot.workspace(samples=samples, seed=seed)))


def gci(robot: Any, samples: int, seed: int) -> float:
    """Gosselin and Angeles' global conditioning index of the position rows over the workspace."""
    return float(robot.workspace(samples=samples, seed=seed).dexterity_map().gci)


def peak_payload(robot: Any, samples: int, seed: int) -> float:
    """The largest payload (kg) the effort limits hold after gravity, over joint samples."""
    return float(np.max(robot.payload_capacity(_configurations(robot, samples, seed))))


#: The metrics known by name.
METRICS: dict[str, Metric] = {
    "mean_manipulability": mean_manipulability,
    "reach": reach,
    "reachable_volume": reachable_volume,
    "length_sum": length_sum,
    "structural_length_index": structural_length_index,
    "gci": gci,
    "peak_payload": peak_payload,
}


def resolve(metric: str | Metric) -> tuple[str, Metric]:
    """(name, function) of a metric given by name or as a callable ``f(robot, samples, seed)``."""
    if callable(metric):
        return getattr(metric, "__name__", "metric"), metric
    if metric not in METRICS:
        known = ", ".join(sorted(METRICS))
        raise KeyError(
            f"unknown metric {metric!r}; known: {known}, or pass a function f(robot, samples, seed)"
        )
    return metric, METRICS[metric]
