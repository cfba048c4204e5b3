"""The report page: one self-contained HTML file (inline CSS, images as data URIs, no
scripts or external references), so it opens offline from a file URL."""

from __future__ import annotations

import html
import math
from typing import Any

import numpy as np

from .data import ReportData

CSS = """
body { font-family: system-ui, -apple-system, "Segoe UI", Roboto, sans-serif; margin: 0;
       color: #1d1d1f; background: #fafafa; line-height: 1.45; }
main { max-width: 1000px; margin: 0 auto; padding: 24px 28px 48px; background: #fff; }
h1 { font-size: 1.7em; margin: 0 0 4px; }
h2 { font-size: 1.25em; margin: 32px 0 8px; border-bottom: 2px solid #e4e4e8; padding-bottom: 4px; }
h3 { font-size: 1.05em; margin: 18px 0 6px; }
p.sub { color: #666; margin: 0 0 16px; }
table { border-collapse: collapse; margin: 8px 0 12px; font-size: 0.92em; }
th, td { border: 1px solid #d8d8de; padding: 4px 10px; text-align: left; vertical-align: top; }
thead th { background: #f0f0f4; }
td.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
table.summary th { background: #f6f6f9; font-weight: 600; white-space: nowrap; }
table.summary td.note { color: #555; font-size: 0.9em; }
pre { background: #f4f4f7; padding: 10px 12px; overflow-x: auto; font-size: 0.82em; border-radius: 4px; }
figure { margin: 12px 0 20px; }
figure img { max-width: 100%; height: auto; border: 1px solid #eee; }
figcaption { color: #555; font-size: 0.9em; margin-top: 4px; }
p.note { background: #fff8e1; border-left: 4px solid #f0b400; padding: 6px 10px; }
.two { display: flex; flex-wrap: wrap; gap: 16px; align-items: flex-start; }
.two > * { flex: 1 1 440px; min-width: 0; }
"""


def fmt(value: float, digits: int = 6) -> str:
    """A number as the report prints it: ``digits`` significant digits, "∞" for infinity."""
    if value is None:
        return "—"
    if math.isinf(value):
        return "∞" if value > 0 else "−∞"
    if math.isnan(value):
        return "n/a"
    return f"{value:.{digits}g}"


def _e(text: Any) -> str:
    return html.escape(str(text))


def _summary_rows(data: ReportData) -> list[tuple[str, str, str, str]]:
    """(key, label, value text, note) of each summary row; the keys name the cells for tests."""
    s = data.summary
    unit = "m²" if s.planar else "m³"
    payload_note = (
        "no effort limits in the model: gravity never saturates a joint"
        if not s.has_effort_limits
        else (
            "no effort limit binds" if math.isinf(s.peak_payload) else "largest point mass over joint samples"
        )
    )
    return [
        ("dof", "Degrees of freedom", str(s.dof), ", ".join(data.joint_kinds)),
        ("ik_family", "Closed-form IK family", _e(s.ik_family or "none"), _e(s.ik_family_reason or "")),
        ("length_sum", "Length sum L (m)", fmt(s.length_sum), "to the tool point"),
        (
            "length_sum_table",
            "L of the DH table (m)",
            fmt(s.length_sum_table),
            "Σ (a_{i−1} + d_i) over the modified DH table",
        ),
        (
            "structural_length_index",
            "Structural length index Q_L",
            fmt(s.structural_length_index),
            f"L / {'√A' if s.planar else '∛W'}; smaller is better",
        ),
        (
            "reachable_volume",
            f"Reachable volume ({unit})",
            fmt(s.reachable_volume),
            f"{s.samples} joint samples, voxel {s.voxel:.4g} m",
        ),
        (
            "volume_error",
            f"Standard error of the volume ({unit})",
            fmt(s.volume_error),
            f"± {fmt(s.volume_error, 3)} {unit}"
            + (
                " (Workspace.volume_error gave exactly 0 at this sample count)" if s.volume_error == 0 else ""
            ),
        ),
        (
            "dexterous_volume_full",
            f"Dexterous volume, all orientations ({unit})",
            fmt(s.dexterous_volume_full),
            "voxels reaching all 32 test orientations",
        ),
        (
            "dexterous_volume_half",
            f"Dexterous volume, half the orientations ({unit})",
            fmt(s.dexterous_volume_half),
            "voxels reaching ≥ 50 % of 32 orientations",
        ),
        (
            "gci",
            "Global conditioning index GCI",
            fmt(s.gci),
            "mean 1/κ of the position rows over the workspace",
        ),
        ("peak_payload", "Peak payload (kg)", fmt(s.peak_payload), payload_note),
        ("reach", "Reach (m)", fmt(s.reach), "largest base-to-tool distance over joint samples"),
    ]


