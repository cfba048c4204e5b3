"""The viewer's HTTP server: its own static files and a small JSON API over the Rust core.

Bound to 127.0.0.1 on a free port (port 0 by default). Every number is computed by the core
(``Robot.fk``, ``fk_all``, ``manipulability``, ``ik_all``, ``ik``); this module only
translates JSON to numpy and back. Python floats go out as their shortest round-tripping
``repr``, so the page sees the core's numbers bit for bit.

Requests whose ``Host`` header is not ``127.0.0.1:PORT`` or ``localhost:PORT`` get a 403
(DNS rebinding). Routes (anything else is a 404):

- ``GET /`` and the files under ``static/`` (a fixed table built at start-up, never a path
  joined from the request, so no traversal);
- ``GET /api/robot``: name, n, joint names and kinds, limits, the configuration and its
  geometry (link frames ⁰Tᵢ, tool pose, manipulability);
- ``GET /api/trajectory``: the trajectory to play back (times, q, and batched tool poses,
  frames, manipulability), empty without one;
- ``POST /api/fk {"q": [...]}``: tool pose, link frames, manipulability at q;
- ``POST /api/ik {"T": 4x4, "q0": [...]}``: every closed-form solution inside the limits
  (``ik_all``), or the numeric ``ik`` result when the robot has no closed form, with a message
  when there is none.
"""

from __future__ import annotations

import json
import math
import mimetypes
import threading
from http import HTTPStatus
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path
from typing import Any
from urllib.parse import urlsplit

import numpy as np

from ..exceptions import JointspaceError

STATIC = Path(__file__).with_name("static")

#: Largest request body the API reads (a pose and a joint vector are well under 2 kB).
MAX_BODY = 64 * 1024


def _static_table() -> dict[str, tuple[bytes, str]]:
    """URL path -> (content, MIME type) for every file under ``static/``, read once."""
    table: dict[str, tuple[bytes, str]] = {}
    for file in sorted(STATIC.rglob("*")):
        if not file.is_file() or file.name.startswith("."):
            continue
        url = "/" + file.relative_to(STATIC).as_posix()
        kind = mimetypes.guess_type(file.name)[0] or "application/octet-stream"
        if file.suffix == ".js":
            kind = "text/javascript"
        if kind.startswith("text/"):
            kind += "; charset=utf-8"
        table[url] = (file.read_bytes(), kind)
    table["/"] = table["/index.html"]
    return table


def _finite_or_none(x: float) -> float | None:
    return float(x) if math.isfinite(x) else None


def _samples(trajectory: Any, n: int) -> tuple[np.ndarray, np.ndarray] | None:
    """``(t, q)`` of a trajectory to play back: anything with ``.t`` (k,) and ``.q`` (k, n)
    (a sampled trajectory, a simulation result), a ``(t, q)`` pair, or a trajectory with
    ``.sampled(count)`` (sampled at 200 points)."""
    if trajectory is None:
        return None
    if not hasattr(trajectory, "q") and hasattr(trajectory, "sampled"):
        trajectory = trajectory.sampled(200)
    t, q = (trajectory.t, trajectory.q) if hasattr(trajectory, "q") else trajectory
    t = np.asarray(t, dtype=np.float64).ravel()
    q = np.asarray(q, dtype=np.float64)
    if q.ndim != 2 or q.shape != (t.size, n):
        raise ValueError(f"trajectory q has shape {q.shape}, expected ({t.size}, {n}) for its {t.size} times")
    return t, q


