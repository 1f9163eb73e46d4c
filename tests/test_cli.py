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


def test_shapes_starts_fast_without_the_heavy_libraries():
    code = (
        "import sys, time\n"
        "t = time.perf_counter()\n"
        "from conro.cli.main import main\n"
        "main(['shapes'])\n"
        "print(time.perf_counter() - t)\n"
        "heavy = ('pydantic', 'matplotlib', 'mujoco', 'yaml')\n"
        "print(' '.join(m for m in heavy if m in sys.modules))"
    )
    best = None
    for _ in range(3):  # the best of three: this machine is shared
        run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
        seconds, heavy = run.stdout.splitlines()[-2:]
        best = min(best or 9.9, float(seconds))
    assert heavy == ""  # imported: none of them
    assert best < 0.3 * 3  # about 0.2 s measured; generous, for a busy machine


def test_help_mentions_physics_report_plans_and_the_scenarios(capsys):
    assert main(["--help"]) == 0
    out = capsys.readouterr().out
    for word in ("physics", "--report", "plan", "scenarios", "conro demo"):
        assert word in out
    assert main(["run", "--help"]) == 0
    assert "--report FILE.html" in capsys.readouterr().out


def test_scenarios_lists_each_shipped_one_on_a_line(capsys):
    assert main(["scenarios"]) == 0
    lines = capsys.readouterr().out.splitlines()
    names = [line.split()[0] for line in lines if line and not line.startswith("in ")]
    assert "quadruped-split" in names and "snake-to-t" in names and len(names) == 9
    assert all(len(line) <= 110 for line in lines[:7])


def test_a_shipped_scenario_runs_by_name_and_writes_readable_files(tmp_path, capsys):
    out = tmp_path / "r.json"
    assert main(["run", "hexapod-walk", "--check", "--out", str(out)]) == 0
    assert out.stat().st_mode & 0o777 == 0o666 & ~_umask()
    text = capsys.readouterr().out
    assert (
        "ok expected L1 L2 L3 R1 R2 R3 s1 s2 s3 to be one component doing six-legged-walk" in text
    )


def _umask():
    import os

    mask = os.umask(0)
    os.umask(mask)
    return mask


def test_the_result_and_trace_files_are_written_in_pieces_with_the_api_s_bytes(tmp_path):
    # The CLI streams them (cli/files.py: stream_atomic) so that a big robot's text is never
    # held whole; the bytes are still json.dumps's with an indent of 2, and the trace's.
    import json

    from conro.scenario import run_scenario

    out, trace = tmp_path / "r.json", tmp_path / "t.jsonl"
    assert main(["run", "snake-cut", "--out", str(out), "--trace", str(trace)]) == 0
    from conro.cli.scenarios import shipped

    result = run_scenario(shipped("snake-cut"), trace=True)
    assert out.read_text() == json.dumps(result.to_dict(), indent=2) + "\n" == result.to_json()
    assert trace.read_text() == result.world.obs.jsonl()
    assert trace.read_text().count("\n") == len(result.world.obs.records)


def test_a_text_written_in_pieces_is_written_a_batch_at_a_time(tmp_path, monkeypatch):
    import conro.cli.files as files

    writes = []

    class Recording:
        def __init__(self, fh):
            self.fh = fh

        def __enter__(self):
            return self

        def __exit__(self, *exc):
            self.fh.close()

        def write(self, text):
            writes.append(len(text))
            self.fh.write(text)

    real = open
    monkeypatch.setattr(files, "_BATCH", 10)
    monkeypatch.setattr(files, "open", lambda *a, **k: Recording(real(*a, **k)), raising=False)
    files.stream_atomic(tmp_path / "x.txt", ("abc" for _ in range(10)))
    assert (tmp_path / "x.txt").read_text() == "abc" * 10
    assert writes == [12, 12, 6]  # 10 characters or more a write, then what is left


def test_a_text_written_in_pieces_is_whole_or_not_there(tmp_path):
    from conro.cli.files import stream_atomic

    # 3 MB in all: written a MiB at a time, so that the cut comes after some writes
    def pieces(fail):
        for k in range(10_000):
            if fail and k == 5000:
                raise RuntimeError("cut off")
            yield f"{k}\n" * 60

    path = tmp_path / "x.txt"
    with pytest.raises(RuntimeError):
        stream_atomic(path, pieces(fail=True))
    assert list(tmp_path.iterdir()) == []
    stream_atomic(path, pieces(fail=False))
    assert path.read_text() == "".join(f"{k}\n" * 60 for k in range(10_000))
    assert [p.name for p in tmp_path.iterdir()] == ["x.txt"]


def test_without_a_trace_the_summary_shows_the_same_plan_lines(tmp_path, capsys):
    # Without --trace the run keeps only the records the summary reads (cli/run.py): its
    # plan lines are those of a run that keeps every record.
    from pathlib import Path

    scenario = str(Path(__file__).resolve().parent.parent / "scenarios" / "snake-to-t.yaml")
    outs = []
    for extra in ([], ["--trace", str(tmp_path / "t.jsonl")]):
        assert main(["run", scenario, "--out", str(tmp_path / "r.json"), *extra]) == 0
        outs.append([ln for ln in capsys.readouterr().out.splitlines() if "plan:" in ln])
    assert outs[0] and outs[0] == outs[1]


def test_run_scenario_keeps_the_notes_asked_for():
    from conro.scenario import run_scenario

    spec = {
        "name": "k",
        "robot": "snake:3",
        "until": 4.0,
        "events": [{"at": 1.0, "task": {"module": "m1", "name": "move"}}],
    }

    def modules_notes(result):  # (the world's own records, module -1, are all kept)
        return {r[2] for r in result.world.obs.records if r[1] >= 0}

    assert {"topology", "behaviour"} <= modules_notes(run_scenario(spec))
    assert modules_notes(run_scenario(spec, keep=("topology",))) == {"topology"}
