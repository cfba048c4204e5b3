"""SecondOrder (m ẍ + b ẋ + k x = f, course §7) against python-control and the course's
worked facts.

Tolerances: poles, ωn, ζ 1e-9 relative; free and step responses 1e-9 of the response scale
(python-control integrates the state-space form by matrix exponentials, exact to rounding);
step_info: on a 100 001-sample grid over four settling times, times within two samples of
python-control's (it takes the first sample past each threshold), peak to 1e-5 relative and
overshoot to 1e-3 percentage points (it samples the peak), steady state to 1e-12.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from conftest import peer
from jointspace.control import SecondOrder, gains
from jointspace.exceptions import JointspaceError, NonFiniteError, OutOfRangeError

KINDS = ("overdamped", "critically damped", "underdamped", "undamped", "unstable")


def random_systems(kind: str, count: int = 6, seed: int = 20261216) -> list[SecondOrder]:
    """``count`` random (m, b, k) of the given kind (seeded)."""
    rng = np.random.default_rng([seed, KINDS.index(kind)])
    out = []
    for _ in range(count):
        m, k = rng.uniform(0.3, 4.0), rng.uniform(0.5, 20.0)
        zeta = {
            "overdamped": rng.uniform(1.1, 4.0),
            "critically damped": 1.0,
            "underdamped": rng.uniform(0.05, 0.95),
        }
        if kind == "undamped":
            out.append(SecondOrder(m, 0.0, k))
        elif kind == "unstable":
            b = rng.uniform(-3, 3)
            out.append(SecondOrder(m, -abs(b), k) if rng.random() < 0.5 else SecondOrder(m, abs(b), -k))
        else:
            out.append(SecondOrder(m, 2.0 * zeta[kind] * math.sqrt(k * m), k))
    return out


ALL = [(kind, s) for kind in KINDS for s in random_systems(kind)]
STABLE = [(kind, s) for kind, s in ALL if kind != "unstable"][::2]  # python-control's step_info is slow


def state_space(control, s: SecondOrder):
    """ẋ = A x + B f with the state (x, ẋ), output x."""
    return control.ss([[0, 1], [-s.k / s.m, -s.b / s.m]], [[0], [1 / s.m]], [[1, 0]], [[0]])


# -- the course's facts --------------------------------------------------------------------


def test_kind_by_construction():
    for kind, s in ALL:
        assert s.kind == kind, s


def test_course_formulas_for_wn_zeta_and_poles():
    # Course §7: ωn = √(k/m), ζ = b/2√(km), s₁,₂ = −b/2m ± √(b² − 4mk)/2m.
    s = SecondOrder(2.0, 3.0, 4.0)
    assert s.wn == pytest.approx(math.sqrt(2.0))
    assert s.zeta == pytest.approx(3.0 / (2 * math.sqrt(8.0)))
    expected = -3 / 4 + np.array([1, -1]) * np.sqrt(complex(9 - 32)) / 4
    np.testing.assert_allclose(s.poles, expected, rtol=1e-14)


def test_from_wn_zeta_round_trip():
    s = SecondOrder.from_wn_zeta(3.0, 0.4, m=2.5)
    assert (s.wn, s.zeta, s.m) == (pytest.approx(3.0), pytest.approx(0.4), 2.5)


def test_closed_loop_adds_the_gains():
    # Course §7: b' = b + kv, k' = k + kp; with the critical-damping gains of a unit mass the
    # closed loop is critically damped (kv = 2√kp).
    plant = SecondOrder(1.0, 1.0, 1.0)
    loop = plant.closed_loop(kp=24.0, kv=9.0)
    assert (loop.m, loop.b, loop.k) == (1.0, 10.0, 25.0)
    assert loop.kind == "critically damped"
    kp, kv = gains(wn=5.0)
    assert SecondOrder(1.0, 0.0, 0.0).closed_loop(kp, kv).kind == "critically damped"


def test_coefficients_as_the_course_derives_them():
    # Underdamped: c₁ = x₀ = r cos δ, c₂ = (v₀ − λx₀)/μ = r sin δ.
    c = SecondOrder(1.0, 2.0, 5.0).coefficients(x0=1.0, v0=1.0)
    assert c.form == "complex" and (c.lam, c.mu) == (-1.0, 2.0)
    assert (c.c1, c.c2) == (1.0, pytest.approx(1.0))
    assert (c.r * math.cos(c.delta), c.r * math.sin(c.delta)) == (pytest.approx(1.0), pytest.approx(1.0))
    # Critical: c₁ = x₀, c₂ = v₀ + b x₀/2m.
    c = SecondOrder(1.0, 2.0, 1.0).coefficients(x0=2.0, v0=0.5)
    assert c.form == "repeated" and (c.c1, c.c2) == (2.0, 2.5)
    # Overdamped, the course's poles −2, −3: c₁ + c₂ = x₀, c₁s₁ + c₂s₂ = v₀.
    c = SecondOrder(1.0, 5.0, 6.0).coefficients(x0=1.0, v0=0.0)
    assert c.form == "real" and (c.c1, c.c2) == (pytest.approx(3.0), pytest.approx(-2.0))


def test_underdamped_overshoot_formula():
    s = SecondOrder.from_wn_zeta(2.0, 0.3)
    info = s.step_info()
    assert info["overshoot"] == pytest.approx(100 * math.exp(-0.3 * math.pi / math.sqrt(1 - 0.09)), rel=1e-12)
    assert info["peak_time"] == pytest.approx(math.pi / (2.0 * math.sqrt(1 - 0.09)), rel=1e-12)


def test_response_is_continuous_through_critical_damping():
    # Either side of the critical band the two-root formulas must agree with the critical one.
    t = np.linspace(0, 8, 50)
    critical = SecondOrder(1.0, 2.0, 1.0).response(t, 1.0, -0.5)
    for eps in (1e-11, 1e-8, 1e-7):
        for sign in (1, -1):
            x = SecondOrder(1.0, 2.0 * (1 + sign * eps), 1.0).response(t, 1.0, -0.5)
            np.testing.assert_allclose(x, critical, atol=20 * eps + 1e-11)


@pytest.mark.parametrize(
    ("args", "error"),
    [
        ((0.0, 1.0, 1.0), OutOfRangeError),
        ((-1.0, 1.0, 1.0), OutOfRangeError),
        ((1.0, math.nan, 1.0), NonFiniteError),
    ],
)
def test_bad_parameters(args, error):
    with pytest.raises(error):
        SecondOrder(*args)


def test_bad_times_and_step_info_of_unstable():
    s = SecondOrder(1.0, 1.0, 1.0)
    for t in ([0.0, 1.0, 1.0], [1.0, 0.5], [math.nan], [-1.0, 0.0], []):
        with pytest.raises(JointspaceError):
            s.response(t)
    with pytest.raises(OutOfRangeError):
        SecondOrder(1.0, -1.0, 1.0).step_info()
    with pytest.raises(ValueError, match="zeta"):
        SecondOrder.from_wn_zeta(1.0, -0.5)


# -- against python-control ------------------------------------------------------------------


@pytest.mark.peer
@pytest.mark.parametrize(("kind", "s"), ALL, ids=[f"{k}-{i % 6}" for i, (k, _) in enumerate(ALL)])
def test_poles_wn_zeta_against_control_damp(kind, s):
    control = peer("control")
    G = control.tf([1.0], [s.m, s.b, s.k])
    expected = np.sort_complex(control.poles(G))
    tol = 1e-4 if kind == "critically damped" else 1e-9  # a double root: np.roots splits it by ~√ε
    np.testing.assert_allclose(np.sort_complex(s.poles), expected, rtol=tol, atol=tol)
    if kind == "unstable":
        return
    wn, zeta, _ = control.damp(G, doprint=False)
    if kind in ("underdamped", "undamped"):
        np.testing.assert_allclose([s.wn, s.wn], wn, rtol=1e-9)
        np.testing.assert_allclose([s.zeta, s.zeta], zeta, rtol=1e-9, atol=1e-12)
    else:
        # Real poles: control.damp gives each its own ωᵢ = |pᵢ| (ζᵢ = 1); the course's ωn, ζ
        # are those of the pair: ωn² = ω₁ω₂ = k/m, 2ζωn = ω₁ + ω₂ = b/m.
        assert s.wn == pytest.approx(math.sqrt(wn[0] * wn[1]), rel=1e-9)
        assert s.zeta == pytest.approx((wn[0] + wn[1]) / (2 * math.sqrt(wn[0] * wn[1])), rel=1e-9)


@pytest.mark.peer
@pytest.mark.parametrize(("kind", "s"), ALL, ids=[f"{k}-{i % 6}" for i, (k, _) in enumerate(ALL)])
def test_response_against_control_initial_response(kind, s):
    control = peer("control")
    T = np.linspace(0.0, 6.0 if kind != "unstable" else 2.0, 601)
    for x0, v0 in ((1.0, 0.0), (-0.3, 2.0), (0.0, -1.0)):
        ref = control.initial_response(state_space(control, s), T, X0=[x0, v0]).outputs
        x = s.response(T, x0, v0)
        np.testing.assert_allclose(x, ref, rtol=1e-9, atol=1e-9 * np.max(np.abs(ref)))


@pytest.mark.peer
@pytest.mark.parametrize(("kind", "s"), ALL, ids=[f"{k}-{i % 6}" for i, (k, _) in enumerate(ALL)])
def test_step_against_control(kind, s):
    control = peer("control")
    T = np.linspace(0.0, 6.0 if kind != "unstable" else 2.0, 601)
    ref = control.step_response(control.tf([1.0], [s.m, s.b, s.k]), T).outputs
    np.testing.assert_allclose(s.step(T), ref, rtol=1e-9, atol=1e-9 * np.max(np.abs(ref)))
    # A step of 2.5 N from a non-zero state (forced_response on the state-space form).
    forced = control.forced_response(
        state_space(control, s), T, U=np.full_like(T, 2.5), X0=[0.4, -1.0]
    ).outputs
    np.testing.assert_allclose(
        s.step(T, f=2.5, x0=0.4, v0=-1.0), forced, rtol=1e-9, atol=1e-9 * np.max(np.abs(forced))
    )


def test_step_without_stiffness():
    # k = 0: the particular solution is f t/b (b ≠ 0) or f t²/2m (b = 0).
    t = np.linspace(0, 3, 7)
    np.testing.assert_allclose(SecondOrder(2.0, 0.0, 0.0).step(t, f=3.0), 3.0 * t**2 / 4.0, rtol=1e-14)
    x = SecondOrder(1.0, 2.0, 0.0).step(t)  # x = t/2 − (1 − e^{−2t})/4
    np.testing.assert_allclose(x, t / 2 - (1 - np.exp(-2 * t)) / 4, rtol=1e-12, atol=1e-15)


@pytest.mark.peer
@pytest.mark.parametrize(("kind", "s"), STABLE, ids=[f"{k}-{i % 3}" for i, (k, _) in enumerate(STABLE)])
def test_step_info_against_control(kind, s):
    control = peer("control")
    info = s.step_info()
    horizon = 4 * info["settling_time"] if math.isfinite(info["settling_time"]) else 40 / s.wn
    T = np.linspace(0.0, horizon, 100_001)
    dt = T[1]
    ref = control.step_info(control.tf([1.0], [s.m, s.b, s.k]), T=T)
    assert info["steady_state"] == pytest.approx(ref["SteadyStateValue"], rel=1e-12)
    assert info["rise_time"] == pytest.approx(ref["RiseTime"], abs=2 * dt)
    assert info["peak"] == pytest.approx(ref["Peak"], rel=1e-5)
    assert info["overshoot"] == pytest.approx(ref["Overshoot"], abs=1e-3)
    # python-control takes the minimum from the first sample past 90 %: off by up to a sample's rise.
    rise_per_sample = float(np.max(np.abs(np.diff(s.step(T)))))
    assert info["settling_min"] == pytest.approx(ref["SettlingMin"], abs=2 * rise_per_sample + 1e-12)
    assert info["settling_max"] == pytest.approx(ref["SettlingMax"], rel=1e-5)
    assert info["undershoot"] == pytest.approx(ref["Undershoot"], abs=1e-6)
    if kind == "undamped":
        assert math.isinf(info["settling_time"]) and math.isnan(ref["SettlingTime"])
    else:
        assert info["settling_time"] == pytest.approx(ref["SettlingTime"], abs=2 * dt)
    if kind in ("underdamped",):
        assert info["peak_time"] == pytest.approx(ref["PeakTime"], abs=2 * dt)
    elif kind != "undamped":
        assert math.isinf(info["peak_time"])  # the supremum x_ss is only approached


@pytest.mark.peer
def test_step_info_scales_with_the_force():
    control = peer("control")
    s = SecondOrder(1.5, 1.0, 6.0)
    info = s.step_info(f=-3.0)
    T = np.linspace(0.0, 40.0, 100_001)
    ref = control.step_info(control.tf([-3.0], [s.m, s.b, s.k]), T=T)
    assert info["steady_state"] == pytest.approx(ref["SteadyStateValue"], rel=1e-12)
    assert info["peak"] == pytest.approx(ref["Peak"], rel=1e-5)
    assert info["overshoot"] == pytest.approx(ref["Overshoot"], abs=1e-3)
    assert info["settling_time"] == pytest.approx(ref["SettlingTime"], abs=2 * T[1])


def test_underdamped_amplitude_phase_form():
    # x(t) = r e^{λt} cos(μt − δ) with c₁ = r cos δ, c₂ = r sin δ (course §7).
    s = SecondOrder(1.3, 0.8, 7.0)
    c = s.coefficients(x0=0.4, v0=-2.0)
    t = np.linspace(0, 5, 101)
    np.testing.assert_allclose(
        s.response(t, 0.4, -2.0), c.r * np.exp(c.lam * t) * np.cos(c.mu * t - c.delta), atol=1e-14
    )


@pytest.mark.peer
def test_closed_loop_against_control_feedback():
    # f = −kp x − kv ẋ around 1/(m s² + b s + k) is the unity feedback of C(s) = kp + kv s.
    control = peer("control")
    s, kp, kv = SecondOrder(2.0, 0.4, 3.0), 50.0, 12.0
    loop = control.feedback(control.tf([1.0], [s.m, s.b, s.k]), control.tf([kv, kp], [1.0]))
    closed = s.closed_loop(kp, kv)
    np.testing.assert_allclose(
        np.sort_complex(closed.poles), np.sort_complex(control.poles(loop)), rtol=1e-12
    )
    T = np.linspace(0, 4, 201)
    np.testing.assert_allclose(closed.step(T), control.step_response(loop, T).outputs, atol=1e-12)
