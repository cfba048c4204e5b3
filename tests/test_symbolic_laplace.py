"""The Laplace table of course §7 (jointspace.symbolic) against SymPy's own
``laplace_transform`` and ``inverse_laplace_transform``: every pair both ways (symbolic
constants, and concrete ones), every property on f = e^{−2t} sin 3t (and g = e^{−t}), on a
second f with f(0) ≠ 0, and by inverse transform where SymPy can invert. Equality is exact
(the difference simplifies to 0), except where SymPy cannot simplify an arctangent identity
(checked at real points to 1e-12, see verify_laplace).
"""

from __future__ import annotations

import pytest

from conftest import peer
from jointspace.exceptions import UnknownNameError
from jointspace.symbolic import (
    inverse_laplace,
    laplace_pairs,
    laplace_properties,
    laplace_property,
    laplace_symbols,
    verify_laplace,
    verify_property,
)

sp = peer("sympy")

SYM = laplace_symbols()
t, s = SYM["t"], SYM["s"]
F_EXAMPLE = sp.exp(-2 * t) * sp.sin(3 * t)  # the brief's f(t)
G_EXAMPLE = sp.exp(-t)
PAIRS = laplace_pairs()
PROPERTIES = laplace_properties()


def _equal_for_positive_t(a, b) -> bool:
    """a(t) = b(t) for t > 0 (SymPy's inverse transforms carry a factor u(t))."""
    difference = (sp.sympify(a) - sp.sympify(b)).subs(sp.Heaviside(t), 1)
    return sp.simplify(sp.expand_complex(difference)) == 0


def test_the_tables_are_complete():
    names = {p.name for p in PROPERTIES}
    for expected in (
        "linearity",
        "frequency-domain derivative",
        "frequency-domain general derivative",
        "derivative",
        "second derivative",
        "general derivative",
        "time-domain integration",
        "frequency shifting",
        "time shifting",
        "time scaling",
        "convolution",
    ):
        assert expected in names
    pair_names = " ".join(p.name for p in PAIRS)
    for word in ("step", "ramp", "tⁿ", "exponential", "sine", "cosine", "impulse"):
        assert word in pair_names
    with pytest.raises(UnknownNameError, match="known"):
        laplace_property("frequency doubling")


def test_the_course_worked_transforms():
    # Course §7: L[u(t)] = 1/s and L[t u(t)] = 1/s².
    by_name = {p.name: p for p in PAIRS}
    assert sp.simplify(by_name["unit step u(t)"].F - 1 / s) == 0
    assert sp.simplify(by_name["ramp t u(t)"].F - 1 / s**2) == 0


@pytest.mark.peer
@pytest.mark.parametrize("pair", PAIRS, ids=[p.name for p in PAIRS])
def test_pair_forward_against_sympy(pair):
    F = sp.laplace_transform(pair.f, t, s, noconds=True)
    assert sp.simplify(F - pair.F) == 0


@pytest.mark.peer
@pytest.mark.parametrize("pair", PAIRS, ids=[p.name for p in PAIRS])
def test_pair_inverse_against_sympy(pair):
    f = sp.inverse_laplace_transform(pair.F, s, t)
    if pair.f.has(sp.DiracDelta):
        assert f == pair.f
    else:
        assert _equal_for_positive_t(f, pair.f)
    assert _equal_for_positive_t(inverse_laplace(pair.F), pair.f) or pair.f.has(sp.DiracDelta)


@pytest.mark.peer
@pytest.mark.parametrize("pair", PAIRS, ids=[p.name for p in PAIRS])
def test_pair_with_concrete_constants(pair):
    # a = 2, ω = 3 and n = 0..3: the symbolic row specialises correctly.
    for n in range(4) if pair.f.has(SYM["n"]) else (None,):
        values = {SYM["a"]: 2, SYM["omega"]: 3, **({SYM["n"]: n} if n is not None else {})}
        f, F = pair.f.subs(values), pair.F.subs(values)
        assert sp.simplify(sp.laplace_transform(f, t, s, noconds=True) - F) == 0
        if not f.has(sp.DiracDelta):
            assert _equal_for_positive_t(sp.inverse_laplace_transform(F, s, t), f)


@pytest.mark.peer
@pytest.mark.parametrize("prop", PROPERTIES, ids=[p.name for p in PROPERTIES])
def test_property_forward_against_sympy(prop):
    # L[h] by SymPy equals the rule's H, for f = e^{−2t} sin 3t (and g = e^{−t}).
    h, H = prop.apply(F_EXAMPLE, G_EXAMPLE, n=3)
    assert verify_laplace(h, H)
    assert verify_property(prop.name, F_EXAMPLE, G_EXAMPLE, n=3)


@pytest.mark.peer
@pytest.mark.parametrize("prop", PROPERTIES, ids=[p.name for p in PROPERTIES])
def test_property_with_nonzero_initial_values(prop):
    # f = cos 2t + 1 has f(0⁻) = 2, f′(0⁻) = 0, f″(0⁻) = −4: the initial-value terms matter;
    # a = 3 for the shifts and the scaling, symbolic coefficients α, β for linearity.
    # (f(t)/t needs f(0) = 0: the frequency-domain integration takes sin 2t.)
    f = sp.sin(2 * t) if prop.name == "frequency-domain integration" else sp.cos(2 * t) + 1
    assert verify_property(prop, f, sp.sin(t), a=3, n=3)


@pytest.mark.peer
@pytest.mark.parametrize(
    "prop", [p for p in PROPERTIES if p.name != "frequency-domain integration"], ids=lambda p: p.name
)
def test_property_inverse_against_sympy(prop):
    # L⁻¹[H] by SymPy gives back h (t > 0). SymPy cannot invert the arctangent of the
    # frequency-domain integration, so that row is checked forward only.
    h, H = prop.apply(F_EXAMPLE, G_EXAMPLE, n=2)
    assert _equal_for_positive_t(sp.inverse_laplace_transform(H, s, t), h)


def test_a_wrong_rule_is_caught():
    # The check is not vacuous: L[f′] ≠ s F(s) when f(0) ≠ 0.
    f = sp.cos(3 * t)
    assert not verify_laplace(sp.diff(f, t), s * sp.laplace_transform(f, t, s, noconds=True))
    with pytest.raises(ValueError, match="second function"):
        laplace_property("convolution").apply(F_EXAMPLE)
