"""Where a policy behind the action shield gets stuck: the last robot of a team standing still.

    python tools/stuck_probe.py POLICY SCENARIO [--steps 1000] [--hold 50] [--seed 12345]
                                [--baseline-config YAML] [--max-lines 40]

Runs ``POLICY+shield`` on ``SCENARIO`` (32 worlds, argmax actions, as ``mrtanav eval``) and, for
every robot that is the last one of its team not parked and has not moved for ``--hold`` steps,
prints every 25th such step: its pose, the simulator's distance to the nearest other robot and to
the second nearest, its bearing, the distance to the arena's walls, how many admissible classes
drive forward or back, and the class it took. ``docs/results/distil/legs.md`` (leg 19) uses it.
"""

from __future__ import annotations

import argparse
import math

import torch

from mrtanav.env.config import load_scenario
from mrtanav.eval.protocol import make_eval_env
from mrtanav.policies.builtins import load_baseline_config
from mrtanav.policies.registry import make_policy


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("policy")
    ap.add_argument("scenario")
    ap.add_argument("--steps", type=int, default=1000)
    ap.add_argument("--hold", type=int, default=50)
    ap.add_argument("--seed", type=int, default=12345)
    ap.add_argument("--baseline-config", default=None)
    ap.add_argument("--max-lines", type=int, default=40)
    args = ap.parse_args()
    scen = load_scenario(args.scenario)
    policy, _ = make_policy(f"{args.policy}+shield", scen, seed=args.seed,
                            baselines=load_baseline_config(args.baseline_config))
    env = make_eval_env(policy, scen, 32, "cpu", args.seed)
    obs, _ = env.reset(seed=args.seed)
    k, n = policy.K, env.N
    a = scen.geometry.arena
    still = torch.zeros(32, n)
    prev = env.sim.poses.clone()
    lines = 0
    with torch.inference_mode():
        for t in range(args.steps):
            allowed = policy.core.allowed(obs).view(32, n, k, k)
            act = policy.act(obs)
            poses = env.sim.poses
            moved = (poses[..., :2] - prev[..., :2]).norm(dim=-1)
            prev = poses.clone()
            active = env.parked_goal < 0
            last = active & (active.sum(-1, keepdim=True) == 1)
            still = torch.where(last & (moved < 1e-3), still + 1, torch.zeros_like(still))
            for b, i in (still > args.hold).nonzero().tolist():
                if int(still[b, i]) % 25 != 1 or lines >= args.max_lines:
                    continue
                lines += 1
                p = poses[b, i]
                d = (poses[b, :, :2] - p[:2]).norm(dim=-1)
                d[i] = math.inf
                order = d.argsort()
                rel = poses[b, order[0], :2] - p[:2]
                bearing = (math.atan2(float(rel[1]), float(rel[0])) - float(p[2]) + math.pi) % (2 * math.pi) - math.pi
                adm = allowed[b, i]
                wall = min(float(p[0]) - a.xmin, a.xmax - float(p[0]), float(p[1]) - a.ymin, a.ymax - float(p[1]))
                print(f"t{t} env{b} robot{i} xy=({p[0]:.2f},{p[1]:.2f}) yaw={float(p[2]):.2f} "
                      f"nearest d={float(d[order[0]]):.3f} bearing={bearing:.2f} second d={float(d[order[1]]):.3f} "
                      f"wall={wall:.2f} admissible forward={int(adm[k // 2 + 1:].sum())} "
                      f"back={int(adm[:k // 2].sum())} took={act.actions[b, i].tolist()}")
            obs, _, _, _, _ = env.step(act.to_env())


if __name__ == "__main__":
    main()
