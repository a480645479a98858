"""One robot's controller, as the ROS 2 node runs it (no ROS import: the node only wires messages).

:class:`RobotController` keeps the latest scan, every robot's pose and the goal list with their
stamps, and on every control tick (1 / dt, 5 Hz in the paper) either stops the robot, when an
input is missing or older than ``timeout_s`` (a stale sensor must never leave the last command
running), or builds the observation (:class:`~mrtanav.deploy.observation.ObservationBuilder`),
runs the policy and returns the velocity command. Every goal-list message starts a new episode
(the frame stacks restart, as at a simulator reset). A robot within the goal radius of a goal no
other robot stands on parks (Eq. 7): it stands still until the next goal list, as in the
simulator. It also reports the goal it has claimed: the goal it stands on, else the nearest goal
no other robot stands on (the policy does not output a claim; this is the estimate the node
publishes). With ``shield`` the command is the one of the simulator's ``<policy>+shield``, from
the graph's logits and the robot's own observation (:mod:`mrtanav.deploy.shielding`).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import torch

from mrtanav.deploy.observation import ObservationBuilder, Scan, scan_to_beams, twist
from mrtanav.deploy.onnx_graph import check_graph, open_session
from mrtanav.deploy.shielding import LOGITS, RobotShield, require_logits, shield_config
from mrtanav.env.config import ScenarioConfig
from mrtanav.policies.shield_tables import ShieldConfig

Actor = Callable[[dict[str, torch.Tensor]], np.ndarray]  # observation (1, 1, ...) -> classes (2,)


@dataclass
class Command:
    """A tick's output: velocities, the claimed goal, and what was stale (a stop) if anything."""

    v: float
    w: float
    claimed: int | None
    stale: list[str] = field(default_factory=list)
    shielded: bool = False  # the shield replaced the policy's own choice (the graph's ``actions``)


def sensor_mismatch(scan: Scan, beams: int) -> str | None:
    """Why ``scan`` does not fit a policy trained on ``beams`` beams over a full turn, or None: its rays
    are more than 1.5 x the policy's beam spacing apart (most of the policy's beams would repeat
    one reading, and obstacles between rays would be invisible)."""
    want = 2 * math.pi / beams
    step = abs(scan.angle_increment) if math.isfinite(scan.angle_increment) else float("inf")
    if step > 1.5 * want:
        return (f"scan: {len(scan.ranges)} rays {math.degrees(step):.3g} deg apart do not match the policy's "
                f"{beams} beams ({math.degrees(want):.3g} deg apart); the robot is stopped")
    return None


class OnnxActor:
    """The exported graph (``mrtanav export``) run by ONNX Runtime on one thread: called with robot i's
    observation (leading dims (1, 1)) it returns the action classes (2,); :meth:`outputs` also gives
    the ``logits`` (2, K) of an MRTA graph (what the shield needs, :mod:`mrtanav.deploy.shielding`)."""

    def __init__(self, sess: Any, path: str):
        self.sess, self.path = sess, path
        self.names = [i.name for i in sess.get_inputs()]
        self.output_shapes = {o.name: list(o.shape) for o in sess.get_outputs()}

    def _run(self, obs: dict[str, torch.Tensor], outs: list[str]) -> list[np.ndarray]:
        feed = {k: obs[k].reshape((1,) + tuple(obs[k].shape[2:])).numpy() for k in self.names}
        try:
            return self.sess.run(outs, feed)
        except Exception as err:  # noqa: BLE001 - ONNX Runtime's own error types
            raise ValueError(f"ONNX graph {self.path}: running it failed: {' '.join(str(err).split())[:200]}"
                             ) from None

    def __call__(self, obs: dict[str, torch.Tensor]) -> np.ndarray:
        return self._run(obs, ["actions"])[0][0]

    def outputs(self, obs: dict[str, torch.Tensor]) -> tuple[np.ndarray, np.ndarray]:
        """The graph's action classes (2,) and logits (2, K) for one observation."""
        actions, logits = self._run(obs, ["actions", LOGITS])
        return actions[0], logits[0]


def onnx_actor(path: str, scenario: ScenarioConfig | None = None) -> OnnxActor:
    """The exported graph (``mrtanav export``) run by ONNX Runtime on one thread. A bad file (not a
    regular file, over the size bound, garbage, truncated) is refused in one line naming it, and with
    ``scenario`` so is a graph whose inputs and outputs do not fit that scenario's policy
    (:mod:`mrtanav.deploy.onnx_graph`)."""
    sess = open_session(path)
    if scenario is not None:
        check_graph(sess, path, scenario)
    return OnnxActor(sess, str(path))


