"""jointspace.sim from Python: the course's closed-loop identities on the robots of the zoo
(error dynamics, steady-state error, tracking), digital control, mismatch, batches, Python
controllers, the log's contract, plots and the errors of bad input."""

from __future__ import annotations

import numpy as np
import pytest

import jointspace as js
from jointspace import control, sim
from jointspace import trajectory as tj
from jointspace.exceptions import JointspaceError, ShapeError


@pytest.fixture(scope="module")
def puma() -> js.Robot:
    return js.models.puma560()


@pytest.fixture(scope="module")
def bare_puma(puma) -> js.Robot:
    """The Puma 560's links without its drives: no friction, no rotor inertia."""
    return puma.dh_table("standard").to_robot("puma560 without drives")


def slider(mass: float = 2.0) -> js.Robot:
    """A 1-DoF mass on a horizontal prismatic joint (its axis the world x axis): no gravity
    acts along it, so it is the course's m ẍ = f."""
    base = np.array([[0.0, 0.0, 1.0, 0.0], [0.0, 1.0, 0.0, 0.0], [-1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 1.0]])
    rows = [
        dict(a=0.0, alpha=0.0, d=0.0, theta=0.0, joint="prismatic", m=mass, r=[0, 0, 0], I=np.eye(3) * 0.01)
    ]
    return js.Robot.from_dh(rows, base=base, name="slider")


def fitted_kp_kv(result: sim.SimResult, j: int) -> tuple[float, float]:
    """kp, kv of ë + kv ė + kp e = 0 fitted by least squares to the logged error of joint j."""
    e = result.error[:, j]
    ed = np.gradient(e, result.t)
    edd = np.gradient(ed, result.t)
    inner = slice(5, -5)
    A = np.column_stack([e[inner], ed[inner]])
    kp, kv = np.linalg.lstsq(A, -edd[inner], rcond=None)[0]
    return float(kp), float(kv)


def test_exact_continuous_computed_torque_gives_the_designed_error_dynamics(puma) -> None:
    wn, zeta = 12.0, 0.6
    kp, kv = control.gains(wn, zeta)
    q0 = puma.configuration("qn")
    reference = tj.quintic(q0, q0 + 0.3, 1.0)
    start = q0 + np.array([0.05, -0.04, 0.03, 0.02, -0.05, 0.04])
    result = sim.simulate(puma, control.ComputedTorque(puma, kp, kv), reference, 1.0, dt=5e-4, q0=start)
    for j in range(puma.n):
        kp_fit, kv_fit = fitted_kp_kv(result, j)
        assert np.sqrt(kp_fit) == pytest.approx(wn, rel=1e-2)
        assert kv_fit / (2 * np.sqrt(kp_fit)) == pytest.approx(zeta, rel=1e-2)


def test_computed_torque_on_a_one_dof_mass_gives_the_designed_error_dynamics() -> None:
    robot = slider(3.0)
    wn, zeta = 9.0, 0.4
    kp, kv = control.gains(wn, zeta)
    reference = tj.quintic([0.0], [0.5], 1.0)
    result = sim.simulate(robot, control.ComputedTorque(robot, kp, kv), reference, 2.0, dt=5e-4, q0=[0.05])
    kp_fit, kv_fit = fitted_kp_kv(result, 0)
    assert np.sqrt(kp_fit) == pytest.approx(wn, rel=1e-2)
    assert kv_fit / (2 * np.sqrt(kp_fit)) == pytest.approx(zeta, rel=1e-2)


def test_exact_model_tracks_a_quintic_within_a_microradian(puma) -> None:
    q0 = puma.configuration("qz")
    reference = tj.quintic(q0, puma.configuration("qr"), 1.5)
    kp, kv = control.gains(20.0)
    result = sim.simulate(puma, control.ComputedTorque(puma, kp, kv), reference, 1.5, dt=1e-3)
    assert result.max_error.max() < 1e-6


