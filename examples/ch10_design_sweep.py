"""Course §10, design: sweep the planar 2R arm's link lengths for manipulability and reach,
here and on a Dask cluster (the same table), and keep a large batch of configurations in a
Dask array through robot.fk.

Run: python examples/ch10_design_sweep.py   (needs pip install 'jointspace[design]')
"""

import dask.array as da
import numpy as np
from distributed import Client, LocalCluster

import jointspace as js
from jointspace import design

two_link = design.DhTemplate(
    [{"a": "l1", "alpha": 0, "d": 0, "theta": 0}, {"a": "l2", "alpha": 0, "d": 0, "theta": 0}], name="2R"
)
grid = {"l1": [0.5, 0.75, 1.0], "l2": [0.25, 0.5, 0.75]}

if __name__ == "__main__":
    here = design.sweep(two_link, grid, ["mean_manipulability", "reach"])
    print(here)  # w̄ = l1 l2 · 2/π: the longest links win
    with LocalCluster(n_workers=2, threads_per_worker=1) as cluster, Client(cluster) as client:
        there = design.sweep(two_link, grid, ["mean_manipulability", "reach"], scheduler=client)
        print(
            "same table on the cluster:",
            all(np.array_equal(here.scores[m], there.scores[m]) for m in here.scores),
        )
        puma = js.models.puma560()
        Q = da.random.uniform(-1, 1, size=(200_000, puma.n), chunks=(20_000, puma.n))
        T = da.map_blocks(
            puma.fk, Q, dtype=float, drop_axis=1, new_axis=[1, 2], chunks=(Q.chunks[0], (4,), (4,))
        )
        print("mean tool height over 200 000 configurations:", float(T[:, 2, 3].mean().compute()))
