"""Every command block of README.md runs (issue 37): each ```bash / ```sh / ```python block, on a tiny budget.

Python blocks are executed as written (the README keeps their sizes small). Shell lines run in one
temporary folder, in order (later blocks read what earlier ones wrote, e.g. ``compare`` the
evaluations of the Evaluate section): ``mrtanav ...`` through the CLI's ``main`` in this process,
``python examples/X.py`` and ``python -c`` likewise, ``make X`` as ``make -n X`` only. Budget
options are rewritten (:func:`tiny`): ``--sim-hours`` -> 0.002 with ``--envs 2``, ``--episodes``
-> 1 or 2, ``--steps N`` -> N / 1000 robot-steps of a 2-env, 32-step rollout, a recipe -> a
two-stage recipe of 128 robot-steps each, a scenario family (``--scenario scale``) -> its two smallest
members (one episode of ``scale-128`` alone takes minutes, whatever the budget). Lines that cannot
run here are listed in :data:`SKIPPED` with the reason; the fast tests check that every README line is classified.
"""

from __future__ import annotations

import contextlib
import io
import os
import re
import runpy
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

from mrtanav.eval.families import family_scenarios, is_family

ROOT = Path(__file__).resolve().parent.parent
README = ROOT / "README.md"
FENCE = re.compile(r"^```(\w*)\s*$")
RUN_LANGS = {"bash", "sh", "python"}

# Lines never run by this test, by a prefix of the line, with the reason.
SKIPPED = {
    "pip install": "installs packages (the test environment has every extra)",
    "tensorboard": "a server that runs until stopped",
    "mrtanav sweep ": "starts a Ray instance: tests/sweep/test_sweep_ray.py runs sweep, --resume and sweep-report "
                      "end to end on a tiny spec",
    "mrtanav sweep-report": "needs a finished sweep folder: tests/sweep/test_sweep_ray.py runs it on one",
}
# Lines whose command is not in the package yet: kept out of the run list until it lands.
PENDING: dict[str, str] = {}
# Python blocks not run yet, by a line they contain.
PENDING_PYTHON: dict[str, str] = {}

TRAIN_SET = ["--set", "env.num_envs=2", "--set", "ppo.rollout_steps=32", "--set", "ppo.minibatch_size=64",
             "--set", "ppo.microbatch_size=64"]  # one iteration = 2 envs x 32 steps x 2 robots = 128 robot-steps
TINY_HOURS = "0.002"
TINY_RECIPE = """description: the README test's two-stage recipe (128 robot-steps a stage)
eval: {every: 1, scenario: paper-random-goals, sim_hours: 0.002}
stages:
  - name: first
    config: fast
    steps: 128
    set: {env.num_envs: 2, ppo.rollout_steps: 32, ppo.minibatch_size: 64, ppo.microbatch_size: 64}
  - name: second
    config: fast
    steps: 256
    set: {env.num_envs: 2, ppo.rollout_steps: 32, ppo.minibatch_size: 64, ppo.microbatch_size: 64}
"""


def blocks(text: str | None = None) -> list[tuple[str, str, int]]:
    """(language, body, line number of the fence) of every fenced block of the README."""
    lines = (README.read_text(encoding="utf-8") if text is None else text).splitlines()
    out, lang, body, start = [], None, [], 0
    for i, line in enumerate(lines, 1):
        m = FENCE.match(line)
        if m and lang is None:
            lang, body, start = m.group(1) or "text", [], i
        elif line.strip() == "```" and lang is not None:
            out.append((lang, "\n".join(body), start))
            lang = None
        elif lang is not None:
            body.append(line)
    assert lang is None, f"README.md: the block opened at line {start} is never closed"
    return out


def shell_lines(body: str) -> list[str]:
    """The commands of a shell block: continuation lines joined, comments and blank lines dropped."""
    joined = body.replace("\\\n", " ")
    return [line.strip() for line in joined.splitlines() if shlex.split(line, comments=True)]


def classify(line: str) -> tuple[str, str]:
    """("run" | "skip" | "pending", the reason) for one shell line."""
    for table, kind in ((SKIPPED, "skip"), (PENDING, "pending")):
        for prefix, why in table.items():
            if line.startswith(prefix):
                return kind, why
    head = shlex.split(line, comments=True)[0]
    if head in ("mrtanav", "make", "python"):
        return "run", ""
    raise AssertionError(f"README.md line {line!r}: neither runnable here nor listed in SKIPPED / PENDING")


