"""The conro command line: --help, shapes, demo, and exit code 2 on bad input."""

import subprocess
import sys

import pytest

from conro.cli.main import main


def test_help_lists_the_commands(capsys):
    assert main(["--help"]) == 0
    out = capsys.readouterr().out
    assert "shapes" in out and "demo" in out


@pytest.mark.parametrize("command", ["shapes", "demo"])
def test_command_help(command, capsys):
    assert main([command, "--help"]) == 0
    assert "usage: conro " + command in capsys.readouterr().out


def test_no_command_prints_help(capsys):
    assert main([]) == 0
    assert "usage: conro" in capsys.readouterr().out


def test_shapes_table(capsys):
    assert main(["shapes"]) == 0
    out = capsys.readouterr().out
    for usage in ("snake:N", "quadruped", "hexapod", "tshape", "loop:N"):
        assert usage in out


def test_one_shape(capsys):
    assert main(["shapes", "tshape"]) == 0
    out = capsys.readouterr().out
    assert "3 modules, 2 links" in out and "s1.l-L1.b s1.r-R1.b" in out


def test_bad_shape_exits_2_with_one_message(capsys):
    assert main(["shapes", "snake:0"]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    assert captured.err.strip().splitlines() == [
        "conro: error: shape 'snake:0': size must be >= 1 for snake:N"
    ]


def test_unknown_command_exits_2(capsys):
    assert main(["fly"]) == 2
    assert "fly" in capsys.readouterr().err


def test_demo_refuses_a_file_as_output(tmp_path, capsys):
    target = tmp_path / "file"
    target.write_text("")
    assert main(["demo", "--out", str(target)]) == 2
    assert "not a directory" in capsys.readouterr().err


def test_installed_entry_point_runs():
    run = subprocess.run(
        [sys.executable, "-m", "conro.cli.main", "shapes", "snek"],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert run.returncode == 2
    assert "unknown shape 'snek'" in run.stderr
