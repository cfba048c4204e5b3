"""The browser viewer (``jointspace.view``), tested in a real headless Chromium (Debian's
``chromium``) through Playwright: the page draws the arm, the pose it reports is the core's FK
bit for bit (within 1e-9), the IK target's solutions reproduce the target, and the server
refuses every path that is not its own. Playwright comes from :func:`conftest.peer`, so a
missing one skips locally and fails under CI."""

from __future__ import annotations

import http.client
import json
import os
import signal
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import jointspace as js
from conftest import PEERS_REQUIRED, peer, random_q
from jointspace.view import ViewServer, show

sync_api = peer("playwright.sync_api")

CHROMIUM = os.environ.get("JOINTSPACE_CHROMIUM", "/usr/bin/chromium")
#: Headless Chromium renders WebGL with SwiftShader only when allowed to.
CHROMIUM_ARGS = ["--no-sandbox", "--enable-unsafe-swiftshader", "--use-angle=swiftshader"]
BACKGROUND = np.array([0x20, 0x24, 0x2B])  # scene.background in viewer.js
SHOT = Path("/tmp/view-shot.png")


@pytest.fixture(scope="module")
def puma() -> js.Robot:
    return js.models.load("puma560")


@pytest.fixture(scope="module")
def server(puma):
    with ViewServer(puma, puma.configuration("qn")) as running:
        yield running


@pytest.fixture(scope="module")
def browser():
    if not Path(CHROMIUM).exists():
        message = f"no Chromium at {CHROMIUM} (apt-get install chromium, or set JOINTSPACE_CHROMIUM)"
        if PEERS_REQUIRED:
            pytest.fail(message, pytrace=False)
        pytest.skip(message)
    with sync_api.sync_playwright() as playwright:
        chromium = playwright.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
        yield chromium
        chromium.close()


class Page:
    """A loaded viewer page and every console error or uncaught exception it produced."""

    def __init__(self, browser, url: str) -> None:
        self.errors: list[str] = []
        self.requests: list[str] = []
        self.page = browser.new_page(viewport={"width": 1200, "height": 800})
        self.page.on("request", lambda r: self.requests.append(r.url))
        self.page.on("console", lambda m: m.type == "error" and self.errors.append(m.text))
        self.page.on("pageerror", lambda e: self.errors.append(str(e)))
        self.page.goto(url)
        self.page.wait_for_function("window.jointspace && window.jointspace.ready", timeout=20_000)

    def js(self, expression: str, arg=None):
        return self.page.evaluate(expression, arg)


@pytest.fixture
def page(browser, server):
    loaded = Page(browser, server.url)
    yield loaded
    loaded.page.close()
    assert loaded.errors == []


def wrapped(a, b):
    """Revolute joint differences wrapped to (-pi, pi]."""
    return np.angle(np.exp(1j * (np.asarray(a) - np.asarray(b))))


