"""Design analysis from Python (course §10): workspace volumes against closed forms and against
an independent Monte-Carlo estimate with Pinocchio's FK, the length sum and Q_L by hand,
dexterity maps, isotropy, singularity classes and task requirements."""

from __future__ import annotations

import numpy as np
import pytest

import jointspace as js
from conftest import peer
from jointspace import control, design
from jointspace.exceptions import JointspaceError


def two_link(l1: float, l2: float, qlim=None) -> js.Robot:
    rows = [dict(a=l1, alpha=0, d=0, theta=0), dict(a=l2, alpha=0, d=0, theta=0)]
    if qlim is not None:
        for row, lim in zip(rows, qlim, strict=True):
            row["qlim"] = lim
    return js.Robot.from_dh(rows, name="2R")


def cartesian(travel: tuple[float, float, float]) -> js.Robot:
    """A PPP arm along x, y, z with the given travels (m)."""
    rows = [
        dict(a=0, alpha=-np.pi / 2, d=0, theta=-np.pi / 2, joint="prismatic", qlim=(0, travel[0])),
        dict(a=0, alpha=-np.pi / 2, d=0, theta=np.pi / 2, joint="prismatic", qlim=(0, travel[1])),
        dict(a=0, alpha=0, d=0, theta=0, joint="prismatic", qlim=(0, travel[2])),
    ]
    return js.Robot.from_dh(rows, name="PPP")


def test_the_2r_workspace_is_the_courses_annulus() -> None:
    l1, l2 = 1.0, 0.5
    ws = two_link(l1, l2).workspace(samples=2_000_000, voxel=0.005)
    exact = np.pi * ((l1 + l2) ** 2 - (l1 - l2) ** 2)
    assert ws.planar
    assert ws.reachable_volume == pytest.approx(exact, rel=1e-2)
    assert 0 < ws.volume_error < 0.01 * exact
    counts, volumes = ws.convergence()
    assert counts[-1] == ws.samples and volumes[-1] == ws.reachable_volume
    assert np.all(np.diff(volumes) >= 0)
    coarse = two_link(l1, l2).workspace(samples=2_000_000, voxel=0.02)  # no sampling holes inside
    radii = np.linalg.norm(coarse.boundary[:, :2], axis=1)
    assert np.all((np.abs(radii - 1.5) < 0.04) | (np.abs(radii - 0.5) < 0.04))


def test_joint_limits_shrink_the_2r_workspace_to_the_integrated_area() -> None:
    limits = [(-np.pi / 2, np.pi / 2), (0.0, np.pi / 2)]
    ws = two_link(1.0, 0.5, limits).workspace(samples=2_000_000, voxel=0.005)
    # independent: a fine grid of points, reachable if the elbow-up or -down IK lands in the limits
    h = 0.002
    x, y = np.meshgrid(np.arange(-1.6, 1.6, h), np.arange(-1.6, 1.6, h))
    c2 = (x**2 + y**2 - 1.0 - 0.25) / (2 * 1.0 * 0.5)
    inside = np.abs(c2) <= 1
    reachable = np.zeros_like(x, dtype=bool)
    for sign in (1.0, -1.0):
        t2 = sign * np.arccos(np.clip(c2, -1, 1))
        t1 = np.arctan2(y, x) - np.arctan2(0.5 * np.sin(t2), 1.0 + 0.5 * np.cos(t2))
        t1 = (t1 + np.pi) % (2 * np.pi) - np.pi
        ok = (t1 >= limits[0][0]) & (t1 <= limits[0][1]) & (t2 >= limits[1][0]) & (t2 <= limits[1][1])
        reachable |= inside & ok
    assert ws.reachable_volume == pytest.approx(reachable.sum() * h * h, rel=2e-2)


def test_a_cartesian_arm_fills_its_box() -> None:
    travel = (0.4, 0.3, 0.2)
    ws = cartesian(travel).workspace(samples=1_000_000, voxel=0.01)
    box = np.prod(travel)
    assert box <= ws.reachable_volume <= box * 1.15  # the boundary voxels count whole
    m = ws.dexterity_map()
    assert m.gci == pytest.approx(1.0) and m.well_conditioned_fraction(0.99) == pytest.approx(1.0)


