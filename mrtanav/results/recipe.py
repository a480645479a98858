"""The shipped policy's recipe against the paper's Table 2, a block of its model card (``tools/recipe_table.py``).

Every value is read from the configs themselves (``configs/paper.yaml`` = Table 2, the stage-1
config in ``docs/results/`` and the shipped ``mrtanav/pretrained/config.yaml``), with the
scenario values resolved, so the card cannot drift from them.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from mrtanav.results.markdown import splice, table
from mrtanav.results.paths import PRETRAINED, RESULTS, ROOT
from mrtanav.train.config import TrainConfig, load_train_config
from mrtanav.utils.config import to_dict

TOOL, BLOCK = "tools/recipe_table.py", "recipe-table"
CARD = PRETRAINED / "MODEL_CARD.md"
CONFIGS = (ROOT / "mrtanav" / "configs" / "paper.yaml", RESULTS / "stage1-config.yaml", PRETRAINED / "config.yaml")
ROWS = (("environments in parallel", "env.num_envs"), ("T_th: steps per env and iteration", "ppo.rollout_steps"),
        ("GAE lambda", "ppo.lam"), ("gamma", "ppo.gamma"), ("epochs E", "ppo.epochs"), ("clip epsilon", "ppo.clip_eps"),
        ("c1 (value loss weight)", "ppo.c1"), ("c2 (entropy weight)", "ppo.c2"), ("l_r", "ppo.lr"),
        ("l_r schedule", "ppo.lr_schedule"), ("final l_r (linear schedule)", "ppo.lr_final"),
        ("Adam epsilon", "ppo.adam_eps"), ("minibatch", "ppo.minibatch_size"),
        ("gradient-norm clip", "ppo.max_grad_norm"), ("reward scale", "ppo.reward_scale"),
        ("time-outs bootstrapped", "ppo.bootstrap_truncated"), ("training scenario", "env.scenario"),
        ("goal draw", "scenario.goals.mode"), ("E_g", "scenario.goals.E_g"),
        ("r_o cap", "scenario.reward.r_o_max"), ("q", "scenario.observation.q"), ("T_max", "scenario.task.T_max"),
        ("r_terminal", "scenario.reward.r_terminal"), ("w_g", "scenario.reward.w_g"),
        ("w_oth1", "scenario.reward.w_oth1"), ("w_oth2", "scenario.reward.w_oth2"), ("w_t", "scenario.reward.w_t"),
        ("R", "scenario.task.R"), ("K", "scenario.task.K"), ("laser width", "network.laser_width"))


def value(cfg: TrainConfig, key: str) -> Any:
    """A config's value at a dotted ``key`` (``scenario.*``: of its resolved scenario)."""
    data = to_dict(cfg.scenario()) if key.startswith("scenario.") else to_dict(cfg)
    for part in key.removeprefix("scenario.").split("."):
        data = data[part]
    return data


def _fmt(v: Any) -> str:
    return "null" if v is None else str(v).lower() if isinstance(v, bool) else str(v)


def render(configs: tuple[Path, ...] = CONFIGS) -> str:
    cfgs = [load_train_config(p) for p in configs]
    rows = []
    for name, key in ROWS:
        vals = [_fmt(value(c, key)) for c in cfgs]
        rows.append([name + (" **differs**" if len(set(vals)) > 1 else ""), f"`{key}`", *vals])
    return "\n".join(table(["quantity", "key", "Table 2 (`configs/paper.yaml`)", "stage 1", "stage 2 (shipped)"],
                           "lllll", rows))


def spliced(text: str, block: str) -> str:
    """The card's text with its recipe block replaced."""
    return splice(text, BLOCK, block, TOOL, CARD)


def documents() -> dict[Path, str]:
    return {CARD: spliced(CARD.read_text(encoding="utf-8"), render())}
