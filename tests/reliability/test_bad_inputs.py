"""Bad inputs are refused with one clear line that names the offending argument, key or file.

Table-driven: every row is one bad input. The CLI rows run ``mrtanav.cli.main`` in-process and
want exit code 2 (argparse's ``SystemExit(2)`` counts), no traceback, and a message on stderr
that names the culprit; the API rows want a ``ValueError`` whose message names it. Every row runs
under a time bound. ``match`` holds one or more substrings ("{tmp}" = the case's ``tmp_path``); the
message must contain at least one of them.

So that a wrongly accepted input is reported rather than left running: eval rows use
``--sim-hours 0.001 --envs 1``, and training rows stop at the first PPO iteration
(``Trainer.train_iteration`` is replaced by a stub that raises ``_TrainingStarted``: everything up
to the first iteration, config loading and trainer construction included, runs for real).
"""

from __future__ import annotations

import copy
import math
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pytest
import yaml

import mrtanav
from mrtanav.cli import main
from mrtanav.env.config import load_scenario
from mrtanav.train.config import load_train_config
from mrtanav.train.trainer import Trainer

CLI_TIME_LIMIT_S = 60.0
API_TIME_LIMIT_S = 60.0
DIR = "<a folder>"  # a file content meaning: create a folder at that name


class _TrainingStarted(BaseException):
    """Raised by the stubbed first PPO iteration: the input was accepted and training began."""


def _training_started(self, *args, **kwargs):
    raise _TrainingStarted


def merge(base: dict, patch: dict) -> dict:
    """``base`` with ``patch`` merged in recursively (non-mapping values replace)."""
    out = copy.deepcopy(base)
    for k, v in patch.items():
        out[k] = merge(out[k], v) if isinstance(v, dict) and isinstance(out.get(k), dict) else copy.deepcopy(v)
    return out


def _alts(match: str | tuple[str, ...]) -> tuple[str, ...]:
    return (match,) if isinstance(match, str) else tuple(match)


def _first_line(text: str) -> str:
    lines = [ln for ln in str(text).strip().splitlines() if ln.strip()]
    return lines[0][:240] if lines else ""


def _write(tmp: Path, name: str, content: Any) -> None:
    path = tmp / name
    path.parent.mkdir(parents=True, exist_ok=True)
    if content == DIR:
        path.mkdir()
    elif isinstance(content, bytes):
        path.write_bytes(content)
    elif isinstance(content, (dict, list)):
        path.write_text(yaml.safe_dump(content, sort_keys=False))
    else:
        path.write_text(content)


# ====================================================================================== CLI rows
@dataclass(frozen=True)
class CliCase:
    id: str
    argv: tuple[str, ...]
    match: tuple[str, ...]
    files: tuple[tuple[str, Any], ...] = ()  # (name, content) written into tmp_path first
    forbid: tuple[str, ...] = ()  # substrings that must NOT be in stderr (e.g. the name of another option)


def cli(id: str, argv: list[str], match: str | tuple[str, ...], files: dict[str, Any] | None = None,
        forbid: tuple[str, ...] = ()) -> CliCase:
    return CliCase(id, tuple(argv), _alts(match), tuple((files or {}).items()), forbid)


# a training config that trains quickly if it is (wrongly) accepted
TRAIN_BASE = {"env": {"scenario": "paper", "num_envs": 1},
              "ppo": {"rollout_steps": 4, "minibatch_size": 8, "microbatch_size": 8, "epochs": 1},
              "run": {"total_steps": 8, "seed": 0}}
TRAIN_ARGV = ["train", "{tmp}/cfg.yaml", "--out", "{tmp}/run", "--quiet"]
TRAIN_YAML = yaml.safe_dump(TRAIN_BASE, sort_keys=False)


def train_cfg(id: str, patch: dict, match: str | tuple[str, ...]) -> CliCase:
    """``mrtanav train`` with TRAIN_BASE + ``patch`` as its config file."""
    return cli(id, TRAIN_ARGV, match, {"cfg.yaml": merge(TRAIN_BASE, patch)})


def train_text(id: str, content: Any, match: str | tuple[str, ...] = "{tmp}/cfg.yaml") -> CliCase:
    """``mrtanav train`` with ``content`` (text, bytes, DIR) as the config file."""
    return cli(id, TRAIN_ARGV, match, {"cfg.yaml": content})


def train_args(id: str, extra: list[str], match: str | tuple[str, ...], forbid: tuple[str, ...] = ()) -> CliCase:
    """``mrtanav train`` with a good config and the ``extra`` arguments."""
    return cli(id, TRAIN_ARGV + extra, match, {"cfg.yaml": TRAIN_BASE}, forbid)


EVAL_BASE = {"policy": "nearest-goal", "scenario": "paper-test", "sim_hours": "0.001", "envs": "1", "seed": "0",
             "out": "{tmp}/eval"}


def ev(id: str, match: str | tuple[str, ...], files: dict[str, Any] | None = None, **changes: str) -> CliCase:
    """``mrtanav eval`` with a quick set of arguments, ``changes`` replacing / adding options."""
    opts = {**EVAL_BASE, **changes}
    argv = ["eval"] + [f"--{k.replace('_', '-')}={v}" for k, v in opts.items()] + ["--quiet"]
    return cli(id, argv, match, files)


