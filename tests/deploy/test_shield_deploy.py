"""The action shield on the robot (issue 34 item 4): a bag of the simulator's ``any-n-v1+shield`` on
``clutter-4`` (where the shield vetoes the policy), replayed with ``--shield`` through the exported
ONNX graph, commands exactly what the shielded simulator did; the controller's shield never lets a
forward class the simulator's ShieldCore masks through."""

import csv
import math

import numpy as np
import pytest

from mrtanav.cli import main
from mrtanav.deploy.bags import record_bag, replay_bag
from mrtanav.deploy.controller import RobotController, onnx_actor
from mrtanav.deploy.export import export
from mrtanav.deploy.observation import Scan
from mrtanav.env.config import load_scenario
from mrtanav.policies.shield import ShieldCore
from mrtanav.policies.shield_tables import ShieldConfig

SCENARIO = "clutter-4"  # obstacles and a team of 4: any-n-v1's first choice is vetoed often (docs/shield.md)


@pytest.fixture(scope="module")
def shielded_bag(tmp_path_factory):
    d = tmp_path_factory.mktemp("shield_bag")
    export("any-n-v1", SCENARIO, d / "p.onnx", check=0)
    rec = record_bag("any-n-v1+shield", SCENARIO, d / "bag", episodes=1, seed=1, max_steps=60)
    return d, rec


def _differ(rows):
    rec = [r for r in rows if "recorded" in r]
    return rec, [r for r in rec if abs(r["v"] - r["recorded"][0]) > 1e-9 or abs(r["w"] - r["recorded"][1]) > 1e-9]


def test_replayed_shielded_bag_commands_what_the_shielded_simulator_did(shielded_bag):
    d, rec = shielded_bag
    assert rec["vetoed"] > 0  # the shield acted in the simulator: otherwise the parity proves nothing
    rows = replay_bag(d / "bag", SCENARIO, onnx_actor(str(d / "p.onnx"), load_scenario(SCENARIO)), shield=True)
    recorded, differ = _differ(rows)
    assert len(recorded) == rec["steps"] * rec["robots"] and not differ
    assert all(r["stale"] == "" for r in rows)
    assert sum(r["shielded"] for r in rows) >= rec["vetoed"] > 0  # it acted on the robot too
    plain = replay_bag(d / "bag", SCENARIO, onnx_actor(str(d / "p.onnx")))
    assert _differ(plain)[1] and not any(r["shielded"] for r in plain)  # without it, the commands differ


def test_cli_replay_shield_column(shielded_bag, tmp_path, capsys):
    d, rec = shielded_bag
    args = ["replay", str(d / "bag"), "--policy", str(d / "p.onnx"), "--scenario", SCENARIO, "--out"]
    assert main([*args, str(tmp_path / "cmd.csv"), "--shield"]) == 0
    rows = list(csv.DictReader(open(tmp_path / "cmd.csv")))
    n, changed = len(rows), sum(r["shielded"] == "1" for r in rows)
    assert changed > 0 and all(r["shielded"] in ("0", "1") for r in rows)
    assert (f"{n} commands; equal to the bag's cmd_vel: {n} of {n}; the shield replaced the policy's choice in "
            f"{changed}") in capsys.readouterr().out
    assert main([*args, str(tmp_path / "plain.csv")]) == 0
    assert {r["shielded"] for r in csv.DictReader(open(tmp_path / "plain.csv"))} == {""}


class _Forward:
    """An MRTA graph's stand-in whose heads prefer linear class ``a_v`` straight ahead."""

    def __init__(self, K: int, a_v: int):
        self.K, self.a_v, self.path = K, a_v, "forward.onnx"
        self.output_shapes = {"actions": ["batch", 2], "logits": ["batch", 2, K]}

    def __call__(self, obs):
        return np.array([self.a_v, self.K // 2])

    def outputs(self, obs):
        lg = np.zeros((2, self.K), np.float32)
        lg[0, self.a_v], lg[1, self.K // 2] = 10.0, 10.0
        return self(obs), lg


def _wall_ahead(ctrl: RobotController, t: float, ahead: float) -> None:
    beams = np.full(360, 3.5)
    beams[np.r_[0:40, 320:360]] = ahead  # a wall across +-40 deg
    ctrl.on_scan(Scan(beams.tolist(), 0.0, 2 * math.pi / 360, 0.12, 3.5), t)
    ctrl.on_pose(0, (0.0, 0.0, 0.0), t)
    ctrl.on_pose(1, (-1.5, 1.5, 0.0), t)


@pytest.mark.parametrize("ahead", [0.27, 0.3])
def test_wall_ahead_no_masked_forward_class(ahead):
    scen = load_scenario("paper-test")
    K = scen.task.K
    core = ShieldCore(scen)
    masked_first = 0
    for a_v in range(K // 2 + 1, K):  # every forward speed straight ahead as the policy's choice
        ctrl = RobotController(scen, 0, _Forward(K, a_v), shield=True)
        ctrl.on_goals([[1.5, 0.0], [-1.5, -1.0]], 0.0)  # the goal lies behind the wall
        for step in range(3):
            _wall_ahead(ctrl, 0.2 * step, ahead)
            prev = ctrl.prev
            cmd = ctrl.tick(0.2 * step)
            obs = ctrl.builder.observation(ctrl.step, prev)  # what the controller saw at this tick
            allowed = core.allowed(obs)[0]
            k = int(round((ctrl.prev[0] + 1) * K / 2 - 0.5)) * K + int(round((ctrl.prev[1] + 1) * K / 2 - 0.5))
            assert cmd.stale == [] and bool(allowed[k])  # never a class the simulator's shield masks
            first = a_v * K + K // 2
            assert cmd.shielded == (k != first)
            masked_first += int(not allowed[first])
    assert masked_first > 0  # the wall did veto forward classes


def test_shield_refusals():
    scen = load_scenario("paper-test")
    K = scen.task.K
    with pytest.raises(ValueError, match="must give the policy's logits"):
        RobotController(scen, 0, lambda obs: [K - 1, K // 2], shield=True)
    long_like = _Forward(K, K - 1)
    long_like.output_shapes = {"actions": ["batch", 2], "means": ["batch", 2]}
    with pytest.raises(ValueError, match="no output 'logits'.*Long et al. graph cannot be shielded"):
        RobotController(scen, 0, long_like, shield=True)
    other_k = _Forward(K, K - 1)
    other_k.output_shapes = {"actions": ["batch", 2], "logits": ["batch", 2, K + 2]}
    with pytest.raises(ValueError, match=rf"needs \[M, 2, {K}\]"):
        RobotController(scen, 0, other_k, shield=True)
    with pytest.raises(ValueError, match="shield must be True, False or a ShieldConfig"):
        RobotController(scen, 0, _Forward(K, K - 1), shield="yes")
    assert RobotController(scen, 0, _Forward(K, K - 1), shield=ShieldConfig(margin=0.05)).shield.core.cfg.margin == 0.05
    assert RobotController(scen, 0, lambda obs: [0, 0]).shield is None  # off by default
