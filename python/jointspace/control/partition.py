"""Control-law partitioning (course §7–8, Craig §9.4–9.6 and §10.2).

The control law f = α f′ + β splits into a model-based part (α, β from the plant's model)
and a servo part, independent of the plant, that follows a trajectory x_d(t):

    f′ = ẍ_d + kv ė + kp e,   e = x_d − x.

With α = m and β = b ẋ + k x the plant m ẍ + b ẋ + k x = f becomes the unit mass ẍ = f′, and
the error obeys ë + kv ė + kp e = 0 whatever m, b and k are; with β = b ẋ + q x³ the same
holds for the nonlinear spring of §8. For n axes, α = M (invertible) and β = B ẋ + K x give n
decoupled error equations when Kp, Kv are diagonal. ::

    from jointspace.control import Partitioned, gains
    kp, kv = gains(wn=4.0)                          # (16, 8): critically damped unit mass
    law = Partitioned.nonlinear_spring(m=2.0, b=0.5, q=3.0, kp=kp, kv=kv)
    law.force(x=0.1, xd=0.0, x_ref=0.0)            # −3.197 N = 2 (16 · −0.1) + 3 · 0.1³
    law.error_dynamics()                            # SecondOrder(m=1, b=8, k=16; critically damped)
    tracking = law.following(lambda t: (sin(t), cos(t), -sin(t)))   # a controller (t, x, ẋ) → f
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from ..exceptions import NonFiniteError, ShapeError, SingularError
from ._checks import finite_array
from .second_order import SecondOrder

__all__ = ["Partitioned", "Servo"]

Gain = float | np.ndarray
StateFunction = Callable[[Any, Any], Any]


def _gain(value: Any, name: str) -> float | np.ndarray:
    g = finite_array(value, name)
    if g.ndim == 0:
        return float(g)
    if g.ndim == 2:
        if g.shape[0] != g.shape[1] or np.any(g != np.diag(np.diag(g))):
            raise ShapeError(f"{name} must be a scalar, a vector of diagonal entries or a diagonal matrix")
        g = np.diag(g).copy()
    if g.ndim != 1 or g.size == 0:
        raise ShapeError(
            f"{name} must be a scalar or a non-empty vector of diagonal entries, got shape {g.shape}"
        )
    return g


@dataclass(frozen=True)
class Servo:
    """The servo law f′ = ẍ_d + kv ė + kp e: ``kp`` (1/s²) and ``kv`` (1/s) are scalars or the
    diagonals of Kp, Kv (a diagonal matrix is accepted and stored as its diagonal)."""

    kp: Gain
    kv: Gain

    def __post_init__(self) -> None:
        kp, kv = _gain(self.kp, "kp"), _gain(self.kv, "kv")
        if np.ndim(kp) and np.ndim(kv) and np.shape(kp) != np.shape(kv):
            raise ShapeError(f"kp has {np.size(kp)} axes and kv {np.size(kv)}")
        object.__setattr__(self, "kp", kp)
        object.__setattr__(self, "kv", kv)

    def __call__(self, e: Any, ed: Any, xdd_ref: Any = 0.0) -> Any:
        """f′ = ẍ_d + kv ė + kp e."""
        return (
            np.asarray(xdd_ref, dtype=float)
            + self.kv * np.asarray(ed, dtype=float)
            + self.kp * np.asarray(e, dtype=float)
        )


def _evaluate(term: Any, x: Any, xd: Any) -> Any:
    return term(x, xd) if callable(term) else term


@dataclass(frozen=True)
class Partitioned:
    """The partitioned law f = α f′ + β with the servo f′ = ẍ_d + kv ė + kp e (e = x_d − x).

    ``alpha``: a scalar, an (n, n) matrix, or a callable (x, ẋ) → either; ``beta``: a scalar,
    an (n,) vector, or a callable (x, ẋ) → either; ``servo``: a :class:`Servo`. ``reference``
    is what the law follows when it is called as a controller ``law(t, x, ẋ)`` (see
    :meth:`following`): None (regulate to 0), a constant x_d, or a callable t → x_d or
    t → (x_d, ẋ_d, ẍ_d).
    """

    alpha: Any
    beta: Any
    servo: Servo
    reference: Any = field(default=None)

    def __post_init__(self) -> None:
        if not isinstance(self.servo, Servo):
            raise ShapeError(f"servo must be a Servo(kp, kv), got {type(self.servo).__name__}")
        for name in ("alpha", "beta"):
            value = getattr(self, name)
            if not callable(value):
                object.__setattr__(self, name, finite_array(value, name))
        if not callable(self.alpha) and np.ndim(self.alpha) == 2:
            a = self.alpha
            if a.shape[0] != a.shape[1]:
                raise ShapeError(f"alpha must be square, got shape {a.shape}")
            if np.linalg.matrix_rank(a) < a.shape[0]:
                raise SingularError("alpha (the mass matrix M) is singular: f' could not act as a unit mass")

    # -- constructors (course §7, §8) -------------------------------------------------------

    @classmethod
    def mass_spring_damper(cls, m: float, b: float, k: float, kp: Gain, kv: Gain) -> Partitioned:
        """m ẍ + b ẋ + k x = f: α = m, β = b ẋ + k x."""
        plant = SecondOrder(m, b, k)
        return cls(plant.m, lambda x, xd: plant.b * np.asarray(xd) + plant.k * np.asarray(x), Servo(kp, kv))

    @classmethod
    def nonlinear_spring(cls, m: float, b: float, q: float, kp: Gain, kv: Gain) -> Partitioned:
        """The nonlinear spring m ẍ + b ẋ + q x³ = f (course §8): α = m, β = b ẋ + q x³."""
        plant = SecondOrder(m, b, 0.0)
        q = float(finite_array(q, "q"))
        return cls(plant.m, lambda x, xd: plant.b * np.asarray(xd) + q * np.asarray(x) ** 3, Servo(kp, kv))

    @classmethod
    def multi(cls, M: Any, B: Any, K: Any, kp_diag: Gain, kv_diag: Gain) -> Partitioned:
        """M ẍ + B ẋ + K x = f for n axes: α = M (n, n, invertible), β = B ẋ + K x; Kp, Kv
        diagonal (a scalar applies to every axis), so the errors decouple (course §7)."""
        M, B, K = (finite_array(a, name) for a, name in ((M, "M"), (B, "B"), (K, "K")))
        if M.ndim != 2 or M.shape[0] != M.shape[1]:
            raise ShapeError(f"M must be a square matrix, got shape {M.shape}")
        n = M.shape[0]
        for a, name in ((B, "B"), (K, "K")):
            if a.shape != (n, n):
                raise ShapeError(f"{name} has shape {a.shape}, expected ({n}, {n}) like M")
        kp = np.broadcast_to(_gain(kp_diag, "kp_diag"), (n,)).copy()
        kv = np.broadcast_to(_gain(kv_diag, "kv_diag"), (n,)).copy()
        return cls(
            M, lambda x, xd: B @ np.asarray(xd, dtype=float) + K @ np.asarray(x, dtype=float), Servo(kp, kv)
        )

    def following(self, reference: Any) -> Partitioned:
        """The same law following ``reference`` when called as a controller (class docstring)."""
        return replace(self, reference=reference)

    # -- the law ----------------------------------------------------------------------------

    def force(self, x: Any, xd: Any, x_ref: Any, xd_ref: Any = 0.0, xdd_ref: Any = 0.0) -> Any:
        """f = α f′ + β with f′ = ẍ_ref + kv (ẋ_ref − ẋ) + kp (x_ref − x), for the state
        (``x``, ``xd``) and the reference position, velocity and acceleration. Scalars give a
        float, n axes an (n,) array (N, or N m for a joint). A NaN or infinity in any input
        raises NonFiniteError (checked once, on f, to keep the law cheap inside a simulation)."""
        x, xd = np.asarray(x, dtype=float), np.asarray(xd, dtype=float)
        x_ref, xd_ref, xdd_ref = (np.asarray(v, dtype=float) for v in (x_ref, xd_ref, xdd_ref))
        f_prime = self.servo(x_ref - x, xd_ref - xd, xdd_ref)
        alpha = np.asarray(_evaluate(self.alpha, x, xd), dtype=float)
        beta = np.asarray(_evaluate(self.beta, x, xd), dtype=float)
        f = (alpha @ f_prime if alpha.ndim == 2 else alpha * f_prime) + beta
        if not np.all(np.isfinite(f)):  # a NaN or infinity in any input shows here
            raise NonFiniteError(f"the control force is not finite ({f}): check x, xd and the reference")
        return float(f) if np.ndim(f) == 0 else f

    def __call__(self, t: float, x: Any, xd: Any) -> Any:
        """The law as a controller (t, x, ẋ) → f, following :attr:`reference`."""
        ref = self.reference
        if ref is None:
            return self.force(x, xd, np.zeros_like(np.asarray(x, dtype=float)))
        value = ref(t) if callable(ref) else ref
        if isinstance(value, tuple):
            return self.force(x, xd, *value)
        return self.force(x, xd, value)

    def error_dynamics(self) -> SecondOrder | tuple[SecondOrder, ...]:
        """The designed error equation ë + kv ė + kp e = 0 as SecondOrder(1, kv, kp): one for
        scalar gains, a tuple with one per axis for diagonal gains."""
        kp, kv = self.servo.kp, self.servo.kv
        if np.ndim(kp) == 0 and np.ndim(kv) == 0:
            return SecondOrder(1.0, float(kv), float(kp))
        n = max(np.size(kp), np.size(kv))
        kp, kv = np.broadcast_to(kp, (n,)), np.broadcast_to(kv, (n,))
        return tuple(SecondOrder(1.0, float(v), float(p)) for p, v in zip(kp, kv, strict=True))