def cmp(id: str, argv: list[str], match: str | tuple[str, ...], files: dict[str, Any] | None = None) -> CliCase:
    """``mrtanav compare``; with --methods, a quick protocol (options appended after the run folders, so that
    none of them swallows a folder)."""
    quick = [] if "--methods" not in argv else [
        f"{opt}={value}" for opt, value in (("--sim-hours", "0.001"), ("--envs", "1"), ("--seeds", "0"))
        if not any(a == opt or a.startswith(opt + "=") for a in argv)]
    return cli(id, ["compare"] + argv + quick, match, files)


BAD_UTF8 = b"name: \xff\xfe\xfa broken\nenv: {num_envs: 1}\n"
BAD_YAML = "env: {scenario: paper, num_envs: [1\nppo: {lr: 0.1\n"
PY_TAG = "!!python/object:collections.OrderedDict {}\n"
DUP_KEY = TRAIN_YAML + "ppo: {epochs: 2}\n"  # 'ppo' appears twice at the top level
# "billion laughs": nine levels of aliases, each ten times the previous (10^9 strings if expanded)
BOMB = "a0: &a0 [lol]\n" + "".join(f"a{i}: &a{i} [{', '.join([f'*a{i - 1}'] * 10)}]\n" for i in range(1, 10))

CLI_CASES = [
    # --------------------------------------------------------------- train: the config file itself
    cli("train-config-missing", ["train", "{tmp}/missing.yaml", "--out", "{tmp}/run", "--quiet"],
        "{tmp}/missing.yaml"),
    train_text("train-config-is-directory", DIR),
    train_text("train-config-empty-file", ""),
    train_text("train-config-whitespace-only", "\n   \n"),
    train_text("train-config-non-utf8", BAD_UTF8),
    train_text("train-config-invalid-yaml", BAD_YAML),
    train_text("train-config-python-tag", PY_TAG),
    train_text("train-config-duplicate-top-key", DUP_KEY, "ppo"),
    train_text("train-config-alias-bomb", BOMB, "aliases"),
    train_text("train-config-top-level-list", "- env\n- ppo\n"),
    train_text("train-config-top-level-scalar", "42\n"),
    # --------------------------------------------------------------- train: keys and values
    train_cfg("train-config-unknown-top-key", {"bogus_key": 1}, "bogus_key"),
    train_cfg("train-config-unknown-ppo-key", {"ppo": {"bogus_knob": 1}}, "ppo.bogus_knob"),
    train_cfg("train-config-num-envs-string", {"env": {"num_envs": "4"}}, "env.num_envs"),
    train_cfg("train-config-epochs-float", {"ppo": {"epochs": 1.5}}, "ppo.epochs"),
    train_cfg("train-config-lr-list", {"ppo": {"lr": [0.001]}}, "ppo.lr"),
    train_cfg("train-config-lr-negative", {"ppo": {"lr": -1}}, "ppo.lr"),
    train_cfg("train-config-gamma-2", {"ppo": {"gamma": 2}}, "ppo.gamma"),
    train_cfg("train-config-num-envs-0", {"env": {"num_envs": 0}}, "env.num_envs"),
    train_cfg("train-config-unknown-scenario", {"env": {"scenario": "nowhere"}}, "env.scenario"),
    train_cfg("train-config-unknown-override", {"env": {"overrides": {"bogus_override": 1}}}, "bogus_override"),
    train_cfg("train-config-run-device-gpu", {"run": {"device": "gpu"}}, "run.device"),
    # --------------------------------------------------------------- train: options
    train_args("train-steps-0", ["--steps=0"], "--steps"),
    train_args("train-steps-negative", ["--steps=-5"], "--steps"),
    train_args("train-steps-abc", ["--steps=abc"], "--steps"),
    train_args("train-seed-negative", ["--seed=-1"], "--seed"),
    train_args("train-eval-every-negative", ["--eval-every=-1"], "--eval-every"),
    train_args("train-eval-hours-0", ["--eval-every=1", "--eval-hours=0"], "--eval-hours", forbid=("--sim-hours",)),
    train_args("train-eval-hours-nan", ["--eval-every=1", "--eval-hours=nan"], "--eval-hours",
               forbid=("--sim-hours",)),
    train_args("train-eval-hours-inf", ["--eval-every=1", "--eval-hours=inf"], "--eval-hours",
               forbid=("--sim-hours",)),
    train_args("train-device-cuda-absent", ["--device=cuda"], "cuda"),
    train_args("train-init-from-missing", ["--init-from={tmp}/nothing.safetensors"], "--init-from"),
    train_args("train-resume-without-checkpoint", ["--resume"], "--resume"),
    cli("train-out-is-regular-file", ["train", "{tmp}/cfg.yaml", "--out", "{tmp}/taken.txt", "--quiet"],
        ("--out", "{tmp}/taken.txt"), {"cfg.yaml": TRAIN_BASE, "taken.txt": "not a folder\n"}),
    # --------------------------------------------------------------- eval
    ev("eval-unknown-policy", "--policy", policy="no-such-policy"),
    ev("eval-policy-file-not-a-policy", ("--policy", "{tmp}/junk.safetensors"),
       {"junk.safetensors": b"this is not a safetensors file"}, policy="{tmp}/junk.safetensors"),
    ev("eval-unknown-scenario", "--scenario", scenario="nowhere"),
    ev("eval-scenario-file-bad-value", "n_robots", {"scen.yaml": {"n_robots": 0}}, scenario="{tmp}/scen.yaml"),
    ev("eval-sim-hours-0", "--sim-hours", sim_hours="0"),
    ev("eval-sim-hours-negative", "--sim-hours", sim_hours="-1"),
    ev("eval-sim-hours-nan", "--sim-hours", sim_hours="nan"),
    ev("eval-sim-hours-inf", "--sim-hours", sim_hours="inf"),
    ev("eval-sim-hours-abc", "--sim-hours", sim_hours="abc"),
    ev("eval-envs-0", "--envs", envs="0"),
    ev("eval-envs-negative", "--envs", envs="-3"),
    ev("eval-envs-float", "--envs", envs="1.5"),
    ev("eval-seed-negative", "--seed", seed="-1"),
    ev("eval-seed-abc", "--seed", seed="abc"),
    ev("eval-out-empty", "--out", out=""),
    ev("eval-out-is-regular-file", ("--out", "{tmp}/taken.txt"), {"taken.txt": "x\n"}, out="{tmp}/taken.txt"),
    ev("eval-out-parent-is-regular-file", ("--out", "{tmp}/taken.txt"), {"taken.txt": "x\n"},
       out="{tmp}/taken.txt/sub"),
    ev("eval-device-cuda-absent", "cuda", device="cuda"),
    ev("eval-device-unknown", "--device", device="gpu"),
    ev("eval-baseline-config-missing", "{tmp}/nope.yaml", baseline_config="{tmp}/nope.yaml"),
    ev("eval-baseline-config-invalid-yaml", "{tmp}/b.yaml", {"b.yaml": BAD_YAML}, baseline_config="{tmp}/b.yaml"),
    ev("eval-baseline-config-unknown-key", "fan.bogus", {"b.yaml": {"fan": {"bogus": 1}}},
       baseline_config="{tmp}/b.yaml"),
    ev("eval-baseline-config-wrong-type", "orca.n_v", {"b.yaml": {"orca": {"n_v": "many"}}},
       baseline_config="{tmp}/b.yaml"),
    ev("eval-baseline-config-r-safe-above-r-risk", "fan.r_safe", {"b.yaml": {"fan": {"r_safe": 2.0, "r_risk": 1.0}}},
       baseline_config="{tmp}/b.yaml"),
    # --------------------------------------------------------------- compare
    cmp("compare-neither-runs-nor-methods", [], "--methods"),
    cmp("compare-runs-and-methods", ["{tmp}/a", "--methods", "nearest-goal"], "--methods",
        {"a/results.json": "{}"}),
    cmp("compare-run-folder-missing", ["{tmp}/no-such-run"], "{tmp}/no-such-run"),
    cmp("compare-run-results-corrupt", ["{tmp}/broken"], "{tmp}/broken", {"broken/results.json": "{not json"}),
    cmp("compare-unknown-method", ["--methods", "no-such-method"], "no-such-method"),
    cmp("compare-seeds-abc", ["--methods", "nearest-goal", "--seeds", "abc"], "--seeds"),
    cmp("compare-seeds-negative", ["--methods", "nearest-goal", "--seeds=-1"], "--seeds"),
    cli("compare-sim-hours-0", ["compare", "--methods", "nearest-goal", "--sim-hours=0"], "--sim-hours"),
    cli("compare-envs-0", ["compare", "--methods", "nearest-goal", "--envs=0"], "--envs"),
    # --------------------------------------------------------------- demo
    cli("demo-sim-hours-0", ["demo", "--sim-hours=0", "--envs=1", "--out={tmp}/demo"], "--sim-hours"),
    cli("demo-envs-0", ["demo", "--sim-hours=0.001", "--envs=0", "--out={tmp}/demo"], "--envs"),
    cli("demo-unknown-policy", ["demo", "--policy=no-such-policy", "--sim-hours=0.001", "--envs=1",
                                "--out={tmp}/demo", "--quiet"], "--policy"),
    # --------------------------------------------------------------- sizes, digits, names (this round's classes)
    cli("play-size-100000", ["play", "--policy=random", "--out={tmp}/p.gif", "--size=100000", "--quiet"], "--size"),
    cli("play-episodes-1000", ["play", "--policy=random", "--out={tmp}/p.gif", "--episodes=1000", "--quiet"],
        "--episodes"),
    cli("scenario-draw-size-0", ["scenario", "draw", "paper-test", "--out={tmp}/w.png", "--size=0"], "--size"),
    ev("eval-envs-5000-digits", "--envs", envs="9" * 5000),
    ev("eval-seed-2-to-the-64", "--seed", seed=str(2**64)),
    ev("eval-scenario-5000-digit-n-robots", ("{tmp}/big.yaml", "limited to 100"),
       {"big.yaml": "name: big\nn_robots: " + "9" * 5000 + "\n"}, scenario="{tmp}/big.yaml"),
    ev("eval-scenario-name-300-characters", ("scenario", "bytes long"), scenario="x" * 300),
    ev("eval-policy-name-300-characters", ("too long", "bytes long"), policy="y" * 300 + ".safetensors"),
    ev("eval-threads-2000", "--threads", threads="2000"),
    train_args("train-init-from-empty", ["--init-from="], "--init-from"),
    train_args("train-threads-0", ["--threads=0"], "--threads"),
    cli("export-check-1e9", ["export", "--policy=pretrained", "--out={tmp}/p.onnx", "--check=1000000000"],
        "--check"),
    # --------------------------------------------------------------- files mrtanav reads (this round's classes)
    ev("eval-policy-sb3-not-a-zip", ("{tmp}/m.zip",), {"m.zip": b"PK but not really a zip"},
       policy="sb3:{tmp}/m.zip"),
    ev("eval-policy-sb3-folder", ("{tmp}/mz",), {"mz": DIR}, policy="sb3:{tmp}/mz"),
    ev("eval-policy-safetensors-truncated-header", ("{tmp}/p.safetensors",),
       {"p.safetensors": (10**6).to_bytes(8, "little") + b'{"a": '}, policy="{tmp}/p.safetensors"),
    cli("replay-bag-is-a-file", ["replay", "{tmp}/bag.db3", "--policy={tmp}/p.onnx", "--out={tmp}/r.csv"],
        ("{tmp}/bag.db3", "{tmp}/p.onnx"), {"bag.db3": b"SQLite format 3\x00 garbage", "p.onnx": b"garbage"}),
    cli("replay-bag-empty-folder", ["replay", "{tmp}/bag", "--policy={tmp}/p.onnx", "--out={tmp}/r.csv"],
        ("{tmp}/bag", "{tmp}/p.onnx"), {"bag": DIR, "p.onnx": b"garbage"}),
    cli("replay-onnx-garbage", ["replay", "{tmp}/bag", "--policy={tmp}/p.onnx", "--out={tmp}/r.csv"],
        ("{tmp}/p.onnx", "{tmp}/bag"), {"bag/metadata.yaml": "not: [a bag", "p.onnx": b"\x08\x07garbage"}),
    cli("replay-timeout-nan", ["replay", "{tmp}/bag", "--policy={tmp}/p.onnx", "--out={tmp}/r.csv", "--timeout=nan"],
        "--timeout", forbid=("timeout_s",)),
    cmp("compare-results-json-a-list", ["{tmp}/a"], "{tmp}/a", {"a/results.json": "[1, 2]"}),
]


