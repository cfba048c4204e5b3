"""Force control against time and on the surface: the contact force with its command, and the
tool's path on a plane with the commanded one."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np


def plane_axes(normal: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Two unit vectors (u, v) spanning the plane of ``normal``, with (u, v, n) right-handed, as
    one sees the surface from its free side: v is world up projected into the plane (world y
    for a horizontal surface), u = v × n points to the right."""
    n = np.asarray(normal, dtype=float) / np.linalg.norm(normal)
    up = np.array([0.0, 0.0, 1.0]) if abs(n[2]) < 0.9 else np.array([0.0, 1.0, 0.0])
    v = up - n * (up @ n)
    v /= np.linalg.norm(v)
    return np.cross(v, n), v


def draw_forces(ax: Any, result: Any) -> None:
    """The force panel, N: with a force command, each contact point's force, the sensor's and
    the command along the command's direction (friction across it is left out); without one,
    their magnitudes."""
    t = np.asarray(result.t)
    names = list(result.contact_points) or [f"point {k + 1}" for k in range(result.contact_force.shape[1])]
    commanded = np.asarray(result.wrench_ref[:, :3])
    strengths = np.linalg.norm(commanded, axis=1)
    if np.any(strengths > 0):
        u = commanded[int(np.argmax(strengths))] / strengths.max()
        along, label = (lambda f: np.asarray(f) @ u), "force along the command (N)"
    else:
        along, label = (lambda f: np.linalg.norm(f, axis=-1)), "|f| on the surface (N)"
    for k, name in enumerate(names):
        ax.plot(t, along(result.contact_force[:, k]), label=f"contact at {name}")
    if np.any(result.wrench != 0):
        ax.plot(t, along(result.wrench[:, :3]), color="0.45", linewidth=0.7, label="sensed")
    if np.any(strengths > 0):
        ax.plot(t, along(commanded), "k--", linewidth=1.0, label="command")
    ax.set_ylabel(label)
    ax.legend(loc="lower right", fontsize=8)


def plot_contact(
    result: Any,
    robot: Any,
    plane: Any,
    path: str | Path | None = None,
    *,
    settle: float = 0.0,
    figsize: tuple[float, float] = (11, 4.6),
) -> Any:
    """Two panels for a run against ``plane``: the normal force on the surface against its
    command (N, with the sensed force) over time, and the tool's path in the plane's
    coordinates (mm) beside the commanded path (the forward kinematics of the joint reference),
    from ``settle`` s on. Returns the matplotlib Figure; saves it to ``path`` when given."""
    from matplotlib.figure import Figure

    t = np.asarray(result.t)
    n = np.asarray(plane.normal)
    origin = np.asarray(plane.point)
    u, v = plane_axes(n)
    fig = Figure(figsize=figsize, layout="constrained")
    force_ax, path_ax = fig.subplots(1, 2, width_ratios=[1.5, 1])
    normal_force = -(result.contact_force[:, 0] @ n)  # pressed into the surface: along −n
    force_ax.plot(t, normal_force, label="contact force")
    if np.any(result.wrench != 0):
        force_ax.plot(t, -(result.wrench[:, :3] @ n), color="0.45", linewidth=0.7, label="sensed")
    force_ax.plot(t, -(result.wrench_ref[:, :3] @ n), "k--", linewidth=1.0, label="command")
    force_ax.set_xlabel("t (s)")
    force_ax.set_ylabel("normal force on the surface (N)")
    force_ax.grid(True, alpha=0.3)
    force_ax.legend(loc="lower right", fontsize=8)
    after = t >= settle
    actual = result.x[after, :3, 3] - origin
    commanded = robot.fk(result.q_ref[after])[:, :3, 3] - origin
    path_ax.plot(actual @ u * 1e3, actual @ v * 1e3, linewidth=2.5, alpha=0.6, label="tool")
    path_ax.plot(commanded @ u * 1e3, commanded @ v * 1e3, "k--", linewidth=0.9, label="command")
    path_ax.set_aspect("equal", adjustable="datalim")
    path_ax.set_xlabel("across the surface, u (mm)")
    path_ax.set_ylabel("up the surface, v (mm)")
    path_ax.grid(True, alpha=0.3)
    path_ax.legend(loc="upper right", fontsize=8)
    path_ax.set_title(f"path on the surface, t ≥ {settle:g} s", fontsize=10)
    fig.suptitle(result.title or "force control")
    if path is not None:
        fig.savefig(path, dpi=110)
    return fig
