"""The sensor-model stop in the DDS node process: a simulator publishing a 10-ray scan to a node
serving a 360-beam policy gets only (0, 0) commands back, and the node logs the reason once per robot."""

import os
import random
import subprocess
import sys

import pytest

from mrtanav.deploy.dds import _log_fault, loopback_config, serve_sim
from mrtanav.deploy.export import export

COARSE = "scan: 10 rays 36 deg apart do not match the policy's 360 beams (1 deg apart); the robot is stopped"


def test_a_sensor_fault_is_logged_once_when_it_starts_and_once_when_it_clears(capsys):
    logged = None
    for fault in (None, COARSE, COARSE, COARSE, None, None):
        logged = _log_fault(1, fault, logged)
    assert capsys.readouterr().err.splitlines() == [f"mrtanav.deploy.dds: robot 1: {COARSE}",
                                                    "mrtanav.deploy.dds: robot 1: scan matches the policy's "
                                                    "sensor model again"]


@pytest.mark.slow
def test_node_commands_only_stops_for_a_coarser_scan(tmp_path, monkeypatch):
    export("pretrained", "paper-test", tmp_path / "p.onnx", check=0)
    monkeypatch.setenv("CYCLONEDDS_URI", loopback_config())
    domain = random.Random(os.getpid() + 7).randint(1, 200)
    node = subprocess.Popen([sys.executable, "-m", "mrtanav.deploy.dds", "--policy", str(tmp_path / "p.onnx"),
                             "--robots", "0", "1", "--domain", str(domain), "--seconds", "300"],
                            env={**os.environ, "OMP_NUM_THREADS": "1"}, stderr=subprocess.PIPE, text=True)
    commands: list = []
    try:  # hang guards: each wait ends after timeout_s when the node is silent
        got = serve_sim("paper-test", domain, episodes=1, seed=0, timeout_s=120, scan_beams=10, max_steps=8,
                        commands=commands)
    finally:
        node.kill()
        _, err = node.communicate(timeout=30)
    assert got == [] and len(commands) == 8
    assert all(c == (0.0, 0.0) for step in commands for c in step)
    for i in (0, 1):
        assert err.count(f"robot {i}: {COARSE}") == 1, err
    assert "Traceback" not in err
