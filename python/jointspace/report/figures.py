"""The report's pictures: matplotlib ``Figure`` objects (no pyplot, no global state) rendered
to PNG and inlined as base64 data URIs."""

from __future__ import annotations

import base64
import io
from typing import Any

import numpy as np

from .data import ReportData, Slice

DPI = 100


def _figure(width: float = 6.4, height: float = 4.4) -> Any:
    from matplotlib.figure import Figure

    return Figure(figsize=(width, height), dpi=DPI, layout="constrained")


def data_uri(fig: Any) -> str:
    """The figure as a ``data:image/png;base64,...`` URI."""
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=DPI)
    return "data:image/png;base64," + base64.b64encode(buffer.getvalue()).decode("ascii")


def _volume_unit(data: ReportData) -> str:
    return "m²" if data.summary.planar else "m³"


def arm(data: ReportData) -> Any:
    """The arm at its drawing configuration: links through the frame origins, the link frames
    as RGB triads and the tool triad."""
    fig = _figure(6.0, 5.6)
    ax = fig.add_subplot(projection="3d")
    poses = data.world_poses
    tool = data.tool_pose
    origins = np.vstack([poses[:, :3, 3], tool[None, :3, 3]])
    reach = max(float(np.ptp(origins, axis=0).max()), 1e-3)
    ax.plot(*origins.T, "-o", color="#444444", lw=4, ms=6, mfc="#f0a030", label="links and joints")
    scale = 0.12 * reach
    colors = ("#d62728", "#2ca02c", "#1f77b4")
    for pose in poses:
        for k in range(3):
            ax.plot(
                *np.column_stack([pose[:3, 3], pose[:3, 3] + scale * pose[:3, k]]), color=colors[k], lw=1.2
            )
    for k, label in enumerate(("x axis", "y axis", "z axis")):
        ax.plot(
            *np.column_stack([tool[:3, 3], tool[:3, 3] + 1.6 * scale * tool[:3, k]]),
            color=colors[k],
            lw=3,
            label=f"frame {label}",
        )
    ax.text(*(tool[:3, 3] + 0.05 * reach), "tool", fontsize=9, weight="bold")
    centre = (origins.max(axis=0) + origins.min(axis=0)) / 2
    half = 0.6 * reach
    ax.set_xlim(centre[0] - half, centre[0] + half)
    ax.set_ylim(centre[1] - half, centre[1] + half)
    ax.set_zlim(centre[2] - half, centre[2] + half)
    ax.set_box_aspect((1, 1, 1))
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    if data.summary.planar:
        ax.view_init(elev=55, azim=-60)
    deg = ", ".join(f"{v:.0f}" for v in np.degrees(data.q_pose))
    ax.set_title(f"{data.name} at {data.q_pose_name} = [{deg}] (deg / m)", fontsize=10)
    ax.legend(loc="upper left", fontsize=8)
    return fig


def _image(ax: Any, fig: Any, section: Slice, label: str, cmap: str, **kw: Any) -> None:
    image = np.ma.masked_invalid(section.image)
    im = ax.imshow(image, origin="lower", extent=section.extent, cmap=cmap, aspect="equal", **kw)
    fig.colorbar(im, ax=ax, label=label, shrink=0.85)
    ax.set_xlabel(f"{section.u} (m)")
    ax.set_ylabel(f"{section.v} (m)")


def _plane(section: Slice, planar: bool) -> str:
    return "the plane of motion" if planar else f"{section.axis} = {section.value:.3f} m"


def sections(data: ReportData) -> Any:
    """The workspace's voxel hit counts in cross-sections (one for a planar arm, three else)."""
    n = len(data.sections)
    fig = _figure(3.7 * n + 0.4, 3.6) if n > 1 else _figure(5.6, 4.6)
    for k, section in enumerate(data.sections):
        ax = fig.add_subplot(1, n, k + 1)
        hits = np.where(section.image > 0, section.image, np.nan)
        shown = Slice(hits, section.extent, section.axis, section.value, section.u, section.v)
        _image(ax, fig, shown, "hits", "viridis")
        ax.set_title(f"section at {_plane(section, data.summary.planar)}", fontsize=10)
    fig.suptitle(
        f"Reachable workspace: {data.summary.samples} joint samples, voxel {data.summary.voxel:.3f} m "
        "(blank = not reached)",
        fontsize=11,
    )
    return fig


def convergence(data: ReportData) -> Any:
    """The volume estimate against the number of joint samples."""
    fig = _figure(6.0, 3.8)
    ax = fig.add_subplot()
    n, volume = data.convergence
    ax.semilogx(n, volume, "-o", ms=3, label="volume estimate")
    s = data.summary
    ax.axhline(s.reachable_volume, color="0.4", ls="--", lw=1, label=f"final: {s.reachable_volume:.4g}")
    if s.volume_error > 0:
        ax.axhspan(
            s.reachable_volume - s.volume_error,
            s.reachable_volume + s.volume_error,
            color="0.8",
            alpha=0.6,
            label="± standard error",
        )
    ax.set_xlabel("joint samples")
    ax.set_ylabel(f"reachable volume ({_volume_unit(data)})")
    ax.set_title("Convergence of the reachable volume")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(loc="lower right", fontsize=8)
    return fig


