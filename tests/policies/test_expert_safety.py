"""The expert's safety filter: measuring only the robots near a surface gives every robot's verdict."""

from __future__ import annotations

import torch

from mrtanav.policies import expert_safety
from mrtanav.policies.expert_safety import rollout, unsafe
from tests.tolerance import assert_paths_close


def _world(seed: int, movers: bool):
    g = torch.Generator().manual_seed(seed)
    b, n = 6, 8
    bounds = torch.tensor([-3.0, 3.0, -3.0, 3.0]).expand(b, 4).clone()
    boxes = torch.cat((torch.rand(b, 4, 2, generator=g) * 4 - 2, 0.1 + 0.3 * torch.rand(b, 4, 2, generator=g)), -1)
    circles = torch.cat((torch.rand(b, 3, 2, generator=g) * 4 - 2, 0.1 + 0.2 * torch.rand(b, 3, 1, generator=g),
                         torch.zeros(b, 3, 2)), -1)
    if movers:
        circles[:, 0, 3:5] = torch.randn(b, 2, generator=g) * 0.4
    circles[:, 2, 2] = 0.0  # a padding slot (no circle)
    pose = torch.cat((torch.rand(b, n, 2, generator=g) * 5.4 - 2.7, (torch.rand(b, n, 1, generator=g) - 0.5) * 6), -1)
    vel = torch.cat((torch.rand(b, n, 1, generator=g) * 0.26, (torch.rand(b, n, 1, generator=g) - 0.5) * 3.6), -1)
    vel[:, -2:] = 0.0  # two static robots per world
    cmd = torch.cartesian_prod(torch.linspace(-0.26, 0.26, 9), torch.linspace(-1.8, 1.8, 9))
    return pose, vel, cmd, bounds, circles, boxes


def test_the_cull_gives_the_verdicts_of_measuring_every_robot(monkeypatch):
    culled, total = 0, 0
    for seed, movers in ((0, False), (1, True), (2, True)):
        pose, vel, cmd, bounds, circles, boxes = _world(seed, movers)
        pts = rollout(pose, vel, cmd, 0.2, 2, 0.5, 3.0)
        args = (pose, vel, pts, bounds, circles, boxes, 0.2, 0.42, 0.2, 4)
        fast = unsafe(*args)
        now = expert_safety._surface(pose[..., :2].unsqueeze(2), bounds, circles, boxes, None).squeeze(2)
        near = now - expert_safety._reach(pose[..., :2], pts, circles, 0.2) <= 0.2 + expert_safety._SLACK
        culled, total = culled + int((~near).sum()), total + near.numel()
        with monkeypatch.context() as m:  # every robot measured
            m.setattr(expert_safety, "_reach", lambda xy, *a: torch.full(xy.shape[:2], float("inf")))
            full = unsafe(*args)
        assert torch.equal(fast, full)
        assert (full > 0).any() and (full == 0).any()
    assert 0 < culled < total  # the cull skipped some robots and kept others


def test_reach_bounds_every_rollout_point_and_the_movers():
    pose, vel, cmd, bounds, circles, boxes = _world(3, True)
    pts = rollout(pose, vel, cmd, 0.2, 2, 0.5, 3.0)
    reach = expert_safety._reach(pose[..., :2], pts, circles, 0.2)
    # by loop: the farthest of every candidate's every sub-step point, plus the one mover's speed x 0.2 s
    want = torch.zeros(6, 8, dtype=torch.float64)
    for b in range(6):
        speed = float(torch.hypot(*circles[b, 0, 3:5].double()))
        for i in range(8):
            far = max(float(torch.hypot(*(pts[b, i, c, s].double() - pose[b, i, :2].double())))
                      for c in range(pts.shape[2]) for s in range(pts.shape[3]))
            want[b, i] = far + 0.2 * speed
    assert (want > 0.2 * 0.26).any()  # a mover and a moving robot: not a vacuous bound
    assert_paths_close(reach, want, what="reach")
