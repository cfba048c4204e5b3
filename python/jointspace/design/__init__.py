"""Design analysis (course §10): figures of merit of a robot and sweeps over designs, on this
machine or a Dask cluster.

- :func:`sweep`: score ``make_robot(**params)`` over a parameter grid by metrics and mark the
  best; ``scheduler=`` sends it to a Dask cluster (``pip install 'jointspace[design]'``);
- :class:`DhTemplate`: a DH table whose entries name parameters — a family of designs;
- :data:`METRICS`: the metrics known by name (``mean_manipulability``, ``reach``); any function
  ``f(robot, samples, seed) -> float`` is a metric too.
"""

from __future__ import annotations

from .metrics import METRICS, Metric
from .sweep import SweepResult, grid_points, sweep
from .template import DhTemplate

__all__ = ["METRICS", "DhTemplate", "Metric", "SweepResult", "grid_points", "sweep"]
