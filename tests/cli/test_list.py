"""mrtanav --version and mrtanav list: what is bundled, one line each."""

import pytest

import mrtanav
from mrtanav.cli import main


def test_version(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["--version"])
    assert exc.value.code == 0 and capsys.readouterr().out.strip() == f"mrtanav {mrtanav.__version__}"


def test_list_names_every_bundled_item_with_a_description(capsys):
    assert main(["list"]) == 0
    out = capsys.readouterr().out
    lines = {ln.split()[0]: ln for ln in out.splitlines() if ln.startswith("  ")}
    assert "43 goal pairs" in lines["paper-test"]  # the scenario's own description
    assert lines["fast"].endswith("Our settings for the quickest time-to-quality on a 2-core CPU.")
    assert "Long et al. policy" in lines["long-stage2"]  # "et al." does not end the sentence
    assert "PRIVILEGED" in lines["hungarian-orca"] and "any-n" in lines
    assert main(["list", "configs"]) == 0
    only = capsys.readouterr().out
    assert "paper-test" not in only and "any-n" in only


def test_list_refuses_an_unknown_kind(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["list", "robots"])
    assert exc.value.code == 2 and "invalid choice" in capsys.readouterr().err


def test_train_help_names_every_bundled_config(capsys):
    with pytest.raises(SystemExit):
        main(["train", "--help"])
    out = capsys.readouterr().out
    for name in ("paper", "fast", "any-n", "long", "long-stage2", "long-stage3"):
        assert name in out


def test_every_option_has_help_text():
    import argparse

    from mrtanav.cli import build_parser

    parser = build_parser()
    subs = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    for name, sub in subs.choices.items():
        for action in sub._actions:
            if not isinstance(action, argparse._HelpAction):
                assert action.help, f"mrtanav {name} {action.option_strings or action.dest}: no help text"


def test_stdout_errors_end_quietly(tmp_path):
    """`mrtanav list > /dev/full` says why in one line; `mrtanav list | head -1` is not an error."""
    import subprocess
    import sys

    cmd = [sys.executable, "-m", "mrtanav.cli", "list"]
    with open("/dev/full", "w") as full:
        proc = subprocess.run(cmd, stdout=full, stderr=subprocess.PIPE, text=True, timeout=600)
    assert proc.returncode == 2 and "Traceback" not in proc.stderr
    assert proc.stderr.strip() == "mrtanav: error: cannot write to standard output (No space left on device)"
    head = subprocess.run(f"{sys.executable} -m mrtanav.cli list | head -1", shell=True, capture_output=True,
                          text=True, timeout=600)
    assert head.stdout == "scenarios:\n" and "Traceback" not in head.stderr and head.stderr == ""


def test_list_scenarios_names_random_n_with_its_range_and_the_realistic_variants(capsys):
    """Every name listed loads: the bundled files, random-N (N in the range of n_robots) and NAME-realistic."""
    from mrtanav.env.config import load_scenario, scenario_names

    assert main(["list", "scenarios"]) == 0
    lines = {ln.split()[0]: ln for ln in capsys.readouterr().out.splitlines() if ln.startswith("  ")}
    assert "random" not in lines and "N = 1..128" in lines["random-N"] and "e.g. random-4" in lines["random-N"]
    assert "NAME-realistic" in lines and "latency" in lines["NAME-realistic"]
    assert len(lines) == len(scenario_names()) + 1
    for name in lines:
        if name not in ("random-N", "NAME-realistic"):
            assert load_scenario(name).name == name
            assert load_scenario(f"{name}-realistic").realism.latency_steps == 1
    assert load_scenario("random-1").n_robots == 1 and load_scenario("random-64").n_robots == 64
    with pytest.raises(ValueError, match=r"n_robots: 129 is out of range; allowed \[1, 128\]"):
        load_scenario("random-129")
