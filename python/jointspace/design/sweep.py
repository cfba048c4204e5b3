"""Design sweeps (course §10): build a robot for every point of a parameter grid, score it by
the chosen metrics, and mark the best — on this machine's cores, or on a Dask cluster.

A design is evaluated by ``make_robot(**params)`` and then each metric ``f(robot, samples,
seed)``; the work goes out in chunks of designs sized so that each task takes about
``task_seconds`` (Dask's overhead per task is a few milliseconds), and the results come back
in grid order, so the table is the same wherever it ran. Robots pickle by value
(``Model.to_json``), so a ``make_robot`` may close over one.
"""

from __future__ import annotations

import itertools
import math
import os
import threading
import time
from collections.abc import Callable, Mapping, Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .metrics import Metric, resolve


@dataclass
class SweepResult:
    """The designs, their scores and the best one.

    ``params``: the grid's values per parameter, one entry per design; ``scores``: per metric,
    one float per design; ``best``: the index of the design that ranks first by ``rank_by``
    (largest, or smallest with ``maximize=False``); ``chunks``: how many tasks the designs went
    out in; ``seconds``: the wall time.
    """

    params: dict[str, list[Any]]
    scores: dict[str, np.ndarray]
    rank_by: str
    maximize: bool
    best: int
    chunks: int
    seconds: float
    metrics: list[str] = field(default_factory=list)

    def __len__(self) -> int:
        return len(self.scores[self.rank_by])

    @property
    def best_params(self) -> dict[str, Any]:
        """The parameters of the best design."""
        return {name: values[self.best] for name, values in self.params.items()}

    def table(self) -> Any:
        """A pandas DataFrame (one row per design, a ``best`` column) if pandas is installed,
        else a dict of arrays with the same columns."""
        columns: dict[str, Any] = {name: np.asarray(values) for name, values in self.params.items()}
        columns.update(self.scores)
        columns["best"] = np.arange(len(self)) == self.best
        try:
            import pandas as pd
        except ImportError:
            return columns
        return pd.DataFrame(columns)

    def __str__(self) -> str:
        names = list(self.params) + self.metrics
        lines = ["  ".join(f"{n:>14s}" for n in names) + "  best"]
        for k in range(len(self)):
            row = [self.params[n][k] for n in self.params] + [self.scores[m][k] for m in self.metrics]
            cells = "  ".join(f"{v:>14.6g}" if isinstance(v, (int, float)) else f"{v!s:>14}" for v in row)
            lines.append(cells + ("  *" if k == self.best else ""))
        return "\n".join(lines)


def grid_points(grid: Mapping[str, Sequence[Any]] | Sequence[Mapping[str, Any]]) -> list[dict[str, Any]]:
    """Every design of ``grid``: the Cartesian product of a mapping of parameter → values (in
    the mapping's order, the last parameter varying fastest), or a sequence of parameter dicts
    as given."""
    if isinstance(grid, Mapping):
        names = list(grid)
        for name in names:
            if isinstance(grid[name], (str, bytes)) or not isinstance(grid[name], Sequence | np.ndarray):
                raise TypeError(f"grid[{name!r}] must be a sequence of values, got {grid[name]!r}")
        return [dict(zip(names, values, strict=True)) for values in itertools.product(*grid.values())]
    points = [dict(p) for p in grid]
    if points and any(set(p) != set(points[0]) for p in points):
        raise ValueError("every design of a grid given as a list must set the same parameters")
    return points


def _evaluate(
    make_robot: Callable[..., Any],
    designs: list[dict[str, Any]],
    metrics: list[Metric],
    samples: int,
    seed: int,
) -> list[list[float]]:
    """The scores of a chunk of designs: one row per design, one column per metric."""
    rows = []
    for params in designs:
        robot = make_robot(**params)
        rows.append([float(metric(robot, samples, seed)) for metric in metrics])
    return rows


def _chunks(items: list[Any], size: int) -> list[list[Any]]:
    return [items[k : k + size] for k in range(0, len(items), size)]


class _Progress:
    """Counts finished designs and tells ``callback(done, total)``, from any thread."""

    def __init__(self, callback: Callable[[int, int], None] | None, total: int) -> None:
        self.callback, self.total, self.done = callback, total, 0
        self.lock = threading.Lock()

    def add(self, n: int) -> None:
        if self.callback is None:
            return
        with self.lock:
            self.done += n
            self.callback(self.done, self.total)


