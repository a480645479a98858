"""``expert``: a centralised, privileged MRTA planner that re-assigns goals instead of deadlocking.

The classical pipelines (``hungarian-orca``) fix one goal per robot at the start and then run
decentralised ORCA; they never collide but stall in crowds, aisles and doors
(``docs/baselines.md``). The expert acts in the paper's own ``mrta`` task (a robot parks on any
free goal within ``goal_radius``) and labels the discrete (v, w) class of every robot, so it can
teach the learned MRTA policy. It reads privileged state (:mod:`mrtanav.env.privileged`: true
poses and velocities, which goals are held, the map, the movers, the pending commands). Each
control period, batched over every world:

1. **latency**: with ``realism.latency_steps`` the pose is predicted to where the queued commands
   leave the robot, and the movers along their velocity over the same periods, so the chosen
   command fits the moment it runs;
2. **geodesic costs** to every goal from per-goal wavefront fields on the planner's grid
   (:mod:`mrtanav.policies.expert_fields`; straight-line distances in an empty arena);
3. **re-assignment** every ``reassign_every`` periods (and whenever a robot's target was taken):
   the minimum of the summed *squared* geodesic distances over robots still moving and goals
   still free (the squared cost of CAPT, Turpin, Michael & Kumar, IJRR 2014, which prefers
   assignments whose paths do not cross), with hysteresis for the current target; solved for all
   worlds at once by the auction algorithm (:mod:`mrtanav.policies.expert_assign`);
4. **deadlock detection and target swapping**: a robot whose distance to its target has not
   shrunk by ``progress_m`` within ``stuck_s`` seconds is jammed: its current goal becomes taboo
   for it for ``taboo_s`` (a large cost), so the next assignment gives it another goal and its
   goal to someone else. This is the goal exchange of TSWAP (Okumura & Defago, "Solving
   simultaneous target assignment and path planning efficiently with time-independent
   execution", AIJ 2023), triggered by a stall instead of a blocked grid step, and a jammed
   robot drops to the lowest priority (it yields to every other one);
5. **local motion**: priority ORCA over the action classes (:mod:`mrtanav.policies.expert_local`),
   the preferred velocity along the shortest grid path toward the target at full speed (a robot
   parks as soon as it is within ``goal_radius``, so it need not slow down).

The expert's memory (current targets, progress, taboos) lives in :class:`ExpertMemory`;
:meth:`Expert.label` with no memory plans from scratch, so it labels any state the simulator
can be put in. Its limits: ``docs/baselines.md``.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import torch

from mrtanav.env.config import ScenarioConfig
from mrtanav.env.privileged import PrivilegedState
from mrtanav.env.task import TaskSpec
from mrtanav.policies.base import PolicyOutput
from mrtanav.policies.expert_assign import auction
from mrtanav.policies.expert_fields import GoalFields
from mrtanav.policies.expert_jam import JamFields
from mrtanav.policies.expert_local import LocalInput, PriorityORCA, static_detour
from mrtanav.policies.orca import ORCAConfig, ORCAController
from mrtanav.sim.config import ArenaConfig
from mrtanav.sim.kinematics import unicycle_step
from mrtanav.utils.config import spec


@dataclass(frozen=True)
class ExpertConfig:
    """The expert's constants (``docs/baselines.md``)."""

    reassign_every: int = spec(5, range=(1, 10000), doc="control periods between two assignments")
    hysteresis: float = spec(0.3, range=(0.0, 100.0), doc="m: the current target counts this much nearer")
    stuck_s: float = spec(4.0, range=(0.2, 1000.0), doc="s without progress before a robot is jammed")
    progress_m: float = spec(0.1, range=(0.0, 10.0), doc="m of progress that resets the jam clock")
    taboo_s: float = spec(10.0, range=(0.0, 1000.0), doc="s a jammed robot's goal stays taboo for it")
    taboo_cost: float = spec(100.0, range=(0.0, 1e6), doc="m^2 added to a taboo goal's cost")
    margin: float = spec(0.06, range=(0.0, 1.0), doc="m beyond 2R between the centres of moving robots")
    margin_static: float = spec(0.0, range=(0.0, 1.0), doc="m beyond 2R from a parked robot's centre")
    yield_share: float = spec(0.8, range=(0.5, 1.0), doc="avoidance share of the lower-priority robot")
    auction_eps: float = spec(0.01, range=(1e-6, 10.0), doc="m^2: the auction's bid increment (total within N eps)")
    jam_hold_s: float = spec(60.0, range=(0.0, 1000.0), doc="s a jammed robot follows its own path around "
                                                           "the parked robots")
    detour_reach: float = spec(0.5, range=(0.0, 10.0), doc="m: parked robots this near ahead are walked around")
    grid_margin: float = spec(0.25, range=(0.0, 1.0), doc="m: the path grid's clearance from every surface")
    shield_margin: float = spec(0.02, range=(0.0, 1.0), doc="m beyond the collision thresholds kept by the "
                                                            "one-period safety filter (expert_safety)")
    shield: bool = spec(True, doc="the exact one-period safety filter against walls, obstacles, movers, parked robots")
    orca: ORCAConfig = field(default_factory=lambda: ORCAConfig(margin=0.0))


