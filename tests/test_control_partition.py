"""Gains, the partitioned law and the course's small plants (course §7–8).

- the course's worked facts: kv = 2√kp, ωn ≤ ω_res/2, e_ss = f_dist/kp;
- the partitioned law on the nonlinear spring, simulated: the error obeys the designed
  ë + kv ė + kp e = 0 (fitted ζ and ωn within 1 %; the closed-form error to 1e-7);
- the RK4 plants against scipy.integrate.solve_ivp (DOP853, rtol 1e-12): states to 1e-8;
- steady-state errors under a constant disturbance, both forms named.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from conftest import peer
from jointspace.control import (
    CoupledSprings,
    MassSpringDamper,
    Partitioned,
    PendulumJoint,
    SecondOrder,
    Servo,
    TorsionalInertia,
    gains,
    resonance_limit,
    steady_state_error,
)
from jointspace.exceptions import JointspaceError, OutOfRangeError, ShapeError, SingularError

# -- gains (course §7) -----------------------------------------------------------------------


def test_critical_gains_of_a_unit_mass():
    # Course §7: critical damping of the partitioned (unit-mass) servo, kv = 2√kp.
    for wn in (0.5, 3.0, 40.0):
        kp, kv = gains(wn)
        assert kv == pytest.approx(2 * math.sqrt(kp), rel=1e-14)
        assert SecondOrder(1.0, kv, kp).kind == "critically damped"


def test_gains_give_the_requested_wn_and_zeta():
    kp, kv = gains(wn=4.0, zeta=0.3, m=2.5)
    s = SecondOrder(2.5, kv, kp)
    assert (s.wn, s.zeta) == (pytest.approx(4.0), pytest.approx(0.3))


def test_resonance_limit_and_steady_state_error():
    assert resonance_limit(30.0) == 15.0  # ωn ≤ ω_res/2
    assert steady_state_error(kp=200.0, f_dist=5.0) == pytest.approx(0.025)  # e = f_dist/kp
    for call in (
        lambda: gains(0.0),
        lambda: gains(1.0, -1.0),
        lambda: resonance_limit(-1),
        lambda: steady_state_error(0, 1),
    ):
        with pytest.raises(OutOfRangeError):
            call()


# -- the partitioned law ----------------------------------------------------------------------


def test_force_of_the_mass_spring_damper_law():
    m, b, k, kp, kv = 2.0, 0.7, 3.0, 16.0, 8.0
    law = Partitioned.mass_spring_damper(m, b, k, kp, kv)
    x, xd, xr, xdr, xddr = 0.3, -0.2, 1.0, 0.5, 0.1
    f_prime = xddr + kv * (xdr - xd) + kp * (xr - x)
    assert law.force(x, xd, xr, xdr, xddr) == pytest.approx(m * f_prime + b * xd + k * x, rel=1e-14)
    assert law.error_dynamics() == SecondOrder(1.0, kv, kp)


def test_nonlinear_spring_law():
    law = Partitioned.nonlinear_spring(m=1.5, b=0.4, q=2.0, kp=9.0, kv=6.0)
    x, xd = 0.8, 0.1
    assert law.force(x, xd, 0.0) == pytest.approx(1.5 * (6 * -xd + 9 * -x) + 0.4 * xd + 2.0 * x**3)
    assert law.error_dynamics().kind == "critically damped"


def test_multi_decouples_with_diagonal_gains():
    M = np.array([[2.0, 0.3], [0.3, 1.0]])
    B = np.diag([0.1, 0.2])
    K = np.array([[3.0, -1.0], [-1.0, 1.0]])
    law = Partitioned.multi(M, B, K, kp_diag=[4.0, 9.0], kv_diag=[4.0, 6.0])
    x, xd = np.array([0.1, -0.2]), np.array([0.3, 0.0])
    f = law.force(x, xd, np.zeros(2))
    f_prime = np.array([4.0, 6.0]) * -xd + np.array([4.0, 9.0]) * -x
    np.testing.assert_allclose(f, M @ f_prime + B @ xd + K @ x, rtol=1e-14)
    # M ẍ + B ẋ + K x = f gives ẍ = f′ exactly: each axis obeys its own error equation.
    xdd = np.linalg.solve(M, f - B @ xd - K @ x)
    np.testing.assert_allclose(xdd, f_prime, rtol=1e-12)
    assert [s.kind for s in law.error_dynamics()] == ["critically damped", "critically damped"]


def test_partitioned_bad_input():
    with pytest.raises(SingularError):
        Partitioned.multi(np.zeros((2, 2)), np.eye(2), np.eye(2), 1.0, 1.0)
    with pytest.raises(ShapeError):
        Partitioned.multi(np.eye(2), np.eye(3), np.eye(2), 1.0, 1.0)
    with pytest.raises(ShapeError):
        Servo(kp=[1.0, 2.0], kv=[1.0, 2.0, 3.0])
    with pytest.raises(JointspaceError):
        Partitioned.mass_spring_damper(1.0, 0.0, 0.0, kp=np.nan, kv=1.0)
    with pytest.raises(JointspaceError):
        MassSpringDamper(1.0, 0.0, 1.0).simulate(tf=1.0, dt=0.0)


def _fit_error_equation(e, ed, edd):
    """Least-squares kv, kp of ë + kv ė + kp e = 0, as (ωn, ζ)."""
    (kv, kp), *_ = np.linalg.lstsq(np.column_stack([ed, e]), -edd, rcond=None)
    return math.sqrt(kp), kv / (2 * math.sqrt(kp))


@pytest.mark.parametrize("zeta", [1.0, 0.4])
def test_nonlinear_spring_error_obeys_the_design(zeta):
    # Course §8: m ẍ + b ẋ + q x³ = f with α = m, β = b ẋ + q x³, following x_d = 0.5 sin 2t
    # from a 0.8 m start error; the error must follow ë + kv ė + kp e = 0.
    m, b, q, wn = 2.0, 0.5, 30.0, 3.0
    kp, kv = gains(wn, zeta)

    def reference(t):
        return 0.5 * math.sin(2 * t), math.cos(2 * t), -2.0 * math.sin(2 * t)

    law = Partitioned.nonlinear_spring(m, b, q, kp, kv).following(reference)

    class NonlinearSpring(MassSpringDamper):
        def acceleration(self, x, xd, force):
            return (force - b * xd - q * x**3) / m

    run = NonlinearSpring(m, b, 0.0).simulate(tf=4.0, dt=1e-3, x0=0.8, v0=0.0, controller=law)
    xr, xdr, xddr = (np.array(v) for v in zip(*(reference(t) for t in run.t), strict=True))
    e, ed = xr - run.x, xdr - run.xd
    xdd = (run.f - b * run.xd - q * run.x**3) / m
    fitted_wn, fitted_zeta = _fit_error_equation(e, ed, xddr - xdd)
    assert fitted_wn == pytest.approx(wn, rel=0.01)
    assert fitted_zeta == pytest.approx(zeta, rel=0.01)
    designed = law.error_dynamics().response(run.t, e[0], ed[0])
    np.testing.assert_allclose(e, designed, atol=1e-7)


def test_partitioned_servo_on_coupled_springs_decouples():
    plant = CoupledSprings(1.0, 2.0, 0.1, 0.2, 5.0, 3.0)
    law = Partitioned.multi(*plant.matrices, kp_diag=[16.0, 4.0], kv_diag=[8.0, 2.0])
    run = plant.simulate(tf=5.0, dt=1e-3, x0=[0.5, -0.3], v0=[0.0, 1.0], controller=law)
    for axis, s in enumerate(law.error_dynamics()):
        designed = s.response(run.t, -run.x[0, axis], -run.xd[0, axis])
        np.testing.assert_allclose(-run.x[:, axis], designed, atol=1e-8)


# -- steady-state error under a constant disturbance ---------------------------------------------


def test_steady_state_error_of_a_pd_mass_spring_damper():
    # Plant-level PD: m ẍ + b ẋ + k x = −kp x − kv ẋ + f_dist rests at x = f_dist/(k + kp).
    m, b, k, kp, kv, f_dist = 2.0, 0.5, 3.0, 40.0, 15.0, 6.0
    run = MassSpringDamper(m, b, k).simulate(
        tf=20.0, dt=2e-3, x0=0.0, controller=lambda t, x, xd: -kp * x - kv * xd, disturbance=f_dist
    )
    assert run.x[-1] == pytest.approx(f_dist / (k + kp), rel=1e-9)
    # ...and the whole run is the closed loop's step under f_dist, in closed form.
    np.testing.assert_allclose(
        run.x, SecondOrder(m, b, k).closed_loop(kp, kv).step(run.t, f_dist), atol=1e-10
    )


@pytest.mark.parametrize("m", [1.0, 2.5])
def test_steady_state_error_of_the_partitioned_servo(m):
    # The course's form: the partitioned servo with α = m sees ë + kv ė + kp e = −f_dist/m, so
    # it rests at e = −f_dist/(m kp); for the unit mass of the course, |e| = f_dist/kp.
    b, k, f_dist = 0.5, 3.0, 6.0
    kp, kv = gains(wn=5.0)
    law = Partitioned.mass_spring_damper(m, b, k, kp, kv)
    run = MassSpringDamper(m, b, k).simulate(tf=10.0, dt=2e-3, x0=0.0, controller=law, disturbance=f_dist)
    e = 0.0 - run.x
    assert e[-1] == pytest.approx(-f_dist / (m * kp), rel=1e-9)
    if m == 1.0:
        assert abs(e[-1]) == pytest.approx(steady_state_error(kp, f_dist), rel=1e-9)


# -- the plants against solve_ivp --------------------------------------------------------------


def _plants():
    pd = Partitioned.mass_spring_damper(1.0, 0.3, 2.0, 25.0, 6.0).following(
        lambda t: (math.sin(t), math.cos(t), -math.sin(t))
    )
    return [
        ("mass-spring-damper", MassSpringDamper(1.0, 0.3, 2.0), 1.0, 0.0, None, None),
        (
            "mass-spring-damper, partitioned",
            MassSpringDamper(1.0, 0.3, 2.0),
            0.2,
            0.0,
            pd,
            lambda t: 0.5 * math.cos(3 * t),
        ),
        (
            "torsional inertia",
            TorsionalInertia(0.05, 0.02, 1.5),
            0.3,
            -1.0,
            lambda t, x, xd: -2.0 * x - 0.1 * xd,
            0.1,
        ),
        ("pendulum", PendulumJoint(1.2, 0.6), 0.4, 0.0, None, None),
        (
            "pendulum, gravity compensated",
            PendulumJoint(1.2, 0.6),
            -1.0,
            0.5,
            lambda t, q, qd: 1.2 * 9.81 * 0.6 * math.cos(q) - 20 * q - 5 * qd,
            None,
        ),
        (
            "coupled springs",
            CoupledSprings(1.0, 0.5, 0.2, 0.1, 4.0, 2.0),
            [0.5, -0.5],
            [0.0, 1.0],
            None,
            lambda t: [0.0, math.sin(t)],
        ),
    ]


@pytest.mark.peer
@pytest.mark.parametrize("case", _plants(), ids=[c[0] for c in _plants()])
def test_rk4_against_solve_ivp(case):
    integrate = peer("scipy.integrate")
    _, plant, x0, v0, controller, disturbance = case
    n = plant.n

    def rhs(t, y):
        f = np.zeros(n)
        x, xd = (y[:n], y[n:]) if n > 1 else (y[0], y[1])
        if controller is not None:
            f = f + np.asarray(controller(t, x, xd))
        if disturbance is not None:
            f = f + np.asarray(disturbance(t) if callable(disturbance) else disturbance)
        return plant.derivative(t, y, f)

    run = plant.simulate(tf=3.0, dt=1e-3, x0=x0, v0=v0, controller=controller, disturbance=disturbance)
    y0 = np.concatenate([np.broadcast_to(x0, (n,)), np.broadcast_to(v0, (n,))]).astype(float)
    ref = integrate.solve_ivp(rhs, (0.0, 3.0), y0, method="DOP853", t_eval=run.t, rtol=1e-12, atol=1e-12)
    assert ref.success
    x_ref, xd_ref = ref.y[:n].T, ref.y[n:].T
    if n == 1:
        x_ref, xd_ref = x_ref[:, 0], xd_ref[:, 0]
    np.testing.assert_allclose(run.x, x_ref, atol=1e-8)
    np.testing.assert_allclose(run.xd, xd_ref, atol=1e-8)


def test_simulation_result_shapes_and_last_step():
    run = CoupledSprings(1.0, 1.0, 0.0, 0.0, 1.0, 1.0).simulate(tf=1.05, dt=0.1, x0=[1.0, 0.0])
    assert run.t[-1] == 1.05 and run.t.shape == (12,)
    assert run.x.shape == run.xd.shape == run.f.shape == (12, 2)
    assert run["x"] is run.x
