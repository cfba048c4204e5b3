"""Inverse-kinematics result records, made by the Rust core.

:class:`IKSolution` is what :meth:`jointspace.Robot.ik` and :meth:`~jointspace.Robot.ik_path`
return: ``q``, ``success``, ``iterations``, ``restarts``, ``position_error`` (m),
``orientation_error`` (rad, the angle of R_target^T R), ``reason`` and ``singular``. For one
pose the fields are scalars and ``q`` has shape (n,); for a batch of poses (..., 4, 4) every
field is an array with the batch shape (``q``: (..., n)).

:class:`IKSolutions` is what :meth:`~jointspace.Robot.ik_all` returns: every closed-form
solution of one pose (``q``: (k, n)), nearest ``q0`` first.

Both are built in Rust, so a solve crosses the Python boundary once: ``q`` is a plain
attribute and the other fields are read from the solve's report on access.
"""

from __future__ import annotations

from ._core import IKSolution, IKSolutions

__all__ = ["IKSolution", "IKSolutions"]
