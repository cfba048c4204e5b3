"""A closed-loop run against time: tracking error, joint torques and motor currents."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np


def _error_unit(result: Any) -> tuple[np.ndarray, str]:
    """The tracking error in the unit that keeps its axis readable: rad, mrad, µrad or nrad
    (of revolute joints; the same multiples of metres for prismatic ones)."""
    err = np.asarray(result.error)
    peak = float(np.abs(err).max()) if err.size else 0.0
    for scale, unit in ((1.0, "rad"), (1e-3, "mrad"), (1e-6, "µrad")):
        if peak >= scale:
            return err / scale, unit
    return err / 1e-9, "nrad"


def plot_sim(result: Any, path: str | Path | None = None, *, figsize: tuple[float, float] = (8.5, 8)) -> Any:
    """Stacked panels against t for a ``SimResult``: joint positions with their reference
    (dashed), the tracking error e = q_ref − q, the applied torques, the motor currents when
    any joint has a motor, and the contact forces with their command when anything touched. A
    line per joint in one colour across panels. Built on ``matplotlib.figure.Figure`` (no
    pyplot): headless-safe. Returns the Figure; saves it to ``path`` when given."""
    from matplotlib.figure import Figure

    t = np.asarray(result.t)
    n = result.n
    names = list(result.joint_names) or [f"joint {j + 1}" for j in range(n)]
    has_current = bool(np.any(np.asarray(result.current) != 0))
    has_force = bool(getattr(result, "touched", False) or np.any(getattr(result, "wrench_ref", 0) != 0))
    rows = 3 + has_current + has_force
    fig = Figure(figsize=(figsize[0], figsize[1] * rows / 4 + 1), layout="constrained")
    axes = fig.subplots(rows, 1, sharex=True)
    colours = [f"C{j % 10}" for j in range(n)]
    for j in range(n):
        axes[0].plot(t, result.q[:, j], color=colours[j], label=names[j])
        axes[0].plot(t, result.q_ref[:, j], color=colours[j], linestyle="--", linewidth=0.9)
    axes[0].set_ylabel("q (rad or m)\n— plant, -- reference")
    err, unit = _error_unit(result)
    for j in range(n):
        axes[1].plot(t, err[:, j], color=colours[j])
    axes[1].axhline(0.0, color="0.6", linewidth=0.6)
    axes[1].set_ylabel(f"error q_ref − q ({unit})")
    for j in range(n):
        axes[2].plot(t, result.tau[:, j], color=colours[j])
    axes[2].set_ylabel("τ (N·m or N)")
    if has_current:
        for j in range(n):
            axes[3].plot(t, result.current[:, j], color=colours[j])
        axes[3].set_ylabel("motor current (A)")
    if has_force:
        from .contact import draw_forces

        draw_forces(axes[-1], result)
    axes[-1].set_xlabel("t (s)")
    for ax in axes:
        ax.grid(True, alpha=0.3)
    axes[0].legend(loc="upper right", fontsize=8, ncol=min(n, 4))
    peak = float(np.abs(result.error).max()) if result.error.size else 0.0
    fig.suptitle(f"{result.title}   (max |error| {peak:.3g} rad)" if result.title else "closed loop")
    if path is not None:
        fig.savefig(path, dpi=110)
    return fig