def summary_table(data: ReportData) -> str:
    rows = "".join(
        f'<tr><th scope="row">{label}</th><td class="num" data-key="{key}">{value}</td>'
        f'<td class="note">{note}</td></tr>'
        for key, label, value, note in _summary_rows(data)
    )
    return f'<table class="summary" id="summary"><tbody>{rows}</tbody></table>'


def _table(head: list[str], rows: list[list[str]], numeric_from: int = 1) -> str:
    h = "".join(f"<th>{_e(c)}</th>" for c in head)
    body = "".join(
        "<tr>"
        + "".join(f"<td{' class=num' if i >= numeric_from else ''}>{c}</td>" for i, c in enumerate(r))
        + "</tr>"
        for r in rows
    )
    return f"<table><thead><tr>{h}</tr></thead><tbody>{body}</tbody></table>"


def dh_section(table: Any, convention: str) -> str:
    if table is None:
        return f"<p class=note>No {convention} DH table for this model.</p>"
    return f"<h3>{convention.capitalize()} DH</h3><pre>{_e(table.text.rstrip())}</pre>"


def _limit(value: float, unit: str) -> str:
    return "none" if math.isinf(value) else f"{fmt(value, 4)} {unit}"


def limits_table(data: ReportData) -> str:
    rows = []
    for j, (name, kind) in enumerate(zip(data.joint_names, data.joint_kinds, strict=True)):
        lo, hi = data.qlim[j]
        if kind == "revolute":
            lim = f"[{fmt(np.degrees(lo), 5)}, {fmt(np.degrees(hi), 5)}] deg"
            vel, eff = _limit(data.velocity_limits[j], "rad/s"), _limit(data.effort_limits[j], "N·m")
        else:
            lim = f"[{fmt(lo, 5)}, {fmt(hi, 5)}] m"
            vel, eff = _limit(data.velocity_limits[j], "m/s"), _limit(data.effort_limits[j], "N")
        rows.append([str(j + 1), _e(name), kind, lim, vel, eff])
    return _table(["joint", "name", "kind", "position limits", "velocity limit", "effort limit"], rows, 3)


def inertial_table(data: ReportData) -> str:
    rows = []
    for j, (mass, com, inertia) in enumerate(data.inertials):
        com_text = ", ".join(fmt(v, 4) for v in np.asarray(com))
        I = np.asarray(inertia)
        i_text = ", ".join(fmt(I[a, b], 4) for a, b in ((0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)))
        rows.append([str(j + 1), fmt(mass, 5), f"({com_text})", f"({i_text})"])
    return _table(
        [
            "link",
            "mass (kg)",
            "centre of mass in the link frame (m)",
            "inertia about the COM: Ixx, Iyy, Izz, Ixy, Ixz, Iyz (kg·m²)",
        ],
        rows,
    )


def _figure(uri: str | None, alt: str, caption: str, missing: str) -> str:
    if uri is None:
        return f"<p class=note>{_e(missing)}</p>"
    return f'<figure><img src="{uri}" alt="{_e(alt)}"><figcaption>{caption}</figcaption></figure>'