@pytest.mark.peer
def test_the_puma_volume_matches_a_monte_carlo_estimate_with_pinocchio() -> None:
    pin = peer("pinocchio")
    from test_dynamics_peers import pinocchio_twin

    puma = js.models.puma560()
    model = pinocchio_twin(puma)
    data = model.createData()
    q0 = np.zeros(puma.n)
    pin.forwardKinematics(model, data, q0)
    offset = data.oMi[puma.n].actInv(puma.fk(q0)[:3, 3])  # the tool point on the last body
    rng = np.random.default_rng(11)
    ranges = puma.sample_ranges
    q = rng.uniform(ranges[:, 0], ranges[:, 1], size=(300_000, puma.n))
    tips = np.empty((len(q), 3))
    for k, row in enumerate(q):
        pin.forwardKinematics(model, data, row)
        tips[k] = data.oMi[puma.n].act(offset)
    h = 0.05
    estimate = len({tuple(v) for v in np.floor(tips / h).astype(int)}) * h**3
    ours = puma.workspace(samples=300_000, voxel=h).reachable_volume
    assert ours == pytest.approx(estimate, rel=3e-2)


def test_length_sum_and_structural_length_index_by_hand() -> None:
    arm = two_link(1.0, 0.5)
    assert arm.length_sum().total == pytest.approx(1.5)
    ws = arm.workspace(samples=1_000_000, voxel=0.005)
    assert arm.structural_length_index(ws) == pytest.approx(1.5 / np.sqrt(ws.reachable_volume))  # L / √A
    assert arm.structural_length_index(ws) == pytest.approx(1.5 / np.sqrt(2 * np.pi), rel=3e-2)
    box = cartesian((1.0, 1.0, 1.0))
    assert box.length_sum().total == pytest.approx(3.0)  # the travels (Craig: d as travel)
    puma = js.models.puma560()
    # the published table: d1 = 26.45 in (the shoulder's height), a2 = 0.4318, d3 = 0.15005,
    # a3 = 0.0203, d4 = 0.4318 m
    by_hand = 26.45 * 0.0254 + 0.4318 + 0.15005 + 0.0203 + 0.4318
    assert puma.length_sum().table == pytest.approx(by_hand, abs=1e-4)


def test_isotropy_singularities_and_the_2r_manipulability() -> None:
    arm = two_link(np.sqrt(2.0), 1.0)
    q, inverse_condition = arm.isotropic_configuration(axes="vx vy")
    assert inverse_condition == pytest.approx(1.0, abs=1e-6)
    assert abs(q[1]) == pytest.approx(0.75 * np.pi, abs=1e-3)  # Salisbury & Craig
    kind, _direction, plus, minus = arm.classify_singularity([0.2, 0.0], axes="vx vy")
    assert kind == "boundary" and plus != minus
    wrist = js.models.puma560().classify_singularity([0.3, -0.5, 0.4, 0.2, 0.0, 0.1])
    assert wrist[0] == "interior"
    m = two_link(1.0, 0.5).workspace(samples=500_000, voxel=0.05).dexterity_map()
    assert np.nanmax(m.values("manipulability", "max")) <= 0.5 + 1e-9  # l1 l2 |sin θ2| ≤ l1 l2


def test_requirements_of_the_courses_tasks() -> None:
    scara = js.models.scara()
    r = design.requirements(scara, "circuit assembly", sensors=[control.Encoder(4096)] * scara.n)
    assert (r.task_dof, r.redundancy) == (4, 0) and r.full_rank_fraction > 0.99
    assert r.resolution is not None and r.resolution > 0
    haptic = design.requirements(js.models.puma560(), "haptic positioning")
    assert (haptic.task_dof, haptic.redundancy) == (3, 3)
    planar = design.requirements(two_link(1.0, 0.5), "vx vy vz")
    assert planar.full_rank_fraction == 0.0  # no z motion at all


def test_design_metrics_by_name_in_a_sweep() -> None:
    arms = design.DhTemplate(
        [{"a": "l1", "alpha": 0, "d": 0, "theta": 0}, {"a": 0.5, "alpha": 0, "d": 0, "theta": 0}]
    )
    result = design.sweep(
        arms, {"l1": [0.5, 1.0]}, ["reachable_volume", "length_sum", "gci"], samples=200_000
    )
    assert result.scores["length_sum"] == pytest.approx([1.0, 1.5])
    exact = [np.pi * (1.0**2), np.pi * (1.5**2 - 0.5**2)]
    # the default grid is coarse (about samples/32 cells) and its boundary cells count whole
    assert result.scores["reachable_volume"] == pytest.approx(exact, rel=0.1)


def test_bad_analysis_input_says_what_is_wrong() -> None:
    arm = two_link(1.0, 0.5)
    with pytest.raises(JointspaceError, match="samples"):
        arm.workspace(samples=0)
    with pytest.raises(JointspaceError, match="voxel"):
        arm.workspace(samples=10, voxel=-1.0)
    ws = arm.workspace(samples=10_000)
    with pytest.raises(JointspaceError, match="axis"):
        ws.slice("w")
    with pytest.raises(JointspaceError, match="fraction"):
        ws.dexterous_volume([1.0], 1.5)
    with pytest.raises(JointspaceError, match="task axis"):
        arm.task_fit("up")
