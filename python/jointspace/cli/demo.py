"""``jointspace demo``: a tour of the library on the Puma 560."""

from __future__ import annotations

import argparse
import os

import numpy as np

from .. import control, models, sim, trajectory
from .common import format_matrix, format_q


def register(sub: argparse._SubParsersAction) -> None:
    parser = sub.add_parser(
        "demo",
        help="a tour on the Puma 560 (DH, FK, IK, dynamics, control); 'demo force': wiping a window",
        description="Without a topic: load the Puma 560, print its DH tables in both conventions, FK at "
        "its named configurations, the Jacobian and manipulability, gravity torques and the mass matrix, "
        "IK, a computed-torque move, and save pictures. 'force': hybrid position/force control pressing "
        "10 N on a window while wiping a circle, with the force and path errors and a plot.",
    )
    parser.add_argument(
        "topic", nargs="?", choices=["force"], help="'force' for the force-control demo (default: the tour)"
    )
    parser.add_argument(
        "--out", default="jointspace-demo", help="folder for the pictures (default: ./jointspace-demo)"
    )
    parser.add_argument("--no-plot", action="store_true", help="skip the pictures")
    parser.set_defaults(handler=run)


def section(title: str) -> None:
    print(f"\n== {title} " + "=" * max(0, 70 - len(title)))


def run(args: argparse.Namespace) -> int:
    if args.topic == "force":
        from .demo_force import run as run_force

        return run_force(args)
    puma = models.puma560()
    section("Puma 560 (standard DH)")
    print(puma)
    print(f"source: {puma.source}")
    section("the same arm in Craig's modified DH")
    modified = models.puma560_modified()
    print(modified.dh_text())
    section("forward kinematics at the named configurations")
    for name, q in puma.configurations.items():
        T = puma.fk(q)
        same = np.abs(T - modified.fk(q)).max()
        print(f"{name}: q = {format_q(puma, q)}")
        print(format_matrix(T))
        print(f"   (modified-DH model agrees to {same:.1e})")
    q = puma.configuration("qn")
    section("Jacobian at qn (world axes at the tool, rows vx vy vz wx wy wz)")
    print(format_matrix(puma.jacobian(q)))
    d = puma.dexterity(q)
    print(f"manipulability {d.manipulability:.5f}, condition number {d.condition:.2f}, rank {d.rank}")
    wrist = q.copy()
    wrist[4] = 0.0
    w = puma.dexterity(wrist)
    print(f"with q5 = 0 (wrist singularity): rank {w.rank}, manipulability {w.manipulability:.2e}")
    section("dynamics at qn (Newton-Euler, CRBA; gravity 9.81 m/s^2 along -z)")
    print("gravity torques G(q) [N m]:")
    print(format_matrix(puma.gravity(q)))
    print("mass matrix M(q) [kg m^2] (no motor inertia):")
    print(format_matrix(puma.mass_matrix(q), precision=5))
    target_q = np.array([0.0, 0.5, -2.5, 0.0, 0.7, 0.0])
    section("inverse kinematics: every closed-form solution for one tool pose")
    target = puma.fk(target_q)
    every = puma.ik_all(target, q0=target_q)
    print(f"family from the joint axes: {puma.ik_family}; target = FK{format_q(puma, target_q)}")
    print(f"{len(every.q)} solution(s) inside the joint limits, nearest first:")
    for k, sol in enumerate(every.q):
        err = np.abs(puma.fk(sol) - target).max()
        print(f"  {k + 1}: {format_q(puma, sol)}  |FK(q) - T| = {err:.1e}")
    section("closed loop: computed torque from qz to qr in 2 s (RK4, 1 ms steps)")
    kp, kv = control.gains(wn=20.0, zeta=1.0)
    start = puma.configuration("qz") + np.radians([2.0, -2.0, 2.0, 0.0, 1.0, 0.0])
    move = trajectory.quintic(puma.configuration("qz"), puma.configuration("qr"), 2.0)
    exact = sim.simulate(puma, control.ComputedTorque(puma, kp, kv), move, 2.5, q0=start)
    print(f"gains kp = {kp:g}, kv = {kv:g} (wn = 20 rad/s, critically damped); starts 2 deg off the path")
    print(f"exact model: max |error| after 0.5 s {np.abs(exact.error[exact.t > 0.5]).max():.2e} rad")
    heavy = puma.with_payload(2.0)
    mismatch = sim.simulate(heavy, control.ComputedTorque(puma, kp, kv), move, 2.5, q0=start)
    print(
        "with an unmodelled 2 kg payload: max |error| after 0.5 s "
        f"{np.abs(mismatch.error[mismatch.t > 0.5]).max():.2e} rad"
    )
    if not args.no_plot:
        os.makedirs(args.out, exist_ok=True)
        path = os.path.join(args.out, "puma560.png")
        puma.plot(q, path=path)
        loop = os.path.join(args.out, "computed-torque.png")
        mismatch.title = "puma560: computed torque, unmodelled 2 kg payload"
        mismatch.plot(loop)
        section("pictures")
        print(f"saved {path}")
        print(f"saved {loop}")
    return 0
