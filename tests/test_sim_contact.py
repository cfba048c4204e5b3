"""Contact from Python: a mass against a spring-damper plane agrees with scipy's solve_ivp of
the same ODE, static pressing agrees with the springs in series, the sensor reads the contact
force, and bad input gets a clear error."""

from __future__ import annotations

import numpy as np
import pytest

import jointspace as js
from conftest import peer
from jointspace import control, sim
from jointspace.exceptions import JointspaceError, ShapeError


def slider(mass: float = 2.0) -> js.Robot:
    """A 1-DoF mass on a horizontal prismatic joint along the world x axis (no gravity along it)."""
    base = np.array([[0.0, 0.0, 1.0, 0.0], [0.0, 1.0, 0.0, 0.0], [-1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 1.0]])
    rows = [
        dict(a=0.0, alpha=0.0, d=0.0, theta=0.0, joint="prismatic", m=mass, r=[0, 0, 0], I=np.eye(3) * 0.01)
    ]
    return js.Robot.from_dh(rows, base=base, name="slider")


WALL = dict(point=[0.0, 0.0, 0.0], normal=[-1.0, 0.0, 0.0])  # the solid is x > 0


@pytest.mark.peer
def test_a_mass_hitting_a_wall_follows_solve_ivp_of_the_spring_damper() -> None:
    solve_ivp = peer("scipy.integrate").solve_ivp
    m, k, b, v0 = 2.0, 1e4, 30.0, 0.5
    robot = slider(m)
    free = control.PD(robot, 0.0, 0.0)
    result = sim.simulate(
        robot,
        free,
        [0.0],
        0.08,
        dt=1e-5,
        q0=[-0.005],
        qd0=[v0],
        surfaces=[sim.Plane(**WALL, stiffness=k, damping=b)],
    )

    def rhs(_t: float, s: np.ndarray) -> list[float]:
        x, v = s
        push = k * x + b * v if x > 0 else 0.0  # the wall pushes back, never pulls
        return [v, -max(push, 0.0) / m]

    exact = solve_ivp(rhs, (0.0, 0.08), [-0.005, v0], t_eval=result.t, rtol=1e-11, atol=1e-13, max_step=1e-5)
    assert np.abs(result.q[:, 0] - exact.y[0]).max() < 1e-6
    assert np.abs(result.qd[:, 0] - exact.y[1]).max() < 1e-4
    touching = (exact.y[0] > 0) & (k * exact.y[0] + b * exact.y[1] > 0)
    agree = result.in_contact[:, 0] == touching
    assert agree.mean() > 0.99  # only the samples at the switching instants may differ
    force = result.contact_force[:, 0, 0]
    assert np.abs(force - np.where(touching, k * exact.y[0] + b * exact.y[1], 0.0)).max() < 0.05
    assert result.qd[-1, 0] < 0  # it bounced


def test_pressing_statically_splits_like_springs_in_series_and_the_sensor_reads_it() -> None:
    kp, kv, k, target = 4e3, 200.0, 1e4, 0.01
    robot = slider()
    result = sim.simulate(
        robot,
        control.PD(robot, kp, kv),
        [target],
        3.0,
        q0=[0.0],
        surfaces=[sim.Plane(**WALL, stiffness=k, damping=50.0)],
        wrench_sensor=sim.WrenchSensor(),
    )
    x = kp * target / (kp + k)  # kp (x_d − x) = k x
    assert result.q[-1, 0] == pytest.approx(x, rel=1e-6)
    assert result.contact_force[-1, 0] == pytest.approx([k * x, 0.0, 0.0], abs=1e-6)
    assert result.wrench[-1] == pytest.approx([k * x, 0, 0, 0, 0, 0], abs=1e-6)
    assert result.touched and result.in_contact[-1, 0]


def test_no_force_acts_in_free_space() -> None:
    robot = slider()
    result = sim.simulate(
        robot,
        control.PD(robot, 0.0, 0.0),
        [0.0],
        0.1,
        q0=[-0.5],
        qd0=[1.0],
        surfaces=[sim.Plane(**WALL, stiffness=1e5)],
        wrench_sensor=sim.WrenchSensor(),
    )
    assert not result.touched
    assert np.all(result.contact_force == 0) and np.all(result.wrench == 0)
    assert result.q[:, 0] == pytest.approx(-0.5 + result.t, abs=1e-12)  # x = x0 + v t


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        (dict(point=[0, 0, 0], normal=[0, 0, 0], stiffness=1e3), "normal"),
        (dict(point=[0, 0, 0], normal=[0, 0, 1], stiffness=-1.0), "stiffness"),
        (dict(point=[0, 0, 0], normal=[0, 0, 1], stiffness=1e3, damping=float("nan")), "damping"),
        (dict(point=[0, 0, 0], normal=[0, 0, 1], stiffness=1e3, friction=-0.1), "friction"),
    ],
)
def test_a_bad_plane_says_what_is_wrong(kwargs, match) -> None:
    with pytest.raises(JointspaceError, match=match):
        sim.Plane(**kwargs)


def test_bad_sensors_contact_points_and_force_commands_say_what_is_wrong() -> None:
    with pytest.raises(JointspaceError, match="noise"):
        sim.WrenchSensor(-1.0)
    with pytest.raises(JointspaceError, match="cutoff"):
        sim.WrenchSensor(0.0, 0.0)
    with pytest.raises(TypeError, match="six"):
        sim.WrenchSensor([1.0, 2.0])
    robot = slider()
    law = control.PD(robot, 1.0, 1.0)
    with pytest.raises(JointspaceError, match="frame"):
        sim.simulate(robot, law, [0.0], 0.01, contact_points=["elbow"])
    with pytest.raises(ShapeError, match="wrench_reference"):
        sim.simulate(robot, law, [0.0], 0.01, wrench_reference=[1.0, 2.0])
    with pytest.raises(JointspaceError, match="increase"):
        sim.simulate(robot, law, [0.0], 0.01, wrench_reference=([0.0, 0.0], np.zeros((2, 6))))
