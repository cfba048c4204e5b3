"""Which Cartesian task rows an arm can be controlled in."""

from __future__ import annotations

from typing import Any

import numpy as np

__all__ = ["task_mask"]

#: Task rows in the order they are given up for arms with fewer than six joints: positions
#: first, then the rotation about z (a planar arm's θ), x and y.
_PRIORITY = (0, 1, 2, 5, 3, 4)


def task_mask(robot: Any, *, samples: int = 16, seed: int = 0, tol: float = 1e-9) -> list[bool]:
    """The task rows [x, y, z, ωx, ωy, ωz] (world axes) an arm can be controlled in: the rows
    its Jacobian moves at generic configurations (any entry above ``tol`` times J's largest at
    one of ``samples`` seeded random configurations in the joints' ranges), at most n of them,
    positions first. A planar 2R arm in the xy-plane gets [x, y], a planar 3R arm [x, y, ωz],
    a six-joint arm all six. Pass it as ``mask=`` to the Cartesian controllers and to
    ``robot.cartesian_dynamics``."""
    lo, hi = (np.asarray(b, dtype=float) for b in np.asarray(robot.sample_ranges).T)
    q = np.random.default_rng(seed).uniform(lo, hi, size=(samples, robot.n))
    J = np.abs(np.asarray(robot.jacobian(q)))
    moving = (J.max(axis=2) > tol * np.maximum(J.max(axis=(1, 2)), 1e-300)[:, None]).any(axis=0)
    mask = [False] * 6
    for row in [r for r in _PRIORITY if moving[r]][: robot.n]:
        mask[row] = True
    return mask
