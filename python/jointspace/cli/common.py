"""Helpers the subcommands share: loading a robot, reading joint values, printing arrays."""

from __future__ import annotations

import argparse
from collections.abc import Sequence
from typing import TextIO

import numpy as np

from .. import models
from ..exceptions import ShapeError
from ..robot import Robot


def add_robot_argument(parser: argparse.ArgumentParser) -> None:
    """Adds the positional ROBOT argument (a zoo name)."""
    parser.add_argument("robot", metavar="ROBOT", help="a zoo robot name (see 'jointspace models')")


def add_q_arguments(parser: argparse.ArgumentParser) -> None:
    """Adds ``--q`` (joint values) and ``--config`` (a named configuration) and ``--rad``."""
    group = parser.add_mutually_exclusive_group()
    group.add_argument(
        "--q",
        nargs="+",
        type=float,
        metavar="Q",
        help="joint values (deg for revolute joints, m for prismatic)",
    )
    group.add_argument(
        "--config", metavar="NAME", help="a named configuration such as qz, qr, qn (default: qz)"
    )
    parser.add_argument("--rad", action="store_true", help="read and print revolute joint values in radians")


def load_robot(name: str) -> Robot:
    """The zoo robot called ``name``, or the URDF file ``name`` (a path ending in .urdf)."""
    if name.lower().endswith(".urdf"):
        return Robot.from_urdf(name)
    return models.load(name)


def joint_values(robot: Robot, args: argparse.Namespace) -> np.ndarray:
    """The joint vector the user gave (``--q`` in degrees unless ``--rad``; ``--config``)."""
    if args.q is None:
        return robot.configuration(args.config or "qz")
    q = np.asarray(args.q, dtype=float)
    if q.shape != (robot.n,):
        raise ShapeError(f"--q has {q.size} values, expected {robot.n} for {robot.name}")
    if not args.rad:
        revolute = np.array([k == "revolute" for k in robot.joint_kinds])
        q = np.where(revolute, np.radians(q), q)
    return q


def format_q(robot: Robot, q: Sequence[float], rad: bool = False) -> str:
    """Joint values for printing: degrees for revolute joints unless ``rad``, metres for prismatic."""
    parts = []
    for kind, value in zip(
        robot.joint_kinds, np.where(np.abs(q) < 1e-9, 0.0, q), strict=False
    ):  # no "-0.000°"
        if kind == "revolute" and not rad:
            parts.append(f"{np.degrees(value):8.3f}°")
        elif kind == "revolute":
            parts.append(f"{value:8.4f}")
        else:
            parts.append(f"{value:7.4f} m")
    return "[" + ", ".join(parts) + "]"


def format_matrix(m: np.ndarray, indent: str = "  ", precision: int = 4) -> str:
    """A matrix as aligned rows of numbers."""
    width = precision + 7
    clean = np.where(np.abs(m) < 0.5 * 10.0**-precision, 0.0, m)  # no "-0.0000"
    return "\n".join(
        indent + " ".join(f"{v:{width}.{precision}f}" for v in row) for row in np.atleast_2d(clean)
    )


class ProgressLine:
    """A one-line text progress display on a terminal ("[3/6] manipulability maps ..."),
    silent when ``enabled`` is false."""

    def __init__(self, stream: TextIO, enabled: bool) -> None:
        self.stream = stream
        self.enabled = enabled
        self.width = 0

    def __call__(self, k: int, steps: int, what: str) -> None:
        self.show(f"[{k}/{steps}] {what} ...")

    def show(self, text: str) -> None:
        if not self.enabled:
            return
        pad = max(self.width - len(text), 0)
        self.stream.write("\r" + text + " " * pad)
        self.stream.flush()
        self.width = len(text)

    def done(self) -> None:
        if self.enabled and self.width:
            self.stream.write("\r" + " " * self.width + "\r")
            self.stream.flush()
            self.width = 0