@dataclass
class ExpertMemory:
    """What the expert carries from one period to the next, per world (B, ...)."""

    target: torch.Tensor  # (B, N) goal each robot drives to (-1: none)
    best: torch.Tensor  # (B, N) smallest distance to the target since it was set / progress was last made
    since: torch.Tensor  # (B, N) periods since the last progress
    taboo: torch.Tensor  # (B, N, G) periods a goal stays taboo for a robot
    t: torch.Tensor  # (B,) the episode step this memory was made at
    goals: torch.Tensor  # (B, G, 2) the goals it was made for
    price: torch.Tensor  # (B, G) the auction's goal prices (its warm start)
    clock: int = 0  # periods until the next periodic assignment is due (counts up, reset by a jam)
    tick: int = 0  # periods since the memory was made
    jam: JamFields | None = None  # the jammed robots' path fields
    renewed: torch.Tensor | None = None  # (B,) worlds whose memory was just made fresh

    @classmethod
    def fresh(cls, s: PrivilegedState) -> ExpertMemory:
        b, n = s.pose.shape[:2]
        g = s.goals.shape[1]
        dev = s.pose.device
        return cls(target=torch.full((b, n), -1, dtype=torch.long, device=dev),
                   best=torch.full((b, n), float("inf"), device=dev), since=torch.zeros(b, n, device=dev),
                   taboo=torch.zeros(b, n, g, device=dev),
                   t=(s.t if s.t is not None else torch.zeros(b, dtype=torch.long, device=dev)) - 1,
                   goals=s.goals.clone(), price=torch.zeros(b, g, device=dev))


