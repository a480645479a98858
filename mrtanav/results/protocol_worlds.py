"""Does the evaluation protocol depend on the number of parallel worlds B? (``tools/protocol_worlds.py``)

For every seed and each B, the protocol's success rate; per B their mean and its standard error:
with the one-world timeline (``eval.sequences``) the means agree within sampling noise.
"""

from __future__ import annotations

import statistics
from collections.abc import Sequence

from mrtanav.eval.run import evaluate


def worlds_study(policy: str, scenario: str, sim_hours: float, worlds: Sequence[int], seeds: Sequence[int]) -> dict:
    """The study's record: per B, every seed's success, their mean, its standard error and the
    mean half-width of the per-seed 95% CIs."""
    rows = {}
    for B in worlds:  # noqa: N806 - the paper's name for the number of worlds
        runs = [evaluate(policy, scenario, sim_hours, None, num_envs=B, seed=s) for s in seeds]
        v = [r["success_rate"] for r in runs]
        rows[str(B)] = {"success_per_seed": v, "mean": statistics.mean(v),
                        "standard_error": statistics.stdev(v) / len(v) ** 0.5 if len(v) > 1 else None,
                        "ci95_half_width_mean": statistics.mean(
                            (r["success_rate_ci95"][1] - r["success_rate_ci95"][0]) / 2 for r in runs)}
    return {"policy": policy, "scenario": scenario, "sim_hours": sim_hours, "seeds": list(seeds), "worlds": rows}
