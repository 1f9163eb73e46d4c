"""Running sweeps: the same results.jsonl whatever the engine and the number of workers,
failed jobs recorded, reruns that skip what is done, killed and interrupted sweeps resumed,
the summaries, and a physics job rendering in a worker."""

import csv
import json
import os
import signal
import socket
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

from conro.cli.main import main

SMALL = """\
name: small
scenario:
  name: crawl
  robot: snake:3
  until: 3.0
  events:
    - {at: 1.0, task: {module: m1, name: move}}
grid:
  robot: ["snake:1", "snake:2", "snake:3"]
  seed: [1, 2]
  link.loss: [0.0, 0.2]
"""

# Jobs of a second or so each, to be stopped halfway.
SLOW = """\
name: slow
scenario:
  name: tree
  robot: tree:3000
  until: 6.0
  events:
    - {at: 2.0, task: {module: m1, name: move}}
grid:
  seed: [1, 2, 3, 4, 5, 6]
"""


def write(tmp_path, text, name="sweep.yaml"):
    path = tmp_path / name
    path.write_text(textwrap.dedent(text))
    return path


def sweep(path, out, *args):
    return main(["sweep", str(path), "--out", str(out), *args])


def lines(out):
    return [json.loads(raw) for raw in (Path(out) / "results.jsonl").read_text().splitlines()]


def test_lines_hold_params_and_the_figures_of_the_last_epoch(tmp_path):
    path = write(tmp_path, SMALL)
    assert sweep(path, tmp_path / "out", "--workers", "2") == 0
    got = lines(tmp_path / "out")
    assert [ln["params"] for ln in got[:3]] == [
        {"robot": "snake:1", "seed": 1, "link.loss": 0.0},
        {"robot": "snake:1", "seed": 1, "link.loss": 0.2},
        {"robot": "snake:1", "seed": 2, "link.loss": 0.0},
    ]
    assert len(got) == 12 and all(ln["ok"] for ln in got)
    three = got[-1]
    assert list(three) == ["params", "job", "ok", "scenario", "messages", "components", "expect_ok"]
    (comp,) = three["components"]
    assert list(comp) == ["modules", "task", "gait", "converged_at", "messages", "displacement_m"]
    assert comp["modules"] == ["m1", "m2", "m3"] and comp["gait"] == "caterpillar"
    # without loss a snake's negotiation costs exactly 3(N - 1) messages
    assert got[-2]["components"][0]["messages"] == 6
    rows = list(csv.DictReader((tmp_path / "out" / "summary.csv").open()))
    assert len(rows) == 12 and rows[-1]["c1.gait"] == "caterpillar" and rows[-1]["c1.size"] == "3"
    assert rows[-1]["wall_s"]  # from timings.jsonl, not from the results
    plots = sorted(p.name for p in (tmp_path / "out" / "plots").iterdir())
    assert "converged_at-vs-link.loss.png" in plots and "messages-vs-robot.png" in plots


@pytest.mark.slow
def test_same_results_whatever_the_engine_and_the_workers(tmp_path):
    path = write(tmp_path, SMALL)
    assert sweep(path, tmp_path / "one", "--workers", "1") == 0
    assert sweep(path, tmp_path / "two", "--workers", "2") == 0
    assert sweep(path, tmp_path / "ray", "--engine", "ray", "--workers", "2") == 0
    first = (tmp_path / "one" / "results.jsonl").read_bytes()
    assert first == (tmp_path / "two" / "results.jsonl").read_bytes()
    assert first == (tmp_path / "ray" / "results.jsonl").read_bytes()
    engines = {json.loads(t)["engine"] for t in (tmp_path / "ray" / "timings.jsonl").open()}
    assert engines == {"ray"}


def _free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture
def ray_cluster(tmp_path):
    """A two-CPU Ray cluster on the loopback, started for the test and stopped after it."""
    port = _free_port()
    ray = Path(sys.executable).parent / "ray"
    log = (tmp_path / "ray.log").open("w")
    # Ray 2.61 starts a head only with an authentication token (its client finds the same
    # one): make it if this machine has none yet, as `ray start` asks.
    subprocess.run([ray, "get-auth-token", "--generate"], capture_output=True, check=True)
    head = subprocess.Popen(
        [ray, "start", "--head", "--block", "--num-cpus", "2", "--port", str(port)]
        + ["--node-ip-address", "127.0.0.1", "--include-dashboard", "false"]
        + ["--disable-usage-stats"],
        stdout=log,
        stderr=subprocess.STDOUT,
        start_new_session=True,
    )
    try:
        for _ in range(120):
            if "Ray runtime started" in (tmp_path / "ray.log").read_text():
                break
            if head.poll() is not None:
                pytest.fail("ray start failed:\n" + (tmp_path / "ray.log").read_text())
            time.sleep(0.5)
        yield f"127.0.0.1:{port}"
    finally:
        head.terminate()  # ray start --block stops its cluster on SIGTERM
        try:
            head.wait(timeout=60)
        except subprocess.TimeoutExpired:
            os.killpg(head.pid, signal.SIGKILL)
        log.close()


