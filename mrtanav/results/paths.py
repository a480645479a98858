"""Where the repository keeps its results and the documents generated from them."""

from __future__ import annotations

from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]  # the repository (a source checkout)
RESULTS = ROOT / "docs" / "results"
PRETRAINED = ROOT / "mrtanav" / "pretrained"
README = ROOT / "README.md"
