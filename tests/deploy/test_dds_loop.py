"""Software in the loop over ROS 2's wire protocol (DDS, loopback only): a node process runs the
deployment core on the ROS 2 topics and types; the simulator publishes scans, odometry and goals
and applies the cmd_vel that comes back. The episodes end as the simulator's own policy run does."""

import os
import random
import subprocess
import sys

import numpy as np
import pytest
import torch

from mrtanav.deploy.controller import onnx_actor
from mrtanav.deploy.dds import loopback_config, serve_sim
from mrtanav.deploy.export import export
from mrtanav.deploy.observation import twist
from mrtanav.deploy.shielding import RobotShield
from mrtanav.env.config import load_scenario
from mrtanav.env.episode import OUTCOME_NAMES
from mrtanav.env.vec_env import BatchedEnv
from mrtanav.policies.shield_tables import ShieldConfig


def _reference(onnx_file, episodes: int, seed: int) -> list[tuple]:
    """The simulator's own episodes, each robot acting through the same ONNX graph at batch 1 as the
    node does: the same arithmetic (the node's observation equals the simulator's bit for bit,
    tests/deploy/test_observation.py), so the episodes must be identical, not just close."""
    scen = load_scenario("paper-test")
    actor = onnx_actor(str(onnx_file))
    env = BatchedEnv(scen, 1, seed=seed)
    obs, _ = env.reset(seed=seed)
    out = []
    while len(out) < episodes:
        acts = torch.tensor(np.stack([actor({k: v[:, i:i + 1] for k, v in obs.items()})
                                      for i in range(env.N)]))[None]
        obs, _, _, _, info = env.step(acts)
        if "done_envs" in info:
            out.append((OUTCOME_NAMES[int(info["episode"]["outcome"][0])], int(info["episode"]["length"][0])))
    return out


@pytest.mark.slow
def test_closed_loop_over_dds_matches_the_simulator(tmp_path, monkeypatch):
    export("pretrained", "paper-test", tmp_path / "p.onnx", check=0)
    monkeypatch.setenv("CYCLONEDDS_URI", loopback_config())
    domain = random.Random(os.getpid()).randint(1, 200)
    node = subprocess.Popen([sys.executable, "-m", "mrtanav.deploy.dds", "--policy", str(tmp_path / "p.onnx"),
                             "--robots", "0", "1", "--domain", str(domain), "--seconds", "900"],
                            env={**os.environ, "OMP_NUM_THREADS": "1"})
    try:
        got = serve_sim("paper-test", domain, episodes=2, seed=0, timeout_s=300)  # hang guards: seconds when idle
    finally:
        node.kill()
        node.wait(timeout=10)
    assert got == _reference(tmp_path / "p.onnx", 2, 0) and all(o == "success" for o, _ in got)



def _shielded_reference(onnx_file, scenario: str, steps: int, seed: int) -> tuple[list[list], int]:
    """The simulator's first ``steps`` steps with each robot choosing as the node's shield does (the
    graph's logits at batch 1, then :class:`RobotShield` on the robot's own observation): each step's
    (v, w) per robot (None for a robot parked on its goal, to which the node sends a stop), and how
    many decisions the shield changed."""
    scen = load_scenario(scenario)
    actor = onnx_actor(str(onnx_file), scen)
    shield = RobotShield(scen, ShieldConfig())
    env = BatchedEnv(scen, 1, seed=seed)
    obs, _ = env.reset(seed=seed)
    out, changed = [], 0
    for _ in range(steps):
        acts, cmds = [], []
        parked = env.parked_goal[0] >= 0
        for i in range(env.N):
            o = {k: v[:, i:i + 1] for k, v in obs.items()}
            own, logits = actor.outputs(o)
            classes, _ = shield.choose(o, logits)
            changed += int(not parked[i] and (np.asarray(own).reshape(-1) != classes).any())
            acts.append(classes)
            cmds.append(None if parked[i] else twist(classes.tolist(), scen)[:2])
        out.append(cmds)
        obs, *_ = env.step(torch.tensor(np.stack(acts))[None])
    return out, changed


@pytest.mark.slow
def test_shielded_closed_loop_over_dds_matches_the_shielded_simulator(tmp_path, monkeypatch):
    """Issue 34 item 4 over the wire: nodes started with ``--shield`` send, step by step, the commands
    the simulator takes behind the same shield, on a world where the shield changes the policy's
    choices."""
    scenario, steps = "clutter-4", 120
    export("any-n-v1", scenario, tmp_path / "a.onnx", check=0)
    want, changed = _shielded_reference(tmp_path / "a.onnx", scenario, steps, 1)
    assert changed > 0  # the shield acted: otherwise the parity proves nothing
    monkeypatch.setenv("CYCLONEDDS_URI", loopback_config())
    domain = random.Random(os.getpid() + 1).randint(1, 200)
    node = subprocess.Popen([sys.executable, "-m", "mrtanav.deploy.dds", "--policy", str(tmp_path / "a.onnx"),
                             "--scenario", scenario, "--robots", "0", "1", "2", "3", "--domain", str(domain),
                             "--seconds", "900", "--shield"], env={**os.environ, "OMP_NUM_THREADS": "1"})
    got: list = []
    try:
        serve_sim(scenario, domain, episodes=1, seed=1, timeout_s=300, max_steps=steps, commands=got)
    finally:
        node.kill()
        node.wait(timeout=10)
    assert len(got) == steps
    for t, (g, w) in enumerate(zip(got, want)):
        for i, (cmd, ref) in enumerate(zip(g, w)):
            assert cmd == (ref if ref is not None else (0.0, 0.0)), (t, i, cmd, ref)
