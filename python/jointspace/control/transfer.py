"""Rational transfer functions G(s) = N(s)/D(s) and their partial fractions (course §7).

Poles are the roots of the denominator, zeros the roots of the numerator. The inverse Laplace
transform goes through the partial-fraction expansion, as in the course's
G(s) = 1/((s+2)(s+3)) = K₁/(s+2) + K₂/(s+3), g(t) = K₁e^{−2t} + K₂e^{−3t}:

    G(s) = Σᵢ Σ_{j=1..mᵢ} r_{ij} / (s − pᵢ)^j + direct(s)   ↔   g(t) = Σᵢ Σⱼ r_{ij} t^{j−1}/(j−1)! e^{pᵢt}

::

    from jointspace.control import TransferFunction
    G = TransferFunction([1], [1, 5, 6])            # 1/((s+2)(s+3))
    r, p, k = G.partial_fractions()                  # r = [1, −1] at p = [−2, −3], k = []
    G.impulse([0.0, 0.5, 1.0])                       # e^{−2t} − e^{−3t}
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from ..exceptions import NonFiniteError, OutOfRangeError, ShapeError
from ._checks import times

if TYPE_CHECKING:
    from .second_order import SecondOrder

__all__ = ["TransferFunction", "group_roots"]


_SUPERSCRIPTS = str.maketrans("0123456789", "⁰¹²³⁴⁵⁶⁷⁸⁹")


def _poly(coefficients: Any, name: str) -> np.ndarray:
    """A polynomial (highest power first) as a 1-D float array without leading zeros."""
    c = np.asarray(coefficients, dtype=float)
    if c.ndim == 0:
        c = c.reshape(1)
    if c.ndim != 1:
        raise ShapeError(
            f"{name} must be a 1-D list of coefficients, highest power first; got shape {c.shape}"
        )
    if c.size == 0:
        raise ShapeError(f"{name} is empty; give its coefficients, highest power first")
    if not np.all(np.isfinite(c)):
        raise NonFiniteError(f"{name} contains NaN or an infinity: {c.tolist()}")
    nonzero = np.flatnonzero(c)
    if nonzero.size == 0:
        raise OutOfRangeError(f"{name} is the zero polynomial")
    return c[nonzero[0] :]


def group_roots(roots: np.ndarray, tol: float = 1e-3) -> tuple[np.ndarray, np.ndarray]:
    """Groups numerically repeated roots: returns (distinct roots, multiplicities).

    ``np.roots`` splits a root of multiplicity m into m roots about ε^{1/m} apart, so roots
    closer than ``tol`` · max(1, |r|) to a group's first member join it (scipy.signal.residue's
    rule with tol = 1e-3, made relative for large roots). A group's root is the mean of its
    members, which is accurate to rounding (the perturbations cancel in the sum). Groups come
    out ordered by |root|, then by real part, then by imaginary part (conjugates: + first).
    """
    roots = np.asarray(roots, dtype=complex)
    order = np.lexsort((-roots.imag, roots.real, np.abs(roots)))
    remaining = list(roots[order])
    distinct, counts = [], []
    while remaining:
        first = remaining[0]
        scale = tol * max(1.0, abs(first))
        members = [r for r in remaining if abs(r - first) <= scale]
        remaining = [r for r in remaining if abs(r - first) > scale]
        mean = complex(np.mean(members))
        if abs(mean.imag) <= 1e-12 * max(1.0, abs(mean)):
            mean = complex(mean.real, 0.0)
        distinct.append(mean)
        counts.append(len(members))
    d = np.asarray(distinct, dtype=complex)
    c = np.asarray(counts, dtype=int)
    order = np.lexsort((-d.imag, d.real, np.round(np.abs(d), 12)))
    return d[order], c[order]


def _taylor(poly: np.ndarray, at: complex, terms: int) -> np.ndarray:
    """The first ``terms`` Taylor coefficients of ``poly`` about s = ``at`` (lowest first),
    by repeated synthetic division."""
    out = np.zeros(terms, dtype=complex)
    p = np.asarray(poly, dtype=complex)
    for j in range(terms):
        if p.size == 0:
            break
        quotient, remainder = np.polydiv(p, np.array([1.0, -at]))
        out[j] = remainder[-1] if remainder.size else 0.0
        p = quotient if p.size > 1 else np.zeros(0)
    return out


class TransferFunction:
    """G(s) = num(s)/den(s), the coefficient lists highest power first (real, finite, not all
    zero; leading zeros are dropped). Units: those of output per input (e.g. m/N)."""

    def __init__(self, num: Sequence[float] | np.ndarray, den: Sequence[float] | np.ndarray):
        self.num = _poly(num, "num")
        self.den = _poly(den, "den")

    @classmethod
    def from_second_order(cls, system: SecondOrder) -> TransferFunction:
        """X(s)/F(s) = 1/(m s² + b s + k) of a :class:`SecondOrder`."""
        return system.transfer_function()

    def __repr__(self) -> str:
        return f"TransferFunction(num={self.num.tolist()}, den={self.den.tolist()})"

    @property
    def poles(self) -> np.ndarray:
        """Roots of the denominator (1/s), complex, repeated ones grouped and listed with
        their multiplicity (see :func:`group_roots`)."""
        p, mult = group_roots(np.roots(self.den))
        return np.repeat(p, mult)

    @property
    def zeros(self) -> np.ndarray:
        """Roots of the numerator (1/s), complex, repeated ones grouped."""
        if self.num.size == 1:
            return np.zeros(0, dtype=complex)
        z, mult = group_roots(np.roots(self.num))
        return np.repeat(z, mult)

    @property
    def dc_gain(self) -> float:
        """G(0) = num(0)/den(0): the steady-state output per unit step input; ±inf with a pole
        at s = 0 (nan when num(0) is 0 too)."""
        n0, d0 = float(self.num[-1]), float(self.den[-1])
        if d0 == 0:
            return math.copysign(math.inf, n0) if n0 != 0 else math.nan
        return n0 / d0

    @property
    def is_proper(self) -> bool:
        """deg num ≤ deg den."""
        return self.num.size <= self.den.size

    def partial_fractions(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(residues, poles, direct) in scipy.signal.residue's convention:
        G(s) = Σ residues[i] / (s − poles[i])^{jᵢ} + polyval(direct, s), where a pole of
        multiplicity m appears m times in a row and its residues are for the powers 1, 2, …, m
        in that order; ``direct`` is the quotient num ÷ den (highest power first; empty when
        deg num < deg den). Poles are ordered by |p| (:func:`group_roots`).

        Repeated poles are grouped (group_roots) and each group's residues come from the
        Taylor series of g(s) = G(s)(s − p)^m about p: r_j = g^{(m−j)}(p)/(m−j)!, by exact
        polynomial arithmetic (no differencing).
        """
        if self.num.size >= self.den.size:
            direct, remainder = np.polydiv(self.num, self.den)
        else:
            direct, remainder = np.zeros(0), self.num
        lead = self.den[0]
        distinct, mult = group_roots(np.roots(self.den))
        residues: list[complex] = []
        poles: list[complex] = []
        for i, (p, m) in enumerate(zip(distinct, mult, strict=True)):
            others = np.repeat(np.delete(distinct, i), np.delete(mult, i))
            q = lead * (np.poly(others) if others.size else np.ones(1))
            # g(s) = remainder(s)/q(s) as power series in (s − p): g = n / q term by term.
            n_t = _taylor(remainder, p, m)
            q_t = _taylor(q, p, m)
            g = np.zeros(m, dtype=complex)
            for j in range(m):
                g[j] = (n_t[j] - np.dot(g[:j], q_t[j:0:-1])) / q_t[0]
            # coefficient of (s − p)^{−(m − j)} is g[j]: powers 1..m are g[m−1], …, g[0].
            residues.extend(g[::-1])
            poles.extend([p] * int(m))
        r, p = np.asarray(residues), np.asarray(poles)
        if np.all(np.abs(r.imag) <= 1e-12 * np.maximum(1.0, np.abs(r))) and np.all(p.imag == 0):
            r, p = r.real, p.real
        return r, p, np.asarray(direct, dtype=float)

    def _terms(self) -> list[tuple[complex, complex, int]]:
        """(residue, pole, power) of every partial fraction."""
        r, p, _ = self.partial_fractions()
        out, power, previous = [], 0, None
        for ri, pi in zip(np.asarray(r, dtype=complex), np.asarray(p, dtype=complex), strict=True):
            power = power + 1 if previous is not None and pi == previous else 1
            out.append((ri, pi, power))
            previous = pi
        return out

    def impulse(self, t: Any) -> np.ndarray | float:
        """The impulse response g(t) = Σ r t^{j−1}/(j−1)! e^{pt} at the times ``t`` (s; ≥ 0,
        increasing), real. For deg num = deg den the D δ(t) part (D = direct[0]) is left out,
        as scipy.signal.impulse and control.impulse_response do; improper G raises."""
        t = times(t)
        if self.num.size > self.den.size:
            raise OutOfRangeError(
                "impulse needs deg num <= deg den (an improper G has derivatives of δ(t) in its response)"
            )
        g = np.zeros(np.shape(t), dtype=complex)
        for r, p, j in self._terms():
            g = g + r * t ** (j - 1) / math.factorial(j - 1) * np.exp(p * t)
        out = g.real
        return float(out) if out.ndim == 0 else out

    def step(self, t: Any) -> np.ndarray | float:
        """The unit step response y(t) = L⁻¹[G(s)/s] at the times ``t`` (s; ≥ 0, increasing):
        the impulse response of G(s)/s plus its direct term. Needs deg num ≤ deg den."""
        t = times(t)
        if self.num.size > self.den.size:
            raise OutOfRangeError("step needs deg num <= deg den")
        integrated = TransferFunction(self.num, np.polymul(self.den, [1.0, 0.0]))
        return integrated.impulse(t)

    def pzmap(self, path: str | None = None, title: str | None = None) -> Any:
        """A pole-zero plot (× poles, ○ zeros, the imaginary axis) as a matplotlib Figure,
        saved to ``path`` when given (Agg, no pyplot)."""
        from ..plot.pzmap import plot_pzmap

        return plot_pzmap(self.poles, self.zeros, path=path, title=title, subtitle=self._label())

    def _label(self) -> str:
        def fmt(c: np.ndarray) -> str:
            deg = c.size - 1
            parts = []
            for i, a in enumerate(c):
                power = deg - i
                if a == 0:
                    continue
                mag = abs(a)
                coeff = "" if (mag == 1 and power > 0) else f"{mag:g}"
                var = "" if power == 0 else ("s" if power == 1 else "s" + str(power).translate(_SUPERSCRIPTS))
                sign = "-" if a < 0 else "+"
                parts.append((sign, coeff + var))
            text = "".join(f" {s} {p}" for s, p in parts).strip()
            return text[2:] if text.startswith("+ ") else text.replace("- ", "-", 1)

        num = fmt(self.num) if self.num.size == 1 else f"({fmt(self.num)})"
        return f"G(s) = {num} / ({fmt(self.den)})"