def test_pd_steady_state_error_is_the_disturbance_over_kp() -> None:
    robot = slider(2.0)
    kp, kv, f = 400.0, 40.0, 3.0
    result = sim.simulate(
        robot,
        control.PD(robot, kp, kv),
        np.zeros(1),
        4.0,
        q0=[0.0],
        disturbances=[sim.Disturbance.torque([f])],
    )
    assert -result.error[-1, 0] == pytest.approx(control.steady_state_error(kp, f), rel=1e-2)
    with_integral = sim.simulate(
        robot,
        control.PID(robot, kp, kv, 2000.0),
        np.zeros(1),
        6.0,
        q0=[0.0],
        disturbances=[sim.Disturbance.torque([f])],
    )
    assert abs(with_integral.error[-1, 0]) < 1e-3 * abs(result.error[-1, 0])


def test_digital_control_error_shrinks_with_the_control_period(puma, bare_puma) -> None:
    # Without Coulomb friction: compensating it from sampled velocities chatters about q̇ = 0
    # with an amplitude set by the friction, not by the period.
    q0 = puma.configuration("qz")
    reference = tj.quintic(q0, puma.configuration("qr"), 1.0)
    puma = bare_puma
    law = control.ComputedTorque(puma, *control.gains(20.0))
    errors = []
    periods = [8e-3, 4e-3, 2e-3]
    for period in periods:
        result = sim.simulate(puma, law, reference, 1.0, dt=5e-4, control_dt=period)
        errors.append(result.max_error.max())
    ratios = np.array(errors[:-1]) / np.array(errors[1:])
    assert np.all((ratios > 1.6) & (ratios < 2.5)), (errors, ratios)


def test_payload_mismatch_keeps_the_error_bounded(puma) -> None:
    q0 = puma.configuration("qz")
    reference = tj.quintic(q0, puma.configuration("qr"), 1.0)
    law = control.ComputedTorque(puma, *control.gains(20.0))
    heavy = puma.with_payload(0.2 * sum(m for m, _, _ in puma.link_inertials()))
    exact = sim.simulate(puma, law, reference, 1.5)
    mismatched = sim.simulate(heavy, law, reference, 1.5)
    assert mismatched.max_error.max() > 100 * exact.max_error.max()
    assert mismatched.max_error.max() < 0.05
    assert np.abs(mismatched.error[-1]).max() < np.abs(mismatched.error).max()


def test_the_log_has_the_documented_shapes_and_meanings(puma) -> None:
    law = control.PDGravity(puma, 200.0, 30.0)
    result = sim.simulate(puma, law, "qr", 0.2, dt=1e-3, log_every=10)
    k, n = len(result.t), puma.n
    assert result.t[0] == 0.0 and result.t[-1] == pytest.approx(0.2)
    for name in ("q", "qd", "qdd", "tau", "current", "voltage", "q_ref", "error"):
        assert getattr(result, name).shape == (k, n), name
    assert result.x.shape == (k, 4, 4) and result.energy.shape == (k,)
    np.testing.assert_allclose(result.error, result.q_ref - result.q, atol=1e-15)
    np.testing.assert_allclose(result.x[-1], puma.fk(result.q[-1]), atol=1e-12)
    assert not result.current.any()


def test_a_passive_arm_keeps_its_energy(puma, bare_puma) -> None:
    qn = puma.configuration("qn")
    puma = bare_puma

    class Zero:
        def torque(self, t, q, qd, ref):
            return np.zeros(6)

    result = sim.simulate(puma, Zero(), "qz", 0.5, dt=1e-3, q0=qn, qd0=np.full(6, 0.5))
    assert np.ptp(result.energy) < 1e-8 * np.abs(result.energy).max()