@pytest.mark.slow
def test_a_sweep_joins_a_ray_cluster_by_address(tmp_path, ray_cluster, capsys):
    path = write(tmp_path, SMALL)
    assert sweep(path, tmp_path / "local", "--workers", "2") == 0
    assert sweep(path, tmp_path / "cluster", "--engine", "ray", "--address", ray_cluster) == 0
    assert f"the Ray cluster at {ray_cluster}" in capsys.readouterr().out
    local = (tmp_path / "local" / "results.jsonl").read_bytes()
    assert local == (tmp_path / "cluster" / "results.jsonl").read_bytes()


def test_report_is_one_page_with_the_tables_plots_and_failures(tmp_path, capsys):
    path = write(tmp_path, SMALL.replace("link.loss: [0.0, 0.2]", "link.loss: [0.0, 1.5]"))
    assert sweep(path, tmp_path / "out", "--workers", "2", "--report") == 1
    page = (tmp_path / "out" / "report.html").read_text()
    assert "report.html (open it in a browser)" in capsys.readouterr().out
    assert "<h2>Means over seeds</h2>" in page and "snake:3" in page
    # converged_at and messages (agreed is 1 in every job) against robot and link.loss
    assert page.count('<img src="data:image/png;base64,') == 4  # in the page, not beside it
    assert "6 jobs (e.g. robot=snake:1, seed=1, link.loss=1.5): link.loss: Input should" in page
    assert "http" not in page.replace("http-equiv", "")  # nothing fetched from a network


def test_a_failing_job_is_recorded_and_the_others_go_on(tmp_path, capsys):
    path = write(tmp_path, SMALL.replace("link.loss: [0.0, 0.2]", "link.loss: [0.0, 1.5]"))
    assert sweep(path, tmp_path / "out", "--workers", "2") == 1  # some failed
    got = lines(tmp_path / "out")
    bad = [ln for ln in got if not ln["ok"]]
    assert len(got) == 12 and len(bad) == 6
    assert {ln["params"]["link.loss"] for ln in bad} == {1.5}
    assert bad[0]["error"] == "link.loss: Input should be less than 1"
    assert "failed (6 jobs, e.g. robot=snake:1, seed=1, link.loss=1.5)" in capsys.readouterr().out


def test_rerun_skips_done_jobs_retries_failed_ones_and_force_redoes_all(tmp_path, capsys):
    path = write(tmp_path, SMALL.replace("link.loss: [0.0, 0.2]", "link.loss: [0.0, 1.5]"))
    out = tmp_path / "out"
    assert sweep(path, out, "--workers", "2") == 1
    first = (out / "results.jsonl").read_bytes()
    capsys.readouterr()
    assert sweep(path, out, "--workers", "2") == 1
    said = capsys.readouterr().out
    assert "6 of 12 jobs done before: skipped" in said and "6 jobs on" in said
    assert (out / "results.jsonl").read_bytes() == first
    # a changed base scenario makes every job new: nothing is wrongly reused
    path.write_text(path.read_text().replace("until: 3.0", "until: 2.5"))
    assert sweep(path, out, "--workers", "2") == 1
    said = capsys.readouterr().out
    assert "skipped" not in said and "12 jobs on" in said
    assert sweep(path, out, "--workers", "2", "--force") == 1
    assert "12 jobs on" in capsys.readouterr().out
    assert len(lines(out)) == 12


def test_a_torn_last_line_is_dropped_and_its_job_run_again(tmp_path, capsys):
    path = write(tmp_path, SMALL)
    out = tmp_path / "out"
    assert sweep(path, out, "--workers", "2") == 0
    whole = (out / "results.jsonl").read_bytes()
    kept = whole.splitlines(keepends=True)
    (out / "results.jsonl").write_bytes(b"".join(kept[:5]) + kept[5][:40])  # a crash mid-line
    capsys.readouterr()
    assert sweep(path, out, "--workers", "2") == 0
    assert "5 of 12 jobs done before" in capsys.readouterr().out
    assert (out / "results.jsonl").read_bytes() == whole


