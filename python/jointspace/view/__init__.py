"""A 3-D view of a robot in the browser: three.js page, teach pendant, IK target gizmo.

``show(robot, q)`` starts a local server (127.0.0.1, a free port) whose JSON API calls the
core, opens the page in a browser and returns the :class:`ViewServer` (``.url``,
``.close()``); in Jupyter the returned server displays inline as an iframe (when the
browser runs on the kernel's machine). The command line has ``jointspace view ROBOT|URDF``.

The arm is drawn as link cylinders between consecutive frame origins and joint discs along
the joint axes; URDF meshes are a later step.
"""

from __future__ import annotations

import webbrowser
from typing import Any

from .server import ViewServer

__all__ = ["ViewServer", "show"]


def show(
    robot: Any, q: Any = None, port: int = 0, open_browser: bool = True, trajectory: Any = None
) -> ViewServer:
    """Serves the viewer for ``robot`` (at ``q``, default zeros) from a background thread and
    opens it in the default browser unless ``open_browser`` is false; returns the server
    (``.url``, ``.close()``). ``trajectory`` (a sampled trajectory or simulation result with
    ``.t`` and ``.q``, a ``(t, q)`` pair, or a trajectory, sampled at 200 points) adds a
    playback bar."""
    server = ViewServer(robot, q, port=port, trajectory=trajectory)
    if open_browser:
        webbrowser.open(server.url)
    return server
