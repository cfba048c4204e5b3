"""The command line as a user meets it."""

from __future__ import annotations

import subprocess
import sys

import pytest

from jointspace.cli import main


def test_help_lists_the_commands(capsys):
    with pytest.raises(SystemExit) as exit_info:
        main(["--help"])
    assert exit_info.value.code == 0
    out = capsys.readouterr().out
    for command in ("models", "fk", "jacobian", "demo"):
        assert command in out


def test_models_lists_and_shows(capsys):
    assert main(["models"]) == 0
    out = capsys.readouterr().out
    assert "puma560" in out and "standard" in out
    assert main(["models", "show", "puma560"]) == 0
    out = capsys.readouterr().out
    assert "standard DH" in out and "Corke" in out and "17.4" in out


def test_fk_prints_the_pose_in_degrees(capsys):
    assert main(["fk", "planar2r", "--q", "0", "90"]) == 0
    out = capsys.readouterr().out
    assert "90.000°" in out and "1.0000" in out


def test_errors_are_one_line_not_a_traceback(capsys):
    assert main(["fk", "puma560", "--q", "1", "2"]) == 2
    err = capsys.readouterr().err
    assert "error: --q has 2 values, expected 6" in err and "Traceback" not in err
    assert main(["fk", "r2d2"]) == 2
    assert "unknown model 'r2d2'" in capsys.readouterr().err


def test_jacobian_command(capsys):
    assert main(["jacobian", "puma560", "--config", "qn", "--frame", "local"]) == 0
    assert "manipulability" in capsys.readouterr().out


def test_demo_runs_and_saves_a_picture(tmp_path, capsys):
    assert main(["demo", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "modified DH" in out and "manipulability" in out
    assert (tmp_path / "puma560.png").stat().st_size > 10_000


def test_demo_force_presses_the_window_and_saves_its_plot(tmp_path, capsys):
    assert main(["demo", "force", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "natural constraints" in out and "steady-state force error" in out and "path error" in out
    assert (tmp_path / "force-wiping.png").stat().st_size > 10_000


def test_python_dash_m_works():
    done = subprocess.run(
        [sys.executable, "-m", "jointspace", "models"], capture_output=True, text=True, check=True
    )
    assert "stanford" in done.stdout