class Expert:
    """The planner itself (module doc): ``label(state, memory) -> (class indices, memory)``."""

    def __init__(self, scenario: ScenarioConfig, cfg: ExpertConfig | None = None):
        self.cfg = cfg = cfg or ExpertConfig()
        r, task = scenario.robot, scenario.task
        self.dt, self.K, self.v_scale, self.w_scale = task.dt, task.K, r.v_scale, r.w_scale
        self.v_max = min(r.v_max, r.v_scale * (1 - 1 / task.K))  # the fastest class
        self.stuck_steps = max(1, round(cfg.stuck_s / task.dt))
        self.taboo_steps = round(cfg.taboo_s / task.dt)
        self.orca = ORCAController(cfg.orca, r.v_max, r.w_max, r.v_scale, r.w_scale, task.dt)
        values = (2.0 * torch.arange(self.K, dtype=torch.float32) + 1.0) / self.K - 1.0
        cmd = torch.cartesian_prod(values * r.v_scale, values * r.w_scale)  # (K * K, 2), row a_v * K + a_w
        self.local = PriorityORCA(self.orca, cmd, task.R, cfg.margin, cfg.margin_static, cfg.yield_share,
                                  cfg.orca.keep_right, cfg.orca.w_weight, cfg.orca.k_w, r.lin_acc_max, r.ang_acc_max,
                                  {"substeps": r.substeps, "wall": task.wall_factor * task.R + cfg.shield_margin,
                                   "robot": task.robot_factor * task.R + cfg.shield_margin} if cfg.shield else None)
        self.fields = GoalFields(cfg.grid_margin)
        self.goal_radius = task.goal_radius
        self.jam_steps = round(cfg.jam_hold_s / task.dt)
        self.plan_seconds = 0.0  # wall time spent in label(), summed
        self.plan_calls = 0

    def _predict(self, s: PrivilegedState) -> tuple[torch.Tensor, torch.Tensor]:
        """Pose and velocity when the next command starts to run (after the queued ones)."""
        pose, vel = s.pose, s.vel
        if s.queue is None or s.queue.shape[2] == 0:
            return pose, vel
        for k in range(s.queue.shape[2]):  # latency_steps (1 or 2) periods, batched
            q = s.queue[:, :, k] * torch.tensor([self.v_scale, self.w_scale], device=pose.device)
            q = torch.where(s.static.unsqueeze(-1), torch.zeros_like(q), q)
            pose = unicycle_step(pose, q[..., 0], q[..., 1], self.dt)
            vel = q
        return pose, vel

    def _movers_ahead(self, s: PrivilegedState) -> torch.Tensor | None:
        """``s.circles`` with the movers carried along their velocity over the queued periods: where
        they are when the next command starts to run, the moment :meth:`_predict` gives the robots."""
        lag = 0 if s.queue is None else s.queue.shape[2]
        if s.circles is None or lag == 0:
            return s.circles
        c = s.circles
        return torch.cat((c[..., :2] + c[..., 3:5] * (lag * self.dt), c[..., 2:]), -1)

    def _sync(self, s: PrivilegedState, mem: ExpertMemory | None) -> ExpertMemory:
        """``mem`` with the worlds that started a new episode (or got other goals) made fresh."""
        fresh = ExpertMemory.fresh(s)
        if mem is None or mem.target.shape != fresh.target.shape or mem.taboo.shape != fresh.taboo.shape:
            fresh.renewed = torch.ones(s.pose.shape[0], dtype=torch.bool, device=s.pose.device)
            return fresh
        t = s.t if s.t is not None else mem.t + 1
        new = (t <= mem.t) | (s.goals != mem.goals).flatten(1).any(1)
        mem.renewed = new
        for name in ("target", "best", "since", "taboo", "price"):
            m = new.view(-1, *([1] * (getattr(mem, name).dim() - 1)))
            setattr(mem, name, torch.where(m, getattr(fresh, name), getattr(mem, name)))
        mem.t, mem.goals = t, s.goals.clone()
        return mem

    def _assign(self, s: PrivilegedState, mem: ExpertMemory, dist: torch.Tensor, moving: torch.Tensor) -> None:
        """Re-solve the assignment (step 3 of the module doc) where it is due."""
        cfg = self.cfg
        b, n, g = dist.shape
        free = ~s.claimed.unsqueeze(1) & moving.unsqueeze(-1)
        tgt_ok = (mem.target >= 0) & free.gather(-1, mem.target.clamp_min(0).unsqueeze(-1)).squeeze(-1)
        due = (mem.clock % cfg.reassign_every == 0) | (moving & ~tgt_ok).any(-1)
        if not bool(due.any()):
            return
        current = torch.nn.functional.one_hot(mem.target.clamp_min(0), g).bool() & (mem.target >= 0).unsqueeze(-1)
        d = (dist - cfg.hysteresis * current).clamp_min(0.0)
        cost = d * d + cfg.taboo_cost * (mem.taboo > 0)
        new, price = auction(cost, free, eps=cfg.auction_eps, max_rounds=4 * n + 20, price=mem.price)
        mem.price = torch.where(due.unsqueeze(-1), price, mem.price)
        changed = due.unsqueeze(-1) & (new != mem.target)
        mem.target = torch.where(due.unsqueeze(-1), new, mem.target)
        mem.best = torch.where(changed, torch.full_like(mem.best, float("inf")), mem.best)
        mem.since = torch.where(changed, torch.zeros_like(mem.since), mem.since)

    def _progress(self, mem: ExpertMemory, d_tgt: torch.Tensor, moving: torch.Tensor) -> torch.Tensor:
        """Update the jam clocks (step 4); returns the robots jammed now (B, N)."""
        cfg = self.cfg
        better = d_tgt < mem.best - cfg.progress_m
        mem.best = torch.where(better | ~torch.isfinite(mem.best), d_tgt, mem.best)
        mem.since = torch.where(better | ~moving, torch.zeros_like(mem.since), mem.since + 1)
        jammed = moving & (mem.since >= self.stuck_steps) & (mem.target >= 0)
        mem.taboo = (mem.taboo - 1).clamp_min(0)
        if bool(jammed.any()):
            hit = torch.nn.functional.one_hot(mem.target.clamp_min(0), mem.taboo.shape[-1]).bool()
            hit = hit & jammed.unsqueeze(-1)
            mem.taboo = torch.where(hit, torch.full_like(mem.taboo, float(self.taboo_steps)), mem.taboo)
            mem.since = torch.where(jammed, torch.zeros_like(mem.since), mem.since)
            mem.best = torch.where(jammed, torch.full_like(mem.best, float("inf")), mem.best)
        return jammed

    def _directions(self, s: PrivilegedState, mem: ExpertMemory, xy: torch.Tensor, yaw: torch.Tensor,
                    jammed: torch.Tensor) -> torch.Tensor:
        """Preferred directions (B, N, 2): along the goal field, a jam field (robots that jammed in
        the last ``jam_hold_s``) or a detour around a parked robot in the way."""
        if mem.jam is None:  # cells keep the shield's distances (plus 2 cm) from surfaces and static robots
            sh = self.local.shield or {"wall": self.cfg.grid_margin, "robot": self.local.r_static}
            mem.jam = JamFields(sh["wall"] + 0.02, sh["robot"] + 0.02, self.goal_radius - 0.03)
        mem.jam.prune(mem.tick, mem.target, mem.renewed)
        if bool(jammed.any()) and s.pose.shape[1] > 1 and bool(s.static.any()):
            x0, x1, y0, y1 = (float(v) for v in s.bounds[0])
            mem.jam.add(ArenaConfig(xmin=x0, xmax=x1, ymin=y0, ymax=y1), jammed, mem.target, xy, s.static, s.goals,
                        s.circles, s.boxes, mem.tick + self.jam_steps)
        base = self.fields.directions(xy, s.goals, mem.target)
        steered, held = mem.jam.directions(xy, base)
        return torch.where(held.unsqueeze(-1), steered, self._detour(xy, yaw, base, s, mem.target))

    def _detour(self, xy: torch.Tensor, yaw: torch.Tensor, direction: torch.Tensor, s: PrivilegedState,
                target: torch.Tensor) -> torch.Tensor:
        """Preferred directions turned along a tangent of a parked robot in the way (the side whose
        look-ahead point is nearer the target and free: :func:`static_detour`)."""
        if xy.shape[1] < 2 or not bool(s.static.any()):
            return direction
        e = xy + self.orca.cfg.D * torch.stack((yaw.cos(), yaw.sin()), -1)
        r = self.local.r_static
        tgt = s.goals.gather(1, target.clamp_min(0).unsqueeze(-1).expand(-1, -1, 2))
        to_go = (tgt - e).norm(dim=-1)
        reach_at = (to_go - self.goal_radius + 0.05).clamp_min(0.0)  # it parks within goal_radius
        dirs, blocked = static_detour(e, direction, xy, s.static, r, self.cfg.detour_reach, reach_at)
        look = to_go.clamp(0.15, self.cfg.detour_reach).view(*to_go.shape, 1, 1)
        pts = e.unsqueeze(2) + look * dirs  # (B, N, 2, 2) a look-ahead point on each side
        score = self.fields.target_distances(pts, s.goals, target)
        lo = torch.stack((s.bounds[:, 0], s.bounds[:, 2]), -1).view(-1, 1, 1, 2) + self.local.r_static / 2
        hi = torch.stack((s.bounds[:, 1], s.bounds[:, 3]), -1).view(-1, 1, 1, 2) - self.local.r_static / 2
        outside = ((pts < lo) | (pts > hi)).any(-1)
        near = ((pts.unsqueeze(3) - xy.view(xy.shape[0], 1, 1, -1, 2)).norm(dim=-1) < r) & s.static.view(
            xy.shape[0], 1, 1, -1)
        score = score + 100.0 * (outside | near.any(-1))
        side = score.argmin(-1, keepdim=True)  # (B, N, 1)
        chosen = dirs.gather(2, side.unsqueeze(-1).expand(-1, -1, 1, 2)).squeeze(2)
        return torch.where(blocked.unsqueeze(-1), chosen, direction)

    @torch.no_grad()
    def label(self, s: PrivilegedState, mem: ExpertMemory | None = None) -> tuple[torch.Tensor, ExpertMemory]:
        """Class indices (B, N, 2) for every robot of the worlds in ``s``, and the updated memory."""
        start = time.perf_counter()
        mem = self._sync(s, mem)
        pose, vel = self._predict(s)
        xy = pose[..., :2]
        moving = ~s.static
        self.fields.update(s.goals, s.bounds, s.circles, s.boxes)
        dist = self.fields.distances(xy, s.goals)  # (B, N, G)
        self._assign(s, mem, dist, moving)
        d_tgt = dist.gather(-1, mem.target.clamp_min(0).unsqueeze(-1)).squeeze(-1)
        jammed_now = self._progress(mem, d_tgt, moving)
        if bool(jammed_now.any()):  # a jammed robot gets another goal now (TSWAP-like exchange)
            mem.clock = 0
            self._assign(s, mem, dist, moving)
            d_tgt = dist.gather(-1, mem.target.clamp_min(0).unsqueeze(-1)).squeeze(-1)
        direction = self._directions(s, mem, xy, pose[..., 2], jammed_now)
        has = moving & (mem.target >= 0)
        v_pref = torch.where(has.unsqueeze(-1), direction * self.v_max, torch.zeros_like(direction))
        priority = d_tgt.clamp(max=1e3) - 1e3 * (mem.taboo.amax(-1) > 0)  # longer path first, jammed last
        circles = self._movers_ahead(s)
        idx = self.local(LocalInput(pose, vel, s.static, v_pref, priority, s.bounds, circles, s.boxes), self.dt)
        actions = torch.stack((idx // self.K, idx % self.K), -1)
        mem.clock += 1
        mem.tick += 1
        self.plan_seconds += time.perf_counter() - start
        self.plan_calls += 1
        return actions, mem


class ExpertPolicy:
    """``--policy expert``: :class:`Expert` behind the common policy interface (mrta task with
    privileged ``s_*`` keys). It keeps the memory of the batch it is acting on between calls."""

    n_goals_input = None  # it chooses among every goal (TAI as the learned MRTA policies)

    def __init__(self, scenario: ScenarioConfig, cfg: ExpertConfig | None = None):
        self.expert = Expert(scenario, cfg)
        self.task = TaskSpec("mrta", {"privileged": True})
        self.name = "expert"
        self.memory: ExpertMemory | None = None

    @torch.no_grad()
    def act(self, obs: dict[str, torch.Tensor], deterministic: bool = True) -> PolicyOutput:
        actions, self.memory = self.expert.label(PrivilegedState.from_obs(obs), self.memory)
        return PolicyOutput(actions=actions)