def _counter(report: _Progress, n: int) -> Callable[[Any], None]:
    """A future's done-callback adding its chunk's ``n`` designs to ``report``."""
    return lambda _future: report.add(n)


def _run_on(
    client: Any,
    make_robot: Callable[..., Any],
    pieces: list[list[dict[str, Any]]],
    functions: list[Metric],
    samples: int,
    seed: int,
    report: _Progress,
) -> list[Any]:
    """The chunks' scores from the cluster, in chunk order."""
    from distributed import as_completed

    futures = [client.submit(_evaluate, make_robot, p, functions, samples, seed, pure=False) for p in pieces]
    sizes = {f.key: len(p) for f, p in zip(futures, pieces, strict=True)}
    for future in as_completed(futures):
        report.add(sizes[future.key])
    return client.gather(futures)


def _gather_on(scheduler: Any, tasks: Callable[[Any], list[Any]]) -> list[Any]:
    """``tasks(client)`` on a ``distributed.Client``: the one given, or one connected to the
    scheduler address for this call only."""
    from distributed import Client

    if isinstance(scheduler, Client):
        return tasks(scheduler)
    with Client(scheduler) as client:
        return tasks(client)


def sweep(
    make_robot: Callable[..., Any],
    grid: Mapping[str, Sequence[Any]] | Sequence[Mapping[str, Any]],
    metrics: Sequence[str | Metric] = ("mean_manipulability",),
    *,
    rank_by: str | None = None,
    maximize: bool = True,
    samples: int = 2000,
    seed: int = 0,
    scheduler: Any = None,
    task_seconds: float = 0.1,
    progress: Callable[[int, int], None] | None = None,
) -> SweepResult:
    """Scores ``make_robot(**params)`` for every design of ``grid`` by ``metrics`` (names from
    ``jointspace.design.METRICS`` or functions ``f(robot, samples, seed) -> float``) and marks
    the best by ``rank_by`` (default the first metric).

    ``samples`` and ``seed``: of the sampled metrics (the same for every design).
    ``scheduler``: None runs on this machine's cores (threads: the Rust calls release the
    GIL); a Dask scheduler address (``"tcp://host:8786"``) or a ``distributed.Client`` runs on
    that cluster, in tasks of about ``task_seconds`` each (timed on the first design, here),
    retried by Dask if a worker dies. The result is the same either way. ``progress``: called
    as ``progress(done, total)`` (designs) as the work comes back.
    """
    start = time.perf_counter()
    named = [resolve(m) for m in metrics]
    if not named:
        raise ValueError("give at least one metric")
    names = [n for n, _ in named]
    functions = [f for _, f in named]
    rank_by = rank_by or names[0]
    if rank_by not in names:
        raise ValueError(f"rank_by={rank_by!r} is not one of the metrics {names}")
    designs = grid_points(grid)
    if not designs:
        raise ValueError("the grid has no designs")
    first_start = time.perf_counter()
    first = _evaluate(make_robot, designs[:1], functions, samples, seed)
    per_design = max(time.perf_counter() - first_start, 1e-6)
    rest = designs[1:]
    report = _Progress(progress, len(designs))
    report.add(1)
    if scheduler is None:
        workers = os.cpu_count() or 1
        size = max(1, math.ceil(len(rest) / (4 * workers))) if rest else 1
        pieces = _chunks(rest, size)
        with ThreadPoolExecutor(max_workers=workers) as pool:
            futures = [pool.submit(_evaluate, make_robot, c, functions, samples, seed) for c in pieces]
            for future, piece in zip(futures, pieces, strict=True):
                future.add_done_callback(_counter(report, len(piece)))
            parts = [f.result() for f in futures]
    else:
        size = max(1, math.ceil(task_seconds / per_design))
        pieces = _chunks(rest, size)
        parts = _gather_on(
            scheduler, lambda client: _run_on(client, make_robot, pieces, functions, samples, seed, report)
        )
    rows = first + [row for part in parts for row in part]
    scores = {name: np.array([row[k] for row in rows]) for k, name in enumerate(names)}
    ranked = scores[rank_by] if maximize else -scores[rank_by]
    params = {name: [d[name] for d in designs] for name in designs[0]}
    return SweepResult(
        params=params,
        scores=scores,
        rank_by=rank_by,
        maximize=maximize,
        best=int(np.nanargmax(ranked)),
        chunks=1 + len(pieces),
        seconds=time.perf_counter() - start,
        metrics=names,
    )
