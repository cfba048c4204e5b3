"""Control (Craig ch. 9–10, course §7–8): the control laws of the closed loop, the drives and
sensors it runs through, and the linear-systems toolkit.

- the laws, in Rust (``jointspace.sim`` runs them): :class:`PD`, :class:`PID`,
  :class:`PDGravity`, :class:`ComputedTorque` in joint space; :class:`InverseJacobianControl`,
  :class:`TransposeJacobianControl`, :class:`CartesianComputedTorque` in Cartesian space, with
  :func:`task_mask` for arms of fewer than six joints; any object with
  ``torque(t, q, qd, ref) -> tau`` is a controller too (slower);
- force control (Craig ch. 11): :class:`MassSpringForce`, the course's three 1-DoF laws with
  their steady-state errors and closed loop; :class:`HybridPositionForce` on a
  :class:`TaskConstraints` (the constraint frame, which directions are position- and which
  force-controlled); :class:`Impedance` and :class:`Admittance` — all read the wrench sensor of
  ``jointspace.sim`` (``WrenchSensor``), and ``jointspace.sim.Plane`` is what they press on;
- drives and sensors: :class:`DCMotor`, :class:`Gear` (attach them with
  ``robot.with_drives``), :class:`Encoder`, :class:`Potentiometer`, :class:`Tachometer`;
- :func:`step_info` of sampled responses, by python-control's definitions;

- :class:`SecondOrder`: m ẍ + b ẋ + k x = f — poles, ωn, ζ, kind, closed-form free and step
  responses, step-response characteristics, the closed loop under PD gains;
- :class:`TransferFunction`: poles, zeros, DC gain, partial fractions (scipy.signal.residue's
  convention), impulse and step responses from the residues, a pole-zero plot;
- :func:`gains`, :func:`resonance_limit`, :func:`steady_state_error`: servo design rules;
- :class:`Partitioned` (with :class:`Servo`): the partitioned law f = α f′ + β,
  f′ = ẍ_d + kv ė + kp e, for mass-spring-dampers, the nonlinear spring and n axes;
- :class:`MassSpringDamper`, :class:`TorsionalInertia`, :class:`PendulumJoint`,
  :class:`CoupledSprings`: the course's small plants, simulated by fixed-step RK4.

Only numpy is needed at run time. ::

    from jointspace.control import SecondOrder, gains
    plant = SecondOrder(m=1.0, b=1.0, k=1.0)
    loop = plant.closed_loop(*gains(wn=5.0))     # adds kp = 25, kv = 10
    loop.kind, loop.step_info()["settling_time"]
"""

from __future__ import annotations

from .._core import (
    PD,
    PID,
    Admittance,
    CartesianComputedTorque,
    ComputedTorque,
    Controller,
    DCMotor,
    Encoder,
    Gear,
    HybridPositionForce,
    Impedance,
    InverseJacobianControl,
    PDGravity,
    Potentiometer,
    Sensor,
    Tachometer,
    TaskConstraints,
    TransposeJacobianControl,
)
from .force import MassSpringForce
from .gains import gains, resonance_limit, steady_state_error
from .metrics import step_info
from .partition import Partitioned, Servo
from .second_order import CRITICAL_RTOL, ResponseCoefficients, SecondOrder
from .systems import CoupledSprings, MassSpringDamper, PendulumJoint, Simulation, TorsionalInertia
from .tasks import task_mask
from .transfer import TransferFunction, group_roots

__all__ = [
    "CRITICAL_RTOL",
    "PD",
    "PID",
    "Admittance",
    "CartesianComputedTorque",
    "ComputedTorque",
    "Controller",
    "CoupledSprings",
    "DCMotor",
    "Encoder",
    "Gear",
    "HybridPositionForce",
    "Impedance",
    "InverseJacobianControl",
    "MassSpringDamper",
    "MassSpringForce",
    "PDGravity",
    "Partitioned",
    "PendulumJoint",
    "Potentiometer",
    "ResponseCoefficients",
    "SecondOrder",
    "Sensor",
    "Servo",
    "Simulation",
    "Tachometer",
    "TaskConstraints",
    "TorsionalInertia",
    "TransferFunction",
    "TransposeJacobianControl",
    "gains",
    "group_roots",
    "resonance_limit",
    "steady_state_error",
    "step_info",
    "task_mask",
]
