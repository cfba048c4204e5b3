"""Force control from Python (Craig ch. 11): the mass-spring laws against the course's
steady-state errors, their closed loop against python-control, hybrid control pressing and
wiping a window, impedance against K_d⁻¹ F, and the errors of bad input."""

from __future__ import annotations

import numpy as np
import pytest

import jointspace as js
from conftest import peer
from jointspace import control, sim
from jointspace.cli.demo_force import PRESS, wipe_window
from jointspace.exceptions import JointspaceError


def slider(mass: float) -> js.Robot:
    """A 1-DoF mass on a prismatic joint along the world x axis (no gravity along it)."""
    base = np.array([[0.0, 0.0, 1.0, 0.0], [0.0, 1.0, 0.0, 0.0], [-1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 1.0]])
    rows = [dict(a=0, alpha=0, d=0, theta=0, joint="prismatic", m=mass, r=[0, 0, 0], I=np.eye(3) * 0.01)]
    return js.Robot.from_dh(rows, base=base, name="slider")


def press(robot, law, ke: float, fd, tf: float, f_dist: float = 0.0, x0: float = 0.0) -> sim.SimResult:
    """``robot`` pressing a wall x > 0 of stiffness ``ke`` under ``law`` with force command ``fd``."""
    return sim.simulate(
        robot,
        law,
        [0.0],
        tf,
        dt=2e-4,
        q0=[x0],
        surfaces=[sim.Plane([0, 0, 0], [-1, 0, 0], ke)],
        wrench_sensor=sim.WrenchSensor(),
        wrench_reference=fd,
        disturbances=[sim.Disturbance.torque([-f_dist])],  # the course's f_dist opposes f
    )


@pytest.mark.parametrize("law", ["model", "feedforward", "practical"])
@pytest.mark.parametrize(
    ("m", "ke", "kpf", "kvf", "f_dist"), [(2.0, 1e4, 400.0, 40.0, 1.0), (0.5, 3e3, 900.0, 45.0, -2.0)]
)
def test_each_law_leaves_the_courses_steady_state_force_error(law, m, ke, kpf, kvf, f_dist) -> None:
    robot = slider(m + 0.0)
    c = control.MassSpringForce(robot, m=m, ke=ke, kpf=kpf, kvf=kvf, law=law)
    fd = 40.0
    result = press(robot, c, ke, [fd, 0, 0, 0, 0, 0], 3.0, f_dist=f_dist, x0=fd / ke)
    error = fd - result.contact_force[-1, 0, 0]
    alpha = m * kpf / ke
    course = f_dist / alpha if law == "model" else f_dist / (1 + alpha)
    assert c.alpha == pytest.approx(alpha)
    assert c.steady_state_error(f_dist) == pytest.approx(course)
    assert error == pytest.approx(course, rel=1e-2)


@pytest.mark.peer
def test_the_practical_law_steps_like_python_controls_closed_loop() -> None:
    ct = peer("control")
    m, ke, kpf, kvf, fd = 2.0, 1e4, 400.0, 40.0, 10.0
    robot = slider(m)
    law = control.MassSpringForce(robot, m=m, ke=ke, kpf=kpf, kvf=kvf, law="practical")
    result = press(robot, law, ke, [fd, 0, 0, 0, 0, 0], 1.0)  # a step from rest at x = 0
    # m ẍ + m k_vf ẋ + (k_e + m k_pf) x = (1 + m k_pf / k_e) f_d, f_e = k_e x
    loop = ct.tf([m * kpf + ke], [m, m * kvf, ke + m * kpf])
    _, expected = ct.step_response(loop * fd, result.t)
    assert np.abs(result.contact_force[:, 0, 0] - expected).max() < 1e-3 * fd


def test_the_model_laws_force_error_is_its_closed_loop_second_order() -> None:
    m, ke, kpf, kvf = 2.0, 1e4, 400.0, 24.0
    robot = slider(m)
    law = control.MassSpringForce(robot, m=m, ke=ke, kpf=kpf, kvf=kvf, law="model")
    loop = law.closed_loop()
    assert (loop.wn, loop.zeta) == pytest.approx((20.0, 0.6))
    fd, f0 = 10.0, 4.0
    result = press(robot, law, ke, [fd, 0, 0, 0, 0, 0], 1.0, x0=f0 / ke)
    e = fd - result.contact_force[:, 0, 0]
    assert np.abs(e - loop.response(result.t, x0=fd - f0, v0=0.0)).max() < 1e-3 * (fd - f0)


