"""Control (Craig ch. 9–10, course §7–8): the linear-systems toolkit, in Python.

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

from .gains import gains, resonance_limit, steady_state_error
from .partition import Partitioned, Servo
from .second_order import CRITICAL_RTOL, ResponseCoefficients, SecondOrder
from .systems import CoupledSprings, MassSpringDamper, PendulumJoint, Simulation, TorsionalInertia
from .transfer import TransferFunction, group_roots

__all__ = [
    "CRITICAL_RTOL",
    "CoupledSprings",
    "MassSpringDamper",
    "Partitioned",
    "PendulumJoint",
    "ResponseCoefficients",
    "SecondOrder",
    "Servo",
    "Simulation",
    "TorsionalInertia",
    "TransferFunction",
    "gains",
    "group_roots",
    "resonance_limit",
    "steady_state_error",
]