def dexterity(data: ReportData) -> Any:
    """Mean manipulability and mean inverse condition number over the main cross-section."""
    fig = _figure(9.2, 4.3)
    planar = data.summary.planar
    w_unit = "m²" if planar else "m³"
    for k, (section, label, title) in enumerate(
        (
            (data.manipulability, f"mean manipulability w ({w_unit})", "manipulability"),
            (data.inverse_condition, "mean 1/κ (0 singular … 1 isotropic)", "inverse condition number"),
        )
    ):
        ax = fig.add_subplot(1, 2, k + 1)
        _image(ax, fig, section, label, "magma", vmin=0.0)
        ax.set_title(f"{title}, {_plane(section, planar)}", fontsize=10)
    fig.suptitle(f"Dexterity of the position rows (GCI = {data.summary.gci:.4f})", fontsize=11)
    return fig


def ik_counts(data: ReportData) -> Any | None:
    """Histogram of the number of closed-form IK solutions at sampled reachable poses."""
    if data.ik_counts is None:
        return None
    fig = _figure(6.0, 3.8)
    ax = fig.add_subplot()
    counts = data.ik_counts
    top = int(counts.max()) if counts.size else 0
    ax.hist(counts, bins=np.arange(-0.5, top + 1.5, 1.0), rwidth=0.8, color="#4c72b0")
    ax.set_xticks(range(top + 1))
    ax.set_xlabel("number of IK solutions within the joint limits")
    ax.set_ylabel("poses")
    ax.set_title(f"Closed-form IK ({data.summary.ik_family}) at {counts.size} sampled poses")
    ax.grid(True, axis="y", alpha=0.3)
    return fig


def gravity(data: ReportData) -> Any:
    """Per-joint range of the gravity torque over joint samples, against the effort limits."""
    fig = _figure(6.4, 4.0)
    ax = fig.add_subplot()
    n = len(data.gravity_min)
    x = np.arange(1, n + 1)
    ax.bar(
        x,
        data.gravity_max - data.gravity_min,
        bottom=data.gravity_min,
        width=0.6,
        color="#55a868",
        label="gravity torque range over samples",
    )
    limited = np.isfinite(data.effort_limits)
    if limited.any():
        for k, (xi, limit) in enumerate(zip(x[limited], data.effort_limits[limited], strict=True)):
            ax.hlines(
                [-limit, limit],
                xi - 0.4,
                xi + 0.4,
                colors="#c44e52",
                lw=2,
                label=None if k else "± effort limit",
            )
    ax.axhline(0.0, color="0.3", lw=0.8)
    ax.set_xticks(x, [f"{k}" for k in x])
    ax.set_xlabel("joint")
    ax.set_ylabel("gravity torque (N·m or N)")
    title = "Gravity torques over the joint ranges"
    ax.set_title(title + ("" if limited.any() else " (no effort limits in the model)"), fontsize=10)
    ax.grid(True, axis="y", alpha=0.3)
    ax.legend(fontsize=8)
    return fig


def payload(data: ReportData) -> Any | None:
    """Histogram of the payload capacity over joint samples (None when no limit binds)."""
    finite = data.payload[np.isfinite(data.payload)]
    if finite.size == 0:
        return None
    fig = _figure(6.0, 3.8)
    ax = fig.add_subplot()
    ax.hist(finite, bins=30, color="#8172b2")
    ax.set_xlabel("payload capacity at the tool (kg)")
    ax.set_ylabel("joint samples")
    ax.set_title(f"Payload capacity over {data.payload.size} joint samples")
    ax.grid(True, axis="y", alpha=0.3)
    return fig


def trajectory(data: ReportData) -> Any:
    """Joint positions and inverse-dynamics torques along the demo quintic move."""
    traj = data.trajectory
    fig = _figure(9.2, 4.0)
    axq = fig.add_subplot(1, 2, 1)
    axt = fig.add_subplot(1, 2, 2)
    t = traj["t"]
    for j in range(traj["q"].shape[1]):
        revolute = data.joint_kinds[j] == "revolute"
        axq.plot(t, np.degrees(traj["q"][:, j]) if revolute else traj["q"][:, j], label=f"joint {j + 1}")
        axt.plot(t, traj["tau"][:, j], label=f"joint {j + 1}")
        limit = data.effort_limits[j]
        if np.isfinite(limit) and abs(limit) < 5 * np.abs(traj["tau"]).max():
            axt.axhline(limit, color=axt.lines[-1].get_color(), ls=":", lw=1)
    axq.set_xlabel("time (s)")
    axq.set_ylabel("q (deg; m for prismatic)")
    axq.set_title("Quintic move, joint positions", fontsize=10)
    axt.set_xlabel("time (s)")
    axt.set_ylabel("τ (N·m; N for prismatic)")
    axt.set_title("Inverse dynamics torques (with gravity)", fontsize=10)
    for ax in (axq, axt):
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7, ncol=2)
    return fig


def render_all(data: ReportData) -> dict[str, str | None]:
    """Every figure as a data URI (None where the figure does not apply)."""
    makers = {
        "arm": arm,
        "sections": sections,
        "convergence": convergence,
        "dexterity": dexterity,
        "ik_counts": ik_counts,
        "gravity": gravity,
        "payload": payload,
        "trajectory": trajectory,
    }
    out: dict[str, str | None] = {}
    for key, make in makers.items():
        fig = make(data)
        out[key] = None if fig is None else data_uri(fig)
    return out
