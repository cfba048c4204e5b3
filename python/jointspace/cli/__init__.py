"""The ``jointspace`` command line.

Each subcommand lives in its own module with ``register(subparsers)``; its handler returns an
exit code. Errors from the library print as one line, not a traceback.
"""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence

from ..exceptions import JointspaceError

#: Subcommand modules, in the order ``--help`` lists them.
COMMANDS = ["models", "kinematics", "ik", "trajectory", "simulate", "sweep", "report", "view", "demo"]


def build_parser() -> argparse.ArgumentParser:
    """The argument parser with every subcommand."""
    parser = argparse.ArgumentParser(
        prog="jointspace",
        description="Robot manipulators after Craig's course: models, kinematics, Jacobians and more.",
        epilog="Angles on the command line are in degrees unless --rad is given. "
        "Run 'jointspace COMMAND --help' for a command's options.",
    )
    from .. import __version__

    parser.add_argument("--version", action="version", version=f"jointspace {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for name in COMMANDS:
        importlib.import_module(f"{__name__}.{name}").register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Runs the command line; returns the exit code."""
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.handler(args) or 0)
    except JointspaceError as error:
        print(f"jointspace {args.command}: error: {error}", file=sys.stderr)
        return 2
    except BrokenPipeError:
        return 0