def test_a_python_controller_gives_the_same_run_as_the_built_in_one(puma) -> None:
    kp, kv = 300.0, 25.0

    class PythonPD:
        def torque(self, t, q, qd, ref):
            return kp * (ref["q"] - q) + kv * (ref["qd"] - qd)

    reference = tj.quintic(puma.configuration("qz"), puma.configuration("qr"), 0.3)
    built_in = sim.simulate(puma, control.PD(puma, kp, kv), reference, 0.3)
    python = sim.simulate(puma, PythonPD(), reference, 0.3)
    np.testing.assert_allclose(python.q, built_in.q, atol=1e-12)


def test_an_exception_in_a_python_controller_reaches_the_caller(puma) -> None:
    class Broken:
        def torque(self, t, q, qd, ref):
            raise RuntimeError("sensor unplugged")

    with pytest.raises(RuntimeError, match="sensor unplugged"):
        sim.simulate(puma, Broken(), "qz", 0.1)


def test_a_batch_equals_its_runs_one_by_one(puma) -> None:
    reference = tj.quintic(puma.configuration("qz"), puma.configuration("qr"), 0.5)
    laws = [control.ComputedTorque(puma, *control.gains(wn)) for wn in (5.0, 10.0, 20.0)]
    starts = puma.configuration("qz") + np.linspace(-0.05, 0.05, 3)[:, None]
    batch = sim.simulate_batch(puma, laws, reference, 0.5, q0=starts)
    for law, q0, result in zip(laws, starts, batch, strict=True):
        np.testing.assert_array_equal(result.q, sim.simulate(puma, law, reference, 0.5, q0=q0).q)


def test_step_info_of_a_setpoint_move_is_python_controls_second_order() -> None:
    robot = slider(1.0)
    wn, zeta = 8.0, 0.5
    kp, kv = control.gains(wn, zeta)
    result = sim.simulate(robot, control.PD(robot, kp, kv), [1.0], 3.0, dt=1e-4, q0=[0.0])
    expected = control.SecondOrder(1.0, kv, kp).step_info(f=kp)  # a unit step of the setpoint
    got = result.step_info(0)
    for key in ("rise_time", "settling_time", "peak"):
        assert got[key] == pytest.approx(expected[key], rel=2e-3, abs=2e-4), key
    assert got["overshoot"] == pytest.approx(expected["overshoot"], abs=0.05)


def test_plot_is_saved(puma, tmp_path) -> None:
    result = sim.simulate(puma, control.ComputedTorque(puma, *control.gains(10.0)), "qr", 0.3)
    path = tmp_path / "run.png"
    result.plot(path)
    assert path.stat().st_size > 20_000


@pytest.mark.parametrize(
    ("kwargs", "error", "match"),
    [
        (dict(dt=0.0), JointspaceError, "dt"),
        (dict(dt=1e-3, control_dt=1.5e-3), JointspaceError, "multiple"),
        (dict(integrator="euler"), JointspaceError, "integrator"),
        (dict(q0=[0.0, 0.0]), ShapeError, "q0"),
        (dict(q0=[np.nan] * 6), JointspaceError, "q0"),
        (dict(sensors=[None]), ShapeError, "sensors"),
    ],
)
def test_bad_input_gets_a_clear_error(puma, kwargs, error, match) -> None:
    law = control.PD(puma, 100.0, 10.0)
    with pytest.raises(error, match=match):
        sim.simulate(puma, law, "qr", 0.1, **kwargs)


def test_unstable_gains_are_refused(puma) -> None:
    with pytest.raises(JointspaceError, match="joint 2"):
        control.PD(puma, [100, -1, 100, 100, 100, 100], 10.0)
    with pytest.raises(JointspaceError, match=r"Hurwitz|kv.kp|kp.kv"):
        control.ComputedTorque(puma, 100.0, 1.0, ki=1000.0)


def test_a_reference_that_is_not_one_is_refused(puma) -> None:
    with pytest.raises(ShapeError):
        sim.simulate(puma, control.PD(puma, 1.0, 1.0), np.zeros(3), 0.1)
