"""``jointspace simulate`` as a user meets it: the issue's command, a TOML scenario, the
options that change the run, and errors as one line."""

from __future__ import annotations

import pytest

from jointspace.cli import main


def test_the_issues_command_runs_and_saves_its_plot(capsys, tmp_path) -> None:
    out = tmp_path / "out.png"
    command = ["simulate", "puma560", "--controller", "computed-torque", "--via", "qz", "--via", "qr"]
    code = main([*command, "--tf", "2", "--plot", str(out)])
    text = capsys.readouterr().out
    assert code == 0
    assert "computed-torque control (continuous)" in text and "steps/s" in text
    assert out.stat().st_size > 20_000


def test_a_scenario_file_gives_the_options_and_the_command_line_wins(capsys, tmp_path) -> None:
    scenario = tmp_path / "run.toml"
    scenario.write_text(
        'robot = "puma560"\ncontroller = "pd-gravity"\nvia = ["qz", "qr"]\ntf = 1.0\n'
        "control_dt = 0.002\nwn = 15.0\nno_plot = true\n"
    )
    assert main(["simulate", "--scenario", str(scenario), "--controller", "computed-torque"]) == 0
    text = capsys.readouterr().out
    assert "computed-torque control (every 2 ms)" in text


@pytest.mark.parametrize("controller", ["pd", "pid", "inverse-jacobian", "transpose-jacobian"])
def test_every_controller_runs(capsys, controller) -> None:
    args = ["simulate", "puma560", "--controller", controller, "--via", "qz", "--via", "qr", "--tf", "1"]
    assert main([*args, "--no-plot", "--payload", "1.0"]) == 0
    assert "payload 1.0 kg" in capsys.readouterr().out


def test_errors_are_one_line(capsys, tmp_path) -> None:
    assert main(["simulate", "puma560", "--via", "qz", "--no-plot"]) == 2
    assert "at least two --via" in capsys.readouterr().err
    scenario = tmp_path / "bad.toml"
    scenario.write_text('robot = "puma560"\nspeed = 3\n')
    assert main(["simulate", "--scenario", str(scenario)]) == 2
    assert "unknown keys speed" in capsys.readouterr().err
