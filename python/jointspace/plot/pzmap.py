"""Pole-zero map of a transfer function: × poles, ○ zeros in the s-plane (course §7)."""

from __future__ import annotations

from typing import Any

import numpy as np


def plot_pzmap(
    poles: Any,
    zeros: Any,
    *,
    path: str | None = None,
    title: str | None = None,
    subtitle: str | None = None,
    figsize=(6.4, 5.6),
) -> Any:
    """The s-plane with poles as × and zeros as ○, the imaginary axis (stability boundary) and
    the real axis, repeated roots annotated with their multiplicity. Built on
    ``matplotlib.figure.Figure`` (no pyplot): headless-safe. ``subtitle`` (e.g. the formula of
    G(s)) is set in smaller type under the title and wrapped when long. Returns the Figure; saves it to
    ``path`` when given."""
    from matplotlib.figure import Figure

    p = np.atleast_1d(np.asarray(poles, dtype=complex))
    z = np.atleast_1d(np.asarray(zeros, dtype=complex))
    fig = Figure(figsize=figsize, layout="constrained")
    ax = fig.subplots()
    points = np.concatenate([p, z])
    # The view: every root and the imaginary axis, with a margin; Im symmetric about 0.
    re = np.concatenate([points.real, [0.0]])
    half_height = float(np.max(np.abs(points.imag))) if points.size else 0.0
    width = float(re.max() - re.min())
    pad = 0.2 * max(width, 2 * half_height, 1.0)
    x_lo, x_hi = float(re.min()) - pad, float(re.max()) + pad
    y_lim = max(half_height + pad, 0.5 * (x_hi - x_lo) * 0.6)
    ax.axvspan(0, x_hi, color="#d62728", alpha=0.05, lw=0)
    ax.axhline(0, color="0.55", lw=0.8)
    ax.axvline(0, color="0.25", lw=1.2, label="imaginary axis (Re s = 0)")
    if p.size:
        ax.plot(p.real, p.imag, "x", color="C0", ms=10, mew=2.2, label=f"poles ({p.size})", ls="none")
    if z.size:
        ax.plot(
            z.real, z.imag, "o", mfc="none", mec="C3", ms=10, mew=2.0, label=f"zeros ({z.size})", ls="none"
        )
    for roots in (p, z):
        values, counts = np.unique(np.round(roots, 9), return_counts=True)
        for v, c in zip(values, counts, strict=True):
            if c > 1:
                ax.annotate(
                    f"×{c}" if roots is p else f"○{c}",
                    (v.real, v.imag),
                    xytext=(7, 7),
                    textcoords="offset points",
                )
    ax.set_xlim(x_lo, x_hi)
    ax.set_ylim(-y_lim, y_lim)
    ax.set_xlabel("Re s (1/s)")
    ax.set_ylabel("Im s (rad/s)")
    ax.grid(alpha=0.25)
    ax.text(
        0.98,
        0.02,
        "unstable half-plane",
        transform=ax.transAxes,
        ha="right",
        va="bottom",
        fontsize=8,
        color="#d62728",
    )
    ax.legend(loc="upper left", fontsize=8)
    fig.suptitle(title or "pole-zero map", fontsize=13)
    if subtitle:
        import textwrap

        ax.set_title("\n".join(textwrap.wrap(subtitle, 70)), fontsize=9, color="0.25")
    if path is not None:
        fig.savefig(path, dpi=110)
    return fig