class ViewerApi:
    """The JSON API of one robot: each method makes the core calls and returns plain data."""

    def __init__(self, robot: Any, q: Any = None, trajectory: Any = None) -> None:
        self.robot = robot
        self.q = np.zeros(robot.n) if q is None else np.asarray(q, dtype=np.float64).reshape(robot.n)
        self.trajectory = _samples(trajectory, robot.n)
        # Joint i (1-based) turns about the z axis of frame i in the uniform joint model (modified
        # DH, URDF); in standard DH its axis is z of frame i-1. The disc goes on that frame.
        standard = getattr(robot, "dh_convention", None) == "standard"
        self.joint_frames = [i - 1 if standard else i for i in range(1, robot.n + 1)]

    def _q(self, value: Any, what: str = "q") -> np.ndarray:
        q = np.asarray(value, dtype=np.float64)
        if q.shape != (self.robot.n,):
            raise ValueError(f"{what} has shape {q.shape}, expected ({self.robot.n},)")
        if not np.all(np.isfinite(q)):
            raise ValueError(f"{what} has a value that is not finite")
        return q

    def geometry(self, q: np.ndarray) -> dict[str, Any]:
        """Tool pose, link frames 0..n and manipulability at q, from the core."""
        return {
            "q": q.tolist(),
            "T": self.robot.fk(q).tolist(),
            "frames": self.robot.fk_all(q).tolist(),
            "manipulability": float(self.robot.manipulability(q)),
        }

    def robot_info(self) -> dict[str, Any]:
        r = self.robot
        qlim = np.asarray(r.qlim, dtype=np.float64)
        return {
            "name": r.name,
            "n": r.n,
            "joint_names": list(r.joint_names),
            "joint_kinds": list(r.joint_kinds),
            "qlim": [[_finite_or_none(lo), _finite_or_none(hi)] for lo, hi in qlim],
            "joint_frames": self.joint_frames,
            "ik_family": r.ik_family,
            "trajectory_samples": 0 if self.trajectory is None else int(self.trajectory[0].size),
            **self.geometry(self.q),
        }

    def trajectory_info(self) -> dict[str, Any]:
        """The trajectory's times, joint values and, batched in the core, its tool poses, link
        frames and manipulability at every sample (empty lists when there is none)."""
        if self.trajectory is None:
            return {"t": [], "q": [], "T": [], "frames": [], "manipulability": []}
        t, q = self.trajectory
        return {
            "t": t.tolist(),
            "q": q.tolist(),
            "T": self.robot.fk(q).tolist(),
            "frames": self.robot.fk_all(q).tolist(),
            "manipulability": np.asarray(self.robot.manipulability(q), dtype=np.float64).tolist(),
        }

    def fk(self, body: dict[str, Any]) -> dict[str, Any]:
        return self.geometry(self._q(body.get("q")))

    def ik(self, body: dict[str, Any]) -> dict[str, Any]:
        T = np.asarray(body.get("T"), dtype=np.float64)
        if T.shape != (4, 4) or not np.all(np.isfinite(T)):
            raise ValueError(f"T has shape {T.shape}, expected a finite (4, 4) pose")
        q0 = self._q(body["q0"], "q0") if body.get("q0") is not None else self.q
        if self.robot.ik_family is not None:
            sols = self.robot.ik_all(T, q0=q0)
            q = np.asarray(sols.q, dtype=np.float64).reshape(-1, self.robot.n)
            method = f"closed form ({self.robot.ik_family})"
            reason = sols.reason
        else:
            sol = self.robot.ik(T, q0)
            q = np.asarray(sol.q, dtype=np.float64).reshape(1, self.robot.n)
            if not sol.success:
                q = q[:0]
            method = "numeric (ik, method='auto')"
            reason = sol.reason
        solutions = [{"q": qi.tolist(), **self.geometry(qi)} for qi in q]
        message = "" if solutions else f"no solution: {reason}"
        return {"method": method, "reason": reason, "message": message, "solutions": solutions}


