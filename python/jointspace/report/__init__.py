"""A design report of one robot as a single self-contained HTML file (course §10):
``jointspace report ROBOT -o report.html``, or from Python::

    import jointspace as js
    from jointspace.report import build_report

    report = build_report(js.models.load("puma560"), samples=20_000)
    report.summary.reachable_volume   # the numbers
    report.write("puma560.html")      # the page, figures inlined

:mod:`.data` gathers the numbers, :mod:`.figures` draws them (matplotlib ``Figure``, no
pyplot), :mod:`.html` lays out the page.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from .data import Progress, ReportData, Summary, gather

__all__ = ["Report", "Summary", "build_report"]


@dataclass
class Report:
    """A robot's design report: :attr:`data` (every number and array), :attr:`summary` (the
    headline numbers), :meth:`html` (the page) and :meth:`write`."""

    data: ReportData

    @property
    def summary(self) -> Summary:
        return self.data.summary

    def html(self) -> str:
        """The report as one self-contained HTML document (figures as base64 PNG)."""
        from . import figures, html

        return html.page(self.data, figures.render_all(self.data))

    def write(self, path: str | Path) -> Path:
        """Writes :meth:`html` to ``path``; returns the path."""
        path = Path(path)
        path.write_text(self.html(), encoding="utf-8")
        return path


def build_report(
    robot: Any,
    samples: int = 20_000,
    seed: int = 0,
    *,
    joint_samples: int = 500,
    ik_samples: int = 200,
    progress: Progress | None = None,
) -> Report:
    """The design report of ``robot``: a workspace from ``samples`` joint samples (seeded by
    ``seed``), payload and gravity over ``joint_samples`` configurations, IK solution counts at
    ``ik_samples`` poses. ``progress(k, steps, what)`` is called before each step."""
    return Report(
        gather(
            robot,
            samples=samples,
            seed=seed,
            joint_samples=joint_samples,
            ik_samples=ik_samples,
            progress=progress,
        )
    )
