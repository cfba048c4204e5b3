"""The Cartesian schemes from Python (Craig Figs. 10.12-10.15) in the closed loop: each reaches
a reachable pose, the transpose scheme from a singular start, a planar arm is controlled in
x, y through a task mask, and Cartesian dynamics on masked rows keeps M = J^T Mx J."""

from __future__ import annotations

import numpy as np
import pytest

import jointspace as js
from jointspace import control, sim
from jointspace import trajectory as tj
from jointspace.exceptions import SingularError


@pytest.fixture(scope="module")
def puma() -> js.Robot:
    """The Puma 560's links without its drives: these schemes do not compensate friction, so
    Coulomb friction would stall them short of the goal (a steady-state error, not a bug)."""
    zoo = js.models.puma560()
    return zoo.dh_table("standard").to_robot("puma560 without drives")


def pose_error(A: np.ndarray, B: np.ndarray) -> float:
    """Largest of the position error (m) and the rotation angle (rad) between two poses."""
    angle = np.arccos(np.clip((np.trace(A[:3, :3].T @ B[:3, :3]) - 1) / 2, -1, 1))
    return max(float(np.linalg.norm(A[:3, 3] - B[:3, 3])), float(angle))


def schemes(robot: js.Robot, q0: np.ndarray) -> dict[str, object]:
    wn = 8.0
    kp, kv = control.gains(wn)
    scale = np.diag(robot.mass_matrix(q0, armature=True))
    return {
        "inverse": control.InverseJacobianControl(robot, kp * scale, kv * scale),
        "transpose": control.TransposeJacobianControl(
            robot, [400.0] * 3 + [0.5] * 3, [80.0] * 3 + [0.02] * 3
        ),
        "model-based": control.CartesianComputedTorque(robot, kp, kv),
    }


@pytest.mark.parametrize("name", ["inverse", "transpose", "model-based"])
def test_each_scheme_reaches_a_reachable_pose(puma, name) -> None:
    goal = js.models.puma560().configuration("qn")
    start = goal + np.array([0.15, -0.1, 0.1, 0.2, -0.15, 0.1])
    law = schemes(puma, goal)[name]
    result = sim.simulate(puma, law, goal, 6.0, dt=1e-3, q0=start)
    assert pose_error(result.x[-1], puma.fk(goal)) < 1e-3, name


def test_the_transpose_scheme_leaves_a_singular_start(puma) -> None:
    start = js.models.puma560().configuration("qn").copy()
    start[4] = 0.0  # wrist singularity: J loses rank
    assert puma.dexterity(start).singular
    goal = js.models.puma560().configuration("qn")
    law = schemes(puma, goal)["transpose"]
    result = sim.simulate(puma, law, goal, 8.0, dt=1e-3, q0=start)
    assert np.isfinite(result.tau).all()
    assert pose_error(result.x[-1], puma.fk(goal)) < 1e-3


def test_near_a_singularity_the_model_based_scheme_reports_instead_of_blowing_up(puma) -> None:
    start = js.models.puma560().configuration("qn").copy()
    start[4] = 1e-4
    law = control.CartesianComputedTorque(puma, *control.gains(5.0))
    result = sim.simulate(puma, law, js.models.puma560().configuration("qn"), 0.5, q0=start)
    assert np.isfinite(result.tau).all()
    assert any("singular" in note for note in result.notes), result.notes


def test_a_planar_arm_tracks_a_cartesian_line_in_x_y() -> None:
    arm = js.models.planar2r()
    mask = control.task_mask(arm)
    assert mask == [True, True, False, False, False, False]
    q0 = np.array([0.3, 1.2])
    start = arm.fk(q0)
    goal = start.copy()
    goal[:2, 3] += [-0.3, 0.2]
    path = tj.cartesian(start, goal, 1.0)
    law = control.CartesianComputedTorque(arm, *control.gains(20.0), mask=mask)
    result = sim.simulate(arm, law, path, 1.2, dt=1e-3, q0=q0, mask=mask)
    targets = path.sample(np.minimum(result.t, 1.0))[0]
    np.testing.assert_allclose(result.x[:, :2, 3], targets[:, :2, 3], atol=1e-6)


def test_masked_cartesian_dynamics_keeps_m_equal_jt_mx_j() -> None:
    arm = js.models.planar2r()
    q, qd = np.array([0.4, 0.9]), np.array([0.3, -0.7])
    mask = [True, True, False, False, False, False]
    Mx, Vx, Gx = arm.cartesian_dynamics(q, qd, mask=mask)
    assert Mx.shape == (2, 2) and Vx.shape == (2,) and Gx.shape == (2,)
    J = arm.jacobian(q)[:2]
    np.testing.assert_allclose(J.T @ Mx @ J, arm.mass_matrix(q), atol=1e-12)
    np.testing.assert_allclose(J.T @ Gx, arm.gravity(q), atol=1e-12)
    with pytest.raises(SingularError, match="mask"):
        arm.cartesian_dynamics(q, qd)
