"""Design analysis (course §10): figures of merit of a robot and sweeps over designs, on this
machine or a Dask cluster.

- :func:`sweep`: score ``make_robot(**params)`` over a parameter grid by metrics and mark the
  best; ``scheduler=`` sends it to a Dask cluster (``pip install 'jointspace[design]'``);
- :class:`DhTemplate`: a DH table whose entries name parameters — a family of designs;
- :data:`METRICS`: the metrics known by name (``mean_manipulability``, ``reach``,
  ``reachable_volume``, ``length_sum``, ``structural_length_index``, ``gci``, ``peak_payload``);
  any function ``f(robot, samples, seed) -> float`` is a metric too;
- :func:`requirements`: a robot against a task (its DOF, payload, speed and resolution).

The analyses themselves are the robot's methods, computed in Rust: ``robot.workspace(...)``
(a :class:`jointspace._core.Workspace`: volume with its standard error and convergence,
slices, boundary, the dexterous fractions, dexterity maps with the GCI),
``robot.length_sum()``, ``robot.structural_length_index(ws)``,
``robot.isotropic_configuration()``, ``robot.classify_singularity(q)``,
``robot.payload_capacity(q)``, ``robot.max_tool_speed(q, u)``,
``robot.positioning_resolution(q, sensors)``, ``robot.task_fit(axes)``.
"""

from __future__ import annotations

from .metrics import METRICS, Metric
from .requirements import Requirements, requirements
from .sweep import SweepResult, grid_points, sweep
from .template import DhTemplate

__all__ = [
    "METRICS",
    "DhTemplate",
    "Metric",
    "Requirements",
    "SweepResult",
    "grid_points",
    "requirements",
    "sweep",
]