def page(data: ReportData, images: dict[str, str | None]) -> str:
    """The whole HTML document."""
    s = data.summary
    unit = "m²" if s.planar else "m³"
    notes = "".join(f"<p class=note>{_e(n)}</p>" for n in data.notes)
    payload_missing = (
        "Payload map: the model has no effort limits, so the payload capacity is unbounded (∞) everywhere."
        if not s.has_effort_limits
        else "Payload map: no effort limit binds at any sampled configuration (capacity ∞)."
    )
    traj = data.trajectory
    qa = ", ".join(fmt(v, 3) for v in traj["q_a"])
    qb = ", ".join(fmt(v, 3) for v in traj["q_b"])
    body = f"""
<h1>Design report: {_e(data.name)}</h1>
<p class=sub>jointspace design analysis (course §10) · {s.dof} joints · {s.samples} workspace samples</p>
{notes}
<h2>Summary</h2>
{summary_table(data)}
<h2>The arm</h2>
<div class=two>
{
        _figure(
            images["arm"],
            "3-D drawing of the arm",
            f"The arm at {_e(data.q_pose_name)}: links through the frame "
            "origins, link frames as red/green/blue triads (x/y/z), the tool's triad drawn thicker.",
            "",
        )
    }
</div>
<h2>Kinematic parameters</h2>
{dh_section(data.dh_standard, "standard")}
{dh_section(data.dh_modified, "modified")}
<h3>Joint limits</h3>
{limits_table(data)}
<h3>Inertial parameters</h3>
{inertial_table(data)}
<h2>Workspace</h2>
{
        _figure(
            images["sections"],
            "workspace cross-sections",
            "Voxel hit counts of the Monte-Carlo workspace in "
            "cross-sections through the middle of the reachable region.",
            "",
        )
    }
{
        _figure(
            images["convergence"],
            "volume convergence",
            f"The reachable-volume estimate ({unit}) as the number "
            "of joint samples grows; the band is ± one standard error of the final estimate.",
            "",
        )
    }
<h2>Dexterity</h2>
{
        _figure(
            images["dexterity"],
            "manipulability and condition maps",
            "Mean manipulability and mean inverse "
            "condition number of the position Jacobian per voxel in the main cross-section "
            "(blank: no samples).",
            "",
        )
    }
<h2>Inverse kinematics</h2>
{
        _figure(
            images["ik_counts"],
            "IK solution counts",
            "How many closed-form solutions ik_all returns at poses "
            "reached by random joint samples (always at least one).",
            "No closed-form IK: no solution counts.",
        )
    }
<h2>Statics: gravity and payload</h2>
{
        _figure(
            images["gravity"],
            "gravity torque envelope",
            "Range (min to max) of each joint's gravity torque over "
            "random joint samples, with the effort limits where the model has them.",
            "",
        )
    }
{
        _figure(
            images["payload"],
            "payload capacity histogram",
            "The largest point mass at the tool the effort "
            "limits hold after the arm's own weight, over random joint samples.",
            payload_missing,
        )
    }
<h2>Dynamics along a demo trajectory</h2>
{
        _figure(
            images["trajectory"],
            "trajectory torques",
            f"Quintic move in {fmt(traj['tf'], 3)} s from q = [{qa}] to "
            f"q = [{qb}] (rad / m); torques from inverse dynamics with gravity."
            + (" Dotted lines: effort limits." if s.has_effort_limits else ""),
            "",
        )
    }
"""
    return (
        "<!DOCTYPE html>\n<html lang=en><head><meta charset=utf-8>"
        '<meta name=viewport content="width=device-width, initial-scale=1">'
        f"<title>jointspace report: {_e(data.name)}</title><style>{CSS}</style></head>"
        f"<body><main>{body}</main></body></html>\n"
    )