@pytest.mark.parametrize("case", CLI_CASES, ids=[c.id for c in CLI_CASES])
def test_cli_refuses_bad_input(case: CliCase, tmp_path: Path, capsys, monkeypatch) -> None:
    for name, content in case.files:
        _write(tmp_path, name, content)
    monkeypatch.chdir(tmp_path)  # a wrongly accepted relative / empty --out lands here, not in the repo
    monkeypatch.setattr(Trainer, "train_iteration", _training_started)
    argv = [a.replace("{tmp}", str(tmp_path)) for a in case.argv]
    code: Any = None
    raised: BaseException | None = None
    t0 = time.monotonic()
    try:
        code = main(argv)
    except SystemExit as exc:  # argparse errors
        code = exc.code
    except _TrainingStarted:
        code = "accepted: training started"
    except Exception as exc:  # noqa: BLE001 - an exception escaping main() is a traceback for the user
        raised = exc
    elapsed = time.monotonic() - t0
    out, err = capsys.readouterr()
    problems = []
    if raised is not None:
        problems.append(f"traceback: {type(raised).__name__}: {_first_line(raised)}")
    elif code != 2:
        problems.append(f"exit code {code!r} (want 2), stderr {_first_line(err)!r}")
    if "Traceback" in out + err:
        problems.append("'Traceback' printed")
    if raised is None and code == 2:
        want = [m.replace("{tmp}", str(tmp_path)) for m in case.match]
        if not any(m in err for m in want):
            problems.append(f"stderr does not name {' / '.join(want)}: {err.strip()[-300:]!r}")
        for bad in case.forbid:
            if bad in err:
                problems.append(f"stderr names {bad!r} (the wrong option): {err.strip()[-200:]!r}")
    if elapsed > CLI_TIME_LIMIT_S:
        problems.append(f"took {elapsed:.0f} s (limit {CLI_TIME_LIMIT_S:.0f} s)")
    assert not problems, "; ".join(problems)


