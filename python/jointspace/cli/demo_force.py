"""``jointspace demo force``: hybrid position/force control (Craig §11.3–11.6) wiping a circle
on a window while pressing 10 N, with friction on the glass and a noisy, filtered wrench sensor."""

from __future__ import annotations

import argparse
import os
from dataclasses import dataclass

import numpy as np

from .. import control, models, sim
from .. import trajectory as tj
from ..robot import Robot

PRESS = 10.0  # N, pushed into the glass
RADIUS = 0.08  # m
LAP = 6.0  # s for one lap
SETTLE = 1.0  # s: the force builds and the first transient decays before the errors are measured


@dataclass
class Wiping:
    """The task and its outcome."""

    robot: Robot
    window: sim.Plane
    task: control.TaskConstraints
    result: sim.SimResult
    force_error: float  # RMS of normal force − command after SETTLE, N
    path_error: float  # largest tangential distance from the commanded path after SETTLE, m
    mean_force: float  # N


def wipe_window(stiffness: float = 1e4, friction: float = 0.3, control_dt: float = 1e-3) -> Wiping:
    """The Puma 560's rigid-body model (the course's ideal arm, drives left out) pressing
    ``PRESS`` newtons on a vertical window x = 0.6 m of stiffness ``stiffness`` (N/m) and
    Coulomb friction ``friction`` while wiping a circle of ``RADIUS`` on it, hybrid-controlled
    every ``control_dt`` s: force along the window's normal, position in the five other
    directions of a constraint frame on the glass."""
    robot = models.puma560().dh_table("standard").to_robot("puma560 (rigid links)")
    facing = np.array([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]])  # tool z into the glass
    center = np.eye(4)
    center[:3, :3] = facing
    center[:3, 3] = [0.6, -0.15, 0.5]
    window = sim.Plane([0.6, 0.0, 0.0], [-1.0, 0.0, 0.0], stiffness, friction=friction)
    circle = tj.cartesian_circle(center, RADIUS, LAP)
    q0 = robot.ik(circle.sample(0.0)[0], q0=models.puma560().configuration("qn")).q
    task = control.TaskConstraints(position=["x", "y", "rx", "ry", "rz"], force=["z"], frame=center)
    jacobian, mass = robot.jacobian(q0), robot.mass_matrix(q0)
    apparent = 1.0 / (jacobian @ np.linalg.solve(mass, jacobian.T))[0, 0]  # kg along the normal
    kpf = 1.0
    kvf = 2.0 * np.sqrt((1.0 + kpf) * stiffness / apparent)  # the contact mode critically damped
    law = control.HybridPositionForce(robot, task, kp=400.0, kv=40.0, kpf=kpf, kvf=kvf, kif=50.0)
    result = sim.simulate(
        robot,
        law,
        circle,
        LAP + 0.5,
        dt=1e-4,
        control_dt=control_dt,
        q0=q0,
        surfaces=[window],
        wrench_sensor=sim.WrenchSensor(noise=[0.05] * 3 + [0.002] * 3, cutoff_hz=200.0),
        wrench_reference=([0.0, 0.3], [np.zeros(6), [PRESS, 0, 0, 0, 0, 0]]),
        log_every=10,
    )
    after = result.t >= SETTLE
    normal = result.contact_force[after, 0, 0]
    actual = result.x[after, :3, 3]
    commanded = robot.fk(result.q_ref[after])[:, :3, 3]
    tangential = np.linalg.norm((actual - commanded)[:, 1:], axis=1)
    return Wiping(
        robot=robot,
        window=window,
        task=task,
        result=result,
        force_error=float(np.sqrt(np.mean((normal - PRESS) ** 2))),
        path_error=float(tangential.max()),
        mean_force=float(normal.mean()),
    )


def run(args: argparse.Namespace) -> int:
    print("== hybrid position/force control: wiping a window (Craig §11) " + "=" * 8)
    w = wipe_window()
    window = f"window x = 0.6 m, k_e = {w.window.stiffness:.0e} N/m, μ = {w.window.friction}"
    print(f"robot: {w.robot.name}; {window}")
    print(f"task: {w.task}")
    print("natural constraints:    " + ", ".join(w.task.natural()))
    print("artificial constraints: " + ", ".join(w.task.artificial()))
    print(f"press {PRESS:g} N while wiping a circle of radius {RADIUS * 1e3:g} mm in {LAP:g} s;")
    print("control every 1 ms with a wrench sensor (noise 0.05 N and 2 mN·m, 200 Hz filter)")
    print(f"after {SETTLE:g} s: mean normal force {w.mean_force:.3f} N, steady-state force error")
    print(f"  {w.mean_force - PRESS:+.3f} N, RMS {w.force_error:.3f} N ({100 * w.force_error / PRESS:.2f} %)")
    print(f"largest path error along the glass: {w.path_error * 1e3:.3f} mm")
    if not args.no_plot:
        from ..plot.contact import plot_contact

        os.makedirs(args.out, exist_ok=True)
        path = os.path.join(args.out, "force-wiping.png")
        w.result.title = f"{w.robot.name}: hybrid control, {PRESS:g} N on a window while wiping a circle"
        plot_contact(w.result, w.robot, w.window, path, settle=SETTLE)
        print(f"saved {path}")
    return 0
