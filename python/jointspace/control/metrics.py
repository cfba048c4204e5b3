"""Step-response metrics of a sampled response, by python-control's definitions.

``step_info(t, y)`` gives what ``control.step_info(y, t)`` gives for one output: rise time from
10 % to 90 % of the final value, settling time into a 2 % band, overshoot in percent of the
final value, peak and steady state. The response is taken to start from 0; subtract the
initial value first for a move that starts elsewhere (``SimResult.step_info`` does).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from ..exceptions import NonFiniteError, ShapeError

__all__ = ["step_info"]


def step_info(
    t: ArrayLike,
    y: ArrayLike,
    final: float | None = None,
    *,
    settling: float = 0.02,
    rise: tuple[float, float] = (0.1, 0.9),
) -> dict[str, float]:
    """Step metrics of the samples ``y`` (any unit) at times ``t`` (s), both of shape (K,).

    ``final``: the steady-state value (default: the last sample). Returns a dict with
    ``rise_time`` (s, from ``rise[0]`` to ``rise[1]`` of ``final``), ``settling_time`` (s, the
    first sample after which ``|y/final - 1| < settling`` holds to the end), ``settling_min``,
    ``settling_max``, ``overshoot`` and ``undershoot`` (% of ``|final|``), ``peak`` (largest
    ``|y|``), ``peak_time`` (s) and ``steady_state``. Times are NaN when the response never gets
    there (a zero or non-finite final value, or no settling within the samples).
    """
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    if t.ndim != 1 or y.shape != t.shape or t.size < 2:
        raise ShapeError(
            f"t and y must be two 1-D arrays of the same length >= 2, got {t.shape} and {y.shape}"
        )
    if not (np.isfinite(t).all() and np.isfinite(y).all()):
        raise NonFiniteError("t and y must be finite")
    if np.any(np.diff(t) <= 0):
        raise ShapeError("t must be increasing")
    final = float(y[-1]) if final is None else float(final)
    nan = float("nan")
    info = {
        "rise_time": nan,
        "settling_time": nan,
        "settling_min": nan,
        "settling_max": nan,
        "overshoot": nan,
        "undershoot": nan,
        "peak": nan,
        "peak_time": nan,
        "steady_state": final,
    }
    if not np.isfinite(final) or final == 0.0:
        return info
    sign = np.sign(final)
    reached_lower = np.nonzero(sign * (y - rise[0] * final) >= 0)[0]
    reached_upper = np.nonzero(sign * (y - rise[1] * final) >= 0)[0]
    if reached_upper.size:
        upper = reached_upper[0]
        info["rise_time"] = float(t[upper] - t[reached_lower[0]])
        info["settling_min"] = float(min(y[upper:].min(), final))
        info["settling_max"] = float(max(y[upper:].max(), final))
    outside = np.nonzero(np.abs(y / final - 1) >= settling)[0]
    settled = 0 if outside.size == 0 else outside[-1] + 1
    if settled < t.size:
        info["settling_time"] = float(t[settled])
    excess = np.abs((sign * y).max()) - abs(final)
    info["overshoot"] = float(abs(100.0 * excess / final)) if excess > 0 else 0.0
    lowest = (sign * y).min()
    info["undershoot"] = float(-100.0 * lowest / abs(final)) if lowest < 0 else 0.0
    peak = int(np.abs(y).argmax())
    info["peak"] = float(abs(y[peak]))
    info["peak_time"] = float(t[peak])
    return info
