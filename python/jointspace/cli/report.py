"""``jointspace report ROBOT|URDF -o report.html``: a design report (workspace, dexterity, length
sum, payload, gravity torques, IK solution counts, a demo trajectory's torques) as one
self-contained HTML file."""

from __future__ import annotations

import argparse
import sys

from .common import ProgressLine, load_robot


def register(sub: argparse._SubParsersAction) -> None:
    parser = sub.add_parser(
        "report",
        help="a design report of a robot as one self-contained HTML file",
        description="Sample the workspace and write a design report (summary table, DH tables, limits, "
        "inertias, workspace sections, dexterity maps, IK solution counts, gravity and payload, a demo "
        "trajectory's torques) as one HTML file with every figure inlined.",
    )
    parser.add_argument(
        "robot", metavar="ROBOT", help="a zoo robot name (see 'jointspace models') or a URDF path"
    )
    parser.add_argument(
        "-o", "--output", default="report.html", help="the HTML file to write (default: %(default)s)"
    )
    parser.add_argument(
        "--samples", type=int, default=200_000, help="joint samples for the workspace (default: %(default)s)"
    )
    parser.add_argument("--seed", type=int, default=0, help="the random seed (default: %(default)s)")
    parser.add_argument("--quiet", action="store_true", help="print nothing but errors")
    parser.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    from ..exceptions import JointspaceError
    from ..report import build_report

    if args.samples < 100:
        raise JointspaceError(f"--samples is {args.samples}; give at least 100")
    robot = load_robot(args.robot)
    progress = ProgressLine(sys.stdout, enabled=not args.quiet and sys.stdout.isatty())
    report = build_report(robot, samples=args.samples, seed=args.seed, progress=progress)
    progress.show("drawing the figures ...")
    path = report.write(args.output)
    progress.done()
    if not args.quiet:
        s = report.summary
        unit = "m²" if s.planar else "m³"
        print(
            f"{robot.name}: reachable volume {s.reachable_volume:.4g} ± {s.volume_error:.2g} {unit}, "
            f"GCI {s.gci:.3f}, Q_L {s.structural_length_index:.3f}"
        )
        print(f"wrote {path}")
    return 0
