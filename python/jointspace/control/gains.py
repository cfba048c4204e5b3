"""Servo gains from a desired natural frequency and damping ratio (course §7, Craig §9.3–9.7).

For the closed loop m ẍ + kv ẋ + kp x = 0 (or the partitioned unit-mass servo, m = 1):
ωn = √(kp/m) and ζ = kv / 2√(kp m), so kp = m ωn² and kv = 2 ζ ωn m; critical damping
(ζ = 1) of a unit mass gives the course's kv = 2√kp. ::

    from jointspace.control import gains, resonance_limit, steady_state_error
    kp, kv = gains(wn=resonance_limit(20.0))     # ωn = 10 rad/s, critically damped: (100, 20)
    steady_state_error(kp, f_dist=5.0)           # 0.05: e = f_dist/kp
"""

from __future__ import annotations

from ._checks import finite, non_negative, positive

__all__ = ["gains", "resonance_limit", "steady_state_error"]


def gains(wn: float, zeta: float = 1.0, m: float = 1.0) -> tuple[float, float]:
    """(kp, kv) with kp = m ωn² (N/m) and kv = 2 ζ ωn m (N s/m) for the natural frequency
    ``wn`` > 0 (rad/s), damping ratio ``zeta`` ≥ 0 (1: critically damped) and mass ``m`` > 0
    (kg; 1 for the partitioned servo)."""
    wn, zeta, m = positive(wn, "wn"), non_negative(zeta, "zeta"), positive(m, "m")
    return m * wn * wn, 2.0 * zeta * wn * m


def resonance_limit(w_res: float) -> float:
    """The highest closed-loop natural frequency advisable below the lowest structural
    resonance ``w_res`` > 0 (rad/s): ωn ≤ ω_res/2 (course §7; Craig §9.7)."""
    return positive(w_res, "w_res") / 2.0


def steady_state_error(kp: float, f_dist: float) -> float:
    """The steady-state servo error e = f_dist/kp under a constant disturbance ``f_dist`` (N)
    of the partitioned unit-mass servo ë + kv ė + kp e = f_dist (course §7, disturbance
    rejection), ``kp`` > 0. (A plain PD loop on m ẍ + b ẋ + k x = f rests at f_dist/(k + kp).)"""
    return finite(f_dist, "f_dist") / positive(kp, "kp")