# ====================================================================================== API rows
@dataclass(frozen=True)
class ApiCase:
    id: str
    call: Callable[[Path], Any]  # gets tmp_path
    match: tuple[str, ...]


def api(id: str, call: Callable[[Path], Any], match: str | tuple[str, ...]) -> ApiCase:
    return ApiCase(id, call, _alts(match))


def run_api_case(case: ApiCase, tmp_path: Path) -> None:
    problems = []
    t0 = time.monotonic()
    try:
        result = case.call(tmp_path)
    except ValueError as exc:
        want = [m.replace("{tmp}", str(tmp_path)) for m in case.match]
        if not any(m in str(exc) for m in want):
            problems.append(f"{type(exc).__name__} does not name {' / '.join(want)}: {_first_line(exc)!r}")
    except Exception as exc:  # noqa: BLE001 - the wrong exception type is what this reports
        problems.append(f"{type(exc).__name__} instead of ValueError: {_first_line(exc)!r}")
    else:
        problems.append(f"silently accepted (returned {type(result).__name__})")
    elapsed = time.monotonic() - t0
    if elapsed > API_TIME_LIMIT_S:
        problems.append(f"took {elapsed:.0f} s (limit {API_TIME_LIMIT_S:.0f} s)")
    assert not problems, "; ".join(problems)


