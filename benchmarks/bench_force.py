"""Force control's cost per step (course §11): simulated steps per second on the 7-DoF Panda,
RK4 at 1 kHz with the controller digital at the step rate, in one run:

- computed torque in joint space along a joint trajectory (the control issue's loop);
- Cartesian computed torque along a circle in free space (Mx, Vx, Gx decoupling, the IK of
  the Cartesian reference each step);
- hybrid position/force control along the same circle in free space, and pressing 10 N on a
  plane while tracing it (contact, the wrench sensor and its filter, the force servo).

Run: ``python benchmarks/bench_force.py``. Quote ratios: the machine's load moves all numbers.
"""

from __future__ import annotations

import time

import numpy as np

import jointspace as js
from jointspace import control, sim
from jointspace import trajectory as tj

TF, DT = 2.0, 1e-3


def steps_per_second(run) -> float:
    times = []
    for _ in range(5):
        start = time.perf_counter()
        run()
        times.append(time.perf_counter() - start)
    return TF / DT / float(np.median(times))


def main() -> None:
    panda = js.models.panda()
    q0 = panda.configuration("qr")
    start = panda.fk(q0)
    center = start.copy()
    center[:3, 3] -= 0.04 * start[:3, 0]  # the circle passes through the start
    circle = tj.cartesian_circle(center, 0.04, TF)
    common = dict(dt=DT, control_dt=DT, q0=q0, log_every=100)
    joint = tj.quintic(q0, q0 + 0.2, TF)
    ct = control.ComputedTorque(panda, 400.0, 40.0)
    cct = control.CartesianComputedTorque(panda, 400.0, 40.0)
    plane = sim.Plane(start[:3, 3], [0, 0, 1], 1e4, friction=0.3)
    task = control.TaskConstraints(["x", "y", "rx", "ry", "rz"], ["z"], frame=np.eye(4))
    hybrid = control.HybridPositionForce(panda, task, kp=400, kv=40, kpf=1.0, kvf=150.0, kif=20.0)
    press = dict(wrench_sensor=sim.WrenchSensor(0.05, 200.0), wrench_reference=[0, 0, -10, 0, 0, 0])
    rows = [
        ("computed torque, joint trajectory", lambda: sim.simulate(panda, ct, joint, TF, **common)),
        (
            "Cartesian computed torque, circle, free space",
            lambda: sim.simulate(panda, cct, circle, TF, **common),
        ),
        (
            "hybrid, circle, free space",
            lambda: sim.simulate(panda, hybrid, circle, TF, wrench_sensor=sim.WrenchSensor(), **common),
        ),
        (
            "hybrid, circle, pressing a plane",
            lambda: sim.simulate(panda, hybrid, circle, TF, surfaces=[plane], **press, **common),
        ),
    ]
    base = None
    for name, run in rows:
        rate = steps_per_second(run)
        base = base or rate
        print(f"{name:48s} {rate / 1e3:7.1f} k steps/s  ({base / rate:.2f}x the first's time)")


if __name__ == "__main__":
    main()
