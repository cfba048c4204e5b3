"""Robots pickle by value (what Dask sends to its workers): every zoo model, URDF robots and
robots with drives or payloads come back equal, as Robots, computing the same numbers."""

from __future__ import annotations

import pickle

import numpy as np
import pytest

import jointspace as js
from jointspace import _core, control
from jointspace.exceptions import ModelError


@pytest.mark.parametrize("name", js.models.names())
def test_every_zoo_robot_round_trips(name) -> None:
    robot = js.models.load(name)
    back = pickle.loads(pickle.dumps(robot))
    assert type(back) is js.Robot and back.name == robot.name and back.n == robot.n
    assert back.to_json() == robot.to_json()
    q = np.random.default_rng(1).uniform(-1.0, 1.0, (5, robot.n))
    assert np.array_equal(back.fk(q), robot.fk(q))
    assert np.array_equal(back.mass_matrix(q), robot.mass_matrix(q))
    assert back.ik_family == robot.ik_family
    assert np.array_equal(back.qlim, robot.qlim)


def test_variants_and_the_bare_core_model_round_trip() -> None:
    puma = js.models.puma560()
    drives = [(control.DCMotor(km=0.2, ke=0.2, ra=1.0, la=1e-3, rotor_inertia=2e-4), control.Gear(50))] * 6
    for robot in (puma.with_payload(2.0), puma.with_drives(drives), puma.with_scaled_masses(1.1)):
        assert pickle.loads(pickle.dumps(robot)).to_json() == robot.to_json()
    core = _core.zoo_model("planar2r")
    back = pickle.loads(pickle.dumps(core))
    assert type(back) is _core.Model and back.to_json() == core.to_json()


def test_damaged_json_is_refused() -> None:
    with pytest.raises(ModelError, match="JSON"):
        _core.model_from_json("{}")