# ---------------------------------------------------------------------------- training configs
TRAIN_API_BASE = {"env": {"scenario": "paper", "num_envs": 1}}


def tc(id: str, patch: dict, match: str | tuple[str, ...]) -> ApiCase:
    """``load_train_config`` of TRAIN_API_BASE + ``patch`` (a dict)."""
    return api(id, lambda tmp: load_train_config(merge(TRAIN_API_BASE, patch)), match)


def tcf(id: str, content: Any, match: str | tuple[str, ...] = "{tmp}/train.yaml") -> ApiCase:
    """``load_train_config`` of a file holding ``content``."""
    def call(tmp: Path) -> Any:
        _write(tmp, "train.yaml", content)
        return load_train_config(tmp / "train.yaml")
    return api(id, call, match)


ANY_N = {"method": "any-n"}
TRAIN_CONFIG_CASES = [
    tc("cfg-unknown-top-key", {"bogus_key": 1}, "bogus_key"),
    tc("cfg-unknown-ppo-key", {"ppo": {"bogus_knob": 1}}, "ppo.bogus_knob"),
    tc("cfg-unknown-env-key", {"env": {"num_env": 4}}, "env.num_env"),
    tc("cfg-ppo-not-mapping", {"ppo": 5}, "ppo"),
    tc("cfg-ppo-lr-negative", {"ppo": {"lr": -1}}, "ppo.lr"),
    tc("cfg-ppo-lr-string", {"ppo": {"lr": "fast"}}, "ppo.lr"),
    tc("cfg-ppo-lr-list", {"ppo": {"lr": [0.1]}}, "ppo.lr"),
    tc("cfg-ppo-lr-nan", {"ppo": {"lr": math.nan}}, "ppo.lr"),
    tc("cfg-ppo-gamma-2", {"ppo": {"gamma": 2.0}}, "ppo.gamma"),
    tc("cfg-ppo-lam-negative", {"ppo": {"lam": -0.1}}, "ppo.lam"),
    tc("cfg-ppo-epochs-float", {"ppo": {"epochs": 2.5}}, "ppo.epochs"),
    tc("cfg-ppo-epochs-0", {"ppo": {"epochs": 0}}, "ppo.epochs"),
    tc("cfg-ppo-rollout-steps-0", {"ppo": {"rollout_steps": 0}}, "ppo.rollout_steps"),
    tc("cfg-ppo-minibatch-bool", {"ppo": {"minibatch_size": True}}, "ppo.minibatch_size"),
    tc("cfg-ppo-lr-schedule-unknown", {"ppo": {"lr_schedule": "cosine"}}, "ppo.lr_schedule"),
    tc("cfg-env-num-envs-0", {"env": {"num_envs": 0}}, "env.num_envs"),
    tc("cfg-env-num-envs-string", {"env": {"num_envs": "4"}}, "env.num_envs"),
    tc("cfg-env-num-envs-negative", {"env": {"num_envs": -1}}, "env.num_envs"),
    tc("cfg-env-scenario-unknown", {"env": {"scenario": "nowhere"}}, "env.scenario"),
    tc("cfg-env-scenario-int", {"env": {"scenario": 5}}, "env.scenario"),
    tc("cfg-env-overrides-unknown", {"env": {"overrides": {"bogus_override": 1}}}, "bogus_override"),
    tc("cfg-env-overrides-bad-value", {"env": {"overrides": {"n_robots": 0}}}, "n_robots"),
    tc("cfg-env-overrides-not-mapping", {"env": {"overrides": "q=3"}}, "env.overrides"),
    tc("cfg-env-assignment-unknown", {"env": {"assignment": "telepathy"}}, "env.assignment"),
    tc("cfg-env-compile-auto", {"env": {"compile": "auto"}}, "env.compile"),
    tc("cfg-env-navigation-reward-range", {"env": {"navigation_reward": {"r_collision": 5.0}}},
       "env.navigation_reward.r_collision"),
    tc("cfg-env-mix-not-list", {**ANY_N, "env": {"mix": "paper"}}, "env.mix"),
    tc("cfg-env-mix-unknown-scenario", {**ANY_N, "env": {"mix": [{"scenario": "nowhere", "num_envs": 1}]}},
       "env.mix[0].scenario"),
    tc("cfg-env-mix-num-envs-0", {**ANY_N, "env": {"mix": [{"scenario": "paper", "num_envs": 0}]}},
       "env.mix[0].num_envs"),
    tc("cfg-env-mix-unknown-key", {**ANY_N, "env": {"mix": [{"scenario": "paper", "bogus": 1}]}},
       "env.mix[0].bogus"),
    tc("cfg-env-mix-fixed-n-method", {"env": {"mix": [{"scenario": "paper", "num_envs": 1}]}}, "env.mix"),
    tc("cfg-run-total-steps-0", {"run": {"total_steps": 0}}, "run.total_steps"),
    tc("cfg-run-total-steps-string", {"run": {"total_steps": "many"}}, "run.total_steps"),
    tc("cfg-run-seed-negative", {"run": {"seed": -1}}, "run.seed"),
    tc("cfg-run-device-gpu", {"run": {"device": "gpu"}}, "run.device"),
    tc("cfg-run-threads-0", {"run": {"threads": 0}}, "run.threads"),
    tc("cfg-network-laser-width-0", {"network": {"laser_width": 0}}, "network.laser_width"),
    tc("cfg-network-laser-width-float", {"network": {"laser_width": 1.5}}, "network.laser_width"),
    tc("cfg-set-network-width-2", {"set_network": {"width": 2}}, "set_network.width"),
    tc("cfg-long-network-log-std-100", {"long_network": {"log_std_init": 100.0}}, "long_network.log_std_init"),
    tc("cfg-method-unknown", {"method": "telepathy"}, "method"),
    tc("cfg-resolved-scenario-mismatch", {"resolved_scenario": {"n_robots": 3}}, "resolved_scenario"),
    api("cfg-file-missing", lambda tmp: load_train_config(tmp / "missing.yaml"), "{tmp}/missing.yaml"),
    tcf("cfg-file-invalid-yaml", BAD_YAML),
    tcf("cfg-file-non-utf8", BAD_UTF8),
    tcf("cfg-file-top-level-list", "- env\n- ppo\n"),
]


