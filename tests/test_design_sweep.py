"""Design sweeps: the course's 2R numbers (mean manipulability l₁ l₂ · 2/π, reach l₁ + l₂),
the best design marked, and the same table from a 2-worker Dask LocalCluster — also when a
worker dies mid-sweep — and configurations kept in Dask arrays through robot.fk."""

from __future__ import annotations

import os
import signal
import sys
import threading
import time
from pathlib import Path

import cloudpickle
import numpy as np
import pytest

import jointspace as js
from jointspace import design

distributed = pytest.importorskip("distributed")
da = pytest.importorskip("dask.array")

cloudpickle.register_pickle_by_value(sys.modules[__name__])  # workers do not import tests/


def two_link(l1: float, l2: float) -> js.Robot:
    return js.Robot.from_dh([dict(a=l1, alpha=0, d=0, theta=0), dict(a=l2, alpha=0, d=0, theta=0)], name="2R")


def slow_reach(robot, samples: int, seed: int) -> float:
    """The reach, taking 40 ms a design (so that a sweep lasts long enough to lose a worker)."""
    time.sleep(0.04)
    return design.METRICS["reach"](robot, samples, seed)


GRID = {"l1": [0.5, 0.75, 1.0], "l2": [0.25, 0.5, 1.0]}


@pytest.fixture(scope="module")
def cluster():
    with (
        distributed.LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
        ) as c,
        distributed.Client(c) as client,
    ):
        yield c, client


def test_a_local_sweep_scores_the_2r_arms_as_the_course_does() -> None:
    result = design.sweep(two_link, GRID, ["mean_manipulability", "reach"], samples=40_000)
    l1, l2 = np.array(result.params["l1"]), np.array(result.params["l2"])
    assert result.scores["mean_manipulability"] == pytest.approx(l1 * l2 * 2 / np.pi, rel=2e-2)
    assert result.scores["reach"] == pytest.approx(l1 + l2, rel=1e-3)
    assert result.best_params == {"l1": 1.0, "l2": 1.0}
    table = result.table()
    assert list(np.asarray(table["best"])).count(True) == 1
    shortest = design.sweep(two_link, GRID, ["reach"], maximize=False)
    assert shortest.best_params == {"l1": 0.5, "l2": 0.25}


def test_the_cluster_gives_the_local_table(cluster) -> None:
    _, client = cluster
    local = design.sweep(two_link, GRID, ["mean_manipulability", "reach"])
    remote = design.sweep(two_link, GRID, ["mean_manipulability", "reach"], scheduler=client)
    for name in local.scores:
        assert np.array_equal(local.scores[name], remote.scores[name])
    assert local.params == remote.params and local.best == remote.best


def test_a_worker_killed_mid_sweep_loses_no_result(cluster) -> None:
    _, client = cluster
    grid = {"l1": np.linspace(0.5, 1.0, 6).tolist(), "l2": np.linspace(0.2, 1.0, 5).tolist()}
    out: dict[str, design.SweepResult] = {}
    run = threading.Thread(
        target=lambda: out.setdefault("r", design.sweep(two_link, grid, [slow_reach], scheduler=client))
    )
    pids = client.run(os.getpid)
    run.start()
    time.sleep(0.4)
    assert run.is_alive()  # mid-sweep
    os.kill(pids[sorted(pids)[0]], signal.SIGKILL)  # its nanny starts a new worker
    run.join(timeout=60)
    client.wait_for_workers(2, timeout=30)
    assert set(client.run(os.getpid).values()) != set(pids.values())  # one worker was replaced
    result = out["r"]
    assert result.chunks > 2
    l1, l2 = np.array(result.params["l1"]), np.array(result.params["l2"])
    assert result.scores["slow_reach"] == pytest.approx(l1 + l2, rel=1e-3)


def test_configurations_stay_in_dask_arrays_through_fk(cluster) -> None:
    _, client = cluster
    puma = js.models.puma560()
    q = np.random.default_rng(3).uniform(-1, 1, (6_000, puma.n))
    Q = da.from_array(q, chunks=(1_000, puma.n))
    T = da.map_blocks(puma.fk, Q, dtype=float, drop_axis=1, new_axis=[1, 2], chunks=(Q.chunks[0], (4,), (4,)))
    assert np.array_equal(client.compute(T).result(), puma.fk(q))


def test_bad_sweeps_say_what_is_wrong() -> None:
    with pytest.raises(KeyError, match="unknown metric"):
        design.sweep(two_link, GRID, ["beauty"])
    with pytest.raises(ValueError, match="rank_by"):
        design.sweep(two_link, GRID, ["reach"], rank_by="mean_manipulability")
    with pytest.raises(TypeError, match="sequence"):
        design.sweep(two_link, {"l1": 1.0, "l2": [1.0]}, ["reach"])


def test_the_sweep_command_runs_a_scenario_here_and_on_the_cluster(cluster, tmp_path, capsys) -> None:
    from jointspace.cli import main

    scenario = Path(__file__).parent.parent / "examples" / "sweep_2r.toml"
    assert main(["sweep", str(scenario), "--csv", str(tmp_path / "t.csv")]) == 0
    here = capsys.readouterr().out
    assert "best by mean_manipulability (largest): l1 = 1, l2 = 0.75" in here
    assert (tmp_path / "t.csv").read_text().count("\n") == 10
    c, _ = cluster
    assert main(["sweep", str(scenario), "--scheduler", c.scheduler_address]) == 0
    there = capsys.readouterr().out
    assert there.splitlines()[1:] == here.splitlines()[1:-1]  # the same table and best design


def test_a_bad_scenario_says_what_is_wrong(tmp_path, capsys) -> None:
    from jointspace.cli import main

    bad = tmp_path / "bad.toml"
    bad.write_text('[robot]\ndh = [{ a = "l1", alpha = 0, d = 0, theta = 0 }]\n[grid]\nl2 = [1.0]\n')
    assert main(["sweep", str(bad)]) == 2
    assert "l1" in capsys.readouterr().err
    bad.write_text('[robot]\ndh = [{ a = 1, alpha = 0, d = 0, theta = 0 }]\n[sweep]\nmetrics = ["beauty"]\n')
    assert main(["sweep", str(bad)]) == 2
    assert "unknown metric" in capsys.readouterr().err


def test_a_sweep_reports_its_progress_up_to_every_design(cluster) -> None:
    _, client = cluster
    for scheduler in (None, client):
        seen: list[tuple[int, int]] = []
        design.sweep(
            two_link, GRID, ["reach"], scheduler=scheduler, progress=lambda d, t, s=seen: s.append((d, t))
        )
        assert seen[-1] == (9, 9) and [d for d, _ in seen] == sorted(d for d, _ in seen)
