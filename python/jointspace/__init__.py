"""jointspace: serial robot manipulators after Craig's *Introduction to Robotics*.

A Rust core with a numpy front::

    import jointspace as js
    puma = js.models.puma560()
    T = puma.fk(puma.configuration("qn"))          # (4, 4) tool pose
    J = puma.jacobian(puma.configuration("qn"))    # (6, n), rows [v; w]
"""

from __future__ import annotations

from . import control, exceptions, models, sim, spatial, trajectory
from ._core import __version__
from .exceptions import JointspaceError
from .ik import IKSolution, IKSolutions
from .robot import Dexterity, DhTableResult, Robot

__all__ = [
    "Dexterity",
    "DhTableResult",
    "IKSolution",
    "IKSolutions",
    "JointspaceError",
    "Robot",
    "__version__",
    "control",
    "exceptions",
    "models",
    "sim",
    "spatial",
    "trajectory",
]
