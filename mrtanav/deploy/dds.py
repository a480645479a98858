"""A second transport for the node: ROS 2's wire protocol (DDS) through ``cyclonedds``, no ROS install.

``python -m mrtanav.deploy.dds --policy P.onnx --scenario S --robots 0 1`` runs one
:class:`~mrtanav.deploy.controller.RobotController` per robot on the ROS 2 topics and types
(``rt/tb3_<i>/scan`` of ``sensor_msgs::msg::dds_::LaserScan_``, ``rt/tb3_<j>/odom``,
``rt/goals``; publishes ``rt/tb3_<i>/cmd_vel``). A robot ticks when its scan and every robot's
odometry of the same stamp have arrived, so a software-in-the-loop run is deterministic.
:func:`loopback_config` keeps the traffic on 127.0.0.1 (``CYCLONEDDS_URI``). Interoperability with
a stock ROS 2 graph is not shown here (docs/deploy.md).
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    import torch

    from mrtanav.env.config import ScenarioConfig
    from mrtanav.env.vec_env import BatchedEnv

LOOPBACK = ("<CycloneDDS><Domain><General><Interfaces><NetworkInterface address=\"127.0.0.1\"/></Interfaces>"
            "<AllowMulticast>false</AllowMulticast></General><Discovery><ParticipantIndex>auto</ParticipantIndex>"
            "<Peers><Peer address=\"127.0.0.1\"/></Peers></Discovery></Domain></CycloneDDS>")


def loopback_config() -> str:
    """A ``CYCLONEDDS_URI`` value: unicast discovery on the loopback interface only."""
    return LOOPBACK


def qos():  # noqa: ANN201
    from cyclonedds.core import Policy, Qos
    from cyclonedds.util import duration

    return Qos(Policy.Reliability.Reliable(max_blocking_time=duration(seconds=1)), Policy.History.KeepAll)


def stamp_of(header) -> float:  # noqa: ANN001
    return header.stamp.sec + header.stamp.nanosec * 1e-9


def run_nodes(policy: str, scenario: str, robots: list[int], domain: int, seconds: float, shield: bool = False
              ) -> int:
    """Serve ``robots`` for ``seconds`` of wall time (``shield``: behind the action shield, as
    ``RobotController``'s option); returns the number of commands sent."""
    from cyclonedds.domain import DomainParticipant
    from cyclonedds.pub import DataWriter
    from cyclonedds.sub import DataReader
    from cyclonedds.topic import Topic

    from mrtanav.deploy import dds_types as m
    from mrtanav.deploy.controller import RobotController, onnx_actor
    from mrtanav.deploy.observation import Scan, yaw_of_quaternion
    from mrtanav.env.config import load_scenario

    scen = load_scenario(scenario)
    dp = DomainParticipant(domain)
    q = qos()
    act = onnx_actor(policy, scen)  # a bad graph, or one of another model, is refused in one line
    ctrl = {i: RobotController(scen, i, act, shield=shield) for i in robots}
    odom = {j: DataReader(dp, Topic(dp, m.topic(f"tb3_{j}/odom"), m.Odometry), qos=q) for j in range(scen.n_robots)}
    scans = {i: DataReader(dp, Topic(dp, m.topic(f"tb3_{i}/scan"), m.LaserScan), qos=q) for i in robots}
    goals = DataReader(dp, Topic(dp, m.topic("goals"), m.PoseArray), qos=q)
    cmd = {i: DataWriter(dp, Topic(dp, m.topic(f"tb3_{i}/cmd_vel"), m.Twist), qos=q) for i in robots}
    pending: dict[int, list] = {i: [] for i in robots}  # scans waiting for their stamp's odometry
    seen: dict[int, float] = {j: -1.0 for j in range(scen.n_robots)}  # newest odometry stamp per robot
    faults: dict[int, str | None] = {i: None for i in robots}  # the sensor fault last logged per robot
    sent, end = 0, time.monotonic() + seconds
    while time.monotonic() < end:
        for g in goals.take(N=100):
            if not isinstance(g, m.PoseArray):  # an invalid sample: a writer went away
                continue
            for c in ctrl.values():
                c.on_goals(np.array([[p.position.x, p.position.y] for p in g.poses], np.float32), stamp_of(g.header))
        for j, r in odom.items():
            for o in r.take(N=100):
                if not isinstance(o, m.Odometry):
                    continue
                p, s = o.pose.pose, stamp_of(o.header)
                for c in ctrl.values():
                    c.on_pose(j, (p.position.x, p.position.y, yaw_of_quaternion(p.orientation)), s)
                seen[j] = max(seen[j], s)
        for i, r in scans.items():
            pending[i].extend(x for x in r.take(N=100) if isinstance(x, m.LaserScan))
            while pending[i] and min(seen.values()) >= stamp_of(pending[i][0].header) - 1e-9:
                sc = pending[i].pop(0)
                s = stamp_of(sc.header)
                ctrl[i].on_scan(Scan(list(sc.ranges), sc.angle_min, sc.angle_increment, sc.range_min,
                                     sc.range_max), s)
                c = ctrl[i].tick(s)
                faults[i] = _log_fault(i, ctrl[i].sensor_fault, faults[i])
                cmd[i].write(m.Twist(linear=m.Vector3(x=c.v), angular=m.Vector3(z=c.w)))
                sent += 1
        time.sleep(0.001)
    return sent


def _log_fault(robot: int, fault: str | None, logged: str | None) -> str | None:
    """Log (stderr) a sensor fault once when it starts, and once when it clears; returns the fault now."""
    if fault != logged:
        print(f"mrtanav.deploy.dds: robot {robot}: " + (fault or "scan matches the policy's sensor model again"),
              file=sys.stderr, flush=True)
    return fault


def _wait_matched(entities: list, timeout_s: float) -> None:
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        if all((e.get_matched_subscriptions() if hasattr(e, "get_matched_subscriptions") else
                e.get_matched_publications()) for e in entities):
            return
        time.sleep(0.05)
    raise TimeoutError("DDS discovery: the node processes did not match within the timeout")


def _header(scen: ScenarioConfig, step: int, frame: str):  # noqa: ANN202 - a dds_types.Header
    """The header of everything published at ``step`` (stamps start at 1 s and advance by ``dt``)."""
    from mrtanav.deploy import dds_types as m

    ns = 10**9 + step * int(round(scen.task.dt * 1e9))
    return m.Header(stamp=m.Time(sec=ns // 10**9, nanosec=ns % 10**9), frame_id=frame)


def _publish_world(env: BatchedEnv, scen: ScenarioConfig, step: int, odom_w: list, scan_w: list,
                   goals_w: Any | None, scan_beams: int | None = None) -> None:
    """Publish every robot's odometry and scan at ``step``, and the goals first when ``goals_w`` is given
    (``scan_beams``: publish that many evenly spaced rays of the simulator's scan, a coarser lidar)."""
    from mrtanav.deploy import dds_types as m

    lid = scen.lidar
    rays = scan_beams or lid.beams
    inc = 2 * math.pi / rays
    pick = np.rint(np.arange(rays) * lid.beams / rays).astype(np.int64) % lid.beams
    poses, goals = env.poses[0].tolist(), env.goals[0].tolist()
    if goals_w is not None:
        goals_w.write(m.PoseArray(header=_header(scen, step, "map"), poses=[m.Pose(position=m.Point(x=x, y=y))
                                                                            for x, y in goals]))
    for j, (x, y, yaw) in enumerate(poses):
        rot = m.Quaternion(z=math.sin(yaw / 2), w=math.cos(yaw / 2))
        pose = m.Pose(position=m.Point(x=x, y=y), orientation=rot)
        odom_w[j].write(m.Odometry(header=_header(scen, step, "map"), child_frame_id=f"tb3_{j}/base_footprint",
                                   pose=m.PoseWithCovariance(pose=pose)))
    readings = (env.stacks["lidar"][0, :, -1] * scen.observation.lidar_norm).numpy()[:, pick].tolist()
    for i in range(scen.n_robots):
        scan_w[i].write(m.LaserScan(header=_header(scen, step, f"tb3_{i}/base_scan"), angle_min=0.0,
                                    angle_max=2 * math.pi - inc, angle_increment=inc, scan_time=scen.task.dt,
                                    range_min=lid.range_min, range_max=lid.range_max, ranges=readings[i]))


def _collect_commands(cmd_r: list, step: int, timeout_s: float) -> dict:
    """One ``cmd_vel`` Twist from each robot, waiting at most ``timeout_s``."""
    from mrtanav.deploy import dds_types as m

    n = len(cmd_r)
    cmds: dict[int, m.Twist] = {}
    end = time.monotonic() + timeout_s
    while len(cmds) < n:
        for i in range(n):
            if i not in cmds:
                got = [x for x in cmd_r[i].take(N=1) if isinstance(x, m.Twist)]
                if got:
                    cmds[i] = got[0]
        if time.monotonic() > end:
            raise TimeoutError(f"step {step}: no cmd_vel from robots {sorted(set(range(n)) - set(cmds))}")
        time.sleep(0.0005)
    return cmds


def _actions_of(cmds: dict, scen: ScenarioConfig) -> torch.Tensor:
    """The env's discrete actions (1, N, 2) nearest to the robots' (v, w) commands (Eq. 3-4 inverted)."""
    import torch

    n, k, r = scen.n_robots, scen.task.K, scen.robot
    c = torch.tensor([[cmds[i].linear.x / r.v_scale, cmds[i].angular.z / r.w_scale] for i in range(n)])
    return torch.round(((c + 1) * k - 1) / 2).clamp(0, k - 1).long().unsqueeze(0)  # Eq. 3-4 inverted


def serve_sim(scenario: str, domain: int, episodes: int, seed: int = 0, timeout_s: float = 30.0,
              scan_beams: int | None = None, max_steps: int | None = None,
              commands: list | None = None) -> list[tuple]:
    """The simulator side of a software-in-the-loop run: publish every robot's scan and odometry (and
    the goals at each episode start) on DDS, apply the ``cmd_vel`` that comes back, for ``episodes``
    episodes or ``max_steps`` steps, whichever ends first; returns the finished episodes' (outcome,
    length in steps). ``scan_beams``: publish a coarser scan (that many rays over the turn), as a
    misconfigured lidar would; ``commands``: a list that receives each step's [(v, w) per robot]."""
    from cyclonedds.domain import DomainParticipant
    from cyclonedds.pub import DataWriter
    from cyclonedds.sub import DataReader
    from cyclonedds.topic import Topic

    from mrtanav.deploy import dds_types as m
    from mrtanav.env.config import load_scenario
    from mrtanav.env.episode import OUTCOME_NAMES
    from mrtanav.env.vec_env import BatchedEnv

    scen = load_scenario(scenario)
    n = scen.n_robots
    dp = DomainParticipant(domain)
    q = qos()
    goals_w = DataWriter(dp, Topic(dp, m.topic("goals"), m.PoseArray), qos=q)
    odom_w = [DataWriter(dp, Topic(dp, m.topic(f"tb3_{j}/odom"), m.Odometry), qos=q) for j in range(n)]
    scan_w = [DataWriter(dp, Topic(dp, m.topic(f"tb3_{i}/scan"), m.LaserScan), qos=q) for i in range(n)]
    cmd_r = [DataReader(dp, Topic(dp, m.topic(f"tb3_{i}/cmd_vel"), m.Twist), qos=q) for i in range(n)]
    _wait_matched([goals_w, *odom_w, *scan_w, *cmd_r], timeout_s)
    env = BatchedEnv(scen, 1, seed=seed)
    env.reset(seed=seed)
    step, new_episode, out = 0, True, []
    while len(out) < episodes and (max_steps is None or step < max_steps):
        _publish_world(env, scen, step, odom_w, scan_w, goals_w if new_episode else None, scan_beams)
        new_episode = False
        cmds = _collect_commands(cmd_r, step, timeout_s)
        if commands is not None:
            commands.append([(cmds[i].linear.x, cmds[i].angular.z) for i in range(n)])
        _, _, _, _, info = env.step(_actions_of(cmds, scen))
        step += 1
        if "done_envs" in info:
            out.append((OUTCOME_NAMES[int(info["episode"]["outcome"][0])], int(info["episode"]["length"][0])))
            new_episode = True
    return out


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--policy", required=True, help="FILE.onnx (mrtanav export)")
    p.add_argument("--scenario", default="paper-test")
    p.add_argument("--robots", type=int, nargs="+", default=[0, 1])
    p.add_argument("--domain", type=int, default=0)
    p.add_argument("--seconds", type=float, default=60.0, help="wall time to serve")
    p.add_argument("--shield", action="store_true", help="behind the action shield (docs/deploy.md; MRTA graphs)")
    a = p.parse_args()
    try:
        sent = run_nodes(a.policy, a.scenario, a.robots, a.domain, a.seconds, a.shield)
    except ValueError as err:  # a bad graph, scenario or message: one line, never a traceback
        print(f"mrtanav.deploy.dds: error: {err}", file=sys.stderr, flush=True)
        raise SystemExit(2) from None
    print(sent, flush=True)


if __name__ == "__main__":
    main()
