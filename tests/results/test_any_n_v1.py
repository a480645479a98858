"""The any-n-v1 model card holds exactly the tables its files give (mrtanav.results.any_n_v1,
tools/any_n_v1_card.py)."""

import csv
from pathlib import Path

from mrtanav.results import any_n_v1 as any_n

ROOT = Path(__file__).resolve().parents[2]


def test_card_is_up_to_date_with_its_files():
    tool = any_n
    assert tool.rendered() == tool.CARD.read_text(encoding="utf-8"), "run python tools/any_n_v1_card.py --write"


def test_training_block_matches_the_run_files():
    tool = any_n
    with open(tool.RUN / "progress.csv", newline="") as fh:
        last = list(csv.DictReader(fh))[-1]
    with open(tool.RUN / "quick_eval.csv", newline="") as fh:
        q = list(csv.DictReader(fh))[-1]
    text = tool.training_block()
    assert f"{int(last['robot_steps']):,} robot-steps" in text
    row = f"| {q['iteration']} | {int(q['robot_steps']):,} | {q['episodes']} | {100 * float(q['success_rate']):.1f}% |"
    assert row in text
    assert (ROOT / "mrtanav" / "pretrained" / "any-n-v1" / "policy.safetensors").is_file()
