"""The shipped policies: the MRTA policy (``--policy pretrained``), the any-N policy distilled from
the privileged planner (``--policy any-n``), the first any-N policy, trained by PPO alone
(``--policy any-n-v1``, shipped as ``any-n`` until 2026-12-22), the latter fine-tuned for the complex
worlds (``--policy any-n-worlds``) and the Long et al. baseline (``--policy long``, also inside
``fan``): weights, training configs and model cards."""

from pathlib import Path

PRETRAINED_DIR = Path(__file__).resolve().parent
POLICY_FILE = PRETRAINED_DIR / "policy.safetensors"
MODEL_CARD = PRETRAINED_DIR / "MODEL_CARD.md"
LONG_DIR = PRETRAINED_DIR / "long"
LONG_POLICY_FILE = LONG_DIR / "policy.safetensors"
LONG_MODEL_CARD = LONG_DIR / "MODEL_CARD.md"
ANY_N_DIR = PRETRAINED_DIR / "any-n"
ANY_N_POLICY_FILE = ANY_N_DIR / "policy.safetensors"
ANY_N_MODEL_CARD = ANY_N_DIR / "MODEL_CARD.md"
ANY_N_V1_DIR = PRETRAINED_DIR / "any-n-v1"
ANY_N_V1_POLICY_FILE = ANY_N_V1_DIR / "policy.safetensors"
ANY_N_V1_MODEL_CARD = ANY_N_V1_DIR / "MODEL_CARD.md"
ANY_N_WORLDS_DIR = PRETRAINED_DIR / "any-n-worlds"
ANY_N_WORLDS_POLICY_FILE = ANY_N_WORLDS_DIR / "policy.safetensors"
