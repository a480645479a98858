"""The shipped MRTA policy (``--policy pretrained``): weights, training config and model card."""

from pathlib import Path

PRETRAINED_DIR = Path(__file__).resolve().parent
POLICY_FILE = PRETRAINED_DIR / "policy.safetensors"
MODEL_CARD = PRETRAINED_DIR / "MODEL_CARD.md"
