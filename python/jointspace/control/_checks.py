"""Input checks shared by the linear-systems modules (private)."""

from __future__ import annotations

from typing import Any

import numpy as np

from ..exceptions import NonFiniteError, OutOfRangeError, ShapeError


def finite(value: Any, name: str) -> float:
    """``value`` as a finite float, else a NonFiniteError naming ``name``."""
    try:
        v = float(value)
    except (TypeError, ValueError) as error:
        raise ShapeError(f"{name} must be a real number, got {value!r}") from error
    if not np.isfinite(v):
        raise NonFiniteError(f"{name} must be finite, got {v}")
    return v


def positive(value: Any, name: str) -> float:
    """``value`` as a finite float > 0."""
    v = finite(value, name)
    if v <= 0:
        raise OutOfRangeError(f"{name} must be > 0, got {v:g}")
    return v


def non_negative(value: Any, name: str) -> float:
    """``value`` as a finite float >= 0."""
    v = finite(value, name)
    if v < 0:
        raise OutOfRangeError(f"{name} must be >= 0, got {v:g}")
    return v


def finite_array(value: Any, name: str) -> np.ndarray:
    """``value`` as a float array with no NaN or infinity."""
    a = np.asarray(value, dtype=float)
    if not np.all(np.isfinite(a)):
        raise NonFiniteError(f"{name} contains NaN or an infinity")
    return a


def times(t: Any, name: str = "t") -> np.ndarray:
    """Sample times (s): a scalar or a 1-D array, finite, >= 0 and strictly increasing."""
    a = finite_array(t, name)
    if a.ndim > 1:
        raise ShapeError(f"{name} must be a scalar or 1-D, got shape {a.shape}")
    if a.ndim == 1 and a.size == 0:
        raise ShapeError(f"{name} is empty")
    if np.any(a < 0):
        raise OutOfRangeError(f"{name} must be >= 0 (the response starts at t = 0), min is {a.min():g}")
    if a.ndim == 1 and np.any(np.diff(a) <= 0):
        i = int(np.argmax(np.diff(a) <= 0))
        raise OutOfRangeError(
            f"{name} must be strictly increasing; {name}[{i + 1}] = {a[i + 1]:g} <= {name}[{i}] = {a[i]:g}"
        )
    return a
