"""Closed-loop steps per second, side by side: computed-torque control of a 7-DoF arm with RK4,
the controller digital at the step rate (``control_dt = dt``, as MuJoCo holds its controls
over a step), in one run on the same URDF arm.

- jointspace: ``sim.simulate`` (Rust loop; logging every step, and every 100th step);
  ``sim.simulate_batch`` of 8 runs (both cores) for the scaling;
- MuJoCo: a Python ``mj_step`` loop with the computed torque from ``mj_mulM`` and
  ``qfrc_bias`` (what a user writes), the bare ``mj_step`` loop with fixed controls, and
  ``mujoco.rollout`` (a C loop, fixed controls: MuJoCo's ceiling); RK4, contacts off;
- Pinocchio: a Python RK4 loop over ``pin.aba`` with ``pin.rnea`` as the controller;
- Drake: ``Simulator`` with ``InverseDynamicsController`` on the same URDF, if ``pydrake``
  imports.

The arm is the 7-DoF box-link Panda twin of ``bench_dynamics.py``, written as URDF and loaded
by every library. Run: ``python benchmarks/bench_sim.py [--tf 2]``. Compare within one run:
the machine's load moves all numbers together.
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time

import numpy as np

import jointspace as js
from jointspace import control, sim
from jointspace import trajectory as tj

try:
    import mujoco
except ImportError:  # pragma: no cover
    mujoco = None
try:
    import pinocchio as pin
except ImportError:  # pragma: no cover
    pin = None
try:
    import pydrake
except ImportError:  # pragma: no cover
    pydrake = None

from bench_dynamics import seven_dof_rows, urdf_of

DT = 1e-3
WN, ZETA = 20.0, 1.0


def best(f, repeat=5):
    """The fastest of `repeat` runs of f() (s): the least disturbed by other load."""
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        f()
        times.append(time.perf_counter() - t)
    return min(times)


def jointspace_rates(robot, reference, q0, tf, steps):
    kp, kv = control.gains(WN, ZETA)
    law = control.ComputedTorque(robot, kp, kv)

    def run(log_every=1):
        return lambda: sim.simulate(
            robot, law, reference, tf, dt=DT, control_dt=DT, q0=q0, log_every=log_every
        )

    rates = {
        "jointspace simulate (log every step)": steps / best(run(1)),
        "jointspace simulate (log every 100th)": steps / best(run(100)),
    }
    k = 8
    batch = lambda: sim.simulate_batch(  # noqa: E731
        robot, law, reference, tf, dt=DT, control_dt=DT, q0=np.tile(q0, (k, 1)), log_every=100
    )
    rates[f"jointspace simulate_batch x{k} (total)"] = k * steps / best(batch, repeat=3)
    return rates


def mujoco_model(urdf: str):
    model = mujoco.MjModel.from_xml_string(urdf)
    model.opt.timestep = DT
    model.opt.integrator = mujoco.mjtIntegrator.mjINT_RK4
    model.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONTACT
    model.opt.gravity[:] = [0.0, 0.0, -9.81]
    return model


def mujoco_rates(urdf, reference, q0, steps):
    model = mujoco_model(urdf)
    data = mujoco.MjData(model)
    n = model.nv
    kp, kv = control.gains(WN, ZETA)
    q_d, qd_d, qdd_d = reference.sample(np.minimum(np.arange(steps) * DT, reference.end))
    tau = np.zeros(n)

    def controlled():
        mujoco.mj_resetData(model, data)
        data.qpos[:] = q0
        mujoco.mj_forward(model, data)
        for k in range(steps):
            acc = qdd_d[k] + kv * (qd_d[k] - data.qvel) + kp * (q_d[k] - data.qpos)
            mujoco.mj_mulM(model, data, tau, acc)
            data.qfrc_applied[:] = tau + data.qfrc_bias
            mujoco.mj_step(model, data)

    def bare():
        mujoco.mj_resetData(model, data)
        data.qpos[:] = q0
        for _ in range(steps):
            mujoco.mj_step(model, data)

    rates = {
        "MuJoCo mj_step loop + computed torque (Python)": steps / best(controlled),
        "MuJoCo mj_step loop, fixed controls (Python)": steps / best(bare),
    }
    try:
        from mujoco import rollout

        state = np.zeros((1, mujoco.mj_stateSize(model, mujoco.mjtState.mjSTATE_FULLPHYSICS)))
        mujoco.mj_resetData(model, data)
        data.qpos[:] = q0
        mujoco.mj_getState(model, data, state[0], mujoco.mjtState.mjSTATE_FULLPHYSICS)
        ctrl = np.zeros((1, steps, model.nu))
        rates["MuJoCo rollout, fixed controls (C loop)"] = steps / best(
            lambda: rollout.rollout(model, data, state, ctrl)
        )
    except (ImportError, AttributeError, TypeError) as error:  # pragma: no cover
        print(f"(mujoco.rollout unavailable: {error})")
    # The twin check: MuJoCo's bias forces equal our gravity + velocity torques at rest.
    data.qpos[:] = q0
    data.qvel[:] = 0
    mujoco.mj_forward(model, data)
    return rates, np.array(data.qfrc_bias)


def pinocchio_rate(robot, urdf, reference, q0, steps):
    with tempfile.TemporaryDirectory() as folder:
        path = os.path.join(folder, "arm.urdf")
        with open(path, "w") as f:
            f.write(urdf)
        model = pin.buildModelFromUrdf(path)
    data = model.createData()
    kp, kv = control.gains(WN, ZETA)
    q_d, qd_d, qdd_d = reference.sample(np.minimum(np.arange(steps) * DT, reference.end))

    def loop():
        q, qd = q0.copy(), np.zeros(model.nv)
        for k in range(steps):
            e, ed = q_d[k] - q, qd_d[k] - qd
            tau = pin.rnea(model, data, q, qd, qdd_d[k] + kv * ed + kp * e)
            k1v, k1a = qd, pin.aba(model, data, q, qd, tau)
            k2v = qd + 0.5 * DT * k1a
            k2a = pin.aba(model, data, q + 0.5 * DT * k1v, k2v, tau)
            k3v = qd + 0.5 * DT * k2a
            k3a = pin.aba(model, data, q + 0.5 * DT * k2v, k3v, tau)
            k4v = qd + DT * k3a
            k4a = pin.aba(model, data, q + DT * k3v, k4v, tau)
            q = q + DT / 6 * (k1v + 2 * k2v + 2 * k3v + k4v)
            qd = qd + DT / 6 * (k1a + 2 * k2a + 2 * k3a + k4a)

    return steps / best(loop, repeat=3)


def with_actuators(urdf: str, n: int) -> str:
    """The URDF with a simple transmission per joint, so that Drake's plant is actuated."""
    transmissions = "".join(
        f'<transmission name="t{i}"><type>transmission_interface/SimpleTransmission</type>'
        f'<joint name="j{i}"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>'
        f'<actuator name="a{i}"><mechanicalReduction>1</mechanicalReduction></actuator></transmission>'
        for i in range(n)
    )
    return urdf.replace("</robot>", transmissions + "</robot>")


