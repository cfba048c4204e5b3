"""Design analysis, side by side (course §10):

- workspace sampling throughput, configurations per second on both cores: jointspace's
  ``robot.workspace`` (Rust, rayon) against a Python loop over Pinocchio's FK binning the same
  number of tool positions into the same voxel size (the Puma 560 rebuilt in Pinocchio from
  its joint placements);
- a sweep of 1,000 planar 2R designs (mean manipulability and reach, 2,000 samples each):
  the wall time on this machine, and on a 2-worker ``distributed.LocalCluster`` with its
  start-up overhead apart.

Run: ``python benchmarks/bench_design.py``. The machine may be loaded: compare within a run.
"""

from __future__ import annotations

import time

import numpy as np

import jointspace as js
from jointspace import design

try:
    import pinocchio as pin

    from bench_dynamics import pinocchio_twin
except ImportError:  # pragma: no cover
    pin = None


def median_time(f, repeats: int = 5) -> float:
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        f()
        times.append(time.perf_counter() - start)
    return float(np.median(times))


def workspace_throughput(samples: int = 1_000_000, peer_samples: int = 100_000, voxel: float = 0.05) -> None:
    puma = js.models.puma560()
    ours = median_time(lambda: puma.workspace(samples=samples, voxel=voxel))
    print(f"jointspace robot.workspace: {samples / ours / 1e6:.2f} M configurations/s ({samples} samples)")
    if pin is None:
        print("pinocchio not installed: no peer")
        return
    model = pinocchio_twin(puma)
    data = model.createData()
    ranges = puma.sample_ranges
    q = np.random.default_rng(0).uniform(ranges[:, 0], ranges[:, 1], size=(peer_samples, puma.n))

    def loop() -> int:
        cells = set()
        for row in q:
            pin.forwardKinematics(model, data, row)
            p = data.oMi[puma.n].translation
            cells.add((int(p[0] // voxel), int(p[1] // voxel), int(p[2] // voxel)))
        return len(cells)

    theirs = median_time(loop, repeats=3)
    print(f"Python loop over Pinocchio FK + binning: {peer_samples / theirs / 1e6:.3f} M configurations/s")
    print(f"ratio: {(samples / ours) / (peer_samples / theirs):.0f}x")


def sweep_wall_time(designs: int = 1000) -> None:
    arm = design.DhTemplate(
        [{"a": "l1", "alpha": 0, "d": 0, "theta": 0}, {"a": "l2", "alpha": 0, "d": 0, "theta": 0}]
    )
    side = int(np.sqrt(designs))
    grid = {"l1": np.linspace(0.3, 1.0, side).tolist(), "l2": np.linspace(0.2, 1.0, designs // side).tolist()}
    start = time.perf_counter()
    local = design.sweep(arm, grid, ["mean_manipulability", "reach"])
    print(f"sweep of {len(local)} designs here: {time.perf_counter() - start:.2f} s ({local.chunks} chunks)")
    try:
        from distributed import Client, LocalCluster
    except ImportError:  # pragma: no cover
        print("distributed not installed: no cluster run")
        return
    start = time.perf_counter()
    with (
        LocalCluster(n_workers=2, threads_per_worker=1, dashboard_address=None) as cluster,
        Client(cluster) as client,
    ):
        up = time.perf_counter() - start
        start = time.perf_counter()
        remote = design.sweep(arm, grid, ["mean_manipulability", "reach"], scheduler=client)
        run = time.perf_counter() - start
    same = all(np.array_equal(local.scores[m], remote.scores[m]) for m in local.scores)
    where = f"on a 2-worker LocalCluster: {run:.2f} s in {remote.chunks} tasks"
    print(f"{where} (+ {up:.2f} s to start it); same table: {same}")


if __name__ == "__main__":
    workspace_throughput()
    sweep_wall_time()