def _set_option(argv: list[str], name: str, value: str) -> list[str]:
    """``argv`` with ``name``'s value replaced by ``value``, or the option added."""
    if name in argv:
        i = argv.index(name)
        return [*argv[:i + 1], value, *argv[i + 2:]]
    return [*argv, name, value]


def tiny(argv: list[str], recipe: str = "tiny-recipe.yaml") -> list[str]:
    """A README command line's arguments (after ``mrtanav`` or the script) rewritten to a tiny budget."""
    cmd = argv[0] if argv else ""
    if cmd in ("eval", "compare") and (cmd == "eval" or "--methods" in argv):
        if "--episodes" in argv:
            argv = _set_option(argv, "--episodes", "2")
        else:
            argv = _set_option(argv, "--sim-hours", TINY_HOURS)
        argv = _set_option(argv, "--envs", "2")
        if "--scenario" in argv and is_family(target := argv[argv.index("--scenario") + 1]):
            argv = _set_option(argv, "--scenario", ",".join(family_scenarios(target)[:2]))
    elif cmd == "play":
        argv = _set_option(_set_option(argv, "--episodes", "1"), "--size", "96")
    elif cmd == "train" and "--recipe" in argv:
        argv = _set_option(argv, "--recipe", recipe)
    elif cmd == "train":
        steps = int(argv[argv.index("--steps") + 1]) if "--steps" in argv else 128_000
        argv = _set_option(argv, "--steps", str(max(128, steps // 1000)))
        if "--eval-every" in argv:
            argv = _set_option(_set_option(argv, "--eval-every", "1"), "--eval-hours", TINY_HOURS)
        argv = [*argv, *TRAIN_SET]
    elif cmd == "export":
        argv = _set_option(argv, "--check", "8")
    elif cmd.endswith("sb3_ppo.py"):
        argv = _set_option(_set_option(_set_option(argv, "--steps", "256"), "--worlds", "2"), "--eval-hours",
                           TINY_HOURS)
    elif cmd.endswith("benchmarl_mappo.py"):
        argv = _set_option(_set_option(_set_option(argv, "--frames", "200"), "--batch", "100"), "--envs", "2")
    return argv


def tiny_code(code: str) -> str:
    """A ``python -c`` snippet with its episode counts cut to 1."""
    return re.sub(r"episodes=\d+", "episodes=1", code)


def _run_mrtanav(argv: list[str], stdout_to: str | None) -> int:
    from mrtanav.cli.app import main

    sink = open(stdout_to, "w", encoding="utf-8") if stdout_to else io.StringIO()  # noqa: SIM115
    with sink, contextlib.redirect_stdout(sink):
        return main(argv)


def _run_script(path: Path, argv: list[str]) -> int:
    old = sys.argv
    sys.argv = [str(path), *argv]
    try:
        with contextlib.redirect_stdout(io.StringIO()):
            runpy.run_path(str(path), run_name="__main__")
        return 0
    except SystemExit as e:
        return int(e.code or 0)
    finally:
        sys.argv = old


def run_line(line: str) -> int:
    """Run one README shell line (already classified "run") in the current folder; its exit status."""
    words = shlex.split(line, comments=True)
    stdout_to = None
    if ">" in words:  # `mrtanav scenario show NAME > FILE`
        i = words.index(">")
        words, stdout_to = words[:i], words[i + 1]
    if words[0] == "make":
        return subprocess.run(["make", "-n", *words[1:]], cwd=ROOT, capture_output=True).returncode
    if words[0] == "mrtanav":
        return _run_mrtanav(tiny(words[1:]), stdout_to)
    if words[:2] == ["python", "-c"]:
        exec(compile(tiny_code(words[2]), "<README python -c>", "exec"), {"__name__": "__main__"})
        return 0
    script = ROOT / words[1]
    return _run_script(script, tiny([str(script), *words[2:]])[1:])


def runnable_python(body: str) -> str | None:
    """None if the block is pending (with a TODO in :data:`PENDING_PYTHON`), else the block."""
    return None if any(key in body for key in PENDING_PYTHON) else body


# ---------------------------------------------------------------- fast checks of the parser and the plan


def test_quick_start_is_exactly_make_demo_and_make_test_first():
    lang, body, _ = blocks()[0]
    assert lang == "bash"
    assert [" ".join(shlex.split(line, comments=True)) for line in shell_lines(body)] == ["make demo", "make test"]


def test_every_readme_line_is_run_or_skipped_with_a_reason():
    kinds = []
    for lang, body, _ in blocks():
        if lang in ("bash", "sh"):
            kinds += [classify(line)[0] for line in shell_lines(body)]
    assert kinds.count("run") >= 20, kinds  # the README's commands are run, not skipped


def test_budgets_are_rewritten_small():
    assert tiny(["eval", "--policy", "x", "--sim-hours", "2", "--out", "o"]) == [
        "eval", "--policy", "x", "--sim-hours", TINY_HOURS, "--out", "o", "--envs", "2"]
    assert tiny(["eval", "--policy", "x", "--episodes", "200", "--out", "o"])[4] == "2"
    assert tiny(["train", "fast", "--out", "r", "--steps", "400000", "--resume"])[:6] == [
        "train", "fast", "--out", "r", "--steps", "400"]
    assert tiny(["train", "--recipe", "pretrained", "--out", "p"], recipe="t.yaml") == [
        "train", "--recipe", "t.yaml", "--out", "p"]
    assert tiny(["compare", "a", "b", "--out", "c"]) == ["compare", "a", "b", "--out", "c"]
    assert tiny(["compare", "--methods", "m", "--scenario", "scale", "--sim-hours", "0.5"]) == [
        "compare", "--methods", "m", "--scenario", "scale-2,scale-4", "--sim-hours", TINY_HOURS, "--envs", "2"]
    assert tiny(["compare", "--methods", "m", "--scenario", "dense-8"])[4] == "dense-8"
    assert "episodes=1" in tiny_code("record_bag('p', 's', 'b', episodes=5)")
    lines = shell_lines("mrtanav compare --methods a \\\n    --sim-hours 0.5 --out x   # note\n\n# only a comment")
    assert lines == ["mrtanav compare --methods a      --sim-hours 0.5 --out x   # note"]


LINK = re.compile(r"\]\(([^)#\s]+)(?:#[^)]*)?\)")


@pytest.mark.parametrize("page", ["README.md", "docs/README.md", "docs/results.md"])
def test_every_relative_link_resolves(page):
    path = ROOT / page
    missing = [t for t in LINK.findall(path.read_text(encoding="utf-8"))
               if "://" not in t and not (path.parent / t).exists()]
    assert not missing, f"{page}: links to missing files {missing}"


def test_docs_index_lists_every_docs_page():
    index = (ROOT / "docs" / "README.md").read_text(encoding="utf-8")
    listed = set(LINK.findall(index))
    pages = {p.name for p in (ROOT / "docs").glob("*.md")} - {"README.md"}
    assert pages <= listed, f"docs/README.md does not list {sorted(pages - listed)}"


# ---------------------------------------------------------------- the README itself


@pytest.mark.slow
def test_every_readme_block_runs_on_a_tiny_budget(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("MRTANAV_THREADS", "1")
    (tmp_path / "tiny-recipe.yaml").write_text(TINY_RECIPE, encoding="utf-8")
    failures = []
    for lang, body, start in blocks():
        if lang not in RUN_LANGS:
            continue
        if lang == "python":
            code = runnable_python(body)
            if code is None:
                continue
            try:
                with contextlib.redirect_stdout(io.StringIO()):
                    exec(compile(code, f"README.md:{start}", "exec"), {"__name__": "__main__"})
            except Exception as err:  # noqa: BLE001 - every failure is reported with its block
                failures.append(f"README.md:{start} (python): {type(err).__name__}: {err}")
            continue
        for line in shell_lines(body):
            if classify(line)[0] != "run":
                continue
            try:
                rc = run_line(line)
            except Exception as err:  # noqa: BLE001
                rc = f"{type(err).__name__}: {err}"
            if rc != 0:
                failures.append(f"README.md:{start}: {line!r} -> {rc}")
    assert not failures, "\n".join(failures)
    assert os.path.isfile(tmp_path / "runs" / "x" / "policy.safetensors")
