"""The design report (``jointspace.report``, ``jointspace report``): built for the 2R arm and the
Puma, opened in a real headless Chromium (Debian's ``chromium`` through Playwright), checked for
console errors, loaded images, and a summary table equal to the Python API's numbers."""

from __future__ import annotations

import math
import os
import re
import shutil
from pathlib import Path

import numpy as np
import pytest

import jointspace as js
from conftest import PEERS_REQUIRED, peer
from jointspace.cli import main
from jointspace.report import build_report
from jointspace.report.data import configurations

CHROMIUM = Path("/usr/bin/chromium")
SAMPLES = 5000
JOINT_SAMPLES = 300


def expected_summary(robot: js.Robot) -> dict[str, float]:
    """The summary numbers straight from the Python API (seed 0, as the report uses)."""
    ws = robot.workspace(samples=SAMPLES, seed=0)
    f = ws.dexterous(orientations=32, seed=0)
    Q = configurations(robot, JOINT_SAMPLES, 0)
    tips = robot.fk(Q)[:, :3, 3] - robot.base[:3, 3]
    return {
        "dof": robot.n,
        "length_sum": robot.length_sum().total,
        "length_sum_table": robot.length_sum().table,
        "structural_length_index": robot.structural_length_index(ws),
        "reachable_volume": ws.reachable_volume,
        "volume_error": ws.volume_error,
        "dexterous_volume_full": ws.dexterous_volume(f, 1.0),
        "dexterous_volume_half": ws.dexterous_volume(f, 0.5),
        "gci": ws.dexterity_map().gci,
        "peak_payload": float(np.max(robot.payload_capacity(Q))),
        "reach": float(np.linalg.norm(tips, axis=1).max()),
    }


def parse_number(text: str) -> float:
    text = text.strip().replace("−", "-")
    if text in ("∞", "-∞"):
        return math.inf if text == "∞" else -math.inf
    return float(text)


def check_numbers(cells: dict[str, str], expected: dict[str, float]) -> None:
    for key, value in expected.items():
        shown = parse_number(cells[key])
        if math.isinf(value):
            assert shown == value, key
        else:
            assert shown == pytest.approx(value, rel=1e-5, abs=1e-12), key  # 6 significant digits


@pytest.fixture(scope="module", params=["planar2r", "puma560"])
def built(request, tmp_path_factory):
    robot = js.models.load(request.param)
    report = build_report(robot, samples=SAMPLES, seed=0, joint_samples=JOINT_SAMPLES, ik_samples=100)
    path = report.write(tmp_path_factory.mktemp("report") / f"{request.param}.html")
    return robot, report, path


def test_report_numbers_are_the_apis(built):
    robot, report, _ = built
    s = report.summary
    expected = expected_summary(robot)
    for key, value in expected.items():
        assert getattr(s, key) == pytest.approx(value, rel=1e-12), key
    assert s.ik_family == robot.ik_family
    assert s.planar == (robot.name == "planar2r")
    # neither zoo model has effort limits: the payload is unbounded and the page says so
    assert math.isinf(s.peak_payload) and not s.has_effort_limits


def test_report_is_self_contained(built):
    _, report, path = built
    text = path.read_text(encoding="utf-8")
    assert text.startswith("<!DOCTYPE html>")
    sources = re.findall(r'<img src="([^"]*)"', text)
    assert len(sources) >= 6
    assert all(src.startswith("data:image/png;base64,") for src in sources)
    assert not re.search(r'(src|href)="(https?:|//|file:)', text)  # nothing fetched
    assert "no effort limits" in text
    for convention in ("standard DH", "modified DH"):
        assert convention in text
    assert report.data.ik_counts is not None and report.data.ik_counts.min() >= 1


def test_report_in_chromium(built, tmp_path):
    robot, _, path = built
    if not CHROMIUM.exists():
        if PEERS_REQUIRED or os.environ.get("CI"):
            pytest.fail(f"{CHROMIUM} is missing and CI is set: apt-get install chromium", pytrace=False)
        pytest.skip(f"{CHROMIUM} is missing (apt-get install chromium); CI is unset")
    sync_api = peer("playwright.sync_api")
    errors: list[str] = []
    with sync_api.sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=str(CHROMIUM), args=["--no-sandbox"])
        try:
            page = browser.new_page(viewport={"width": 1100, "height": 900})
            page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
            page.on("pageerror", lambda e: errors.append(str(e)))
            page.goto(path.resolve().as_uri())
            page.wait_for_load_state("load")
            images = page.eval_on_selector_all(
                "img", "els => els.map(e => [e.complete, e.naturalWidth, e.naturalHeight])"
            )
            cells = page.eval_on_selector_all(
                "#summary td[data-key]",
                "els => Object.fromEntries(els.map(e => [e.dataset.key, e.innerText]))",
            )
            overflow = page.evaluate("document.documentElement.scrollWidth > window.innerWidth")
            shot = tmp_path / f"{robot.name}.png"
            page.screenshot(path=str(shot), full_page=True)
        finally:
            browser.close()
    assert errors == []
    assert len(images) >= 6
    assert all(complete and width > 0 and height > 0 for complete, width, height in images), images
    check_numbers(cells, expected_summary(robot))
    assert cells["ik_family"] == robot.ik_family
    assert not overflow, "the page scrolls sideways"
    assert shot.stat().st_size > 10_000
    if robot.name == "puma560":
        shutil.copy(shot, "/tmp/report-shot.png")  # for the reviewer


def test_cli_report(tmp_path, capsys):
    out = tmp_path / "r.html"
    assert main(["report", "planar2r", "-o", str(out), "--samples", "2000"]) == 0
    printed = capsys.readouterr().out
    assert "wrote" in printed and "reachable volume" in printed
    assert out.read_text(encoding="utf-8").count("data:image/png;base64,") >= 6
    assert main(["report", "planar2r", "-o", str(out), "--samples", "2000", "--quiet"]) == 0
    assert capsys.readouterr().out == ""


def test_cli_report_urdf(tmp_path):
    urdf = tmp_path / "rr.urdf"
    urdf.write_text(RR_URDF)
    out = tmp_path / "rr.html"
    assert main(["report", str(urdf), "-o", str(out), "--samples", "1000", "--quiet"]) == 0
    text = out.read_text(encoding="utf-8")
    assert "No closed-form inverse kinematics" in text  # an RR arm with crossed axes
    assert 'alt="payload capacity histogram"' in text  # it has effort limits
    assert 'alt="IK solution counts"' not in text


def test_cli_report_bad_robot(capsys):
    assert main(["report", "no_such_robot", "--quiet"]) == 2
    assert "error" in capsys.readouterr().err


RR_URDF = """<?xml version="1.0"?>
<robot name="rr">
  <link name="base"/>
  <link name="l1"><inertial><mass value="1"/><origin xyz="0.25 0 0"/>
    <inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="l2"><inertial><mass value="1"/><origin xyz="0.2 0 0"/>
    <inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="20" velocity="2"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0.5 0 0"/>
    <axis xyz="0 0 1"/><limit lower="-2" upper="2" effort="10" velocity="2"/></joint>
</robot>
"""