@pytest.mark.parametrize("case", TRAIN_CONFIG_CASES, ids=[c.id for c in TRAIN_CONFIG_CASES])
def test_train_config_refuses_bad_input(case: ApiCase, tmp_path: Path) -> None:
    run_api_case(case, tmp_path)


# ---------------------------------------------------------------------------------- scenarios
# a small valid scenario (fixed starts and goals in the paper's arena) that the rows break
SCEN_BASE = {"name": "bad-input-base", "n_robots": 2,
             "starts": {"mode": "fixed", "poses": [[1.0, 0.0, 0.0], [-1.0, 0.0, 3.14]]},
             "goals": {"mode": "fixed", "positions": [[0.0, 1.0], [0.0, -1.0]]},
             "lidar": {"noise_std": 0.0, "beams": 36}}


def sc(id: str, patch: dict, match: str | tuple[str, ...], **overrides: Any) -> ApiCase:
    """``load_scenario`` of SCEN_BASE + ``patch`` with ``overrides``."""
    return api(id, lambda tmp: load_scenario(merge(SCEN_BASE, patch), **overrides), match)


def sn(id: str, name: str, match: str | tuple[str, ...], **overrides: Any) -> ApiCase:
    """``load_scenario`` of a bundled name with ``overrides``."""
    return api(id, lambda tmp: load_scenario(name, **overrides), match)


def sf(id: str, content: Any, match: str | tuple[str, ...] = "{tmp}/scen.yaml") -> ApiCase:
    """``load_scenario`` of a file holding ``content``."""
    def call(tmp: Path) -> Any:
        _write(tmp, "scen.yaml", content)
        return load_scenario(tmp / "scen.yaml")
    return api(id, call, match)


