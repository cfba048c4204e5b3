"""``jointspace simulate``: a closed-loop run of a zoo robot, its summary and plot.

Every option can also come from a TOML scenario file (``--scenario``), whose keys are the
long option names with ``_`` for ``-`` (``control_dt = 0.002``, ``via = ["qz", "qr"]``);
options given on the command line win over the file.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

from .. import control, sim
from .. import trajectory as tj
from ..exceptions import JointspaceError
from .common import format_q, load_robot
from .trajectory import _scale, _via_points

#: The controllers by their command-line names.
CONTROLLERS = [
    "pd",
    "pid",
    "pd-gravity",
    "computed-torque",
    "inverse-jacobian",
    "transpose-jacobian",
    "cartesian-computed-torque",
]

#: Defaults of the options a scenario file may set (None: not given).
DEFAULTS: dict[str, Any] = {
    "robot": None,
    "controller": "computed-torque",
    "via": None,
    "times": None,
    "tf": None,
    "wn": 20.0,
    "zeta": 1.0,
    "ki": 0.0,
    "dt": 1e-3,
    "control_dt": None,
    "integrator": "rk4",
    "payload": 0.0,
    "mass_scale": 1.0,
    "disturbance": None,
    "rad": False,
    "plot": "simulate.png",
    "no_plot": False,
}


def register(sub: argparse._SubParsersAction) -> None:
    parser = sub.add_parser(
        "simulate",
        help="a closed-loop run: a controller tracks a trajectory through via points",
        description="Simulate a robot under a controller (Craig ch. 9-10) following a quintic or spline "
        "through the via points, print the tracking error per joint, and save a plot of the "
        "error, torques and currents. Gains come from the closed-loop natural frequency --wn and damping "
        "--zeta: kp = wn^2, kv = 2 zeta wn (per unit mass for the model-based laws; scaled by the diagonal "
        "of M at the start for pd, pid and pd-gravity).",
        epilog="Example: jointspace simulate puma560 --controller computed-torque --via qz --via qr "
        "--tf 2 --plot out.png",
    )
    parser.add_argument("robot", metavar="ROBOT", nargs="?", help="a zoo robot name or a .urdf file")
    parser.add_argument("--scenario", metavar="FILE", help="a TOML file with any of these options")
    parser.add_argument("--controller", choices=CONTROLLERS, help="the control law (default computed-torque)")
    parser.add_argument(
        "--via",
        action="append",
        nargs="+",
        metavar="Q",
        help="a via point: n joint values (deg unless --rad) or a configuration name; repeat, at least twice",
    )
    parser.add_argument("--times", nargs="+", type=float, metavar="T", help="the time of each via point (s)")
    parser.add_argument("--tf", type=float, help="duration of the move (s); the run lasts 20 %% longer")
    parser.add_argument("--wn", type=float, help="closed-loop natural frequency (rad/s, default 20)")
    parser.add_argument("--zeta", type=float, help="closed-loop damping ratio (default 1: critical)")
    parser.add_argument("--ki", type=float, help="integral gain for pid and computed-torque (default 0)")
    parser.add_argument("--dt", type=float, help="plant step (s, default 0.001)")
    parser.add_argument(
        "--control-dt",
        type=float,
        help="digital controller period (s, a multiple of --dt); default continuous",
    )
    parser.add_argument("--integrator", choices=["rk4", "semi-implicit-euler"], help="default rk4")
    parser.add_argument(
        "--payload", type=float, help="a point mass (kg) at the plant's tool the controller ignores"
    )
    parser.add_argument(
        "--mass-scale",
        type=float,
        help="the plant's link masses times this (the controller keeps the nominal)",
    )
    parser.add_argument(
        "--disturbance",
        type=float,
        nargs="+",
        metavar="TAU",
        help="a constant joint torque disturbance (N m)",
    )
    parser.add_argument("--rad", action="store_true", default=None, help="via points in radians")
    parser.add_argument("--plot", metavar="PNG", help="where to save the plot (default simulate.png)")
    parser.add_argument("--no-plot", action="store_true", default=None, help="skip the plot")
    parser.set_defaults(handler=run)


def _settings(args: argparse.Namespace) -> dict[str, Any]:
    """The options: defaults, then the scenario file, then the command line."""
    settings = dict(DEFAULTS)
    if args.scenario:
        if sys.version_info < (3, 11):
            raise JointspaceError("TOML scenario files need Python 3.11 or newer (tomllib)")
        import tomllib

        with open(args.scenario, "rb") as f:
            scenario = tomllib.load(f)
        unknown = sorted(set(scenario) - set(DEFAULTS))
        if unknown:
            raise JointspaceError(
                f"{args.scenario}: unknown keys {', '.join(unknown)}; known: {', '.join(DEFAULTS)}"
            )
        settings.update(scenario)
    for key in DEFAULTS:
        value = getattr(args, key, None)
        if value is not None:
            settings[key] = value
    if settings["robot"] is None:
        raise JointspaceError("give a ROBOT (a zoo name or a .urdf file) or robot = ... in the scenario")
    if not settings["via"] or len(settings["via"]) < 2:
        raise JointspaceError("give at least two --via points (or via = [...] in the scenario)")
    settings["via"] = [[str(v) for v in (p if isinstance(p, list) else [p])] for p in settings["via"]]
    return settings


def _reference(robot: Any, s: dict[str, Any]) -> tuple[Any, np.ndarray]:
    points = _via_points(robot, s["via"], s["rad"])
    m = len(points)
    if s["times"] is not None:
        times = np.asarray(s["times"], dtype=float)
    else:
        times = np.linspace(0.0, s["tf"] if s["tf"] else float(m - 1), m)
    if m == 2:
        return tj.quintic(points[0], points[1], times[1] - times[0]), points
    return tj.via(points, times, method="spline"), points


def _controller(name: str, model: Any, q0: np.ndarray, s: dict[str, Any]) -> Any:
    wn, zeta, ki = float(s["wn"]), float(s["zeta"]), float(s["ki"])
    kp, kv = control.gains(wn, zeta)
    if name == "computed-torque":
        return control.ComputedTorque(model, kp, kv, ki=ki if ki else None)
    if name in ("inverse-jacobian", "transpose-jacobian", "cartesian-computed-torque"):
        return _cartesian_controller(name, model, q0, kp, kv)
    scale = np.diag(model.mass_matrix(q0, armature=True))
    kp_j, kv_j = kp * scale, kv * scale
    if name == "pd":
        return control.PD(model, kp_j, kv_j)
    if name == "pid":
        return control.PID(model, kp_j, kv_j, ki * scale)
    return control.PDGravity(model, kp_j, kv_j)


def _cartesian_controller(name: str, model: Any, q0: np.ndarray, kp: float, kv: float) -> Any:
    mask = control.task_mask(model)
    if name == "inverse-jacobian":
        scale = np.diag(model.mass_matrix(q0, armature=True))
        return control.InverseJacobianControl(model, kp * scale, kv * scale, mask=mask)
    if name == "transpose-jacobian":
        mx = np.abs(np.diag(model.mass_matrix(q0, armature=True))).max()
        return control.TransposeJacobianControl(model, kp * mx, kv * mx, mask=mask)
    return control.CartesianComputedTorque(model, kp, kv, mask=mask)


def run(args: argparse.Namespace) -> int:
    s = _settings(args)
    model = load_robot(s["robot"])
    reference, points = _reference(model, s)
    plant = model
    if s["mass_scale"] != 1.0:
        plant = plant.with_scaled_masses(float(s["mass_scale"]))
    if s["payload"]:
        plant = plant.with_payload(float(s["payload"]))
    controller = _controller(s["controller"], model, points[0], s)
    disturbances = []
    if s["disturbance"] is not None:
        tau = np.broadcast_to(np.asarray(s["disturbance"], dtype=float), (model.n,))
        disturbances.append(sim.Disturbance.torque(tau))
    tf = 1.2 * float(reference.duration)
    started = time.perf_counter()
    result = sim.simulate(
        plant,
        controller,
        reference,
        tf,
        dt=float(s["dt"]),
        control_dt=None if s["control_dt"] is None else float(s["control_dt"]),
        integrator=s["integrator"],
        q0=points[0],
        disturbances=disturbances,
    )
    elapsed = time.perf_counter() - started
    steps = round(tf / float(s["dt"]))
    rate = "continuous" if s["control_dt"] is None else f"every {float(s['control_dt']) * 1e3:g} ms"
    dt_ms = float(s["dt"]) * 1e3
    print(f"{model.name}: {controller.name} control ({rate}), {s['integrator']}, dt = {dt_ms:g} ms")
    print(f"reference: {reference.method} through {len(points)} points over {reference.duration:g} s", end="")
    print(f"; run {tf:g} s")
    if plant is not model:
        print(
            f"plant differs from the controller's model: payload {s['payload']} kg, masses x{s['mass_scale']}"
        )
    print(f"{steps} steps in {elapsed * 1e3:.1f} ms ({steps / elapsed:,.0f} steps/s)")
    unit = _scale(model, s["rad"])
    print("per joint: max |error|, final error (deg for revolute joints unless --rad)")
    for j, name in enumerate(model.joint_names):
        c = 1.0 / unit[j]
        print(f"  {name:>10}: {result.max_error[j] * c:12.6f}  {result.error[-1, j] * c:12.6f}")
    print(f"final q = {format_q(model, result.q[-1], s['rad'])}")
    for note in result.notes:
        print(f"note: {note}")
    if not s["no_plot"]:
        out = Path(s["plot"])
        result.plot(out)
        print(f"plot saved to {out}")
    return 0


__all__ = ["CONTROLLERS", "register", "run"]
