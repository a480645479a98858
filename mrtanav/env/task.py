"""The task seam: what a task variant defines on top of the shared simulator and batched driver.

A task (VMAS's ``BaseScenario`` idea) is one file with one :class:`Task` subclass: its
observation, its action decoding, its reward with named terms, which goals a robot may claim,
its own per-episode state, and its spaces. The batched driver (:class:`mrtanav.env.vec_env.
BatchedEnv`) owns everything that is the same for every task: the simulator, the goal schedule,
time, parking, auto-reset, the frame stacks a task asks for, the episode tracker, ``final_obs``
and snapshots. The episode rules (goal reached and parking, Eq. 7; collisions and categories,
Eq. 8-9; episode end) are the paper's by default (:meth:`Task.rules`) and may be overridden.

Register a new variant with :func:`register_task`; the driver, trainer, policy registry and
evaluation then run it by name (``TaskSpec("my-task")``) without being edited.
"""

from __future__ import annotations

import importlib
from abc import ABC, abstractmethod
from dataclasses import dataclass, field
from typing import Any, ClassVar, Protocol

import torch
from gymnasium import spaces

from mrtanav.env.config import ScenarioConfig
from mrtanav.env.goals import GoalSchedule
from mrtanav.env.observation import goal_polar
from mrtanav.env.rules import collisions, reach_goals
from mrtanav.sim.world import Simulator
from mrtanav.utils.registry import lookup, register


class TaskEnv(Protocol):
    """What a task may read from the batched driver that passes itself to the task hooks.

    This is the whole of the seam: a task imports nothing from the driver module and reads
    only these attributes (all (B, N, ...) tensors unless noted; the task must not assign them).
    """

    cfg: ScenarioConfig
    B: int  # environments
    N: int  # robots per environment
    G: int  # goals per environment
    device: torch.device
    dt: float  # control period [s]
    T_max: float  # episode time limit [s]
    latency: int  # realism.latency_steps
    sim: Simulator  # the world: poses, lidar, obstacles, distances
    schedule: GoalSchedule  # goals (B, G, 2), combos, per-episode obstacles
    stacks: dict[str, torch.Tensor]  # the frame stacks the task asked for (Task.stacks)
    t: torch.Tensor  # (B,) steps into the episode
    parked_goal: torch.Tensor  # (B, N) goal each robot is parked on, -1 if none
    crash_cat: torch.Tensor  # (B, N) collision category of robots stopped by a crash (collision_ends: robot)
    prev_action: torch.Tensor  # (B, N, 2) last normalised commands
    obs_poses: torch.Tensor  # (B, N, 3) the poses the robots observe (pose noise applied)
    cmd_queue: torch.Tensor  # (B, N, latency, 2) commands issued but not executed yet

    @property
    def time_s(self) -> torch.Tensor:
        """Episode time (B,) in seconds."""
        ...


@dataclass(frozen=True)
class StackSpec:
    """A frame stack the driver keeps for a task: ``depth`` frames, newest last. At an episode
    start the older frames are zeros (``pad="zero"``, the paper) or copies of the first frame
    (``pad="repeat"``, Long et al.)."""

    depth: int
    pad: str = "zero"

    def __post_init__(self) -> None:
        if self.depth < 1 or self.pad not in ("zero", "repeat"):
            raise ValueError(f"StackSpec needs depth >= 1 and pad 'zero' or 'repeat', got {self}")


@dataclass(frozen=True)
class TaskSpec:
    """Which task an environment runs: a registered task name and its options (keyword
    arguments of the task's constructor, e.g. ``{"assignment": "hungarian"}``)."""

    name: str = "mrta"
    options: dict[str, Any] = field(default_factory=dict)

    def __hash__(self) -> int:
        return hash((self.name, tuple(sorted(self.options.items()))))


@dataclass
class StepRules:
    """The outcome of one step under the episode rules, all (B, N) unless noted.

    ``dist`` / ``heading`` (B, N, G): every goal in every robot's polar frame after the step;
    ``reached`` robots that park this step and ``goal`` the goal they take (-1 otherwise);
    ``parked`` robots standing on a goal after the step; ``category`` collision category of
    every robot (0 none, 1 A, 2 B, 3 C); ``terminated`` (B,) the episode ended (a collision or
    every robot parked); ``all_parked`` / ``any_collision`` (B,). With ``task.collision_ends:
    robot`` the driver sets ``ended`` (B,): every robot parked or crashed; ``any_collision`` is
    then whether any robot crashed in the episode so far.
    """

    dist: torch.Tensor
    heading: torch.Tensor
    reached: torch.Tensor
    goal: torch.Tensor
    parked: torch.Tensor
    category: torch.Tensor
    all_parked: torch.Tensor
    any_collision: torch.Tensor
    ended: torch.Tensor | None = None

    @property
    def collided(self) -> torch.Tensor:
        return self.category > 0

    @property
    def terminated(self) -> torch.Tensor:
        return self.any_collision | self.all_parked if self.ended is None else self.ended


