"""The course's small example plants as simulatable models (course §7, "other systems").

Each model has n = 1 or 2 degrees of freedom, a state (x, ẋ), and

- ``derivative(t, state, force)`` → d/dt [x, ẋ] (state and result: (2n,));
- ``simulate(tf, dt, x0, v0, controller=None, disturbance=None)`` → :class:`Simulation`.

The force on the plant is ``controller(t, x, ẋ) + disturbance``: a controller is a
:class:`~jointspace.control.Partitioned` law or any callable (t, x, ẋ) → f (a float, or (n,)),
the disturbance a constant or a callable t → f_dist. Integration is the classical fixed-step
Runge–Kutta method of order 4 written with numpy (global error O(dt⁴)); the controller is
evaluated at every stage, i.e. as a continuous-time law with no sample-and-hold. These are
teaching systems of one or two degrees of freedom; robots are simulated by the Rust
simulator (``jointspace.sim``). ::

    from jointspace.control import MassSpringDamper
    run = MassSpringDamper(1.0, 0.5, 4.0).simulate(tf=10.0, dt=1e-3, x0=1.0)
    run.t, run.x, run.xd                                   # (m,), (m,) or (m, n), …
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..exceptions import ShapeError
from ._checks import finite, finite_array, non_negative, positive

__all__ = ["CoupledSprings", "MassSpringDamper", "PendulumJoint", "Simulation", "TorsionalInertia"]


@dataclass(frozen=True)
class Simulation:
    """A simulated run: times ``t`` (s, (m,)), positions ``x`` and velocities ``xd`` ((m,) for
    one degree of freedom, (m, n) otherwise), and the force ``f`` applied at each time
    (controller + disturbance, same shape as x)."""

    t: np.ndarray
    x: np.ndarray
    xd: np.ndarray
    f: np.ndarray

    def __getitem__(self, key: str) -> np.ndarray:
        return getattr(self, key)


def _as_force(value: Any, n: int, name: str) -> np.ndarray:
    """A force as an (n,) array (a scalar applies to every axis)."""
    f = np.asarray(value, dtype=float)
    if f.shape == (n,):
        return f
    if f.ndim == 0 or f.shape == (1,):
        return np.full(n, float(f.reshape(-1)[0]))
    raise ShapeError(f"{name} has shape {f.shape}, expected a scalar or ({n},)")


class _Plant:
    """Shared machinery: a plant with n degrees of freedom and an acceleration law."""

    n: int = 1

    def acceleration(self, x: np.ndarray, xd: np.ndarray, force: np.ndarray) -> np.ndarray:
        raise NotImplementedError

    def derivative(self, t: float, state: Any, force: Any = 0.0) -> np.ndarray:
        """d/dt [x, ẋ] = [ẋ, ẍ] at time ``t`` (s) for ``state`` = [x, ẋ] ((2n,)) under
        ``force`` (N or N m; a scalar or (n,))."""
        state = np.asarray(state, dtype=float)
        if state.shape != (2 * self.n,):
            raise ShapeError(f"state has shape {state.shape}, expected ({2 * self.n},) = [x, xd]")
        return self._rate(state, _as_force(force, self.n, "force"))

    def _rate(self, state: np.ndarray, force: np.ndarray) -> np.ndarray:
        """d/dt [x, ẋ] without the input checks (the integrator's inner loop)."""
        n = self.n
        xd = state[n:]
        return np.concatenate([xd, self.acceleration(state[:n], xd, force)])

    def simulate(
        self,
        tf: float,
        dt: float,
        x0: Any = 0.0,
        v0: Any = 0.0,
        controller: Callable[[float, Any, Any], Any] | None = None,
        disturbance: float | Callable[[float], Any] | None = None,
    ) -> Simulation:
        """Integrates from t = 0 to ``tf`` (s) with the fixed step ``dt`` (s; the last step is
        shortened to land on tf) by RK4, from x(0) = ``x0``, ẋ(0) = ``v0`` (scalars or (n,))."""
        tf, dt = positive(tf, "tf"), positive(dt, "dt")
        n = self.n
        x0 = np.broadcast_to(finite_array(x0, "x0"), (n,)).astype(float)
        v0 = np.broadcast_to(finite_array(v0, "v0"), (n,)).astype(float)
        steps = int(np.ceil(tf / dt - 1e-9))
        t = np.minimum(np.arange(steps + 1) * dt, tf)
        t[-1] = tf

        varying = disturbance if callable(disturbance) else None
        constant = (
            None if disturbance is None or varying is not None else _as_force(disturbance, n, "disturbance")
        )

        def force(time: float, state: np.ndarray) -> np.ndarray:
            f = np.zeros(n)
            if controller is not None:
                if n == 1:
                    u = controller(time, float(state[0]), float(state[1]))
                else:
                    u = controller(time, state[:n], state[n:])
                f = f + _as_force(u, n, "the controller's force")
            if constant is not None:
                f = f + constant
            elif varying is not None:
                f = f + _as_force(varying(time), n, "the disturbance")
            return f

        def rate(time: float, state: np.ndarray) -> np.ndarray:
            return self._rate(state, force(time, state))

        states = np.empty((steps + 1, 2 * n))
        forces = np.empty((steps + 1, n))
        states[0] = np.concatenate([x0, v0])
        for i in range(steps):
            y, ti, h = states[i], t[i], t[i + 1] - t[i]
            forces[i] = force(ti, y)
            k1 = self._rate(y, forces[i])
            k2 = rate(ti + h / 2, y + h / 2 * k1)
            k3 = rate(ti + h / 2, y + h / 2 * k2)
            k4 = rate(ti + h, y + h * k3)
            states[i + 1] = y + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        forces[-1] = force(t[-1], states[-1])
        x, xd = states[:, :n], states[:, n:]
        if n == 1:
            x, xd, forces = x[:, 0], xd[:, 0], forces[:, 0]
        return Simulation(t, x, xd, forces)


class MassSpringDamper(_Plant):
    """m ẍ + b ẋ + k x = f: mass ``m`` > 0 (kg), damping ``b`` (N s/m), stiffness ``k`` (N/m)."""

    def __init__(self, m: float, b: float, k: float):
        self.m, self.b, self.k = positive(m, "m"), finite(b, "b"), finite(k, "k")

    def acceleration(self, x: np.ndarray, xd: np.ndarray, force: np.ndarray) -> np.ndarray:
        return (force - self.b * xd - self.k * x) / self.m

    def __repr__(self) -> str:
        return f"MassSpringDamper(m={self.m:g}, b={self.b:g}, k={self.k:g})"


class TorsionalInertia(_Plant):
    """The torsional damped inertia J θ̈ + D θ̇ + K θ = τ (course: τ = J θ̈ + D θ̇ with K = 0):
    inertia ``J`` > 0 (kg m²), damping ``D`` (N m s/rad), torsional stiffness ``K`` ≥ 0 (N m/rad)."""

    def __init__(self, J: float, D: float, K: float = 0.0):
        self.J, self.D, self.K = positive(J, "J"), finite(D, "D"), non_negative(K, "K")

    def acceleration(self, x: np.ndarray, xd: np.ndarray, force: np.ndarray) -> np.ndarray:
        return (force - self.D * xd - self.K * x) / self.J

    def __repr__(self) -> str:
        return f"TorsionalInertia(J={self.J:g}, D={self.D:g}, K={self.K:g})"


class PendulumJoint(_Plant):
    """The frictionless joint 0 = −m l² q̈ − m g l cos q + τ: a point mass ``m`` > 0 (kg) at
    distance ``l`` > 0 (m) from the axis, q (rad) measured from the horizontal, gravity ``g``
    (m/s²)."""

    def __init__(self, m: float, l: float, g: float = 9.81):
        self.m, self.l, self.g = positive(m, "m"), positive(l, "l"), finite(g, "g")

    def acceleration(self, x: np.ndarray, xd: np.ndarray, force: np.ndarray) -> np.ndarray:
        m, l = self.m, self.l
        return (force - m * self.g * l * np.cos(x)) / (m * l * l)

    def __repr__(self) -> str:
        return f"PendulumJoint(m={self.m:g}, l={self.l:g}, g={self.g:g})"


class CoupledSprings(_Plant):
    """Two masses on springs (course "coupled springs"), x = (x₁, x₂) (m), forces (f₁, f₂):

        m₁ ẍ₁ = −d₁ ẋ₁ − k₁ x₁ + k₂ (x₂ − x₁) + f₁
        m₂ ẍ₂ = −d₂ ẋ₂ + k₂ (x₁ − x₂) + f₂

    (mass 1 is tied to the wall by k₁, to mass 2 by k₂; d₁, d₂ viscous dampers to ground).
    """

    n = 2

    def __init__(self, m1: float, m2: float, d1: float, d2: float, k1: float, k2: float):
        self.m1, self.m2 = positive(m1, "m1"), positive(m2, "m2")
        self.d1, self.d2 = finite(d1, "d1"), finite(d2, "d2")
        self.k1, self.k2 = finite(k1, "k1"), finite(k2, "k2")

    @property
    def matrices(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(M, B, K) of M ẍ + B ẋ + K x = f, e.g. for :meth:`Partitioned.multi`."""
        M = np.diag([self.m1, self.m2])
        B = np.diag([self.d1, self.d2])
        K = np.array([[self.k1 + self.k2, -self.k2], [-self.k2, self.k2]])
        return M, B, K

    def acceleration(self, x: np.ndarray, xd: np.ndarray, force: np.ndarray) -> np.ndarray:
        x1, x2 = x
        a1 = (-self.d1 * xd[0] - self.k1 * x1 + self.k2 * (x2 - x1) + force[0]) / self.m1
        a2 = (-self.d2 * xd[1] + self.k2 * (x1 - x2) + force[1]) / self.m2
        return np.array([a1, a2])

    def __repr__(self) -> str:
        return (
            f"CoupledSprings(m1={self.m1:g}, m2={self.m2:g}, d1={self.d1:g}, d2={self.d2:g}, "
            f"k1={self.k1:g}, k2={self.k2:g})"
        )