@pytest.mark.parametrize("stiffness", [1e3, 1e5])
def test_hybrid_control_presses_the_window_and_follows_the_circle(stiffness) -> None:
    w = wipe_window(stiffness=stiffness)
    assert w.force_error < 0.02 * PRESS
    assert w.path_error < 1e-3
    assert w.result.in_contact[w.result.t > 0.5, 0].all()


def test_impedance_deflects_by_the_stiffness_under_a_wrench() -> None:
    arm = js.models.panda()
    q = arm.configuration("qr")
    own = np.diag(arm.cartesian_dynamics(q, np.zeros(arm.n))[0])  # the arm's task inertia Λ
    kd = np.array([2000.0, 3000.0, 4000.0, 300.0, 300.0, 300.0])
    push = np.array([20.0, -15.0, 10.0, 0.0, 0.0, 0.0])  # N on the tool, world axes
    for md in (None, 5.0):
        inertia = own if md is None else md
        law = control.Impedance(arm, kd=kd, bd=2 * np.sqrt(kd * inertia), md=md, posture=(10.0, 5.0))
        result = sim.simulate(
            arm,
            law,
            q,
            3.0,
            q0=q,
            disturbances=[sim.Disturbance.wrench(push)],
            wrench_sensor=None if md is None else sim.WrenchSensor(),
        )
        moved = result.x[-1, :3, 3] - arm.fk(q)[:3, 3]
        assert moved == pytest.approx(push[:3] / kd[:3], rel=1e-2)


def test_task_constraints_state_the_natural_and_artificial_constraints() -> None:
    task = control.TaskConstraints(position=["x", "y", 3, 4, "rz"], force="z")
    assert task.force == ["z"] and task.selection == [True, True, False, True, True, True]
    assert "v_z = 0" in task.natural() and "f_x = 0" in task.natural()
    assert "f_z = f_z,d" in task.artificial()


@pytest.mark.parametrize(
    ("position", "force", "frame", "match"),
    [
        (["x", "y", "z"], ["z", "rx", "ry", "rz"], None, "z"),
        (["x"], ["z", "rx", "ry", "rz"], None, "neither"),
        ([0, 1, 3, 4, 5], [6], None, "outside"),
        (["x", "y", "rx", "ry", "rz"], ["w"], None, "direction"),
        (
            ["x", "y", "rx", "ry", "rz"],
            ["z"],
            np.diag([1.0, 1.0, -1.0, 1.0]),
            "rotation|det|reflection|proper",
        ),
        (["x", "y", "rx", "ry", "rz"], ["z"], "world", "frame"),
    ],
)
def test_bad_task_constraints_say_what_is_wrong(position, force, frame, match) -> None:
    with pytest.raises(JointspaceError, match=match):
        control.TaskConstraints(position, force, frame)


def test_force_controllers_refuse_the_wrong_arm_law_or_a_missing_sensor() -> None:
    puma, one = js.models.puma560(), slider(1.0)
    with pytest.raises(JointspaceError, match="one joint"):
        control.MassSpringForce(puma, m=1.0, ke=1e4, kpf=1.0, kvf=1.0)
    with pytest.raises(JointspaceError, match="law"):
        control.MassSpringForce(one, m=1.0, ke=1e4, kpf=1.0, kvf=1.0, law="magic")
    with pytest.raises(JointspaceError, match="stiffness"):
        control.MassSpringForce(one, m=1.0, ke=-1.0, kpf=1.0, kvf=1.0)
    task = control.TaskConstraints(["x", "y", "rx", "ry", "rz"], ["z"])
    with pytest.raises(JointspaceError, match="6"):
        control.HybridPositionForce(js.models.planar2r(), task, 1.0, 1.0, 1.0, 1.0)
    with pytest.raises(JointspaceError, match="kvf"):
        control.HybridPositionForce(puma, task, 1.0, 1.0, 1.0, -1.0)
    law = control.MassSpringForce(one, m=1.0, ke=1e4, kpf=1.0, kvf=1.0)
    with pytest.raises(JointspaceError, match="wrench sensor"):
        sim.simulate(one, law, [0.0], 0.1)
