"""The HTML report in a real browser (Debian's chromium, driven by Playwright): it opens
from disk with no network request and no console error, its scrubber and play button
change what the replay draws, and a physics run's report carries its video.

Outside CI the test skips when chromium or Playwright is missing; under CI=true it never
skips (.ci/run installs chromium)."""

import os
import shutil
from pathlib import Path

import pytest

from conro.cli.main import main

CHROMIUM = "/usr/bin/chromium"
ARGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
]
HOW = "install it with `apt-get install -y chromium` (Playwright: `pip install -e '.[dev]'`)"


def _browser_or_skip():
    missing = []
    if not Path(CHROMIUM).exists():
        missing.append(f"no {CHROMIUM}")
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        missing.append("no playwright")
        sync_playwright = None
    if missing:
        message = f"browser test: {', '.join(missing)}; {HOW}"
        if os.environ.get("CI") == "true":
            pytest.fail(message)  # CI installs it: a missing browser is a broken CI
        pytest.skip(message)
    return sync_playwright


@pytest.fixture(scope="module")
def browser():
    sync_playwright = _browser_or_skip()
    with sync_playwright() as p:
        b = p.chromium.launch(executable_path=CHROMIUM, args=ARGS)
        yield b
        b.close()


def _open(browser, path):
    page = browser.new_page(viewport={"width": 1280, "height": 1000})
    errors, requests = [], []
    page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.on("request", lambda r: requests.append(r.url))
    page.goto(path.resolve().as_uri())
    page.wait_for_function("window.conroReplay !== undefined")
    return page, errors, requests


def _scrub(page, t):
    page.locator("#scrubber").evaluate(
        "(e, t) => { e.value = t; e.dispatchEvent(new Event('input')); }", t
    )


def _keep(shot, name):
    """Keep a screenshot where CONRO_SCREENSHOTS says (docs/make_report_shots.py)."""
    keep = os.environ.get("CONRO_SCREENSHOTS")
    if keep:
        shutil.copy(shot, Path(keep) / name)


def test_report_opens_offline_and_the_scrubber_redraws_the_robot(browser, tmp_path):
    out = tmp_path / "split.html"
    assert main(["run", "quadruped-split", "--report", str(out)]) == 0
    page, errors, requests = _open(browser, out)
    try:
        replay = page.locator("#replay")
        _scrub(page, 10.0)
        whole = replay.inner_html()
        assert replay.locator(".piece").count() == 1 and replay.locator(".link").count() == 5
        _scrub(page, 25.0)  # after the cut: two T-shapes doing the butterfly stroke
        assert replay.inner_html() != whole
        assert replay.locator(".piece").count() == 2 and replay.locator(".link").count() == 4
        assert "epoch 2 of 3" in page.locator("#clock").inner_text()
        strokes = replay.locator("polygon[data-behaviour='stroke-left']").count()
        assert strokes == 2
        _scrub(page, 1.25)  # negotiation: messages on their way
        assert replay.locator(".message").count() > 0
        page.locator("#play").click()
        page.wait_for_timeout(600)
        page.locator("#play").click()
        assert page.evaluate("window.conroReplay.time()") > 1.3
        page.locator(".bar").first.click()  # the timeline takes the replay there
        assert page.evaluate("window.conroReplay.time()") < 1.0
        _scrub(page, 25.0)
        shot = tmp_path / "report.png"
        page.screenshot(path=shot, full_page=True)
        _keep(shot, "report-quadruped-split.png")
        text = page.locator("body").inner_text()
        assert "None" not in text and "undefined" not in text and "NaN" not in text
        assert "expected L1 R1 s1 to be one component doing butterfly at 35 s" in text
    finally:
        page.close()
    assert errors == []
    assert [u for u in requests if not u.startswith(("file:", "data:"))] == []


def test_report_of_a_plan_tells_its_steps(browser, tmp_path):
    out = tmp_path / "t.html"
    assert main(["run", "snake-to-t", "--report", str(out)]) == 0
    page, errors, _ = _open(browser, out)
    try:
        assert "m4 was given a plan of 6 steps" in page.locator("#plans").inner_text()
        _scrub(page, 30.0)
        assert page.locator("#replay polygon").count() == 7
        page.screenshot(path=tmp_path / "t.png", full_page=True)
        _keep(tmp_path / "t.png", "report-snake-to-t.png")
    finally:
        page.close()
    assert errors == []


@pytest.mark.slow
def test_report_of_a_physics_run_plays_its_video(browser, tmp_path):
    pytest.importorskip("mujoco")
    scenario = tmp_path / "crawl.yaml"
    scenario.write_text(
        "name: crawl\nrobot: snake:4\nuntil: 3.0\n"
        "physics: {timestep: 0.008, control_period: 0.016}\n"
        "events:\n  - {at: 0.5, task: {module: m1, name: move}}\n"
    )
    out, video = tmp_path / "crawl.html", tmp_path / "crawl.mp4"
    assert main(["run", str(scenario), "--video", str(video), "--report", str(out)]) == 0
    page, errors, requests = _open(browser, out)
    try:
        page.wait_for_function("document.querySelector('video').readyState >= 1")
        assert abs(page.evaluate("document.querySelector('video').duration") - 3.0) < 0.3
        assert page.locator("#paths polyline").count() >= 1
        assert "cm/min" in page.locator("#summary").inner_text()
        _scrub(page, 2.0)
        assert page.evaluate("document.querySelector('video').currentTime") > 1.5
        page.screenshot(path=tmp_path / "physics.png", full_page=True)
        _keep(tmp_path / "physics.png", "report-physics.png")
    finally:
        page.close()
    assert errors == []
    assert [u for u in requests if not u.startswith(("file:", "data:"))] == []
