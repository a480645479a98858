"""Batched world state: B environments x N Turtlebot3 robots, static and moving obstacles.

No Python loop over environments, robots or beams: every call works on whole tensors.
"""

from __future__ import annotations

import torch

from mrtanav.sim.accel import CompiledOrEager, resolve_compile
from mrtanav.sim.config import GeometryConfig, LidarConfig, RobotConfig
from mrtanav.sim.geometry import arena_distance, box_distance, circle_distance
from mrtanav.sim.kinematics import rate_limit, unicycle_step
from mrtanav.sim.lidar import Lidar, readings
from mrtanav.utils.state import check_tensors


def other_index(n: int, device: torch.device | str = "cpu") -> torch.Tensor:
    """(N, N-1): row i holds the indices of the robots other than i, in index order (the order of
    every per-robot "others" tensor: o_o, the robot-robot distances)."""
    eye = torch.eye(n, device=device, dtype=torch.bool)
    return torch.arange(n, device=device).repeat(n, 1)[~eye].reshape(n, n - 1)


class Simulator:
    """Differential-drive robots in a fenced arena with boxes, circles and moving circles.

    State (read-only from outside): ``poses`` (B, N, 3) x, y, yaw; ``velocity`` (B, N, 2) actual
    (v, w); ``circles`` (B, Mc, 3) with ``circle_valid`` (B, Mc) (static circles may differ per
    environment, e.g. random obstacles); ``mover_pos`` (B, Mm, 2).
    """

    def __init__(self, num_envs: int, n_robots: int, robot: RobotConfig, lidar: LidarConfig,
                 geometry: GeometryConfig, device: torch.device | str = "cpu",
                 dtype: torch.dtype = torch.float32, max_circles: int | None = None,
                 compile: bool | None = None, max_boxes: int | None = None):
        self.B, self.N = int(num_envs), int(n_robots)
        self.robot, self.geometry = robot, geometry
        self.device, self.dtype = torch.device(device), dtype
        dev, B, N = self.device, self.B, self.N
        a = geometry.arena
        self.bounds = torch.tensor([a.xmin, a.xmax, a.ymin, a.ymax], device=dev, dtype=dtype)
        self.boxes = torch.tensor(geometry.boxes, device=dev, dtype=dtype).reshape(1, -1, 4)
        # per-environment boxes (random clutter): (B, Mb, 4), the scenario's first; unused slots are
        # parked far outside the arena with zero size (no hit, no contact)
        self.per_env_boxes = bool(max_boxes) and max_boxes > len(geometry.boxes)
        if self.per_env_boxes:
            far = torch.tensor([[1e4, 1e4, 0.0, 0.0]], device=dev, dtype=dtype)
            extra = far.expand(max_boxes - len(geometry.boxes), 4)
            self.boxes = torch.cat((self.boxes[0], extra)).unsqueeze(0).repeat(B, 1, 1)
        mc = max(len(geometry.circles), max_circles or 0)
        self.circles = torch.zeros(B, mc, 3, device=dev, dtype=dtype)
        self.circle_valid = torch.zeros(B, mc, device=dev, dtype=torch.bool)
        if geometry.circles:
            k = len(geometry.circles)
            self.circles[:, :k] = torch.tensor(geometry.circles, device=dev, dtype=dtype)
            self.circle_valid[:, :k] = True
        self._init_movers()
        self.lidar = Lidar(lidar, dev, dtype)
        # compile (None: by size, see mrtanav.sim.accel) fuses the ~40 element-wise ops of a full
        # scan into one loop; partial scans (auto-reset of a few envs) vary in size and stay eager.
        self.compile = resolve_compile(compile, B, N, lidar.beams)
        self._cast_full = CompiledOrEager(self.lidar.cast, "the lidar scan") if self.compile else self.lidar.cast
        self._readings_full = CompiledOrEager(readings, "the lidar scan") if self.compile else readings
        self._culled_full = (CompiledOrEager(self.lidar.bucket_hits, "the culled lidar scan", dynamic=True)
                             if self.compile else self.lidar.bucket_hits)
        self.poses = torch.zeros(B, N, 3, device=dev, dtype=dtype)
        self.velocity = torch.zeros(B, N, 2, device=dev, dtype=dtype)
        eye = torch.eye(N, device=dev, dtype=torch.bool)
        self._eye = eye
        self.other_idx = other_index(N, dev)

    # ----------------------------------------------------------------- movers
    def _init_movers(self) -> None:
        movers, dev, dt, B = self.geometry.movers, self.device, self.dtype, self.B
        m = len(movers)
        self.mover_radius = torch.tensor([mv.radius for mv in movers], device=dev, dtype=dt)
        self._mover_p0 = torch.tensor([mv.position if mv.mode == "bounce" else mv.waypoints[0]
                                       for mv in movers], device=dev, dtype=dt).reshape(m, 2)
        self._mover_v0 = torch.tensor([mv.velocity for mv in movers], device=dev, dtype=dt).reshape(m, 2)
        self.mover_is_wp = torch.tensor([mv.mode == "waypoints" for mv in movers], device=dev)
        self.mover_speed = torch.tensor([mv.speed for mv in movers], device=dev, dtype=dt)
        p = max([len(mv.waypoints) for mv in movers] + [1])
        wp = torch.zeros(m, p, 2, device=dev, dtype=dt)
        nwp = torch.ones(m, device=dev, dtype=torch.long)
        for i, mv in enumerate(movers):  # config-time loop over obstacles, not a hot path
            if mv.waypoints:
                wp[i, : len(mv.waypoints)] = torch.tensor(mv.waypoints, device=dev, dtype=dt)
                nwp[i] = len(mv.waypoints)
        self.mover_wp, self.mover_nwp = wp, nwp
        self.mover_pos = self._mover_p0.expand(B, m, 2).clone()
        self.mover_vel = self._mover_v0.expand(B, m, 2).clone()
        self.mover_target = torch.ones(B, m, device=dev, dtype=torch.long) % nwp.clamp_min(1)

    def _step_movers(self, dt: float) -> None:
        if self.mover_pos.shape[1] == 0:
            return
        # waypoint loops: head for the current target at constant speed, advance when reached
        tgt = self.mover_wp[torch.arange(self.mover_wp.shape[0], device=self.device), self.mover_target]
        to = tgt - self.mover_pos
        dist = to.norm(dim=-1, keepdim=True)
        step = (self.mover_speed * dt).unsqueeze(-1)
        wp_vel = to / dist.clamp_min(1e-9) * self.mover_speed.unsqueeze(-1)
        arrive = (dist <= step).squeeze(-1) & self.mover_is_wp
        wp_pos = torch.where(dist <= step, tgt, self.mover_pos + wp_vel * dt)
        self.mover_target = torch.where(arrive, (self.mover_target + 1) % self.mover_nwp, self.mover_target)
        # bouncing movers: constant velocity, reflected by the arena's inner faces
        pos = self.mover_pos + self.mover_vel * dt
        r = self.mover_radius.unsqueeze(-1)
        lo = torch.stack((self.bounds[0], self.bounds[2])) + r
        hi = torch.stack((self.bounds[1], self.bounds[3])) - r
        vel = torch.where((pos < lo) & (self.mover_vel < 0) | (pos > hi) & (self.mover_vel > 0),
                          -self.mover_vel, self.mover_vel)
        pos = torch.minimum(torch.maximum(pos, lo), hi)
        is_wp = self.mover_is_wp.unsqueeze(-1)
        self.mover_pos = torch.where(is_wp, wp_pos, pos)
        self.mover_vel = torch.where(is_wp, wp_vel, vel)

    # ---------------------------------------------------------------- queries
    def surface_distance(self, xy: torch.Tensor | None = None) -> torch.Tensor:
        """Distance (B, N) from robot reference points to the nearest wall / obstacle surface."""
        xy = self.poses[..., :2] if xy is None else xy
        d = arena_distance(xy, self.bounds)
        if self.boxes.shape[1] > 0:
            d = torch.minimum(d, box_distance(xy, self.boxes.unsqueeze(1)).amin(-1))
        if self.circles.shape[1] > 0:
            dc = circle_distance(xy, self.circles.unsqueeze(1))
            dc = torch.where(self.circle_valid.unsqueeze(1), dc, torch.full_like(dc, float("inf")))
            d = torch.minimum(d, dc.amin(-1))
        if self.mover_pos.shape[1] > 0:
            mc = torch.cat((self.mover_pos, self.mover_radius.expand(self.B, -1).unsqueeze(-1)), -1)
            d = torch.minimum(d, circle_distance(xy, mc.unsqueeze(1)).amin(-1))
        return d

    def robot_distances(self, xy: torch.Tensor | None = None) -> torch.Tensor:
        """Centre distances (B, N, N) between robots; ``inf`` on the diagonal."""
        xy = self.poses[..., :2] if xy is None else xy
        d = (xy.unsqueeze(2) - xy.unsqueeze(1)).norm(dim=-1)
        return d.masked_fill(self._eye, float("inf"))

    def nearest_robot_distance(self, xy: torch.Tensor | None = None) -> torch.Tensor:
        """Centre distance (B, N) from each robot to its nearest other robot: the minimum of
        squared distances, then one square root per robot (3.5x faster than the minimum of
        :meth:`robot_distances` at N = 32; equal to it within a float rounding)."""
        xy = self.poses[..., :2] if xy is None else xy
        x, y = xy[..., 0], xy[..., 1]
        dx, dy = x.unsqueeze(2) - x.unsqueeze(1), y.unsqueeze(2) - y.unsqueeze(1)
        return torch.addcmul(dx * dx, dy, dy).masked_fill_(self._eye, float("inf")).amin(-1).sqrt()

    def scan_hits(self, env_idx: torch.Tensor | slice | None = None) -> torch.Tensor:
        """Exact lidar hit distances (B, N, R): walls, boxes, circles, movers and other robots.
        With ``CULL_MIN_CIRCLES`` or more circles per robot the circles are cast culled: hits
        beyond ``range_max`` then read larger than the full cast's, every reading is the same.

        With ``env_idx`` (E,) indices or a slice, only those environments are scanned: (E, N, R).
        """
        cfg, N = self.lidar.cfg, self.N
        sel = (lambda x: x) if env_idx is None else (lambda x: x[env_idx])
        poses = sel(self.poses)
        B = poses.shape[0]
        parts = []  # (B, M, 3) per environment: static circles, movers, every robot's housing
        if self.circles.shape[1] > 0:
            circles, valid = sel(self.circles), sel(self.circle_valid)
            radius = torch.where(valid, circles[..., 2], torch.zeros_like(circles[..., 2]))
            parts.append(torch.cat((circles[..., :2], radius.unsqueeze(-1)), -1))
        if self.mover_pos.shape[1] > 0:
            parts.append(torch.cat((sel(self.mover_pos), self.mover_radius.expand(B, -1).unsqueeze(-1)), -1))
        fixed = sum(p.shape[1] for p in parts)
        housings = N > 1 and cfg.robot_scan_radius > 0
        if housings:
            yaw = poses[..., 2]
            hx = poses[..., 0] - cfg.robot_scan_offset * torch.cos(yaw)
            hy = poses[..., 1] - cfg.robot_scan_offset * torch.sin(yaw)
            parts.append(torch.stack((hx, hy, torch.full_like(hx, cfg.robot_scan_radius)), -1))  # LDS housings
        boxes = sel(self.boxes) if self.per_env_boxes else self.boxes
        cast = self._cast_full if env_idx is None else self.lidar.cast
        seen = fixed + (N - 1 if housings else 0)  # circles each robot can see
        if not parts or seen == 0:
            return cast(poses, self.bounds, boxes, None)
        circles = torch.cat(parts, dim=1) if len(parts) > 1 else parts[0]  # (B, M, 3)
        if seen >= self.CULL_MIN_CIRCLES:  # many robots / obstacles: the culled cast, on the shared list
            t = cast(poses, self.bounds, boxes, None)
            hits = self._culled_full if env_idx is None else self.lidar.bucket_hits
            hide = self._own_housing(fixed) if housings else None
            # far pairs, then near ones; t is this scan's own tensor, lowered in place
            return self.lidar.min_hits(t, [hits(poses, *bucket)
                                           for bucket in self.lidar.cull_circles(poses, circles, hide)])
        per_robot = [circles[:, :fixed].unsqueeze(1).expand(B, N, fixed, 3)] if fixed else []
        if housings:  # (B, N, N-1, 3): the others' housings
            per_robot.append(circles[:, fixed:][:, self.other_idx])
        return cast(poses, self.bounds, boxes, torch.cat(per_robot, 2) if len(per_robot) > 1 else per_robot[0])

    def _own_housing(self, fixed: int) -> torch.Tensor:
        """(N, fixed + N) mask of each robot's own housing in the shared circle list of :meth:`scan_hits`
        (built once: the number of static circles and movers is fixed at construction)."""
        hide = getattr(self, "_hide", None)
        if hide is None or hide.shape[1] != fixed + self.N:
            hide = torch.zeros(self.N, fixed + self.N, dtype=torch.bool, device=self.device)
            hide[:, fixed:] = self._eye
            self._hide = hide
        return hide

    def scan(self, generator: torch.Generator | None = None, env_idx: torch.Tensor | None = None
             ) -> torch.Tensor:
        """LDS-01 readings (B, N, R) in metres (noise and range limits applied); see
        :meth:`scan_hits` for ``env_idx``.

        A full eager scan of many environments runs in chunks of about ``SCAN_CHUNK`` readings:
        the ~40 element-wise passes of the ray cast then work on tensors that stay in the CPU's
        caches instead of streaming (B, N, R) arrays through memory (measured 1.3x faster at 1024
        envs on a 2-core CPU). Every reading is computed by the same element-wise arithmetic
        from the same noise draw, so the result is bit-identical to one pass.
        """
        chunk = max(1, self.SCAN_CHUNK // (self.N * self.lidar.cfg.beams))
        if env_idx is not None or self.compile or chunk >= self.B:
            fn = self._readings_full if env_idx is None else readings
            return self.lidar.drop(self.lidar.measure(self.scan_hits(env_idx), generator, fn), generator)
        cfg = self.lidar.cfg
        shape = (self.B, self.N, cfg.beams)
        noise = self.lidar.noise(shape, self.poses, generator)
        out = torch.empty(shape, device=self.device, dtype=self.dtype)
        for start in range(0, self.B, chunk):  # a few cache-sized blocks of environments, not a loop over them
            sl = slice(start, start + chunk)
            hits = self.scan_hits(sl)
            out[sl] = readings(hits, noise[sl], cfg.noise_std, cfg.range_min, cfg.range_max)
        return self.lidar.drop(out, generator)

    # ------------------------------------------------------------------ state
    # from this many circles per robot (other robots' housings, obstacles, movers) the lidar tests
    # only the beams and circles that can hit within range (Lidar.cast_circles_culled: same readings)
    CULL_MIN_CIRCLES = 4
    SCAN_CHUNK = 184_320  # readings per block of a chunked scan (256 envs x 2 robots x 360 beams)
    STATE = ("poses", "velocity", "circles", "circle_valid", "mover_pos", "mover_vel", "mover_target")

    def _state_names(self) -> tuple[str, ...]:
        return self.STATE + (("boxes",) if self.per_env_boxes else ())

    def state_dict(self) -> dict[str, torch.Tensor]:
        """The dynamic state (copies): robots, per-env circles, movers and the lidar's noise pool."""
        state = {k: getattr(self, k).clone() for k in self._state_names()}
        lidar = self.lidar.state_dict()
        state["lidar_pool_age"] = torch.tensor(int(lidar["pool_age"]))
        if lidar["pool"] is not None:
            state["lidar_pool"] = lidar["pool"].clone()
        return state

    def load_state_dict(self, state: dict[str, torch.Tensor]) -> None:
        """Restore a :meth:`state_dict` of a simulator of the same size; mismatches raise ValueError."""
        check_tensors("sim", {k: getattr(self, k) for k in self._state_names()},
                      {k: v for k, v in state.items() if not k.startswith("lidar_")})
        if "lidar_pool_age" not in state:
            raise ValueError("simulator state 'lidar_pool_age' is missing")
        for k in self._state_names():
            setattr(self, k, state[k].to(self.device).clone())
        pool = state.get("lidar_pool")
        self.lidar.load_state_dict({"pool": None if pool is None else pool.to(self.device).clone(),
                                    "pool_age": int(state["lidar_pool_age"])})

    def reset_envs(self, mask: torch.Tensor, poses: torch.Tensor) -> None:
        """Put the robots of environments ``mask`` (B,) at ``poses`` (B, N, 3); zero their velocity
        and restart their moving obstacles."""
        m3 = mask.view(-1, 1, 1)
        self.poses = torch.where(m3, poses.to(self.dtype), self.poses)
        self.velocity = torch.where(m3, torch.zeros_like(self.velocity), self.velocity)
        if self.mover_pos.shape[1] > 0:
            self.mover_pos = torch.where(m3, self._mover_p0.expand_as(self.mover_pos), self.mover_pos)
            self.mover_vel = torch.where(m3, self._mover_v0.expand_as(self.mover_vel), self.mover_vel)
            self.mover_target = torch.where(mask.view(-1, 1), torch.ones_like(self.mover_target)
                                            % self.mover_nwp, self.mover_target)

    def set_boxes(self, mask: torch.Tensor, boxes: torch.Tensor) -> None:
        """Replace the random boxes (after the scenario's own) of environments ``mask`` (B,) by
        ``boxes`` (B, Mr, 4) (cx, cy, half_x, half_y); needs ``max_boxes`` at construction."""
        k = len(self.geometry.boxes)
        new = torch.cat((self.boxes[:, :k], boxes.to(self.dtype)), 1)
        self.boxes = torch.where(mask.view(-1, 1, 1), new, self.boxes)

    def set_circles(self, mask: torch.Tensor, circles: torch.Tensor, valid: torch.Tensor) -> None:
        """Replace the static circles of environments ``mask`` (B,) by ``circles`` (B, Mc, 3)."""
        self.circles = torch.where(mask.view(-1, 1, 1), circles.to(self.dtype), self.circles)
        self.circle_valid = torch.where(mask.view(-1, 1), valid, self.circle_valid)

    def step(self, v_cmd: torch.Tensor, w_cmd: torch.Tensor, dt: float,
             frozen: torch.Tensor | None = None) -> None:
        """Advance all environments by ``dt`` seconds under commands (B, N) in m/s and rad/s.

        Commands are clipped to the robot's limits; ``frozen`` robots (B, N) get (0, 0). The period
        is split into ``substeps`` so that no robot moves more than ``v_max dt / substeps`` between
        contact checks (0.026 m by default, a sixth of a 0.15 m wall; two robots close at most
        0.052 m per sub-step against 0.3 m of combined body). A sub-step that would push a
        robot's body disc deeper into a surface or another robot's disc is not taken and that
        robot's velocity drops to zero (robots stop on contact instead of passing through).
        """
        rc = self.robot
        v_cmd = v_cmd.to(self.dtype).clamp(-rc.v_max, rc.v_max)
        w_cmd = w_cmd.to(self.dtype).clamp(-rc.w_max, rc.w_max)
        if frozen is not None:
            v_cmd = v_cmd.masked_fill(frozen, 0.0)
            w_cmd = w_cmd.masked_fill(frozen, 0.0)
        h = dt / rc.substeps
        body = rc.body_radius
        old_s = self.surface_distance() if body > 0 else None
        old_r = self.nearest_robot_distance() if body > 0 and self.N > 1 else None
        for k in range(rc.substeps):  # fixed small count; each iteration is batched over B x N
            v = rate_limit(self.velocity[..., 0], v_cmd, rc.lin_acc_max, h)
            w = rate_limit(self.velocity[..., 1], w_cmd, rc.ang_acc_max, h)
            new = unicycle_step(self.poses, v, w, h)
            blocked = torch.zeros_like(v, dtype=torch.bool)
            if body > 0:
                new_s = self.surface_distance(new[..., :2])
                blocked = (new_s < body) & (new_s < old_s)
                if old_r is not None:
                    new_r = self.nearest_robot_distance(new[..., :2])
                    blocked = blocked | ((new_r < 2 * body) & (new_r < old_r))
            self.poses = torch.where(blocked.unsqueeze(-1), self.poses, new)
            if body > 0:  # distances at the accepted poses seed the next sub-step's check
                old_s = torch.where(blocked, old_s, new_s)
                if old_r is not None and k + 1 < rc.substeps:  # recomputed (a blocked robot changes its
                    old_r = self.nearest_robot_distance()  # neighbours' distances) unless no sub-step follows
            zero = torch.zeros_like(v)
            self.velocity = torch.stack((torch.where(blocked, zero, v), torch.where(blocked, zero, w)), -1)
            self._step_movers(h)
