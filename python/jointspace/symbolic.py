"""Closed-form dynamics of small DH arms with SymPy (optional dependency).

The equations of motion tau = M(q) qdd + V(q, qd) + G(q) (Craig eq. 6.59) derived by the
Lagrangian method (Craig §6.10), symbolically:

- M = sum_i  m_i Jv_i^T Jv_i + Jw_i^T (R_i I_i R_i^T) Jw_i, with Jv_i, Jw_i the Jacobians of the
  centre of mass of link i (so k = 1/2 qd^T M qd, eq. 6.72);
- V_k = sum_ij c_kij qd_i qd_j with the Christoffel symbols
  c_kij = 1/2 (dM_kj/dq_i + dM_ki/dq_j - dM_ij/dq_k)  (d/dt dk/dqd - dk/dq);
- G = du/dq with u = -sum_i m_i g^T p_Ci (eq. 6.74).

``planar_2r()`` reproduces Craig Example 6.7; ``dh_dynamics(rows)`` handles any short DH table
(revolute and prismatic joints, symbols or numbers). Print with ``.latex()``.

The Laplace table of course §7 (F(s) = ∫_{0⁻}^∞ f(t) e^{−st} dt): ``laplace_pairs()`` lists
f(t) ↔ F(s), ``laplace_properties()`` the rules (linearity, derivatives, integration, shifts,
scaling, convolution); ``prop.apply(f)`` builds both sides of a rule for a concrete f, and
``verify_property(prop, f)`` checks it with SymPy's ``laplace_transform``::

    from jointspace.symbolic import laplace_symbols, verify_property
    t = laplace_symbols()["t"]
    verify_property("derivative", sympy.exp(-2 * t) * sympy.sin(3 * t))     # True
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

__all__ = [
    "LaplacePair",
    "LaplaceProperty",
    "SymbolicDynamics",
    "dh_dynamics",
    "inverse_laplace",
    "laplace",
    "laplace_pairs",
    "laplace_properties",
    "laplace_property",
    "laplace_symbols",
    "planar_2r",
    "verify_laplace",
    "verify_property",
]


def _sympy():
    try:
        import sympy
    except ImportError as error:  # pragma: no cover - exercised only without sympy
        raise ImportError("jointspace.symbolic needs SymPy: pip install sympy") from error
    return sympy


@dataclass
class SymbolicDynamics:
    """M (n x n), V (n x 1), G (n x 1) as SymPy matrices in the symbols ``q``, ``qd``."""

    M: Any
    V: Any
    G: Any
    q: tuple
    qd: tuple
    qdd: tuple

    @property
    def tau(self) -> Any:
        """tau = M qdd + V + G as an n x 1 SymPy matrix."""
        sp = _sympy()
        return self.M * sp.Matrix(self.qdd) + self.V + self.G

    def latex(self) -> str:
        """M, V and G as LaTeX equations."""
        sp = _sympy()
        return "\n".join(
            f"{name} = {sp.latex(expr)}"
            for name, expr in (
                ("M(\\Theta)", self.M),
                ("V(\\Theta, \\dot\\Theta)", self.V),
                ("G(\\Theta)", self.G),
            )
        )

    def numeric(self, values: Mapping[Any, float]):
        """A function (q, qd, qdd) -> tau (numpy) with the parameters in ``values`` substituted."""
        sp = _sympy()
        expr = self.tau.subs(values)
        return sp.lambdify((self.q, self.qd, self.qdd), expr, "numpy")


def _dh(sp, convention: str, a, alpha, d, theta):
    def rot(axis: str, angle):
        c, s = sp.cos(angle), sp.sin(angle)
        m = {"x": [[1, 0, 0], [0, c, -s], [0, s, c]], "z": [[c, -s, 0], [s, c, 0], [0, 0, 1]]}[axis]
        return sp.Matrix([[*m[0], 0], [*m[1], 0], [*m[2], 0], [0, 0, 0, 1]])

    def trans(x, y, z):
        return sp.Matrix([[1, 0, 0, x], [0, 1, 0, y], [0, 0, 1, z], [0, 0, 0, 1]])

    if convention == "standard":
        return rot("z", theta) * trans(0, 0, d) * trans(a, 0, 0) * rot("x", alpha)
    if convention == "modified":
        return rot("x", alpha) * trans(a, 0, 0) * rot("z", theta) * trans(0, 0, d)
    raise ValueError(f"unknown DH convention '{convention}'; known: standard, modified")


def dh_dynamics(
    rows: Sequence[Mapping[str, Any]],
    convention: str = "modified",
    gravity: Sequence[Any] = (0, 0, -9.81),
    simplify: bool = True,
) -> SymbolicDynamics:
    """M, V, G of the DH arm ``rows`` in closed form.

    Each row: ``a``, ``alpha``, ``d``, ``theta`` (q is added to theta, or to d for
    ``joint="prismatic"``), ``m`` (mass), ``r`` (centre of mass in the link frame, 3) and ``I``
    (3 x 3 about the centre of mass, link-frame axes; default zero: a point mass). Entries may
    be numbers or SymPy symbols. ``gravity``: the gravity vector in the base frame.
    """
    sp = _sympy()
    n = len(rows)
    q = sp.symbols(f"theta1:{n + 1}")
    qd = sp.symbols(f"thetadot1:{n + 1}")
    qdd = sp.symbols(f"thetaddot1:{n + 1}")
    g = sp.Matrix(gravity)
    T = sp.eye(4)
    frames, kinds = [], []
    for i, row in enumerate(rows):
        prismatic = row.get("joint", "revolute") == "prismatic"
        theta = row.get("theta", 0) + (0 if prismatic else q[i])
        d = row.get("d", 0) + (q[i] if prismatic else 0)
        if convention == "modified":
            T = T * _dh(sp, convention, row.get("a", 0), row.get("alpha", 0), d, theta)
            axis_frame = T  # the joint moves about z of its own frame {i}
        else:
            axis_frame = T  # standard DH: joint i moves about z of frame {i-1}
            T = T * _dh(sp, convention, row.get("a", 0), row.get("alpha", 0), d, theta)
        frames.append((axis_frame, T))
        kinds.append(prismatic)
    M = sp.zeros(n, n)
    u = 0
    qv = sp.Matrix(q)
    for i, row in enumerate(rows):
        T_i = frames[i][1]
        R = T_i[:3, :3]
        p_c = (T_i * sp.Matrix([*row.get("r", (0, 0, 0)), 1]))[:3, 0]
        Jv = p_c.jacobian(qv)
        Jw = sp.zeros(3, n)
        for j in range(i + 1):
            if not kinds[j]:
                Jw[:, j] = frames[j][0][:3, 2]
        inertia = sp.Matrix(row.get("I", sp.zeros(3, 3)))
        m = row.get("m", 0)
        M += m * Jv.T * Jv + Jw.T * (R * inertia * R.T) * Jw
        u += -m * (g.T * p_c)[0, 0]
    if simplify:
        M = sp.simplify(M)
    V = sp.zeros(n, 1)
    for k in range(n):
        V[k] = sum(
            sp.Rational(1, 2)
            * (sp.diff(M[k, j], q[i]) + sp.diff(M[k, i], q[j]) - sp.diff(M[i, j], q[k]))
            * qd[i]
            * qd[j]
            for i in range(n)
            for j in range(n)
        )
    G = sp.Matrix([sp.diff(u, qi) for qi in q])
    if simplify:
        V, G = sp.simplify(V), sp.simplify(G)
    return SymbolicDynamics(M, V, G, q, qd, qdd)


def planar_2r() -> SymbolicDynamics:
    """Craig Example 6.7: the 2R arm with point masses m1, m2 at the distal ends of links of
    lengths l1, l2, gravity g along -y0. ``planar_2r().latex()`` prints M, V, G."""
    sp = _sympy()
    l1, l2, m1, m2, g = sp.symbols("l_1 l_2 m_1 m_2 g", positive=True)
    rows = [
        dict(a=0, alpha=0, d=0, theta=0, m=m1, r=(l1, 0, 0)),
        dict(a=l1, alpha=0, d=0, theta=0, m=m2, r=(l2, 0, 0)),
    ]
    return dh_dynamics(rows, "modified", gravity=(0, -g, 0))


# -- Laplace transform table (course §7) --------------------------------------------------------


@dataclass(frozen=True)
class LaplacePair:
    """One row of the transform table: f(t) (for t ≥ 0) ↔ F(s) = ∫_{0⁻}^∞ f(t) e^{−st} dt."""

    name: str
    f: Any
    F: Any


@dataclass(frozen=True)
class LaplaceProperty:
    """One row of the property table: ``time`` and ``frequency`` say it in words (the course's
    notation); :meth:`apply` builds both sides for concrete functions."""

    name: str
    time: str
    frequency: str
    _rule: Any = field(repr=False, compare=False)
    needs_g: bool = False

    def apply(
        self, f: Any, g: Any = None, *, a: Any = None, n: int = 2, c: tuple = (None, None)
    ) -> tuple[Any, Any]:
        """(h(t), H(s)) for this property applied to f(t) (and g(t) for linearity and
        convolution), with H built by the rule from F = L[f] (and G = L[g]); ``a`` is the
        shift or scale (default 2), ``n`` the order of the general rules, ``c`` the
        linearity coefficients (default the symbols α, β). Expressions are in the symbols
        of :func:`laplace_symbols` (t > 0, s)."""
        sp = _sympy()
        if self.needs_g and g is None:
            raise ValueError(f"the {self.name} property needs a second function g(t)")
        sym = laplace_symbols()
        a = sp.Integer(2) if a is None else sp.sympify(a)
        c1, c2 = (sp.Symbol("alpha") if c[0] is None else c[0]), (sp.Symbol("beta") if c[1] is None else c[1])
        return self._rule(sp, sym, sp.sympify(f), None if g is None else sp.sympify(g), a, int(n), c1, c2)


def laplace_symbols() -> dict[str, Any]:
    """The symbols of the tables: ``t`` (time, real), ``s`` (complex frequency), ``a`` and
    ``omega`` (positive constants), ``n`` (a positive integer), ``tau`` and ``sigma``
    (integration variables)."""
    sp = _sympy()
    return {
        "t": sp.Symbol("t", real=True),  # real, not positive: δ(t) must not evaluate to 0
        "s": sp.Symbol("s"),
        "a": sp.Symbol("a", positive=True),
        "omega": sp.Symbol("omega", positive=True),
        "n": sp.Symbol("n", integer=True, positive=True),
        "tau": sp.Symbol("tau", positive=True),
        "sigma": sp.Symbol("sigma"),
    }


def laplace(f: Any) -> Any:
    """F(s) = L[f(t)], by SymPy (``laplace_transform(f, t, s, noconds=True)``)."""
    sp = _sympy()
    sym = laplace_symbols()
    return sp.laplace_transform(sp.sympify(f), sym["t"], sym["s"], noconds=True)


def inverse_laplace(F: Any) -> Any:
    """f(t) = L⁻¹[F(s)], by SymPy (``inverse_laplace_transform``), with the factor u(t) that
    SymPy puts on every term replaced by 1: the table's f(t) for t ≥ 0 (u(t − a) of a shift and
    δ(t) stay)."""
    sp = _sympy()
    sym = laplace_symbols()
    f = sp.inverse_laplace_transform(sp.sympify(F), sym["s"], sym["t"])
    return f.subs(sp.Heaviside(sym["t"]), 1)


def laplace_pairs() -> list[LaplacePair]:
    """The course's transform pairs, f(t) ↔ F(s), in the symbols of :func:`laplace_symbols`:
    the unit impulse and step, t, tⁿ, exponentials (also times t and tⁿ), sine and cosine,
    and the damped sine and cosine (L[u] = 1/s and L[t u] = 1/s², course §7)."""
    sp = _sympy()
    sym = laplace_symbols()
    t, s, a, w, n = sym["t"], sym["s"], sym["a"], sym["omega"], sym["n"]
    return [
        LaplacePair("unit impulse δ(t)", sp.DiracDelta(t), sp.Integer(1)),
        LaplacePair("unit step u(t)", sp.Heaviside(t), 1 / s),
        LaplacePair("ramp t u(t)", t, 1 / s**2),
        LaplacePair("power tⁿ", t**n, sp.factorial(n) / s ** (n + 1)),
        LaplacePair("exponential e^{−at}", sp.exp(-a * t), 1 / (s + a)),
        LaplacePair("t e^{−at}", t * sp.exp(-a * t), 1 / (s + a) ** 2),
        LaplacePair("tⁿ e^{−at}", t**n * sp.exp(-a * t), sp.factorial(n) / (s + a) ** (n + 1)),
        LaplacePair("sine sin ωt", sp.sin(w * t), w / (s**2 + w**2)),
        LaplacePair("cosine cos ωt", sp.cos(w * t), s / (s**2 + w**2)),
        LaplacePair("damped sine e^{−at} sin ωt", sp.exp(-a * t) * sp.sin(w * t), w / ((s + a) ** 2 + w**2)),
        LaplacePair(
            "damped cosine e^{−at} cos ωt", sp.exp(-a * t) * sp.cos(w * t), (s + a) / ((s + a) ** 2 + w**2)
        ),
    ]


def _initial(sp, f, t, k):
    """f^{(k)}(0⁻): for the smooth f(t) of the tables, its value at 0 (the limit from the right)."""
    return sp.limit(sp.diff(f, t, k), t, 0, "+")


def _rules() -> list[tuple[str, str, str, Any, bool]]:
    def linearity(sp, y, f, g, a, n, c1, c2):
        return c1 * f + c2 * g, c1 * laplace(f) + c2 * laplace(g)

    def t_times(sp, y, f, g, a, n, c1, c2):
        return y["t"] * f, -sp.diff(laplace(f), y["s"])

    def tn_times(sp, y, f, g, a, n, c1, c2):
        return y["t"] ** n * f, (-1) ** n * sp.diff(laplace(f), y["s"], n)

    def derivative(sp, y, f, g, a, n, c1, c2):
        t, s = y["t"], y["s"]
        return sp.diff(f, t), s * laplace(f) - _initial(sp, f, t, 0)

    def second_derivative(sp, y, f, g, a, n, c1, c2):
        t, s = y["t"], y["s"]
        return sp.diff(f, t, 2), s**2 * laplace(f) - s * _initial(sp, f, t, 0) - _initial(sp, f, t, 1)

    def general_derivative(sp, y, f, g, a, n, c1, c2):
        t, s = y["t"], y["s"]
        initial = sum(s ** (n - k) * _initial(sp, f, t, k - 1) for k in range(1, n + 1))
        return sp.diff(f, t, n), s**n * laplace(f) - initial

    def frequency_integration(sp, y, f, g, a, n, c1, c2):
        sigma = y["sigma"]
        F = laplace(f).subs(y["s"], sigma)
        return f / y["t"], sp.integrate(F, (sigma, y["s"], sp.oo))

    def time_integration(sp, y, f, g, a, n, c1, c2):
        tau = y["tau"]
        return sp.integrate(f.subs(y["t"], tau), (tau, 0, y["t"])), laplace(f) / y["s"]

    def frequency_shift(sp, y, f, g, a, n, c1, c2):
        return sp.exp(a * y["t"]) * f, laplace(f).subs(y["s"], y["s"] - a)

    def time_shift(sp, y, f, g, a, n, c1, c2):
        t = y["t"]
        return f.subs(t, t - a) * sp.Heaviside(t - a), sp.exp(-a * y["s"]) * laplace(f)

    def time_scaling(sp, y, f, g, a, n, c1, c2):
        t, s = y["t"], y["s"]
        return f.subs(t, a * t), laplace(f).subs(s, s / a) / a

    def convolution(sp, y, f, g, a, n, c1, c2):
        t, tau = y["t"], y["tau"]
        h = sp.integrate(f.subs(t, tau) * g.subs(t, t - tau), (tau, 0, t))
        return h, laplace(f) * laplace(g)

    return [
        ("linearity", "a f(t) + b g(t)", "a F(s) + b G(s)", linearity, True),
        ("frequency-domain derivative", "t f(t)", "−F′(s)", t_times, False),
        ("frequency-domain general derivative", "tⁿ f(t)", "(−1)ⁿ F⁽ⁿ⁾(s)", tn_times, False),
        ("derivative", "f′(t)", "s F(s) − f(0⁻)", derivative, False),
        ("second derivative", "f″(t)", "s² F(s) − s f(0⁻) − f′(0⁻)", second_derivative, False),
        (
            "general derivative",
            "f⁽ⁿ⁾(t)",
            "sⁿ F(s) − Σ_{k=1..n} s^{n−k} f^{(k−1)}(0⁻)",
            general_derivative,
            False,
        ),
        ("frequency-domain integration", "f(t)/t", "∫_s^∞ F(σ) dσ", frequency_integration, False),
        ("time-domain integration", "∫_0^t f(τ) dτ", "F(s)/s", time_integration, False),
        ("frequency shifting", "e^{at} f(t)", "F(s − a)", frequency_shift, False),
        ("time shifting", "f(t − a) u(t − a)", "e^{−as} F(s)", time_shift, False),
        ("time scaling", "f(at)", "F(s/a)/a", time_scaling, False),
        ("convolution", "(f * g)(t) = ∫_0^t f(τ) g(t − τ) dτ", "F(s) G(s)", convolution, True),
    ]


def laplace_properties() -> list[LaplaceProperty]:
    """The course's property table (linearity; t f and tⁿ f; first, second and general
    derivative; frequency- and time-domain integration; frequency and time shifting; time
    scaling; convolution) as :class:`LaplaceProperty` rows. The initial values f^{(k)}(0⁻) are
    those of the smooth f(t) at 0 (the table's functions are f(t) u(t), continuous for t ≥ 0)."""
    return [LaplaceProperty(name, time, freq, rule, needs_g) for name, time, freq, rule, needs_g in _rules()]


def laplace_property(name: str) -> LaplaceProperty:
    """The property called ``name`` (see :func:`laplace_properties`)."""
    table = {p.name: p for p in laplace_properties()}
    if name not in table:
        from .exceptions import UnknownNameError

        raise UnknownNameError(f"unknown Laplace property '{name}'; known: {', '.join(table)}")
    return table[name]


def verify_laplace(f: Any, F: Any, points: tuple[float, ...] = (0.7, 1.9, 3.4, 7.3)) -> bool:
    """Whether L[f(t)] = F(s), by SymPy's ``laplace_transform``: true when the difference
    simplifies to 0, or, when SymPy cannot simplify it (e.g. atan(1/s) + atan(s) − π/2) and it
    depends on s alone, when it vanishes (|·| < 1e-12) at the real ``points`` (inside the
    region of convergence of the table's functions)."""
    sp = _sympy()
    difference = sp.simplify(laplace(f) - sp.sympify(F))
    if difference == 0:
        return True
    s = laplace_symbols()["s"]
    if difference.free_symbols != {s} or difference.has(sp.LaplaceTransform):
        return False
    return all(abs(complex(difference.subs(s, p).evalf())) < 1e-12 for p in points)


def verify_property(prop: LaplaceProperty | str, f: Any, g: Any = None, **params: Any) -> bool:
    """Whether ``prop`` holds for the concrete f (and g): L[h(t)] = H(s) for
    (h, H) = prop.apply(f, g, **params), with L computed by SymPy."""
    prop = laplace_property(prop) if isinstance(prop, str) else prop
    h, H = prop.apply(f, g, **params)
    return verify_laplace(h, H)