class _Handler(BaseHTTPRequestHandler):
    server: ViewerHttpServer
    server_version = "jointspace-view"

    def log_message(self, format: str, *args: Any) -> None:  # quiet unless asked
        if self.server.verbose:
            super().log_message(format, *args)

    def _send(self, status: int, body: bytes, kind: str) -> None:
        self.send_response(status)
        self.send_header("Content-Type", kind)
        self.send_header("Content-Length", str(len(body)))
        self.send_header("Cache-Control", "no-store")
        self.send_header("X-Content-Type-Options", "nosniff")
        self.end_headers()
        if self.command != "HEAD":
            self.wfile.write(body)

    def _json(self, status: int, data: Any) -> None:
        self._send(status, json.dumps(data, allow_nan=False).encode(), "application/json")

    def _not_found(self) -> None:
        self._json(HTTPStatus.NOT_FOUND, {"error": "not found"})

    def _path(self) -> str:
        # The raw request path, not decoded: "/%2e%2e/x" is simply not in the table.
        return urlsplit(self.path).path

    def _host_allowed(self) -> bool:
        # Only the page's own origin: a foreign Host header is a DNS-rebinding attempt.
        port = self.server.server_address[1]
        if self.headers.get("Host") in {f"127.0.0.1:{port}", f"localhost:{port}"}:
            return True
        self._json(HTTPStatus.FORBIDDEN, {"error": "unexpected Host header"})
        return False

    def do_GET(self) -> None:
        if not self._host_allowed():
            return
        path = self._path()
        if path == "/api/robot":
            self._json(HTTPStatus.OK, self.server.api.robot_info())
            return
        if path == "/api/trajectory":
            self._json(HTTPStatus.OK, self.server.api.trajectory_info())
            return
        entry = self.server.static.get(path)
        if entry is None:
            self._not_found()
            return
        self._send(HTTPStatus.OK, *entry)

    do_HEAD = do_GET

    def do_POST(self) -> None:
        if not self._host_allowed():
            return
        routes = {"/api/fk": self.server.api.fk, "/api/ik": self.server.api.ik}
        route = routes.get(self._path())
        if route is None:
            self._not_found()
            return
        try:
            length = int(self.headers.get("Content-Length", "0"))
            if not 0 <= length <= MAX_BODY:
                raise ValueError(f"request body of {length} bytes (at most {MAX_BODY})")
            body = json.loads(self.rfile.read(length) or b"{}")
            if not isinstance(body, dict):
                raise ValueError("the request body must be a JSON object")
            result = route(body)
        except (ValueError, TypeError, KeyError, JointspaceError) as error:
            self._json(HTTPStatus.BAD_REQUEST, {"error": str(error)})
            return
        self._json(HTTPStatus.OK, result)


class ViewerHttpServer(ThreadingHTTPServer):
    daemon_threads = True

    def __init__(self, api: ViewerApi, host: str, port: int, verbose: bool = False) -> None:
        self.api = api
        self.static = _static_table()
        self.verbose = verbose
        super().__init__((host, port), _Handler)


class ViewServer:
    """A running viewer: ``url``, ``close()``; also a context manager.

    ``ViewServer(robot, q)`` binds 127.0.0.1 (a free port unless ``port`` is given) and serves
    from a daemon thread (``start()``, the default) or, with ``serve_forever()``, in the
    calling thread until Ctrl-C.
    """

    def __init__(
        self,
        robot: Any,
        q: Any = None,
        port: int = 0,
        start: bool = True,
        verbose: bool = False,
        trajectory: Any = None,
    ) -> None:
        self.robot = robot
        self.httpd = ViewerHttpServer(ViewerApi(robot, q, trajectory), "127.0.0.1", port, verbose)
        self.port = self.httpd.server_address[1]
        self.url = f"http://127.0.0.1:{self.port}/"
        self._thread: threading.Thread | None = None
        if start:
            self.start()

    def start(self) -> ViewServer:
        if self._thread is None:
            self._thread = threading.Thread(
                target=self.httpd.serve_forever, name="jointspace-view", daemon=True
            )
            self._thread.start()
        return self

    def serve_forever(self) -> None:
        try:
            self.httpd.serve_forever()
        finally:
            self.httpd.server_close()

    def close(self) -> None:
        if self._thread is not None:
            self.httpd.shutdown()
            self._thread.join()
            self._thread = None
        self.httpd.server_close()

    def __enter__(self) -> ViewServer:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def _repr_html_(self) -> str:
        """Jupyter shows the viewer inline (the browser must reach 127.0.0.1 of the kernel)."""
        return f'<iframe src="{self.url}" width="100%" height="560" style="border:0"></iframe>'

    def __repr__(self) -> str:
        return f"ViewServer({self.robot.name!r}, url={self.url!r})"
