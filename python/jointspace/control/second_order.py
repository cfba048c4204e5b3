"""The second-order linear system m ẍ + b ẋ + k x = f (course §7, Craig §9.2–9.3).

Characteristic equation m s² + b s + k = 0 with poles s₁,₂ = −b/2m ± √(b² − 4mk)/2m, natural
frequency ωn = √(k/m) (rad/s) and damping ratio ζ = b / 2√(km). The free response is written
in closed form for each kind of roots, with the constants c₁, c₂ from x(0) = x₀, ẋ(0) = v₀:

- real unequal roots (b² > 4mk, overdamped): x = c₁ e^{s₁t} + c₂ e^{s₂t},
  c₁ = (v₀ − s₂x₀)/(s₁ − s₂), c₂ = (s₁x₀ − v₀)/(s₁ − s₂);
- real equal roots (b² = 4mk, critically damped): x = (c₁ + c₂t) e^{−bt/2m},
  c₁ = x₀, c₂ = v₀ + b x₀/2m;
- complex roots λ ± μi (b² < 4mk, underdamped): x = e^{λt}(c₁ cos μt + c₂ sin μt)
  = r e^{λt} cos(μt − δ), c₁ = x₀ = r cos δ, c₂ = (v₀ − λx₀)/μ = r sin δ.

Units: any consistent SI set (kg, N s/m, N/m, N, m; or kg m², N m s/rad, N m/rad, N m, rad
for a joint). ::

    from jointspace.control import SecondOrder
    s = SecondOrder(1.0, 2.0, 5.0)          # poles −1 ± 2i: underdamped
    s.kind, s.wn, s.zeta                     # ('underdamped', 2.236…, 0.447…)
    x = s.response([0, 0.5, 1.0], x0=1.0, v0=0.0)
    s.step_info()["overshoot"]               # 20.79 … (%)
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from ..exceptions import OutOfRangeError
from ._checks import finite, non_negative, positive, times

if TYPE_CHECKING:
    from .transfer import TransferFunction

__all__ = ["CRITICAL_RTOL", "ResponseCoefficients", "SecondOrder"]

#: Roots count as equal (critically damped) when |b² − 4mk| ≤ CRITICAL_RTOL · (b² + 4m|k|),
#: i.e. |ζ − 1| ≲ 1e-9. Inside that band the critical formula differs from the exact
#: over/underdamped one by about |ζ − 1| (ωn t)², well below 1e-8 over the settling time; outside
#: it the two-root formulas lose at most ~1e-16/√|ζ − 1| ≈ 3e-12 to cancellation.
CRITICAL_RTOL = 1e-9


@dataclass(frozen=True)
class ResponseCoefficients:
    """The constants of a free response (see the module docstring for the three forms).

    ``form`` is "real" (c₁ e^{s₁t} + c₂ e^{s₂t}), "repeated" ((c₁ + c₂t) e^{s₁t}) or "complex"
    (e^{λt}(c₁ cos μt + c₂ sin μt) = r e^{λt} cos(μt − δ)); ``s1``, ``s2`` are the poles (1/s),
    ``lam`` = λ and ``mu`` = μ (rad/s, 0 unless complex); ``r`` and ``delta`` (rad) are given
    for the complex form only (None otherwise).
    """

    form: str
    c1: float
    c2: float
    s1: complex
    s2: complex
    lam: float
    mu: float
    r: float | None = None
    delta: float | None = None

    def __call__(self, t: Any) -> np.ndarray | float:
        """x(t) at the times ``t`` (s), vectorised."""
        t = np.asarray(t, dtype=float)
        if self.form == "real":
            x = self.c1 * np.exp(self.s1.real * t) + self.c2 * np.exp(self.s2.real * t)
        elif self.form == "repeated":
            x = (self.c1 + self.c2 * t) * np.exp(self.lam * t)
        else:
            x = np.exp(self.lam * t) * (self.c1 * np.cos(self.mu * t) + self.c2 * np.sin(self.mu * t))
        return float(x) if x.ndim == 0 else x


@dataclass(frozen=True)
class SecondOrder:
    """m ẍ + b ẋ + k x = f: mass m > 0 (kg), damping b (N s/m), stiffness k (N/m), all finite.

    Negative b or k are allowed and give ``kind == "unstable"``.
    """

    m: float
    b: float
    k: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "m", positive(self.m, "m"))
        object.__setattr__(self, "b", finite(self.b, "b"))
        object.__setattr__(self, "k", finite(self.k, "k"))

    @classmethod
    def from_wn_zeta(cls, wn: float, zeta: float, m: float = 1.0) -> SecondOrder:
        """The system with natural frequency ``wn`` > 0 (rad/s) and damping ratio ``zeta`` ≥ 0:
        k = m ωn², b = 2 ζ ωn m (course §7)."""
        wn, zeta, m = positive(wn, "wn"), non_negative(zeta, "zeta"), positive(m, "m")
        return cls(m, 2.0 * zeta * wn * m, m * wn * wn)

    # -- characterisation -------------------------------------------------------------------

    @property
    def discriminant(self) -> float:
        """b² − 4mk: > 0 real unequal roots, = 0 equal roots, < 0 complex roots."""
        return self.b * self.b - 4.0 * self.m * self.k

    @property
    def _form(self) -> str:
        d = self.discriminant
        if abs(d) <= CRITICAL_RTOL * (self.b * self.b + 4.0 * self.m * abs(self.k)):
            return "repeated"
        return "real" if d > 0 else "complex"

    @property
    def poles(self) -> np.ndarray:
        """The roots s₁, s₂ of m s² + b s + k (1/s), complex (2,): for real roots s₁ ≥ s₂ (s₁ the
        dominant, slower one when both are negative); for complex roots λ + μi first."""
        m, b, k = self.m, self.b, self.k
        form = self._form
        if form == "repeated":
            s = -b / (2.0 * m)
            return np.array([s, s], dtype=complex)
        if form == "complex":
            lam, mu = -b / (2.0 * m), math.sqrt(-self.discriminant) / (2.0 * m)
            return np.array([complex(lam, mu), complex(lam, -mu)])
        sq = math.sqrt(self.discriminant)
        # q = −(b + sign(b)√D)/2 avoids cancellation; the roots are q/m and k/q.
        q = -(b + math.copysign(sq, b)) / 2.0
        roots = sorted([q / m, k / q], reverse=True)
        return np.array(roots, dtype=complex)

    @property
    def wn(self) -> float:
        """Natural frequency ωn = √(k/m) (rad/s); NaN when k < 0."""
        return math.sqrt(self.k / self.m) if self.k >= 0 else math.nan

    @property
    def zeta(self) -> float:
        """Damping ratio ζ = b / 2√(km); inf when k = 0 < b, NaN when k < 0 or b = k = 0."""
        if self.k > 0:
            return self.b / (2.0 * math.sqrt(self.k * self.m))
        if self.k == 0 and self.b > 0:
            return math.inf
        return math.nan

    @property
    def kind(self) -> str:
        """ "overdamped", "critically damped", "underdamped", "undamped" or "unstable".

        Unstable: b < 0, k < 0, or b = k = 0 (a double pole at 0, x = x₀ + v₀t). Undamped:
        b = 0 < k (poles ±ωn i, oscillates forever). Otherwise the roots decide, with equal
        roots meaning |b² − 4mk| ≤ :data:`CRITICAL_RTOL` (b² + 4mk), i.e. |ζ − 1| ≲ 1e-9.
        k = 0 < b (poles 0 and −b/m) is overdamped (ζ = ∞).
        """
        if self.b < 0 or self.k < 0 or (self.b == 0 and self.k == 0):
            return "unstable"
        if self.b == 0:
            return "undamped"
        return {"repeated": "critically damped", "real": "overdamped", "complex": "underdamped"}[self._form]

    # -- responses --------------------------------------------------------------------------

    def coefficients(self, x0: float = 1.0, v0: float = 0.0) -> ResponseCoefficients:
        """c₁, c₂ (and r, δ for complex roots) of the free response from x(0) = ``x0`` (m) and
        ẋ(0) = ``v0`` (m/s), as the course derives them (module docstring)."""
        x0, v0 = finite(x0, "x0"), finite(v0, "v0")
        s1, s2 = (complex(p) for p in self.poles)
        form = self._form
        if form == "real":
            c1 = (v0 - s2.real * x0) / (s1.real - s2.real)
            c2 = (s1.real * x0 - v0) / (s1.real - s2.real)
            return ResponseCoefficients(form, c1, c2, s1, s2, 0.0, 0.0)
        lam = -self.b / (2.0 * self.m)
        if form == "repeated":
            return ResponseCoefficients(form, x0, v0 - lam * x0, s1, s2, lam, 0.0)
        mu = s1.imag
        c1, c2 = x0, (v0 - lam * x0) / mu
        return ResponseCoefficients(form, c1, c2, s1, s2, lam, mu, math.hypot(c1, c2), math.atan2(c2, c1))

    def response(self, t: Any, x0: float = 1.0, v0: float = 0.0) -> np.ndarray | float:
        """Free response x(t) (f = 0) from x(0) = ``x0``, ẋ(0) = ``v0`` at the times ``t`` (s;
        scalar or 1-D, ≥ 0, increasing). Closed form (module docstring), exact to rounding."""
        return self.coefficients(x0, v0)(times(t))

    def _particular(self, f: float) -> tuple[Callable[[np.ndarray], np.ndarray], float, float]:
        """A particular solution of m ẍ + b ẋ + k x = f (constant f), with x_p(0), ẋ_p(0)."""
        m, b, k = self.m, self.b, self.k
        if k != 0:
            return (lambda t: np.full_like(t, f / k)), f / k, 0.0
        if b != 0:
            return (lambda t: f * t / b), 0.0, f / b
        return (lambda t: f * t * t / (2.0 * m)), 0.0, 0.0

    def step(self, t: Any, f: float = 1.0, x0: float = 0.0, v0: float = 0.0) -> np.ndarray | float:
        """x(t) under the constant force ``f`` (N) applied from t = 0, from x(0) = ``x0``,
        ẋ(0) = ``v0`` (the unit step response by default; its final value is f/k). Closed form:
        a particular solution (f/k, or f t/b when k = 0, or f t²/2m) plus the free response."""
        t = times(t)
        f = finite(f, "f")
        xp, xp0, vp0 = self._particular(f)
        x = xp(t) + self.coefficients(finite(x0, "x0") - xp0, finite(v0, "v0") - vp0)(t)
        return float(x) if np.ndim(x) == 0 else x

    def step_info(self, f: float = 1.0) -> dict[str, float]:
        """Step-response characteristics of x under the step force ``f`` (N), zero initial
        state, by python-control's definitions (``control.step_info``):

        - ``steady_state``: f/k; ``rise_time``: from 10 % to 90 % of it (s);
        - ``settling_time``: the last time |x − x_ss| = 2 % |x_ss| (s; inf when undamped);
        - ``peak``: max |x| (inf-time supremum |x_ss| when there is no overshoot), ``peak_time``
          (s; inf when the supremum is only approached);
        - ``overshoot`` (%, 100 e^{−ζπ/√(1−ζ²)} when underdamped), ``undershoot`` (%, always 0:
          no zeros), ``settling_min``/``settling_max``: extremes of x after the rise.

        Computed analytically: the peaks are at t = nπ/μ, and rise and settling times are roots
        of the closed-form response found by bisection between known bracketing times
        (monotone pieces), to ~1e-14 relative. python-control samples a grid, so its values
        approach these as its grid is refined (it picks the first sample past each threshold).
        Needs a stable system with k > 0 (b ≥ 0); else OutOfRangeError.
        """
        f = finite(f, "f")
        if self.k <= 0 or self.b < 0:
            raise OutOfRangeError(
                f"step_info needs k > 0 and b >= 0 (a finite steady state); got b = {self.b:g}, "
                f"k = {self.k:g}"
            )
        if f == 0:
            raise OutOfRangeError("step_info needs a non-zero step force f")
        yss = f / self.k
        free = self.coefficients(1.0, 0.0)

        def g(t: float) -> float:  # normalised step response x / x_ss = 1 − free(t; 1, 0)
            return 1.0 - float(free(t))

        form = self._form
        if form == "complex":
            lam, mu = free.lam, free.mu
            tp = math.pi / mu
            bracket_end = tp
        else:
            lam, mu = free.lam, 0.0
            tp = math.inf
            tau = 1.0 / abs(float(self.poles[0].real))  # the slowest time constant
            bracket_end = tau
            while g(bracket_end) < 0.99:
                bracket_end *= 2.0
        t10 = _bisect(lambda t: g(t) - 0.1, 0.0, bracket_end)
        t90 = _bisect(lambda t: g(t) - 0.9, 0.0, bracket_end)
        if form == "complex":
            overshoot_ratio = math.exp(lam * tp)  # g(nπ/μ) − 1 = −(−1)^n e^{λnπ/μ}
            peak = 1.0 + overshoot_ratio
            low = min(0.9, 1.0 - math.exp(2.0 * lam * tp))
            if lam == 0.0:
                settling = math.inf
            else:
                n = math.floor(math.log(0.02) / (lam * tp))  # last extremum outside the 2 % band
                side = -((-1) ** n)
                settling = _bisect(
                    lambda t: side * (g(t) - 1.0) - 0.02, n * tp, (n + 1) * tp, decreasing=True
                )
        else:
            overshoot_ratio, peak, low = 0.0, 1.0, 0.9
            settling = _bisect(lambda t: g(t) - 0.98, 0.0, bracket_end)
        ay = abs(yss)
        lo, hi = sorted((yss * low, yss * peak))
        return {
            "rise_time": t90 - t10,
            "settling_time": settling,
            "settling_min": lo,
            "settling_max": hi,
            "overshoot": 100.0 * overshoot_ratio,
            "undershoot": 0.0,
            "peak": ay * peak,
            "peak_time": tp,
            "steady_state": yss,
        }

    # -- links ------------------------------------------------------------------------------

    def closed_loop(self, kp: float, kv: float) -> SecondOrder:
        """The system under f = −kp x − kv ẋ: m ẍ + b′ ẋ + k′ x = 0 with b′ = b + kv and
        k′ = k + kp (course §7, control of second-order systems)."""
        return SecondOrder(self.m, self.b + finite(kv, "kv"), self.k + finite(kp, "kp"))

    def transfer_function(self) -> TransferFunction:
        """X(s)/F(s) = 1 / (m s² + b s + k)."""
        from .transfer import TransferFunction

        return TransferFunction([1.0], [self.m, self.b, self.k])

    def __repr__(self) -> str:
        return f"SecondOrder(m={self.m:g}, b={self.b:g}, k={self.k:g}; {self.kind})"


def _bisect(fn: Callable[[float], float], a: float, b: float, decreasing: bool = False) -> float:
    """The root of ``fn`` in [a, b] where fn goes from < 0 to ≥ 0 (or ≥ 0 to < 0 when
    ``decreasing``), by bisection to the last representable digit."""
    sign = -1.0 if decreasing else 1.0
    for _ in range(200):
        mid = 0.5 * (a + b)
        if mid in (a, b):
            break
        if sign * fn(mid) >= 0:
            b = mid
        else:
            a = mid
    return b