def drake_rate(urdf, q0, tf, steps):
    from pydrake.multibody.parsing import Parser
    from pydrake.multibody.plant import MultibodyPlant
    from pydrake.systems.analysis import ResetIntegratorFromFlags, Simulator
    from pydrake.systems.controllers import InverseDynamicsController
    from pydrake.systems.framework import DiagramBuilder
    from pydrake.systems.primitives import ConstantVectorSource

    urdf = with_actuators(urdf, len(q0))
    builder = DiagramBuilder()
    plant = builder.AddSystem(MultibodyPlant(0.0))
    Parser(plant).AddModelsFromString(urdf, "urdf")
    plant.WeldFrames(plant.world_frame(), plant.GetFrameByName("base"))
    plant.Finalize()
    control_plant = MultibodyPlant(0.0)
    Parser(control_plant).AddModelsFromString(urdf, "urdf")
    control_plant.WeldFrames(control_plant.world_frame(), control_plant.GetFrameByName("base"))
    control_plant.Finalize()
    n = plant.num_velocities()
    kp, kv = control.gains(WN, ZETA)
    idc = builder.AddSystem(InverseDynamicsController(control_plant, [kp] * n, [0.0] * n, [kv] * n, False))
    target = builder.AddSystem(ConstantVectorSource(np.concatenate([q0, np.zeros(n)])))
    builder.Connect(plant.get_state_output_port(), idc.get_input_port_estimated_state())
    builder.Connect(target.get_output_port(), idc.get_input_port_desired_state())
    builder.Connect(idc.get_output_port_control(), plant.get_actuation_input_port())
    diagram = builder.Build()

    def run():
        simulator = Simulator(diagram)
        context = simulator.get_mutable_context()
        plant.SetPositions(plant.GetMyMutableContextFromRoot(context), q0)
        integrator = ResetIntegratorFromFlags(simulator, "runge_kutta3", DT)
        integrator.set_fixed_step_mode(True)
        integrator.set_maximum_step_size(DT)
        simulator.Initialize()
        simulator.AdvanceTo(tf)

    return steps / best(run, repeat=3)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tf", type=float, default=2.0, help="simulated time per run (s)")
    args = parser.parse_args()
    robot = js.Robot.from_dh(seven_dof_rows(), "modified", name="7-DoF box-link Panda twin")
    urdf = urdf_of(robot)
    robot = js.Robot.from_urdf(urdf)
    q0 = np.array([0.0, -0.3, 0.0, -2.0, 0.0, 1.8, 0.7])
    reference = tj.quintic(q0, q0 + 0.4, args.tf)
    steps = round(args.tf / DT)
    rates = jointspace_rates(robot, reference, q0, args.tf, steps)
    if mujoco is not None:
        more, bias = mujoco_rates(urdf, reference, q0, steps)
        rates.update(more)
        ours = robot.gravity(q0)
        print(f"MuJoCo twin check: |qfrc_bias - G(q0)| = {np.abs(bias - ours).max():.2e} N m")
    if pin is not None:
        rates["Pinocchio Python RK4 loop + rnea"] = pinocchio_rate(robot, urdf, reference, q0, steps)
    if pydrake is not None:
        try:
            rates["Drake Simulator + InverseDynamicsController (RK3 fixed step)"] = drake_rate(
                urdf, q0, args.tf, steps
            )
        except Exception as error:  # pragma: no cover - Drake's API moves between releases
            print(f"(Drake skipped: {error})")
    else:
        print("(Drake skipped: pydrake does not import)")
    ours = rates["jointspace simulate (log every step)"]
    print(f"\n{robot.name}, {steps} steps of {DT * 1e3:g} ms, computed torque, RK4, control_dt = dt")
    print(f"{'':62s} {'steps/s':>12s} {'jointspace ×':>13s}")
    for name, rate in rates.items():
        print(f"{name:62s} {rate:12,.0f} {ours / rate:13.2f}")


if __name__ == "__main__":
    main()
