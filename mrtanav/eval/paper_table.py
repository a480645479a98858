"""The paper's published Table 3 (2 h test on paper-test, Sec. 5.3) and the table layout we print it in."""

from __future__ import annotations

from mrtanav.eval.metrics import METRICS

# Table 3 and Sec. 5.3 of the paper (2 h test on paper-test): published numbers, for comparison
PAPER_TABLE3 = {
    "paper: ours (Elfakharany & Ismail)": {"episodes": 268, "collision_pct": 8.955, "category_a_pct": 1.522,
                                           "category_b_pct": 7.433, "category_c_pct": 0.0, "timeout_pct": 0.746,
                                           "episodes_per_2h": 268, "tai": 0.926},
    "paper: Long et al.": {"episodes": 402, "collision_pct": 2.239, "category_a_pct": 1.254, "category_b_pct": 0.985,
                           "category_c_pct": 0.0, "timeout_pct": 0.0, "episodes_per_2h": 402, "tai": 0.0},
    "paper: Fan et al.": {"episodes": 425, "collision_pct": 2.118, "category_a_pct": 2.118, "category_b_pct": 0.0,
                          "category_c_pct": 0.0, "timeout_pct": 0.0, "episodes_per_2h": 425, "tai": 0.0},
}


def table_columns() -> tuple[tuple[str, str, float], ...]:
    """(key, heading, display scale) of the results table: the episode count, then every metric
    of the registry marked ``table``."""
    return (("episodes", "episodes", 1),) + tuple((m.name, m.heading, m.scale) for m in METRICS.values() if m.table)
