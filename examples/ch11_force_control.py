"""Course §9 (Craig ch. 11), force control: the mass-spring laws' steady-state errors, and hybrid
position/force control pressing 10 N on a window while wiping a circle.

Run: python examples/ch11_force_control.py  (writes ch11_force_control.png)
"""

import numpy as np

import jointspace as js
from jointspace import control, sim
from jointspace import trajectory as tj
from jointspace.plot.contact import plot_contact

# The course's 1-DoF case: α = m k_pf / k_e, e_ss = f_dist / α (model law), f_dist / (1 + α).
slider = js.Robot.from_dh(
    [dict(a=0, alpha=0, d=0, theta=0, joint="prismatic", m=2.0, r=[0, 0, 0], I=np.eye(3) * 0.01)],
    base=np.array([[0, 0, 1, 0], [0, 1, 0, 0], [-1, 0, 0, 0], [0, 0, 0, 1.0]]),  # its axis along world x
)
wall = sim.Plane(point=[0, 0, 0], normal=[-1, 0, 0], stiffness=1e4)
for law in ("model", "feedforward", "practical"):
    c = control.MassSpringForce(slider, m=2.0, ke=1e4, kpf=400.0, kvf=40.0, law=law)
    r = sim.simulate(
        slider, c, [0.0], 2.0, q0=[0.0], surfaces=[wall], wrench_sensor=sim.WrenchSensor(),
        wrench_reference=[20, 0, 0, 0, 0, 0], disturbances=[sim.Disturbance.torque([-1.0])],
    )  # fmt: skip
    simulated = 20 - r.contact_force[-1, 0, 0]
    print(f"{law:12s} e_ss simulated {simulated:.4f} N, course {c.steady_state_error(1.0):.4f} N")

# Hybrid control: force along the window's normal, position in the other five directions.
puma = js.models.puma560().dh_table("standard").to_robot("puma560 (rigid links)")
center = np.array(
    [[0, 0, 1, 0.6], [0, 1, 0, -0.15], [-1, 0, 0, 0.5], [0, 0, 0, 1.0]]
)  # tool z into the glass
window = sim.Plane(point=[0.6, 0, 0], normal=[-1, 0, 0], stiffness=1e4, friction=0.3)
circle = tj.cartesian_circle(center, radius=0.08, tf=6.0)
task = control.TaskConstraints(position=["x", "y", "rx", "ry", "rz"], force=["z"], frame=center)
law = control.HybridPositionForce(puma, task, kp=400, kv=40, kpf=1.0, kvf=190.0, kif=50.0)
q0 = puma.ik(circle.sample(0.0)[0], q0=js.models.puma560().configuration("qn")).q
result = sim.simulate(
    puma, law, circle, 6.5, dt=1e-4, control_dt=1e-3, q0=q0, surfaces=[window],
    wrench_sensor=sim.WrenchSensor(noise=[0.05] * 3 + [0.002] * 3, cutoff_hz=200.0),  # N, N·m
    wrench_reference=([0.0, 0.3], [np.zeros(6), [10, 0, 0, 0, 0, 0]]),  # ramp to 10 N into the glass
)  # fmt: skip
after = result.t > 1.0
print(f"normal force after 1 s: {result.contact_force[after, 0, 0].mean():.3f} N (command 10 N)")
plot_contact(result, puma, window, "ch11_force_control.png", settle=1.0)
