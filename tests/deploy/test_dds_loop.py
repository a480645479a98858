"""Software in the loop over ROS 2's wire protocol (DDS, loopback only): a node process runs the
deployment core on the ROS 2 topics and types; the simulator publishes scans, odometry and goals
and applies the cmd_vel that comes back. The episodes end as the simulator's own policy run does."""

import os
import random
import subprocess
import sys

from mrtanav.deploy.dds import loopback_config, serve_sim
from mrtanav.deploy.export import export
from mrtanav.env.config import load_scenario
from mrtanav.env.episode import OUTCOME_NAMES
from mrtanav.env.vec_env import BatchedEnv
from mrtanav.policies.registry import make_policy


def _reference(episodes: int, seed: int) -> list[tuple]:
    scen = load_scenario("paper-test")
    policy, _ = make_policy("pretrained", scen)
    env = BatchedEnv(scen, 1, seed=seed)
    obs, _ = env.reset(seed=seed)
    out = []
    while len(out) < episodes:
        obs, _, _, _, info = env.step(policy.act(obs).to_env())
        if "done_envs" in info:
            out.append((OUTCOME_NAMES[int(info["episode"]["outcome"][0])], int(info["episode"]["length"][0])))
    return out


def test_closed_loop_over_dds_matches_the_simulator(tmp_path, monkeypatch):
    export("pretrained", "paper-test", tmp_path / "p.onnx", check=0)
    monkeypatch.setenv("CYCLONEDDS_URI", loopback_config())
    domain = random.Random(os.getpid()).randint(1, 200)
    node = subprocess.Popen([sys.executable, "-m", "mrtanav.deploy.dds", "--policy", str(tmp_path / "p.onnx"),
                             "--robots", "0", "1", "--domain", str(domain), "--seconds", "90"],
                            env={**os.environ, "OMP_NUM_THREADS": "1"})
    try:
        got = serve_sim("paper-test", domain, episodes=2, seed=0, timeout_s=30)
    finally:
        node.kill()
        node.wait(timeout=10)
    assert got == _reference(2, 0) and all(o == "success" for o, _ in got)
