"""ROS 2 bags of simulator episodes, and replaying any bag through the deployment core.

:func:`record_bag` writes what N robots running a policy in the simulator would publish, with the
standard message types (``rosbags``, pure Python, no ROS install): ``/goals``
(geometry_msgs/PoseArray, once per episode), and per robot ``/tb3_<i>/scan`` (sensor_msgs/LaserScan),
``/tb3_<i>/odom`` (nav_msgs/Odometry, poses in the shared ``map`` frame) and ``/tb3_<i>/cmd_vel``
(geometry_msgs/Twist: the velocity the simulator applied) at the control rate.

:func:`replay_bag` feeds a bag's scans, poses and goals to one
:class:`~mrtanav.deploy.controller.RobotController` per robot, ticking at every stamp that holds a
scan, and returns what each commanded (and, where the bag holds ``cmd_vel``, whether it equals
the recorded command).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import torch

from mrtanav.deploy.bagfile import read_bag, robot_of
from mrtanav.deploy.controller import Actor, RobotController
from mrtanav.deploy.observation import Scan, twist, yaw_of_quaternion
from mrtanav.env.config import ScenarioConfig, load_scenario
from mrtanav.env.vec_env import make_env
from mrtanav.policies.registry import make_policy
from mrtanav.policies.shield_tables import ShieldConfig

DT_NS = 200_000_000  # 5 Hz


def _typestore():  # noqa: ANN202
    try:
        from rosbags.typesys import Stores, get_typestore
    except ImportError:
        raise ValueError("bags need rosbags (pip install 'mrtanav[deploy]')") from None
    return get_typestore(Stores.ROS2_HUMBLE)


def _header(ts, stamp_ns: int, frame: str):  # noqa: ANN001, ANN202
    t = ts.types
    return t["std_msgs/msg/Header"](stamp=t["builtin_interfaces/msg/Time"](sec=stamp_ns // 10**9,
                                                                          nanosec=stamp_ns % 10**9), frame_id=frame)


class _BagOut:
    """A bag's connections (``/goals`` and each robot's scan, odom and cmd_vel), and the messages written to them."""

    def __init__(self, w: Any, ts: Any, n: int) -> None:
        self.w, self.ts, self.t = w, ts, ts.types
        self.goals_c = w.add_connection("/goals", "geometry_msgs/msg/PoseArray", typestore=ts)
        self.conns = [{k: w.add_connection(f"/tb3_{i}/{k}", m, typestore=ts)
                       for k, m in (("scan", "sensor_msgs/msg/LaserScan"), ("odom", "nav_msgs/msg/Odometry"),
                                    ("cmd_vel", "geometry_msgs/msg/Twist"))} for i in range(n)]

    def put(self, conn: Any, stamp: int, msg: Any) -> None:
        self.w.write(conn, stamp, self.ts.serialize_cdr(msg, msg.__msgtype__))

    def vec(self, x: float = 0.0, y: float = 0.0, z: float = 0.0):  # noqa: ANN201
        return self.t["geometry_msgs/msg/Vector3"](x=x, y=y, z=z)

    def goals(self, stamp: int, goals: np.ndarray) -> None:
        """The episode's goals, as a PoseArray."""
        t = self.t
        self.put(self.goals_c, stamp, t["geometry_msgs/msg/PoseArray"](header=_header(self.ts, stamp, "map"), poses=[
            t["geometry_msgs/msg/Pose"](position=t["geometry_msgs/msg/Point"](x=float(x), y=float(y), z=0.0),
                                        orientation=t["geometry_msgs/msg/Quaternion"](x=0.0, y=0.0, z=0.0, w=1.0))
            for x, y in goals]))

    def sensors(self, stamp: int, poses: np.ndarray, readings: np.ndarray, scen: ScenarioConfig) -> None:
        """Each robot's scan (``readings`` in metres) then its odometry (``poses`` (N, 3), in ``map``)."""
        t, lid = self.t, scen.lidar
        inc = 2 * math.pi / lid.beams
        for i in range(scen.n_robots):
            self.put(self.conns[i]["scan"], stamp, t["sensor_msgs/msg/LaserScan"](
                header=_header(self.ts, stamp, f"tb3_{i}/base_scan"), angle_min=0.0, angle_max=2 * math.pi - inc,
                angle_increment=inc, time_increment=0.0, scan_time=0.2, range_min=lid.range_min,
                range_max=lid.range_max, ranges=readings[i].astype(np.float32),
                intensities=np.zeros(0, np.float32)))
            x, y, yaw = (float(v) for v in poses[i])
            pose = t["geometry_msgs/msg/Pose"](position=t["geometry_msgs/msg/Point"](x=x, y=y, z=0.0),
                                               orientation=t["geometry_msgs/msg/Quaternion"](
                                                   x=0.0, y=0.0, z=math.sin(yaw / 2), w=math.cos(yaw / 2)))
            self.put(self.conns[i]["odom"], stamp, t["nav_msgs/msg/Odometry"](
                header=_header(self.ts, stamp, "map"), child_frame_id=f"tb3_{i}/base_footprint",
                pose=t["geometry_msgs/msg/PoseWithCovariance"](pose=pose, covariance=np.zeros(36)),
                twist=t["geometry_msgs/msg/TwistWithCovariance"](
                    twist=t["geometry_msgs/msg/Twist"](linear=self.vec(), angular=self.vec()),
                    covariance=np.zeros(36))))

    def commands(self, stamp: int, actions: torch.Tensor, parked: torch.Tensor, scen: ScenarioConfig) -> None:
        """Each robot's applied velocity (zero once parked), as a Twist."""
        for i in range(scen.n_robots):
            v, wz = (0.0, 0.0) if bool(parked[i]) else twist(actions[0, i].tolist(), scen)[:2]
            self.put(self.conns[i]["cmd_vel"], stamp, self.t["geometry_msgs/msg/Twist"](linear=self.vec(x=v),
                                                                                        angular=self.vec(z=wz)))


