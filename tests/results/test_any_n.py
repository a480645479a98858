"""The any-n model card holds exactly the tables its files give (tools/any_n_card.py)."""

import csv
from pathlib import Path

from tests.scripts import load_script

ROOT = Path(__file__).resolve().parent.parent


def _tool():
    return load_script("tools/any_n_card.py", "any_n_card")


def test_card_is_up_to_date_with_its_files():
    tool = _tool()
    assert tool.rendered() == tool.CARD.read_text(encoding="utf-8"), "run python tools/any_n_card.py --write"


def test_training_block_matches_the_run_files():
    tool = _tool()
    with open(tool.RUN / "progress.csv", newline="") as fh:
        last = list(csv.DictReader(fh))[-1]
    with open(tool.RUN / "quick_eval.csv", newline="") as fh:
        q = list(csv.DictReader(fh))[-1]
    text = tool.training_block()
    assert f"{int(last['robot_steps']):,} robot-steps" in text
    row = f"| {q['iteration']} | {int(q['robot_steps']):,} | {q['episodes']} | {100 * float(q['success_rate']):.1f}% |"
    assert row in text
    assert (ROOT / "mrtanav" / "pretrained" / "any-n" / "policy.safetensors").is_file()
