"""Bag replay parity: a simulator episode recorded as a ROS 2 bag, replayed through the deployment
core with the exported ONNX graph, commands exactly what the simulator's policy commanded."""

import csv

import pytest

from mrtanav.cli import main
from mrtanav.deploy.bags import record_bag, replay_bag
from mrtanav.deploy.controller import RobotController, onnx_actor
from mrtanav.deploy.export import export
from mrtanav.deploy.observation import Scan
from mrtanav.env.config import load_scenario


def _same(rows):
    rec = [r for r in rows if "recorded" in r]
    return rec, [r for r in rec if abs(r["v"] - r["recorded"][0]) > 1e-9 or abs(r["w"] - r["recorded"][1]) > 1e-9]


@pytest.mark.slow
@pytest.mark.parametrize("spec, scen, episodes", [("pretrained", "paper-test", 6), ("any-n-v1", "scale-4", 3)])
def test_replayed_bag_commands_what_the_simulator_did(tmp_path, spec, scen, episodes):
    export(spec, scen, tmp_path / "p.onnx", check=0)
    rec = record_bag(spec, scen, tmp_path / "bag", episodes=episodes, seed=1)
    rows = replay_bag(tmp_path / "bag", scen, onnx_actor(str(tmp_path / "p.onnx")))
    recorded, differ = _same(rows)
    assert len(recorded) == rec["steps"] * rec["robots"] and not differ
    assert all(r["stale"] == "" and r["claimed"] is not None for r in rows)


def test_cli_replay_writes_commands(tmp_path, capsys):
    export("pretrained", "paper-test", tmp_path / "p.onnx", check=0)
    record_bag("pretrained", "paper-test", tmp_path / "bag", episodes=1)
    assert main(["replay", str(tmp_path / "bag"), "--policy", str(tmp_path / "p.onnx"), "--out",
                 str(tmp_path / "cmd.csv")]) == 0
    out = capsys.readouterr().out
    n = sum(1 for _ in csv.DictReader(open(tmp_path / "cmd.csv")))
    assert f"{n} commands; equal to the bag's cmd_vel: {n} of {n}" in out
    assert main(["replay", str(tmp_path / "bag"), "--policy", "pretrained", "--out", str(tmp_path / "x.csv")]) == 2
    assert "FILE.onnx" in capsys.readouterr().err


def test_stale_inputs_stop_the_robot():
    scen = load_scenario("paper-test")
    calls = []
    ctrl = RobotController(scen, 0, lambda obs: calls.append(1) or [16, 8], timeout_s=0.5)
    assert ctrl.tick(0.0).stale == ["scan", "pose of robot 0", "pose of robot 1", "goals"]
    scan = Scan([2.0] * 360, 0.0, 2 * 3.141592653589793 / 360, 0.12, 3.5)
    ctrl.on_goals([[1.0, 1.0], [-1.0, -1.0]], 0.0)
    for t in (0.0, 0.2):
        ctrl.on_scan(scan, t)
        ctrl.on_pose(0, (0.0, 0.0, 0.0), t)
        ctrl.on_pose(1, (0.5, -1.5, 0.0), t)
        cmd = ctrl.tick(t)
        assert cmd.v > 0 and cmd.stale == [] and cmd.claimed == 0  # goal 0 is the nearer one
    ctrl.on_scan(scan, 0.4)
    ctrl.on_pose(0, (0.05, 0.0, 0.0), 0.4)  # robot 1's odometry stops arriving
    cmd = ctrl.tick(0.8)
    assert (cmd.v, cmd.w) == (0.0, 0.0) and cmd.stale == ["pose of robot 1"] and len(calls) == 2
    with pytest.raises(ValueError, match="robots 0..1"):
        ctrl.on_pose(2, (0, 0, 0), 0.0)


def test_a_scan_of_another_sensor_model_stops_the_robot():
    """A 10-ray scan for a 360-beam policy is not resampled into commands: the robot stops and the
    reason is reported, until a matching scan arrives."""
    scen = load_scenario("paper-test")
    calls = []
    ctrl = RobotController(scen, 0, lambda obs: calls.append(1) or [16, 8], timeout_s=0.5)
    ctrl.on_goals([[1.0, 1.0], [-1.0, -1.0]], 0.0)
    ctrl.on_pose(0, (0.0, 0.0, 0.0), 0.0)
    ctrl.on_pose(1, (0.5, -1.5, 0.0), 0.0)
    ctrl.on_scan(Scan([2.0] * 10, 0.0, 2 * 3.141592653589793 / 10, 0.12, 3.5), 0.0)
    cmd = ctrl.tick(0.0)
    assert (cmd.v, cmd.w) == (0.0, 0.0) and calls == []
    assert cmd.stale == ["scan: 10 rays 36 deg apart do not match the policy's 360 beams (1 deg apart); "
                         "the robot is stopped"]
    ctrl.on_scan(Scan([2.0] * 720, 0.0, 2 * 3.141592653589793 / 720, 0.12, 3.5), 0.1)  # finer is fine
    assert ctrl.tick(0.1).v > 0 and calls == [1]


def test_replaying_a_bag_of_a_coarser_lidar_commands_only_stops(tmp_path):
    coarse = load_scenario("paper-test", lidar_beams=10)  # the bag's robots carried a 10-ray lidar
    record_bag("nearest-goal", coarse, tmp_path / "bag", episodes=1)
    calls = []
    rows = replay_bag(tmp_path / "bag", "paper-test", lambda obs: calls.append(1) or [16, 8])
    assert rows and calls == [] and all((r["v"], r["w"]) == (0.0, 0.0) for r in rows)
    assert all(r["stale"].startswith("scan: 10 rays 36 deg apart") for r in rows)
