"""Fingerprints of behaviour that a refactor must keep bit-identical (issue 32).

Runs ``mrtanav eval`` for four policies on three scenarios (seed 0, 0.5 simulated h)
and one short training, and prints one JSON object: the SHA-256 of every
``episodes.csv`` and of the trained checkpoint's tensors. Run it before and after a
change and compare the two files::

    python tools/bit_identity.py --out /tmp/before.json
    python tools/bit_identity.py --out /tmp/after.json
    diff /tmp/before.json /tmp/after.json
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

POLICIES = ("pretrained", "long-hungarian", "hungarian-orca", "any-n-v1", "any-n")
SCENARIOS = ("paper-test", "scale-8", "clutter-4")
REPO = Path(__file__).resolve().parents[1]


def _sha(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def _mrtanav(*args: str) -> subprocess.CompletedProcess:
    env = dict(os.environ, OMP_NUM_THREADS="1", MKL_NUM_THREADS="1", MRTANAV_THREADS="1")
    command = [str(Path(sys.executable).parent / "mrtanav"), *args, "--quiet"]
    return subprocess.run(command, env=env, capture_output=True, text=True)


def _tensors_sha(path: Path) -> str:
    """Hash of the tensors in a safetensors file (names, dtypes, shapes, bytes), not its metadata."""
    from safetensors.torch import load_file

    digest = hashlib.sha256()
    for name, tensor in sorted(load_file(str(path)).items()):
        digest.update(f"{name}:{tensor.dtype}:{tuple(tensor.shape)}".encode())
        digest.update(tensor.contiguous().numpy().tobytes())
    return digest.hexdigest()


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, required=True, help="JSON file to write")
    parser.add_argument("--sim-hours", type=float, default=0.5)
    parser.add_argument("--train-steps", type=int, default=4096)
    parser.add_argument("--only", nargs="*", default=[], help="keys containing any of these (e.g. orca scale-8 train)")
    args = parser.parse_args(argv)
    fingerprints: dict[str, str] = {}
    with tempfile.TemporaryDirectory() as tmp:
        for policy in POLICIES:
            for scenario in SCENARIOS:
                out = Path(tmp) / f"{policy}-{scenario}"
                key = f"eval/{policy}/{scenario}"
                if args.only and not any(part in key for part in args.only):
                    continue
                done = _mrtanav("eval", "--policy", policy, "--scenario", scenario, "--seed", "0",
                                "--sim-hours", str(args.sim_hours), "--envs", "8", "--out", str(out))
                if done.returncode == 0:
                    fingerprints[key] = _sha(out / "episodes.csv")
                else:  # a refusal is behaviour too (the 2-robot policy on an 8-robot scenario)
                    message = done.stderr.strip().splitlines()[-1].replace(str(REPO), "<repo>")
                    fingerprints[key] = f"exit {done.returncode}: {message}"
                print(f"{key} {fingerprints[key][:60]}", file=sys.stderr)
        run = Path(tmp) / "train"
        if args.only and not any(part in "train/paper" for part in args.only):
            args.out.write_text(json.dumps(fingerprints, indent=1, sort_keys=True) + "\n")
            return 0
        _mrtanav("train", "paper", "--out", str(run), "--steps", str(args.train_steps), "--seed", "0",
                 "--set", "env.num_envs=4").check_returncode()
        for name in sorted(p.name for p in run.glob("*.safetensors")):
            fingerprints[f"train/paper/{name}"] = _tensors_sha(run / name)
    args.out.write_text(json.dumps(fingerprints, indent=1, sort_keys=True) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