class Task(ABC):
    """One task variant, batched over B environments x N robots x G goals (see the module doc).

    Hooks are called by the driver in this order. ``reset(env, mask)`` after the world of the
    environments ``mask`` (B,) was reset; ``frames(env, scan, idx)`` for the new frames of every
    stack (``idx`` (E,) the environments being reset, or None after a step: all of them);
    ``decode_actions`` before anything changes in a step (it must raise ``ValueError`` on bad
    input); ``rules`` and ``reward`` after the simulator moved; ``observe`` last.
    """

    name: ClassVar[str] = ""
    reward_terms: ClassVar[tuple[str, ...]] = ()
    continuous: ClassVar[bool] = False  # float (v, w) actions in [-1, 1] instead of class indices

    def __init__(self, scenario: ScenarioConfig, num_envs: int, device: torch.device):
        self.cfg, self.B, self.N, self.G, self.device = scenario, num_envs, scenario.n_robots, scenario.G, device

    # ------------------------------------------------------------- interface
    @abstractmethod
    def spaces(self) -> tuple[spaces.Dict, spaces.Space]:
        """One robot's observation space and action space."""

    @abstractmethod
    def stacks(self) -> dict[str, StackSpec]:
        """The frame stacks this task needs, by name (``env.stacks[name]``: (B, N, depth, ...))."""

    @abstractmethod
    def frames(self, env: TaskEnv, scan: torch.Tensor, idx: torch.Tensor | None,
               rules: StepRules | None = None) -> dict[str, torch.Tensor]:
        """The newest frame of every stack for environments ``idx`` (all when None); ``scan`` is
        the lidar scan of those environments divided by ``observation.lidar_norm``. After a step,
        ``rules`` is that step's outcome (its goal distances need not be computed again)."""

    @abstractmethod
    def decode_actions(self, actions: Any) -> torch.Tensor:
        """Validated actions -> normalised commands (B, N, 2) in [-1, 1] (scaled by the robot's
        ``v_scale`` / ``w_scale``). Raises ``ValueError`` naming the problem."""

    @abstractmethod
    def reward(self, env: TaskEnv, rules: StepRules, commands: torch.Tensor) -> dict[str, torch.Tensor]:
        """Every reward term (B, N) by name, in ``reward_terms`` order (the driver zeroes the
        terms of robots that did not act and sums them). May update the task's own running state."""

    @abstractmethod
    def observe(self, env: TaskEnv) -> dict[str, torch.Tensor]:
        """The observation dict, every tensor with leading dims (B, N)."""

    # ------------------------------------------------------ default behaviour
    def observe_envs(self, env: TaskEnv, idx: torch.Tensor, obs: dict[str, torch.Tensor]
                     ) -> dict[str, torch.Tensor]:
        """The observation after environments ``idx`` (E,) were auto-reset, given ``obs``, built this
        step before their reset and not handed out yet. Default: :meth:`observe` again; a task may
        instead rebuild only those rows (the paper's o_o is O(N^2 G) per environment)."""
        return self.observe(env)

    def reset(self, env: TaskEnv, mask: torch.Tensor) -> None:  # noqa: B027 (optional hook)
        """Reset the task's own per-episode state in the environments ``mask`` (B,)."""
        return None

    def allowed_goals(self, env: TaskEnv) -> torch.Tensor | None:
        """(B, N, G) bool: the goals each robot may park on; None (the paper): any free goal."""
        return None

    def rules(self, env: TaskEnv, active: torch.Tensor) -> StepRules:
        """The paper's rules: park on the nearest free goal within ``goal_radius`` (Eq. 7; the
        lower index wins a tie); collision categories of the robots still moving (Eq. 8-9, B > C
        > A); the episode ends on any collision or when every robot has parked."""
        task = self.cfg.task
        dist, heading = goal_polar(env.sim.poses, env.schedule.goals)
        held = torch.nn.functional.one_hot(env.parked_goal.clamp_min(0), self.G).bool()
        claimed = (held & ((env.parked_goal >= 0) & ~active).unsqueeze(-1)).any(1)  # (B, G) held by a parked robot
        reached, goal = reach_goals(dist, active, claimed, task.goal_radius, self.allowed_goals(env))
        parked = (env.parked_goal >= 0) | reached
        stopped = env.crash_cat > 0 if task.collision_ends == "robot" else None
        cat = collisions(env.sim.surface_distance(), env.sim.robot_distances(), parked, active & ~reached,
                         task.wall_factor * task.R, task.robot_factor * task.R, stopped)
        return StepRules(dist, heading, reached, goal, parked, cat, parked.all(-1), (cat > 0).any(-1))

    def step_info(self, env: TaskEnv) -> dict[str, torch.Tensor]:
        """Extra per-step ``info`` entries."""
        return {}

    def episode_info(self, env: TaskEnv, idx: torch.Tensor) -> dict[str, torch.Tensor]:
        """Extra entries of the episode summary of the finished environments ``idx``."""
        return {}

    def state_dict(self) -> dict[str, torch.Tensor]:
        """The task's own state (copies), for exact resume."""
        return {}

    def load_state_dict(self, state: dict[str, torch.Tensor]) -> None:
        if state:
            raise ValueError(f"task {self.name!r} has no state, got {sorted(state)[:5]}")


TASKS: dict[str, type[Task]] = {}
# the bundled tasks, imported by name on first use: the driver and this module never import them
BUNDLED_TASKS = {"mrta": "mrtanav.env.tasks.mrta", "navigation": "mrtanav.env.tasks.navigation"}


def register_task(cls: type[Task]) -> type[Task]:
    """Make a :class:`Task` subclass available by its ``name`` (usable as a class decorator)."""
    return register(TASKS, cls, isinstance(cls, type) and issubclass(cls, Task), "register_task",
                    "a Task subclass with a name")


def task_class(name: str) -> type[Task]:
    """The task registered as ``name``; the bundled tasks' modules are imported (and so register
    themselves) the first time a name is not found."""
    if name not in TASKS:
        for module in BUNDLED_TASKS.values():
            importlib.import_module(module)
    return lookup(TASKS, name, "task")
