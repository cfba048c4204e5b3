"""TransferFunction against scipy.signal (residue, impulse, step) and python-control
(poles, zeros, dcgain, impulse_response).

Tolerances: residues 1e-9 relative for simple poles, 1e-6 with repeated poles (both codes
group np.roots' split roots, whose mean is accurate to ~1e-10 for multiplicity ≤ 3);
responses 1e-8 of their scale.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from conftest import peer
from jointspace.control import SecondOrder, TransferFunction, group_roots
from jointspace.exceptions import JointspaceError, NonFiniteError, OutOfRangeError, ShapeError

CASES = {
    # the course's example 1/((s+2)(s+3))
    "course": ([1.0], [1.0, 5.0, 6.0]),
    "double": ([1.0], np.poly([-1, -1, -2])),  # 1/((s+1)²(s+2))
    "triple-and-pair": ([2.0, 3.0, 1.0, 5.0], np.poly([-1, -1, -1, -2 + 1j, -2 - 1j])),
    "double-pair": ([1.0, 1.0], np.poly([-1 + 2j, -1 - 2j, -1 + 2j, -1 - 2j])),
    "improper": ([1.0, 2.0, 3.0, 4.0], [1.0, 3.0, 2.0]),  # deg num > deg den: direct s − 1
    "biproper": ([3.0, 1.0, 2.0], [1.0, 4.0, 5.0]),  # direct 3
    "integrator": ([1.0, 3.0], [1.0, 2.0, 0.0]),  # a pole at s = 0
    "oscillator": ([1.0, 0.0, 0.0], [1.0, 0.0, 4.0]),  # poles ±2i, direct 1
    "scaled": ([4.0, 2.0], [2.0, 6.0, 10.0, 6.0]),  # leading coefficient ≠ 1
}
REPEATED = {"double", "triple-and-pair", "double-pair"}


def _terms(r, p):
    """[(pole, power, residue)] sorted by pole then power: an order-free form to compare."""
    out, previous, power = [], None, 0
    for ri, pi in zip(np.asarray(r, complex), np.asarray(p, complex), strict=True):
        power = power + 1 if previous is not None and abs(pi - previous) < 1e-6 else 1
        previous = pi
        out.append((pi, power, ri))
    return sorted(out, key=lambda x: (round(x[0].real, 6), round(x[0].imag, 6), x[1]))


def _sorted(roots):
    """Roots in an order that does not depend on how a repeated root was split."""
    roots = np.asarray(roots, complex)
    return roots[np.lexsort((np.round(roots.imag, 3), np.round(roots.real, 3)))]


def _same(a, b, tol):
    """Two _terms lists agree: the same poles (to 1e-6) and powers, residues to ``tol``."""
    assert len(a) == len(b)
    for (pa, ja, ra), (pb, jb, rb) in zip(a, b, strict=True):
        assert abs(pa - pb) <= 1e-6 and ja == jb
        assert abs(ra - rb) <= tol * max(1.0, abs(rb)), (pa, ja, ra, rb)


def test_course_example():
    # G(s) = 1/((s+2)(s+3)) = K₁/(s+2) + K₂/(s+3) with K₁ = 1, K₂ = −1 (course §7).
    r, p, k = TransferFunction([1], [1, 5, 6]).partial_fractions()
    np.testing.assert_allclose(r, [1.0, -1.0], rtol=1e-14)
    np.testing.assert_allclose(p, [-2.0, -3.0], rtol=1e-14)
    assert k.size == 0
    t = np.linspace(0, 4, 9)
    np.testing.assert_allclose(
        TransferFunction([1], [1, 5, 6]).impulse(t), np.exp(-2 * t) - np.exp(-3 * t), atol=1e-15
    )


def test_repeated_pole_by_hand():
    # 1/((s+1)²(s+2)) = −1/(s+1) + 1/(s+1)² + 1/(s+2)
    r, p, _ = TransferFunction([1], np.poly([-1, -1, -2])).partial_fractions()
    np.testing.assert_allclose(r, [-1.0, 1.0, 1.0], atol=1e-9)
    np.testing.assert_allclose(p, [-1.0, -1.0, -2.0], atol=1e-9)


@pytest.mark.parametrize("name", sorted(CASES))
def test_partial_fractions_rebuild_the_function(name):
    # Identity: Σ r/(s − p)^j + direct(s) equals num(s)/den(s) away from the poles.
    num, den = CASES[name]
    G = TransferFunction(num, den)
    r, p, k = G.partial_fractions()
    s = np.array([0.3 + 0.7j, -4.1 + 2.0j, 2.5 - 1.5j, 5.0])
    value = np.polyval(k, s) if k.size else np.zeros_like(s)
    for pole, power, residue in _terms(r, p):
        value = value + residue / (s - pole) ** power
    np.testing.assert_allclose(value, np.polyval(num, s) / np.polyval(den, s), rtol=1e-8)


def test_group_roots_of_a_perturbed_quadruple_root():
    roots = np.roots(np.poly([-2.0] * 4 + [-5.0]))
    distinct, mult = group_roots(roots)
    np.testing.assert_allclose(distinct, [-2.0, -5.0], atol=1e-9)
    assert mult.tolist() == [4, 1]


def test_poles_zeros_dc_gain_by_hand():
    G = TransferFunction([1.0, 1.0], [1.0, 5.0, 6.0])
    np.testing.assert_allclose(G.poles, [-2.0, -3.0])
    np.testing.assert_allclose(G.zeros, [-1.0])
    assert G.dc_gain == pytest.approx(1 / 6)
    assert TransferFunction([1.0], [1.0, 1.0, 0.0]).dc_gain == np.inf


def test_from_second_order_and_step_agree():
    s = SecondOrder(2.0, 1.0, 3.0)
    G = TransferFunction.from_second_order(s)
    t = np.linspace(0, 10, 101)
    np.testing.assert_allclose(G.step(t), s.step(t), atol=1e-13)
    np.testing.assert_allclose(G.impulse(t), s.response(t, 0.0, 1 / s.m), atol=1e-13)


@pytest.mark.parametrize(
    ("num", "den", "error"),
    [
        ([], [1.0, 1.0], ShapeError),
        ([1.0], [], ShapeError),
        ([1.0], [0.0, 0.0], OutOfRangeError),
        ([0.0], [1.0, 1.0], OutOfRangeError),
        ([1.0], [1.0, np.nan], NonFiniteError),
        ([[1.0, 2.0]], [1.0, 1.0], ShapeError),
    ],
)
def test_bad_polynomials(num, den, error):
    with pytest.raises(error):
        TransferFunction(num, den)


def test_improper_responses_and_bad_times_raise():
    with pytest.raises(OutOfRangeError):
        TransferFunction([1.0, 0.0, 0.0], [1.0, 1.0]).impulse([0.0, 1.0])
    with pytest.raises(JointspaceError):
        TransferFunction([1.0], [1.0, 1.0]).step([0.0, 2.0, 1.0])


def test_pzmap_writes_a_png(tmp_path):
    G = TransferFunction([1.0, 0.5, 2.0], np.poly([-1, -1, -2 + 3j, -2 - 3j, 0.5]))
    path = tmp_path / "pz.png"
    fig = G.pzmap(str(path))
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    ax = fig.axes[0]
    markers = {line.get_marker() for line in ax.get_lines()}
    assert {"x", "o"} <= markers
    assert "Re" in ax.get_xlabel() and "Im" in ax.get_ylabel()


# -- peers -------------------------------------------------------------------------------------


@pytest.mark.peer
@pytest.mark.parametrize("name", sorted(CASES))
def test_partial_fractions_against_scipy_residue(name):
    signal = peer("scipy.signal")
    num, den = CASES[name]
    r, p, k = TransferFunction(num, den).partial_fractions()
    r_ref, p_ref, k_ref = signal.residue(num, den)
    assert len(r) == len(r_ref) and len(p) == len(p_ref)
    # The same multiset of poles, and for repeated poles the same run of powers 1..m.
    np.testing.assert_allclose(np.sort_complex(p), np.sort_complex(p_ref), atol=1e-6)
    _same(_terms(r, p), _terms(r_ref, p_ref), 1e-6 if name in REPEATED else 1e-9)
    np.testing.assert_allclose(k, np.asarray(k_ref, dtype=float), atol=1e-12)


@pytest.mark.peer
def test_random_partial_fractions_against_scipy_residue():
    signal = peer("scipy.signal")
    rng = np.random.default_rng(1613)
    for _ in range(30):
        distinct = np.round(rng.uniform(-4, -0.2, size=rng.integers(1, 4)), 3)
        mult = rng.integers(1, 3, size=distinct.size)
        den = np.poly(np.repeat(distinct, mult))
        num = rng.uniform(-2, 2, size=rng.integers(1, den.size + 1))
        r, p, k = TransferFunction(num, den).partial_fractions()
        r_ref, p_ref, k_ref = signal.residue(num, den)
        _same(_terms(r, p), _terms(r_ref, p_ref), 1e-6)
        np.testing.assert_allclose(k, np.asarray(k_ref, dtype=float), atol=1e-12)


PROPER = sorted(n for n in CASES if n not in ("improper",))


@pytest.mark.peer
@pytest.mark.parametrize("name", PROPER)
def test_impulse_and_step_against_scipy(name):
    signal = peer("scipy.signal")
    num, den = CASES[name]
    G = TransferFunction(num, den)
    T = np.linspace(0.0, 6.0, 301)
    _, y_imp = signal.impulse((num, den), T=T)
    _, y_step = signal.step((num, den), T=T)
    # For the biproper cases scipy leaves out D δ(t) too.
    np.testing.assert_allclose(G.impulse(T), y_imp, rtol=1e-8, atol=1e-8 * np.max(np.abs(y_imp)))
    np.testing.assert_allclose(G.step(T), y_step, rtol=1e-8, atol=1e-8 * np.max(np.abs(y_step)))


@pytest.mark.peer
@pytest.mark.parametrize("name", PROPER)
def test_poles_zeros_dc_gain_and_impulse_against_control(name):
    control = peer("control")
    num, den = CASES[name]
    G = TransferFunction(num, den)
    ref = control.tf(num, den)
    # python-control leaves a repeated root split by np.roots (~ε^{1/m}); jointspace groups it.
    tol = 1e-4 if name in REPEATED else 1e-9
    np.testing.assert_allclose(_sorted(G.poles), _sorted(control.poles(ref)), atol=tol)
    np.testing.assert_allclose(_sorted(G.zeros), _sorted(control.zeros(ref)), atol=1e-6)
    dc = control.dcgain(ref)
    assert G.dc_gain == pytest.approx(dc, rel=1e-12) if np.isfinite(dc) else np.isinf(G.dc_gain)
    T = np.linspace(0.0, 6.0, 301)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # "direct feedthrough": it omits D δ(t), as we do
        y = control.impulse_response(ref, T).outputs
    np.testing.assert_allclose(G.impulse(T), y, rtol=1e-8, atol=1e-8 * np.max(np.abs(y)))
