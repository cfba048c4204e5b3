"""The course's 1-DoF force control (Craig §11.4): the mass-spring laws, their steady-state
force errors and their closed loop."""

from __future__ import annotations

from .._core import MassSpringForce as _MassSpringForce
from .second_order import SecondOrder


class MassSpringForce(_MassSpringForce):
    """Force control of a mass ``m`` (kg) pressing an environment spring ``ke`` (N/m) in one of
    the course's laws, run by ``jointspace.sim`` on a 1-DoF robot (it reads the wrench sensor):

    - ``"model"``: f = m k_e⁻¹ [f̈_d + k_vf ė_f + k_pf e_f] + f_e + f_dist;
    - ``"feedforward"``: f_d in place of f_e + f_dist;
    - ``"practical"``: f = m [k_pf k_e⁻¹ e_f − k_vf ẋ] + f_d (the force rate from ẋ).

    e_f = f_d − f_e; the plant is f = m ẍ + k_e x + f_dist, so a simulated disturbance
    ``Disturbance.torque([-f_dist])`` is the course's f_dist. ::

        law = MassSpringForce(robot, m=2.0, ke=1e4, kpf=400.0, kvf=40.0, law="feedforward")
        law.steady_state_error(1.0)     # f_dist / (1 + α), α = m k_pf / k_e
        law.closed_loop().wn            # 20 rad/s: ë_f + k_vf ė_f + k_pf e_f = 0
    """

    def closed_loop(self) -> SecondOrder:
        """The force-error dynamics ë_f + k_vf ė_f + k_pf e_f = 0 as a unit-mass SecondOrder
        (exact for the model law on the exact plant): ωn = √k_pf, ζ = k_vf / (2 √k_pf)."""
        return SecondOrder(m=1.0, b=self.kvf, k=self.kpf)