def _start(path, out, *args):
    return subprocess.Popen(
        [sys.executable, "-m", "conro.cli.main", "sweep", str(path), "--out", str(out), *args],
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        start_new_session=True,  # its own process group: the test stops all of it
        # Ctrl-C as at a terminal: a test run started in the background (CI's shell) may
        # hand down SIGINT ignored, and Python then never raises KeyboardInterrupt
        preexec_fn=_interruptible,
    )


def _interruptible():
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def _wait_for_lines(out, n, proc, timeout=120):
    results = Path(out) / "results.jsonl"
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if results.exists() and results.read_bytes().count(b"\n") >= n:
            return
        assert proc.poll() is None, proc.stdout.read().decode()
        time.sleep(0.05)
    pytest.fail("the sweep wrote no line in time")


def _group_alive(pgid):
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if int(fields[2]) == pgid and fields[0] != "Z":
            return True
    return False


@pytest.mark.slow
def test_a_killed_sweep_leaves_whole_lines_and_is_resumed(tmp_path, capsys):
    path = write(tmp_path, SLOW)
    out = tmp_path / "out"
    proc = _start(path, out, "--workers", "2")
    _wait_for_lines(out, 2, proc)
    os.killpg(proc.pid, signal.SIGKILL)  # the driver and its workers, at once
    proc.wait()
    raw = (out / "results.jsonl").read_bytes()
    assert raw.endswith(b"\n")
    done = [json.loads(x) for x in raw.splitlines()]
    assert 2 <= len(done) < 6
    capsys.readouterr()
    assert sweep(path, out, "--workers", "2") == 0
    assert f"{len(done)} of 6 jobs done before" in capsys.readouterr().out
    seeds = [ln["params"]["seed"] for ln in lines(out)]
    assert seeds == [1, 2, 3, 4, 5, 6]  # whole, no job twice, in the sweep's order


@pytest.mark.slow
def test_ctrl_c_stops_the_workers_and_says_how_to_resume(tmp_path):
    path = write(tmp_path, SLOW)
    out = tmp_path / "out"
    proc = _start(path, out, "--workers", "2")
    _wait_for_lines(out, 1, proc)
    proc.send_signal(signal.SIGINT)  # the driver only: it is its job to stop the workers
    said = proc.communicate(timeout=60)[0].decode()
    assert proc.returncode == 130
    assert "interrupted:" in said and "the same command again runs the rest" in said
    assert "Traceback" not in said
    time.sleep(0.5)
    assert not _group_alive(proc.pid)  # no worker left behind
    assert all(json.loads(x)["ok"] for x in (out / "results.jsonl").read_text().splitlines())
    assert not (out / "summary.csv").exists()  # no summary of a half sweep


def test_a_worker_that_dies_costs_its_job_and_no_other():
    from conro.sweep.engine_local import LocalEngine

    from sweeputil import die_or_answer

    specs = [
        {"index": i, "params": {"n": i, "die": i == 2}, "job": str(i), "video": None}
        for i in range(6)
    ]
    got = {spec["index"]: out["line"] for spec, out in LocalEngine(2, die_or_answer).run(specs)}
    assert sorted(got) == list(range(6))  # every job answered once
    assert [i for i, line in got.items() if not line["ok"]] == [2]
    assert "the worker process died while running this job" in got[2]["error"]


def test_a_second_sweep_into_the_same_folder_is_refused(tmp_path, capsys):
    from conro.sweep.store import Store

    path = write(tmp_path, SMALL)
    holder = Store(tmp_path / "out")
    holder.open()
    try:
        assert sweep(path, tmp_path / "out") == 2
        assert "another conro sweep is writing there" in capsys.readouterr().err
    finally:
        holder.close()


@pytest.mark.slow
def test_physics_jobs_render_offscreen_in_the_workers(tmp_path):
    path = write(
        tmp_path,
        """\
        name: crawl
        video: gif
        scenario:
          name: crawl
          robot: snake:2
          physics: {timestep: 0.008, control_period: 0.016}
          until: 2.0
          events:
            - {at: 0.5, task: {module: m1, name: move}}
        grid:
          physics.servo_speed: [55, 350]
        """,
    )
    assert sweep(path, tmp_path / "out", "--workers", "2") == 0
    got = lines(tmp_path / "out")
    assert all("speed_cm_per_min" in ln["components"][0] for ln in got)
    videos = sorted((tmp_path / "out" / "videos").iterdir())
    assert [v.suffix for v in videos] == [".gif", ".gif"]
    assert all(v.read_bytes()[:6] == b"GIF89a" for v in videos)
