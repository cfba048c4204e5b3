"""Inverse-kinematics result records.

:class:`IKSolution` is what :meth:`jointspace.Robot.ik` and :meth:`~jointspace.Robot.ik_path`
return: ``q``, ``success``, ``iterations``, ``restarts``, ``position_error`` (m),
``orientation_error`` (rad, the angle of R_target^T R), ``reason`` and ``singular``. For one
pose the fields are scalars and ``q`` has shape (n,); for a batch of poses (..., 4, 4) every
field is an array with the batch shape (``q``: (..., n)).

:class:`IKSolutions` is what :meth:`~jointspace.Robot.ik_all` returns: every closed-form
solution of one pose, nearest ``q0`` first.

``q`` is an array filled by the Rust core; the other fields are views into one report array,
made on access.
"""

from __future__ import annotations

from typing import Any, Union

import numpy as np

from . import _core

#: Reason messages, indexed by the core's reason code.
REASONS: tuple[str, ...] = tuple(_core.ik_reasons())
_REASON_ARRAY = np.array(REASONS, dtype=object)


class IKSolution:
    """Solution(s) of an inverse-kinematics problem (scalars for one pose, arrays for a batch).

    ``success`` is true only when both residuals are under the tolerances *and* q is inside
    the joint limits. ``reason`` says why the solve ended (``"converged"``, ``"closed-form
    solution, verified by forward kinematics"``, ``"target out of reach"``, ...).
    """

    __slots__ = ("q", "_report")

    def __init__(self, q: np.ndarray, report: np.ndarray) -> None:
        #: Joint values (n,) or (..., n), rad or m (the best found when unsuccessful).
        self.q = q
        self._report = report

    def _column(self, k: int) -> np.ndarray:
        return self._report[..., k]

    @property
    def success(self) -> Union[bool, np.ndarray]:
        """Residuals under tolerance and q inside the limits."""
        s = self._column(0) > 0.5
        return bool(s) if s.ndim == 0 else s

    @property
    def iterations(self) -> Union[int, np.ndarray]:
        """Iterations over all starts (0 for a closed form)."""
        return self._int(1)

    @property
    def restarts(self) -> Union[int, np.ndarray]:
        """Random restarts used."""
        return self._int(2)

    @property
    def position_error(self) -> Union[float, np.ndarray]:
        """Position residual, m."""
        return self._float(3)

    @property
    def orientation_error(self) -> Union[float, np.ndarray]:
        """Orientation residual (angle of R_target^T R), rad."""
        return self._float(4)

    @property
    def reason(self) -> Union[str, np.ndarray]:
        """Why the solve ended (a string, or an object array of strings for a batch)."""
        codes = self._column(5).astype(np.intp)
        return REASONS[int(codes)] if codes.ndim == 0 else _REASON_ARRAY[codes]

    @property
    def singular(self) -> Union[bool, np.ndarray]:
        """A closed-form solution on a singularity (one member of a continuous family)."""
        s = self._column(6) > 0.5
        return bool(s) if s.ndim == 0 else s

    def _int(self, k: int) -> Any:
        v = self._column(k).astype(np.int64)
        return int(v) if v.ndim == 0 else v

    def _float(self, k: int) -> Any:
        v = self._column(k)
        return float(v) if v.ndim == 0 else v

    def __len__(self) -> int:
        if self.q.ndim == 1:
            raise TypeError("a single IK solution has no length")
        return self.q.shape[0]

    def __repr__(self) -> str:
        if self.q.ndim == 1:
            q = np.array2string(self.q, precision=6, separator=", ")
            return (
                f"IKSolution(success={self.success}, q={q}, iterations={self.iterations}, restarts={self.restarts}, "
                f"position_error={self.position_error:.3g}, orientation_error={self.orientation_error:.3g}, reason={self.reason!r})"
            )
        s = np.asarray(self.success)
        return f"IKSolution(batch {s.shape}, {int(s.sum())} of {s.size} succeeded)"


class IKSolutions:
    """Every closed-form solution of one pose, inside the joint limits, nearest ``q0`` first.

    ``q``: (k, n); ``singular``, ``position_error``, ``orientation_error``: (k,); ``reason``:
    why there are none when k = 0 (out of reach, or outside the joint limits).
    """

    __slots__ = ("q", "_report", "_code")

    def __init__(self, q: np.ndarray, report: np.ndarray, code: int) -> None:
        #: Solutions (k, n), rad or m.
        self.q = q
        self._report = report
        self._code = code

    @property
    def singular(self) -> np.ndarray:
        """Per solution: on a singularity (k,)."""
        return self._report[:, 0] > 0.5

    @property
    def position_error(self) -> np.ndarray:
        """Per solution: position residual (k,), m."""
        return self._report[:, 1]

    @property
    def orientation_error(self) -> np.ndarray:
        """Per solution: orientation residual (k,), rad."""
        return self._report[:, 2]

    @property
    def reason(self) -> str:
        """A closed form was found, or why not."""
        return REASONS[self._code]

    def __len__(self) -> int:
        return self.q.shape[0]

    def __getitem__(self, k: int) -> np.ndarray:
        return self.q[k]

    def __iter__(self):  # type: ignore[no-untyped-def]
        return iter(self.q)

    def __repr__(self) -> str:
        return f"IKSolutions({len(self)} solutions, reason={self.reason!r})"


def mask_argument(mask: Any) -> Any:
    """``None``/``"pose"`` (all six rows), ``"position"``, ``"orientation"`` or six booleans."""
    if mask is None or (isinstance(mask, str) and mask == "pose"):
        return None
    if isinstance(mask, str):
        table = {"position": [True] * 3 + [False] * 3, "orientation": [False] * 3 + [True] * 3}
        if mask not in table:
            from .exceptions import UnknownNameError

            raise UnknownNameError(f"unknown mask '{mask}'; known: pose, position, orientation, or six booleans")
        return table[mask]
    values = [bool(v) for v in mask]
    if len(values) != 6:
        from .exceptions import ShapeError

        raise ShapeError(f"mask has {len(values)} entries, expected 6 ([x, y, z, wx, wy, wz])")
    return values
