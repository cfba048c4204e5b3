"""``jointspace sweep SCENARIO.toml``: a design sweep over a DH family, locally or on a Dask
cluster, printed as a table with the best design marked.

The scenario::

    [robot]                      # a DH table whose entries may name parameters
    convention = "standard"
    name = "planar 2R"
    dh = [{ a = "l1", alpha = 0, d = 0, theta = 0 }, { a = "l2", alpha = 0, d = 0, theta = 0 }]

    [grid]                       # every combination is one design
    l1 = [0.5, 0.75, 1.0]
    l2 = [0.25, 0.5]

    [sweep]                      # all optional
    metrics = ["mean_manipulability", "reach"]
    rank_by = "mean_manipulability"
    maximize = true
    samples = 2000
    seed = 0
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

import tomllib

from .. import design
from ..design.template import DhTemplate
from ..exceptions import JointspaceError
from .common import ProgressLine

SWEEP_KEYS = {"metrics", "rank_by", "maximize", "samples", "seed"}


def register(sub: argparse._SubParsersAction) -> None:
    parser = sub.add_parser(
        "sweep",
        help="a design sweep over a DH family from a TOML scenario, locally or on a Dask cluster",
        description="Build every design of the scenario's [grid] from its [robot] DH template, score it "
        f"by the [sweep] metrics (known: {', '.join(sorted(design.METRICS))}) and print the table with the "
        "best design marked. The scenario's format is in 'python -m pydoc jointspace.cli.sweep'.",
    )
    parser.add_argument("scenario", help="the TOML scenario file")
    parser.add_argument(
        "--scheduler", help="a Dask scheduler address (tcp://host:8786); default: this machine"
    )
    parser.add_argument("--csv", help="also write the table to this CSV file")
    parser.add_argument("--quiet", action="store_true", help="no progress line")
    parser.set_defaults(handler=run)


def load_scenario(path: str | Path) -> tuple[DhTemplate, dict[str, list[Any]], dict[str, Any]]:
    """(template, grid, sweep options) of a scenario file, with errors that name the key."""
    try:
        text = Path(path).read_text()
    except OSError as error:
        raise JointspaceError(f"cannot read the scenario {path}: {error.strerror}") from None
    try:
        scenario = tomllib.loads(text)
    except tomllib.TOMLDecodeError as error:
        raise JointspaceError(f"{path}: not valid TOML: {error}") from None
    robot = scenario.get("robot", {})
    if not isinstance(robot.get("dh"), list) or not robot["dh"]:
        raise JointspaceError(f"{path}: [robot] needs a 'dh' list of rows (a, alpha, d, theta)")
    template = DhTemplate(
        robot["dh"], robot.get("convention", "standard"), robot.get("name", Path(path).stem)
    )
    grid = scenario.get("grid", {})
    unknown = [p for p in template.parameters if p not in grid]
    if unknown:
        raise JointspaceError(f"{path}: the DH table names {unknown}, which [grid] does not give values for")
    options = scenario.get("sweep", {})
    extra = set(options) - SWEEP_KEYS
    if extra:
        raise JointspaceError(f"{path}: unknown [sweep] keys {sorted(extra)}; known: {sorted(SWEEP_KEYS)}")
    return template, grid, options


def run(args: argparse.Namespace) -> int:
    template, grid, options = load_scenario(args.scenario)
    line = ProgressLine(sys.stdout, enabled=not args.quiet and sys.stdout.isatty())
    try:
        result = design.sweep(
            template,
            grid,
            scheduler=args.scheduler,
            progress=lambda done, total: line.show(f"[{done}/{total}] designs scored ..."),
            **options,
        )
    except (KeyError, ValueError, TypeError) as error:
        raise JointspaceError(f"{args.scenario}: {error}") from None
    finally:
        line.done()
    where = f"the Dask cluster at {args.scheduler}" if args.scheduler else "this machine"
    done = f"in {result.chunks} tasks, {result.seconds:.2f} s"
    print(f"{len(result)} designs of {template.name} on {where} {done}")
    print(result)
    best = ", ".join(f"{k} = {v:g}" for k, v in result.best_params.items())
    print(f"best by {result.rank_by} ({'largest' if result.maximize else 'smallest'}): {best}")
    if args.csv:
        columns = result.table()
        names = list(columns)
        rows = zip(*(list(columns[n]) for n in names), strict=True)
        Path(args.csv).write_text(
            ",".join(names) + "\n" + "\n".join(",".join(map(str, r)) for r in rows) + "\n"
        )
        print(f"saved {args.csv}")
    return 0