def test_page_loads_without_console_errors_and_draws_the_arm(page, puma, server):
    page.js("() => window.jointspace.showFrames(true)")
    page.page.wait_for_timeout(200)
    page.page.screenshot(path=str(SHOT))
    image = _png_pixels(page.page.locator("#scene canvas").screenshot())
    h, w, _ = image.shape
    middle = image[h // 4 : 3 * h // 4, w // 4 : 3 * w // 4, :3].astype(int)
    differs = np.abs(middle - BACKGROUND).sum(axis=2) > 30
    # The arm (and the grid) cover part of the middle, not all of it.
    assert 0.01 < differs.mean() < 0.9
    assert page.page.title() == "jointspace view: puma560"
    # offline: every request went to the viewer's own server (no CDN)
    assert page.requests and all(url.startswith(server.url) for url in page.requests), page.requests
    assert page.js("() => window.jointspace.getJoints()") == puma.configuration("qn").tolist()
    assert page.errors == []


def _png_pixels(png: bytes) -> np.ndarray:
    import io

    from PIL import Image

    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB"))


def test_the_frames_toggle_draws_the_link_frames(page):
    canvas = page.page.locator("#scene canvas")
    before = _png_pixels(canvas.screenshot()).astype(int)
    page.page.locator("#frames-toggle").check()
    page.page.wait_for_timeout(200)
    after = _png_pixels(canvas.screenshot()).astype(int)
    changed = np.abs(after - before).sum(axis=2) > 30
    red = (after[..., 0] > 200) & (after[..., 1] < 90) & (after[..., 2] < 90)
    assert changed.mean() > 0.001 and (red & changed).sum() > 50  # the x axes (red) appeared
    page.page.locator("#frames-toggle").uncheck()
    page.page.wait_for_timeout(200)
    hidden = _png_pixels(canvas.screenshot()).astype(int)
    assert (np.abs(hidden - before).sum(axis=2) > 30).mean() < 1e-4  # back as before


def test_set_joints_reports_the_core_fk(page, puma):
    rng = np.random.default_rng(7)
    for q in random_q(rng, puma, 5):
        T = page.js("q => window.jointspace.setJoints(q)", q.tolist())
        np.testing.assert_allclose(T, puma.fk(q), rtol=0, atol=1e-9)
        np.testing.assert_allclose(page.js("() => window.jointspace.getToolPose()"), puma.fk(q), atol=1e-9)
        assert page.js("() => window.jointspace.getManipulability()") == pytest.approx(
            puma.manipulability(q), abs=1e-12
        )


def test_sliders_move_the_arm_in_degrees(page, puma):
    degrees = [30.0, -20.5, 40.25, 10.0, -60.0, 90.0]
    for j, value in enumerate(degrees, start=1):
        page.page.locator(f"#joint-{j}").fill(str(value))  # fires "input"
    T = page.js("() => window.jointspace.settled()")  # the pose once the last /api/fk is in
    q = np.array(page.js("() => window.jointspace.getJoints()"))
    np.testing.assert_allclose(np.degrees(q), degrees, atol=1e-9)
    np.testing.assert_allclose(T, puma.fk(q), atol=1e-9)
    assert page.page.locator("#joints output").first.inner_text() == "30.00°"


def test_set_target_gives_solutions_whose_fk_is_the_target(page, puma):
    rng = np.random.default_rng(3)
    for q in random_q(rng, puma, 4):
        T = puma.fk(q)
        result = page.js("T => window.jointspace.setTarget(T)", T.tolist())
        solutions = np.array(page.js("() => window.jointspace.solutions()"))
        assert len(solutions) == len(result["solutions"]) >= 1, result["message"]
        for qs in solutions:
            np.testing.assert_allclose(puma.fk(qs), T, rtol=0, atol=1e-9)
        # the configuration the target came from is one of them (revolute joints up to 2 pi)
        assert min(np.abs(wrapped(solutions, q)).max(axis=1)) < 1e-7
        # the arm is drawn at the first solution
        np.testing.assert_allclose(page.js("() => window.jointspace.getToolPose()"), T, atol=1e-9)


def test_buttons_step_through_the_solutions(page, puma):
    # the lefty/righty elbow pair of this pose are both inside the Puma's limits
    T = puma.fk(np.array([0.3, 0.4, -0.5, 0.2, 0.6, 0.1]))
    page.js("T => window.jointspace.setTarget(T)", T.tolist())
    k = len(page.js("() => window.jointspace.solutions()"))
    assert k >= 2
    assert page.page.locator("#sol-index").inner_text() == f"solution 1 of {k}"
    first = page.js("() => window.jointspace.getJoints()")
    page.page.locator("#sol-next").click()
    page.page.wait_for_function(f"document.getElementById('sol-index').textContent == 'solution 2 of {k}'")
    second = page.js("() => window.jointspace.getJoints()")
    assert np.abs(np.subtract(first, second)).max() > 1e-3
    np.testing.assert_allclose(page.js("() => window.jointspace.getToolPose()"), T, atol=1e-9)


def test_dragging_the_gizmo_solves_for_its_pose(page, puma):
    T0 = np.array(page.js("() => window.jointspace.getToolPose()"))
    x, y = page.js("p => window.jointspace.screenOf(p)", T0[:3, 3].tolist())
    mouse = page.page.mouse
    mouse.move(x, y)  # the gizmo's centre handle moves the target in the view plane
    mouse.down()
    for step in range(1, 6):
        mouse.move(x - 6 * step, y + 4 * step)
    mouse.up()
    page.page.wait_for_function("() => window.jointspace.ikResult() !== null")
    page.page.wait_for_timeout(300)  # the request sent on release is the last one
    result = page.js("() => window.jointspace.ikResult()")
    target = np.array(page.js("() => window.jointspace.getTarget()"))
    assert np.abs(target[:3, 3] - T0[:3, 3]).max() > 1e-3, "the drag did not move the target"
    np.testing.assert_allclose(target[:3, :3], T0[:3, :3], atol=1e-9)  # a translation only
    assert result["solutions"], result["message"]
    for solution in result["solutions"]:
        np.testing.assert_allclose(puma.fk(np.array(solution["q"])), target, atol=1e-9)


def test_an_unreachable_target_shows_the_message(page, puma):
    T = np.eye(4)
    T[:3, 3] = [5.0, 0.0, 0.0]
    result = page.js("T => window.jointspace.setTarget(T)", T.tolist())
    assert result["solutions"] == [] and page.js("() => window.jointspace.solutions()") == []
    message = page.page.locator("#ik-message").inner_text()
    assert message.startswith("no solution") and "reach" in message


@pytest.mark.parametrize(
    "path",
    [
        "/../../etc/passwd",
        "/%2e%2e/%2e%2e/etc/passwd",
        "/..%2f..%2fetc%2fpasswd",
        "/%2E%2E%2F%2E%2E%2Fetc%2Fpasswd",
        "/vendor/../../../etc/passwd",
        "/vendor/%2e%2e/index.html",
        "//etc/passwd",
        "/etc/passwd",
        "/server.py",
        "/../server.py",
        "/api/robot/../../etc/passwd",
        "/api",
    ],
)
def test_the_server_refuses_other_paths(server, path):
    connection = http.client.HTTPConnection("127.0.0.1", server.port, timeout=5)
    connection.request("GET", path)
    response = connection.getresponse()
    assert response.status == 404
    assert b"root:" not in response.read()
    connection.close()


def test_a_foreign_host_header_is_refused(server):
    connection = http.client.HTTPConnection("127.0.0.1", server.port, timeout=5)
    connection.request("GET", "/api/robot", headers={"Host": f"evil.example:{server.port}"})
    assert connection.getresponse().status == 403
    connection.close()


def test_jupyter_shows_an_iframe(server):
    assert f'<iframe src="{server.url}"' in server._repr_html_()


def _request(server, method, path, body=None):
    connection = http.client.HTTPConnection("127.0.0.1", server.port, timeout=10)
    connection.request(method, path, body=None if body is None else json.dumps(body))
    response = connection.getresponse()
    data = response.read()
    connection.close()
    return response.status, data


def test_the_api(server, puma):
    status, data = _request(server, "GET", "/api/robot")
    info = json.loads(data)
    assert status == 200 and info["name"] == "puma560" and info["n"] == 6
    assert info["joint_kinds"] == ["revolute"] * 6
    np.testing.assert_array_equal(info["qlim"], puma.qlim)
    np.testing.assert_array_equal(info["frames"], puma.fk_all(puma.configuration("qn")))
    q = [0.1, -0.2, 0.3, -0.4, 0.5, -0.6]
    status, data = _request(server, "POST", "/api/fk", {"q": q})
    fk = json.loads(data)
    assert status == 200
    np.testing.assert_array_equal(fk["T"], puma.fk(np.array(q)))  # bit for bit through JSON
    np.testing.assert_array_equal(fk["frames"], puma.fk_all(np.array(q)))
    assert fk["manipulability"] == puma.manipulability(np.array(q))
    status, data = _request(server, "POST", "/api/fk", {"q": [1.0, 2.0]})
    assert status == 400 and "expected (6,)" in json.loads(data)["error"]
    assert _request(server, "POST", "/api/nothing", {})[0] == 404
    assert _request(server, "GET", "/vendor/README.md")[0] == 200


def test_the_numeric_ik_for_a_robot_without_a_closed_form():
    panda = js.models.load("panda")
    q = np.array([0.2, -0.3, 0.1, -1.8, 0.2, 1.6, 0.5])
    with show(panda, open_browser=False) as server:
        status, data = _request(
            server, "POST", "/api/ik", {"T": panda.fk(q).tolist(), "q0": (q + 0.1).tolist()}
        )
    result = json.loads(data)
    assert status == 200 and result["method"].startswith("numeric")
    assert len(result["solutions"]) == 1
    np.testing.assert_allclose(panda.fk(np.array(result["solutions"][0]["q"])), panda.fk(q), atol=1e-9)


def test_show_returns_a_server_that_closes(puma):
    server = show(puma, open_browser=False)
    assert server.url.startswith("http://127.0.0.1:") and server.url.endswith("/")
    assert _request(server, "GET", "/")[0] == 200
    server.close()
    with pytest.raises(OSError):
        _request(server, "GET", "/")


def test_the_command_serves_a_urdf_until_ctrl_c(tmp_path, browser):
    path = tmp_path / "arm.urdf"
    path.write_text(
        '<robot name="arm"><link name="a"/><link name="b"/><link name="c"/>'
        '<joint name="j1" type="continuous"><parent link="a"/><child link="b"/>'
        '<origin xyz="0 0 0.5"/><axis xyz="0 0 1"/></joint>'
        '<joint name="j2" type="prismatic"><parent link="b"/><child link="c"/>'
        '<origin xyz="0.3 0 0"/><axis xyz="1 0 0"/><limit lower="0" upper="0.2" effort="1" velocity="1"/>'
        "</joint></robot>"
    )
    process = subprocess.Popen(
        [sys.executable, "-m", "jointspace", "view", str(path), "--no-browser"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        line = process.stdout.readline()
        assert line.startswith("jointspace view: arm at http://127.0.0.1:"), line + process.stderr.read()
        url = line.split(" at ")[1].split()[0]
        page = Page(browser, url)
        assert page.page.locator("#joints input").count() == 2
        # the prismatic slider is in millimetres inside the limits
        assert page.page.locator("#joint-2").get_attribute("max") == "200"
        robot = js.Robot.from_urdf(str(path))
        T = page.js("q => window.jointspace.setJoints(q)", [0.7, 0.15])
        np.testing.assert_allclose(T, robot.fk(np.array([0.7, 0.15])), atol=1e-9)
        assert page.errors == []
        page.page.close()
    finally:
        process.send_signal(signal.SIGINT)
        assert process.wait(timeout=10) == 0
        process.stdout.close()
        process.stderr.close()


def test_a_trajectory_plays_back(browser, puma):
    trajectory = js.trajectory.cubic(np.zeros(6), [0.5, -0.4, 0.3, 0.2, 0.6, -0.5], 1.0).sampled(40)
    with show(puma, open_browser=False, trajectory=trajectory) as server:
        page = Page(browser, server.url)
        assert page.page.locator("#playback").is_visible()
        for i in (0, 17, len(trajectory.t) - 1):
            T = page.js("i => window.jointspace.showSample(i)", i)
            np.testing.assert_allclose(T, puma.fk(trajectory.q[i]), rtol=0, atol=1e-9)
            assert page.js("() => window.jointspace.getJoints()") == trajectory.q[i].tolist()
        page.page.locator("#play").click()  # from the start again: the last sample was shown
        page.page.wait_for_function(
            f"window.jointspace.playbackIndex() == {len(trajectory.t) - 1}", timeout=10_000
        )
        np.testing.assert_allclose(
            page.js("() => window.jointspace.getToolPose()"), puma.fk(trajectory.q[-1]), atol=1e-9
        )
        page.page.screenshot(path="/tmp/view-shot-playback.png")
        assert page.errors == []
        page.page.close()


def test_a_pose_reachable_only_outside_the_limits_says_so(server, puma):
    q = np.array([0.0, -2.0, 1.5, 0.0, 0.0, 0.0])  # joint 2 at -115 deg, below its -45 deg limit
    status, data = _request(server, "POST", "/api/ik", {"T": puma.fk(q).tolist(), "q0": [0.0] * 6})
    result = json.loads(data)
    assert status == 200 and result["solutions"] == []
    assert result["message"] == "no solution: solutions exist, but none inside the joint limits"
