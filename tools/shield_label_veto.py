"""How often would the shield veto the expert's label on the states a shielded student visits?
(issue 36, docs/results/distil/legs.md, leg 5; prints JSON)

    python tools/shield_label_veto.py --policy runs/distil-4/policy.safetensors --scenario dense-8 [--steps 300]

The policy drives behind the action shield (``POLICY+shield``) in ``--envs`` worlds of a validation
setting; at every step the privileged ``expert`` labels every robot's state (as a DAgger round
does) and the shield's mask of that state is applied to the label. Counted over acting robots:
robot-steps, labels the shield vetoes, robot-steps where it vetoed the policy's own first choice,
and labels vetoed there too.
"""

from __future__ import annotations

import argparse
import json

import torch

from mrtanav.env.config import load_scenario
from mrtanav.env.privileged import privileged_state
from mrtanav.env.vec_env import BatchedEnv
from mrtanav.eval.splits import check_validation
from mrtanav.policies.expert import Expert
from mrtanav.policies.registry import make_policy
from mrtanav.policies.shield_policy import ShieldedPolicy


def measure(policy: str, scenario: str, steps: int = 300, num_envs: int = 64, seed: int = 12345) -> dict:
    check_validation(scenario, seed, "shield_label_veto")
    scen = load_scenario(scenario)
    inner, _ = make_policy(policy, scen)
    driver = ShieldedPolicy(inner, scen)
    expert, memory = Expert(scen), None
    env = BatchedEnv(scen, num_envs, seed=seed)
    obs, _ = env.reset(seed=seed)
    K = driver.K
    n = {"acting": 0, "label_vetoed": 0, "first_choice_vetoed": 0, "label_vetoed_there": 0}
    for _ in range(steps):
        labels, memory = expert.label(privileged_state(env), memory)
        allowed = driver.allowed(obs)
        out = driver.act(obs)
        acting = env.acting.reshape(-1)
        k = (labels[..., 0] * K + labels[..., 1]).reshape(-1)
        ok = allowed.gather(-1, k[:, None]).squeeze(-1)
        stopped = driver.last_vetoed.reshape(-1)
        n["acting"] += int(acting.sum())
        n["label_vetoed"] += int((acting & ~ok).sum())
        n["first_choice_vetoed"] += int((acting & stopped).sum())
        n["label_vetoed_there"] += int((acting & stopped & ~ok).sum())
        obs, *_ = env.step(out.actions)
    return {"policy": policy, "scenario": scenario, "seed": seed, "steps": steps, "envs": num_envs, **n,
            "label_vetoed_share": n["label_vetoed"] / max(n["acting"], 1),
            "first_choice_vetoed_share": n["first_choice_vetoed"] / max(n["acting"], 1),
            "label_vetoed_where_first_choice_was": n["label_vetoed_there"] / max(n["first_choice_vetoed"], 1)}


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--policy", required=True)
    p.add_argument("--scenario", default="dense-8")
    p.add_argument("--steps", type=int, default=300)
    p.add_argument("--envs", type=int, default=64)
    p.add_argument("--seed", type=int, default=12345)
    a = p.parse_args()
    torch.set_num_threads(1)
    print(json.dumps(measure(a.policy, a.scenario, a.steps, a.envs, a.seed), indent=2))


if __name__ == "__main__":
    main()
