"""``jointspace view``: the robot in a 3-D browser page (teach pendant, IK target gizmo)."""

from __future__ import annotations

import argparse
import contextlib
import webbrowser

from .common import add_q_arguments, joint_values, load_robot


def register(sub: argparse._SubParsersAction) -> None:
    view = sub.add_parser(
        "view",
        help="a 3-D view of the robot in the browser, with a teach pendant and an IK target",
        description="Serve a three.js view of the robot on 127.0.0.1 (offline: no CDN) and open it in "
        "the browser; serves until Ctrl-C. Sliders move the joints, a gizmo at the tool sets an IK target.",
    )
    view.add_argument(
        "robot", metavar="ROBOT", help="a zoo robot name (see 'jointspace models') or a .urdf file"
    )
    add_q_arguments(view)
    view.add_argument("--port", type=int, default=0, help="port to listen on (default: a free one)")
    view.add_argument("--no-browser", action="store_true", help="print the URL only; do not open a browser")
    view.set_defaults(handler=run_view)


def run_view(args: argparse.Namespace) -> int:
    from ..view import ViewServer

    robot = load_robot(args.robot)
    q = joint_values(robot, args)
    server = ViewServer(robot, q, port=args.port, start=False)
    print(f"jointspace view: {robot.name} at {server.url} (Ctrl-C to stop)", flush=True)
    if not args.no_browser:
        webbrowser.open(server.url)
    with contextlib.suppress(KeyboardInterrupt):  # Ctrl-C ends the command with exit code 0
        server.serve_forever()
    return 0