def record_bag(policy_spec: str, scenario: str | ScenarioConfig, out: str | Path, episodes: int = 5,
               seed: int = 0, max_steps: int | None = None) -> dict:
    """Run ``policy_spec`` for ``episodes`` episodes of one world (or ``max_steps`` control periods,
    whichever ends first) and write them as a ROS 2 bag. The record's ``vetoed`` counts the commands
    of robots not parked whose policy's own first choice the shield masked (a ``+shield`` spec; 0
    otherwise)."""
    from rosbags.rosbag2 import Writer

    ts = _typestore()
    scen = scenario if isinstance(scenario, ScenarioConfig) else load_scenario(scenario)
    policy, _ = make_policy(policy_spec, scen, seed=seed)
    env = make_env(policy.task, scen, 1, seed=seed)
    obs, _ = env.reset(seed=seed)
    n = scen.n_robots
    stamp, done, steps, vetoed = 10**9, 0, 0, 0
    with Writer(Path(out), version=8) as w:
        bag = _BagOut(w, ts, n)
        new_episode = True
        while done < episodes and (max_steps is None or steps < max_steps):
            if new_episode:
                bag.goals(stamp, env.goals[0].numpy())
                new_episode = False
            bag.sensors(stamp, env.poses[0].numpy(),
                        (env.stacks["lidar"][0, :, -1] * scen.observation.lidar_norm).numpy(), scen)
            actions = policy.act(obs, deterministic=True).to_env()
            bag.commands(stamp, actions, env.parked[0], scen)
            mask = getattr(policy, "last_vetoed", None)
            vetoed += 0 if mask is None else int((mask[0] & ~env.parked[0]).sum())
            with torch.no_grad():
                obs, _, _, _, info = env.step(actions)
            steps += 1
            stamp += DT_NS
            if "done_envs" in info:
                done += 1
                new_episode = True
    return {"out": str(out), "episodes": done, "steps": steps, "robots": n, "scenario": scen.name, "vetoed": vetoed}


def replay_bag(bag: str | Path, scenario: str | ScenarioConfig, actor: Actor, timeout_s: float = 0.5,
               shield: ShieldConfig | bool | None = None) -> list[dict]:
    """Every robot's command at every stamp with a scan: ``stamp_ns``, ``robot``, ``v``, ``w``,
    ``claimed``, ``stale``, ``shielded`` (the shield replaced the graph's own choice; always False
    without ``shield``, see :class:`~mrtanav.deploy.controller.RobotController`) and, where the bag
    holds ``cmd_vel`` at that stamp, ``recorded`` (v, w).
    A bad bag (:mod:`mrtanav.deploy.bagfile`), a message the controller refuses (e.g. a goal list of
    another size) and a bag with no scan of the team are refused in one line naming the bag."""
    ts = _typestore()
    scen = scenario if isinstance(scenario, ScenarioConfig) else load_scenario(scenario)
    ctrl = [RobotController(scen, i, actor, timeout_s, shield) for i in range(scen.n_robots)]
    by_stamp = read_bag(bag, scen, ts)
    out = []
    for stamp in sorted(by_stamp):
        scanned, recorded = set(), {}
        for topic, msg in by_stamp[stamp]:
            try:
                _feed(ctrl, topic, msg, stamp, bag, scen, scanned, recorded)
            except ValueError as err:
                raise ValueError(f"bag {str(bag)!r}: {topic} at stamp {stamp} ns (scenario {scen.name!r}): "
                                 f"{err}") from None
        for i in sorted(scanned):
            cmd = ctrl[i].tick(stamp / 1e9)
            row = {"stamp_ns": stamp, "robot": i, "v": cmd.v, "w": cmd.w, "claimed": cmd.claimed,
                   "stale": ";".join(cmd.stale), "shielded": cmd.shielded}
            if i in recorded:
                row["recorded"] = recorded[i]
            out.append(row)
    if not out:
        raise ValueError(f"bag {str(bag)!r} holds no sensor_msgs/LaserScan on /tb3_<i>/scan for robots "
                         f"0..{scen.n_robots - 1}: nothing to replay")
    return out


def _feed(ctrl: list[RobotController], topic: str, msg: Any, stamp: int, bag: str | Path, scen: ScenarioConfig,
          scanned: set, recorded: dict) -> None:
    """Hand one message to the controllers (a scan marks its robot to tick; a cmd_vel is recorded)."""
    now = stamp / 1e9
    if topic == "/goals":
        g = np.array([[p.position.x, p.position.y] for p in msg.poses], np.float32).reshape(-1, 2)
        for c in ctrl:
            c.on_goals(g, now)
        return
    rk = robot_of(topic, Path(bag), scen)
    if rk is None:
        return
    i, kind = rk
    if kind == "odom":
        p = msg.pose.pose
        for c in ctrl:
            c.on_pose(i, (p.position.x, p.position.y, yaw_of_quaternion(p.orientation)), now)
    elif kind == "scan":
        ctrl[i].on_scan(Scan(msg.ranges, msg.angle_min, msg.angle_increment, msg.range_min, msg.range_max), now)
        scanned.add(i)
    elif kind == "cmd_vel":
        recorded[i] = (msg.linear.x, msg.angular.z)