SCENARIO_CASES = [
    sc("scen-unknown-top-key", {"bogus_key": 1}, "bogus_key"),
    sc("scen-unknown-lidar-key", {"lidar": {"bogus": 1}}, "lidar.bogus"),
    sc("scen-unknown-arena-key", {"geometry": {"arena": {"zmax": 1.0}}}, "geometry.arena.zmax"),
    sc("scen-section-not-mapping", {"task": 3}, "task"),
    sc("scen-n-robots-string", {"n_robots": "2"}, "n_robots"),
    sc("scen-n-robots-float", {"n_robots": 2.5}, "n_robots"),
    sc("scen-n-robots-bool", {"n_robots": True}, "n_robots"),
    sc("scen-lidar-beams-string", {"lidar": {"beams": "many"}}, "lidar.beams"),
    sc("scen-task-dt-string", {"task": {"dt": "fast"}}, "task.dt"),
    sc("scen-task-dt-nan", {"task": {"dt": math.nan}}, "task.dt"),
    sc("scen-starts-poses-not-list", {"starts": {"poses": "origin"}}, "starts.poses"),
    sc("scen-starts-pose-two-numbers", {"starts": {"poses": [[1.0, 0.0], [-1.0, 0.0]]}}, "starts.poses[0]"),
    sc("scen-circle-two-numbers", {"geometry": {"circles": [[0.0, 0.0]]}}, "geometry.circles[0]"),
    sc("scen-n-robots-0", {"n_robots": 0}, "n_robots"),
    sc("scen-n-robots-1000", {"n_robots": 1000}, "n_robots"),
    sc("scen-task-R-negative", {"task": {"R": -1.0}}, "task.R"),
    sc("scen-task-dt-0", {"task": {"dt": 0.0}}, "task.dt"),
    sc("scen-observation-q-0", {"observation": {"q": 0}}, "observation.q"),
    sc("scen-task-K-1", {"task": {"K": 1}}, "task.K"),
    sc("scen-lidar-range-min-above-max", {"lidar": {"range_min": 2.0, "range_max": 1.0}}, "lidar.range_min"),
    sc("scen-lidar-range-min-equals-max", {"lidar": {"range_min": 1.0, "range_max": 1.0}}, "lidar.range_min"),
    sc("scen-arena-xmin-above-xmax", {"geometry": {"arena": {"xmin": 2.0, "xmax": -2.0}}}, "geometry.arena"),
    sc("scen-box-zero-half-size", {"geometry": {"boxes": [[0.0, 0.5, 0.0, 0.1]]}}, "geometry.boxes[0]"),
    sc("scen-circle-zero-radius", {"geometry": {"circles": [[0.5, 0.5, 0.0]]}}, "geometry.circles[0]"),
    sc("scen-mover-waypoints-too-few", {"geometry": {"movers": [{"mode": "waypoints", "waypoints": [[0.0, 0.0]]}]}},
       "geometry.movers[0].waypoints"),
    sc("scen-starts-count-mismatch", {"n_robots": 3, "goals": {"positions": [[0, 1], [0, -1], [1, 1]]}},
       "starts.poses"),
    sc("scen-goals-count-mismatch", {"goals": {"positions": [[0.0, 1.0]]}}, "goals.positions"),
    sc("scen-n-goals-below-n-robots", {"n_goals": 1}, "n_goals"),
    sc("scen-obstacle-radius-min-above-max", {"obstacles": {"count": 1, "radius_min": 0.5, "radius_max": 0.2}},
       "obstacles.radius_min"),
    sc("scen-table-one-candidate-list",
       {"goals": {"mode": "table", "candidates": [[[0.0, 1.0]]], "combos": [[0, 0]]}}, "goals.candidates"),
    sc("scen-table-no-combos",
       {"goals": {"mode": "table", "candidates": [[[0.0, 1.0]], [[0.0, -1.0]]], "combos": []}}, "goals.combos"),
    sc("scen-table-combo-index-out-of-range",
       {"goals": {"mode": "table", "candidates": [[[0.0, 1.0]], [[0.0, -1.0]]], "combos": [[0, 5]]}},
       "goals.combos[0]"),
    sc("scen-table-combo-wrong-length",
       {"goals": {"mode": "table", "candidates": [[[0.0, 1.0]], [[0.0, -1.0]]], "combos": [[0]]}},
       "goals.combos[0]"),
    sc("scen-goals-mode-unknown", {"goals": {"mode": "anywhere"}}, "goals.mode"),
    sn("scen-unknown-name", "nowhere", "nowhere"),
    sn("scen-missing-yaml-path", "/nonexistent/dir/scen.yaml", "/nonexistent/dir/scen.yaml"),
    sn("scen-unknown-override", "paper", "bogus_override", bogus_override=1),
    sn("scen-ambiguous-override", "paper", "min_separation", min_separation=0.1),
    sn("scen-override-bad-type", "paper", "task.T_max", T_max="long"),
    sn("scen-override-out-of-range", "paper", "n_robots", n_robots=0),
    sn("scen-override-section-key-bad", "paper", "lidar.noise_std", lidar_noise_std=-1.0),
    sf("scen-file-invalid-yaml", BAD_YAML),
    sf("scen-file-non-utf8", BAD_UTF8),
    sf("scen-file-top-level-list", "- a\n- b\n"),
    # geometry the scenario must refuse (a robot or goal where no robot can be)
    sc("scen-fixed-start-outside-arena", {"starts": {"poses": [[5.0, 0.0, 0.0], [-1.0, 0.0, 3.14]]}}, "starts.poses"),
    sc("scen-fixed-start-inside-circle", {"geometry": {"circles": [[1.0, 0.0, 0.3]]}}, "starts.poses"),
    sc("scen-fixed-goal-outside-arena", {"goals": {"positions": [[5.0, 0.0], [0.0, -1.0]]}}, "goals.positions"),
    sc("scen-fixed-goal-inside-circle", {"geometry": {"circles": [[0.0, 1.0, 0.3]]}}, "goals.positions"),
    sc("scen-fixed-goals-identical", {"goals": {"positions": [[0.0, 1.0], [0.0, 1.0]]}}, "goals.positions"),
    sc("scen-dt-above-T-max", {"task": {"dt": 5.0, "T_max": 1.0}}, ("task.dt", "task.T_max")),
]


@pytest.mark.parametrize("case", SCENARIO_CASES, ids=[c.id for c in SCENARIO_CASES])
def test_scenario_refuses_bad_input(case: ApiCase, tmp_path: Path) -> None:
    run_api_case(case, tmp_path)


# ---------------------------------------------------------------------------- env factories
def vec(**kw: Any) -> Callable[[Path], Any]:
    return lambda tmp: mrtanav.make_vec_env(**{"scenario": "paper-test", **kw})


def nav(**kw: Any) -> Callable[[Path], Any]:
    return lambda tmp: mrtanav.make_nav_env(**{"scenario": "paper-test", **kw})


