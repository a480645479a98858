"""report.html opens in headless Chromium without console errors and its replay starts."""

import re
import shutil
import subprocess

import pytest

from mrtanav.eval.run import evaluate

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking", "--disable-component-update",
         "--disable-sync", "--no-first-run", "--enable-logging=stderr", "--v=0"]


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    out = tmp_path_factory.mktemp("eval")
    evaluate("nearest-goal", "paper-test", 0.3, out, num_envs=8, seed=1)
    return out / "report.html"


def test_report_is_self_contained(report):
    page = report.read_text()
    assert "<table>" in page and "data:image/png;base64," in page and 'id="replay"' in page
    assert not re.search(r"(src|href)=['\"]https?://", page)  # nothing fetched from the network


@pytest.mark.skipif(CHROMIUM is None, reason="chromium not installed (Debian package `chromium`; .ci/run installs it)")
def test_report_renders_in_headless_chromium(report, tmp_path):
    shot = tmp_path / "shot.png"
    base = [CHROMIUM, *FLAGS, f"--user-data-dir={tmp_path / 'profile'}", "--window-size=1200,1800",
            "--virtual-time-budget=3000"]
    dom = subprocess.run([*base, "--dump-dom", report.as_uri()], capture_output=True, text=True, timeout=600)
    assert dom.returncode == 0, dom.stderr[-2000:]
    assert 'data-replay="ready"' in dom.stdout, "the replay script did not run"
    assert 'id="replay-caption">episode' in dom.stdout
    console = [line for line in dom.stderr.splitlines() if "CONSOLE" in line or "Uncaught" in line]
    assert not console, console
    run = subprocess.run([*base, f"--screenshot={shot}", report.as_uri()], capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stderr[-2000:]
    assert shot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and shot.stat().st_size > 20_000


@pytest.mark.skipif(CHROMIUM is None, reason="chromium not installed (Debian package `chromium`; .ci/run installs it)")
def test_replay_link_opens_an_episode_at_a_step_paused(report, tmp_path):
    import json

    data = json.loads(re.search(r'id="replay-data">(.*?)</script>', report.read_text(), re.S).group(1))
    assert len(data["episodes"]) >= 2
    second = data["episodes"][1]
    base = [CHROMIUM, *FLAGS, f"--user-data-dir={tmp_path / 'profile'}", "--virtual-time-budget=3000"]
    dom = subprocess.run([*base, "--dump-dom", report.as_uri() + "#episode=1&step=3"], capture_output=True,
                         text=True, timeout=600)
    assert dom.returncode == 0, dom.stderr[-2000:]
    # paused at step 3 of the second episode: 3 x dt after 3 s of (virtual) time
    assert f'id="replay-caption">episode {second["id"]} ({second["outcome"]}), t = {3 * data["dt"]:.1f} s' in dom.stdout
    assert dom.stdout.count("<option") == len(data["episodes"])
