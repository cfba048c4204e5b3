"""The closed loop against an independent simulator: the same continuous computed-torque loop
on URDF arms, integrated by scipy's ``solve_ivp`` with Pinocchio's ``aba`` as the plant and its
``rnea`` as the controller's model, gives the same q(t) as ``jointspace.sim``."""

from __future__ import annotations

import numpy as np
import pytest

import jointspace as js
from conftest import peer
from jointspace import control, sim
from jointspace import trajectory as tj
from test_urdf import random_urdf, reduced_pinocchio

pin = peer("pinocchio")
integrate = peer("scipy.integrate")

pytestmark = pytest.mark.peer


def urdf_without_continuous_joints(seed: int, n: int) -> str:
    """A random URDF arm (see test_urdf) whose movable joints are revolute or prismatic, so that
    Pinocchio's configuration is q itself."""
    rng = np.random.default_rng(seed)
    while True:
        text = random_urdf(rng, n)
        if "continuous" not in text:
            return text


def pinocchio_closed_loop(model, reference, q0, kp, kv, t_eval):
    """q(t) of Pinocchio's plant under computed torque with Pinocchio's own model, by solve_ivp."""
    data = model.createData()
    n = model.nv

    def derivative(t, x):
        q, qd = x[:n], x[n:]
        # The reference holds its end at rest after its end, as jointspace.sim's does.
        q_d, qd_d, qdd_d = reference.sample(min(t, reference.end))
        if t > reference.end:
            qd_d, qdd_d = np.zeros(n), np.zeros(n)
        e, ed = q_d - q, qd_d - qd
        tau = pin.rnea(model, data, q, qd, qdd_d + kv * ed + kp * e)
        return np.concatenate([qd, pin.aba(model, data, q, qd, tau)])

    x0 = np.concatenate([q0, np.zeros(n)])
    span = (t_eval[0], t_eval[-1])
    solution = integrate.solve_ivp(
        derivative, span, x0, t_eval=t_eval, rtol=1e-11, atol=1e-12, method="DOP853"
    )
    assert solution.success, solution.message
    return solution.y[:n].T


@pytest.mark.parametrize("seed", range(4))
def test_computed_torque_matches_solve_ivp_with_pinocchio(seed: int) -> None:
    text = urdf_without_continuous_joints(seed, 4)
    robot = js.Robot.from_urdf(text, tip="tool")
    model = reduced_pinocchio(pin.buildModelFromXML(text), "tool")
    assert model.nv == robot.n
    rng = np.random.default_rng(100 + seed)
    start, goal = rng.uniform(-1, 1, (2, robot.n))
    reference = tj.quintic(start, goal, 1.0)
    q0 = start + rng.uniform(-0.1, 0.1, robot.n)  # an initial error for the loop to remove
    kp, kv = control.gains(wn=15.0, zeta=0.8)
    result = sim.simulate(robot, control.ComputedTorque(robot, kp, kv), reference, 1.5, dt=1e-3, q0=q0)
    q_pin = pinocchio_closed_loop(model, reference, q0, kp, kv, result.t)
    np.testing.assert_allclose(result.q, q_pin, atol=1e-6)