def par(**kw: Any) -> Callable[[Path], Any]:
    return lambda tmp: mrtanav.make_parallel_env(**{"scenario": "paper-test", **kw})


FACTORY_CASES = [
    api("vec-num-envs-0", vec(num_envs=0), "num_envs"),
    api("vec-num-envs-negative", vec(num_envs=-1), "num_envs"),
    api("vec-num-envs-float", vec(num_envs=1.5), "num_envs"),
    api("vec-num-envs-string", vec(num_envs="4"), "num_envs"),
    api("vec-num-envs-bool", vec(num_envs=True), "num_envs"),
    api("vec-device-gpu", vec(device="gpu"), "device"),
    api("vec-device-cuda-absent", vec(device="cuda"), "device"),
    api("vec-scenario-unknown", vec(scenario="nowhere"), "scenario"),
    api("vec-scenario-dict-unknown-key", vec(scenario={**SCEN_BASE, "bogus_key": 1}), "bogus_key"),
    api("vec-scenario-int", vec(scenario=5), "scenario"),
    api("vec-seed-negative", vec(seed=-1), "seed"),
    api("vec-seed-string", vec(seed="x"), "seed"),
    api("vec-seed-float", vec(seed=1.5), "seed"),
    api("vec-auto-reset-string", vec(auto_reset="yes"), "auto_reset"),
    api("vec-compile-auto", vec(compile="auto"), "compile"),
    api("nav-num-envs-0", nav(num_envs=0), "num_envs"),
    api("nav-device-gpu", nav(device="gpu"), "device"),
    api("nav-seed-string", nav(seed="x"), "seed"),
    api("nav-assignment-unknown", nav(assignment="telepathy"), "assignment"),
    api("parallel-scenario-unknown", par(scenario="nowhere"), "scenario"),
    api("parallel-scenario-int", par(scenario=5), "scenario"),
    api("parallel-seed-string", par(seed="x"), "seed"),
    api("parallel-seed-negative", par(seed=-1), "seed"),
    api("parallel-render-mode-unknown", par(render_mode="human"), "render_mode"),
    api("parallel-unknown-override", par(bogus_override=1), "bogus_override"),
]


@pytest.mark.parametrize("case", FACTORY_CASES, ids=[c.id for c in FACTORY_CASES])
def test_factory_refuses_bad_input(case: ApiCase, tmp_path: Path) -> None:
    run_api_case(case, tmp_path)


# ------------------------------------------------------------------------ PettingZoo step()
def pz_step(actions: Any) -> Callable[[Path], Any]:
    """A fresh 2-robot parallel env (agents robot_0, robot_1), reset, then ``step(actions)``."""
    def call(tmp: Path) -> Any:
        env = mrtanav.make_parallel_env("paper-test", seed=0)
        env.reset(seed=0)
        assert env.agents == ["robot_0", "robot_1"]
        return env.step(actions)
    return call


PZ_CASES = [
    api("pz-step-none", pz_step(None), "actions"),
    api("pz-step-list", pz_step([1, 2]), "actions"),
    api("pz-step-empty-dict", pz_step({}), "robot_0"),
    api("pz-step-missing-live-agent", pz_step({"robot_0": [1, 2]}), "robot_1"),
    api("pz-step-string-action", pz_step({"robot_0": "x", "robot_1": [0, 0]}), "robot_0"),
    api("pz-step-float-action", pz_step({"robot_0": [1.5, 2.0], "robot_1": [0, 0]}), "robot_0"),
    api("pz-step-index-out-of-range", pz_step({"robot_0": [0, 17], "robot_1": [0, 0]}), "robot_0"),
    api("pz-step-negative-index", pz_step({"robot_0": [-1, 0], "robot_1": [0, 0]}), "robot_0"),
    api("pz-step-unknown-agent", pz_step({"robot_0": [0, 0], "robot_1": [0, 0], "robot_7": [0, 0]}), "robot_7"),
]


@pytest.mark.parametrize("case", PZ_CASES, ids=[c.id for c in PZ_CASES])
def test_parallel_env_step_refuses_bad_actions(case: ApiCase, tmp_path: Path) -> None:
    run_api_case(case, tmp_path)


# ------------------------------------------------------------------ controls (not bad inputs)
def test_controls_are_valid(tmp_path: Path) -> None:
    """The good inputs the rows above break are themselves accepted (so a failing row is about its one change)."""
    load_scenario(SCEN_BASE)
    load_train_config(TRAIN_API_BASE)
    load_train_config(merge(TRAIN_BASE, {}))
    load_train_config({**ANY_N, "env": {"mix": [{"scenario": "paper", "num_envs": 1}]}})
    env = mrtanav.make_parallel_env("paper-test", seed=0)
    env.reset(seed=0)
    env.step({"robot_0": [0, 0], "robot_1": [0, 0]})


ALL_CASES = CLI_CASES + TRAIN_CONFIG_CASES + SCENARIO_CASES + FACTORY_CASES + PZ_CASES


def test_case_table_is_large_and_ids_unique() -> None:
    ids = [c.id for c in ALL_CASES]
    assert len(ids) >= 110 and len(set(ids)) == len(ids)