class RobotController:
    """Robot ``robot``'s controller (module doc). ``shield`` (off by default): True for the shield's
    defaults, or a :class:`ShieldConfig`; the actor must then be an MRTA graph's :class:`OnnxActor`
    (it needs the ``logits``), and every command is the one the simulator's ``<policy>+shield`` takes
    (:mod:`mrtanav.deploy.shielding`)."""

    def __init__(self, scenario: ScenarioConfig, robot: int, actor: Actor, timeout_s: float = 0.5,
                 shield: ShieldConfig | bool | None = None):
        if not timeout_s > 0:
            raise ValueError(f"timeout_s must be > 0, got {timeout_s}")
        self.cfg, self.robot, self.actor, self.timeout_s = scenario, robot, actor, float(timeout_s)
        cfg = shield_config(shield)
        if cfg is not None:
            require_logits(actor, scenario)
        self.shield = RobotShield(scenario, cfg) if cfg is not None else None
        self.builder = ObservationBuilder(scenario, robot)
        self.scan: tuple[np.ndarray, float] | None = None
        self.sensor_fault: str | None = None  # why the last scan could not be used (it stops the robot)
        self.poses: dict[int, tuple[np.ndarray, float]] = {}
        self.goals: tuple[np.ndarray, float] | None = None
        self._new_episode = False
        self.step = 0
        self.prev = (0.0, 0.0)
        self.parked = False

    def on_scan(self, scan: Scan, stamp: float) -> None:
        """Take a LaserScan. One coarser than the policy's sensor model (its rays further apart than
        1.5 x the policy's beam spacing, e.g. 10 rays for a 360-beam policy) is not used: the robot
        stops until a matching scan arrives, and the reason is reported (``Command.stale``)."""
        lid = self.cfg.lidar
        self.sensor_fault = sensor_mismatch(scan, lid.beams)
        if self.sensor_fault is not None:
            self.scan = None
            return
        self.scan = (scan_to_beams(scan, lid.beams, lid.range_min, lid.range_max), float(stamp))

    def on_pose(self, robot: int, pose: tuple[float, float, float], stamp: float) -> None:
        if not 0 <= robot < self.cfg.n_robots:
            raise ValueError(f"pose of robot {robot}: the team has robots 0..{self.cfg.n_robots - 1}")
        self.poses[robot] = (np.asarray(pose, np.float32), float(stamp))

    def on_goals(self, goals: np.ndarray, stamp: float) -> None:
        g = np.asarray(goals, np.float32)
        if g.shape != (self.cfg.G, 2) or not np.isfinite(g).all():
            raise ValueError(f"goals must be {self.cfg.G} finite (x, y) rows, got shape {g.shape}")
        self._new_episode = True
        self.goals = (g, float(stamp))

    def _stale(self, now: float) -> list[str]:
        old = []
        if self.sensor_fault is not None:
            old.append(self.sensor_fault)
        elif self.scan is None or now - self.scan[1] > self.timeout_s:
            old.append("scan")
        for j in range(self.cfg.n_robots):
            if j not in self.poses or now - self.poses[j][1] > self.timeout_s:
                old.append(f"pose of robot {j}")
        if self.goals is None:  # goals are latched: published once per episode, never stale
            old.append("goals")
        return old

    def tick(self, now: float) -> Command:
        stale = self._stale(now)
        if stale:
            return Command(0.0, 0.0, None, stale)
        poses = np.stack([self.poses[j][0] for j in range(self.cfg.n_robots)])
        goals, beams = self.goals[0], self.scan[0]
        if self._new_episode:
            self.builder.reset(poses, goals, beams)
            self.step, self.prev, self._new_episode, self.parked = 0, (0.0, 0.0), False, False
        else:
            self.builder.push(poses, goals, beams)
            self.step += 1
        claimed, on_free_goal = self._claimed(poses, goals)
        self.parked = self.parked or on_free_goal
        if self.parked:
            return Command(0.0, 0.0, claimed)
        obs = self.builder.observation(self.step, self.prev)
        shielded = False
        if self.shield is None:
            classes = np.asarray(self.actor(obs))
        else:
            own, logits = self.actor.outputs(obs)
            classes, _ = self.shield.choose(obs, logits)
            shielded = bool((np.asarray(own) != classes).any())
        v, w, self.prev = twist(classes.tolist(), self.cfg)
        return Command(v, w, claimed, shielded=shielded)

    def _claimed(self, poses: np.ndarray, goals: np.ndarray) -> tuple[int, bool]:
        """The claimed goal, and whether this robot stands on a goal no other robot stands on."""
        d = np.linalg.norm(goals[None] - poses[:, None, :2], axis=-1)  # (N, G)
        on = d < self.cfg.task.goal_radius
        taken = on[[j for j in range(self.cfg.n_robots) if j != self.robot]].any(0)
        free = np.where(taken, np.inf, d[self.robot])
        return int(np.argmin(free)), bool((on[self.robot] & ~taken).any())
