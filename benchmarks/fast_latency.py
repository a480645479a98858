"""One decision of the fast any-N network (issue 35) at batch 1 on one thread (prints JSON).

    python benchmarks/fast_latency.py [--rounds 7] [--out FILE]

A robot's raw observation (N = 2, paper arena: o_l 5 x 360, o_e, o_o, o_aux) to its two argmax
classes: ``FastPolicy.act`` in PyTorch (inference mode; lidar min-pooled into sectors inside the
decision), and the same actor exported to ONNX and run by ONNX Runtime (one intra-op thread),
interleaved round by round with the paper network's actor-only ``pretrained`` decision; medians.
"""

from __future__ import annotations

import argparse
import io
import json
import statistics
import time
import warnings
from pathlib import Path

import torch

from mrtanav import make_vec_env
from mrtanav.policies.fast_policy import FastPolicy
from mrtanav.policies.io import load_policy
from mrtanav.utils.files import write_json
from mrtanav.utils.perf import cpu_name

ROOT = Path(__file__).resolve().parent.parent
KEYS = ("o_l", "o_e", "o_o", "o_aux")


class Actor(torch.nn.Module):
    """The exported graph: flat raw observation tensors -> argmax classes (1, 2)."""

    def __init__(self, policy: FastPolicy):
        super().__init__()
        self.net = policy.net

    def forward(self, o_l: torch.Tensor, o_e: torch.Tensor, o_o: torch.Tensor, o_aux: torch.Tensor) -> torch.Tensor:
        return self.net.actor_logits({"o_l": o_l, "o_e": o_e, "o_o": o_o, "o_aux": o_aux}).argmax(-1)


def per_call_us(fn, n: int = 300) -> float:  # noqa: ANN001
    for _ in range(20):
        fn()
    t0 = time.perf_counter()
    for _ in range(n):
        fn()
    return (time.perf_counter() - t0) / n * 1e6


def onnx_session(policy: FastPolicy, flat: dict[str, torch.Tensor]):  # noqa: ANN201
    import onnxruntime as ort

    buf = io.BytesIO()
    warnings.filterwarnings("ignore")  # the legacy exporter's deprecation and tracer notes
    torch.onnx.export(Actor(policy), tuple(flat[k] for k in KEYS), buf, input_names=list(KEYS),
                      output_names=["actions"], dynamo=False)
    opts = ort.SessionOptions()
    opts.intra_op_num_threads = opts.inter_op_num_threads = 1
    sess = ort.InferenceSession(buf.getvalue(), opts, providers=["CPUExecutionProvider"])
    feed = {k: flat[k].numpy() for k in KEYS}
    want = Actor(policy)(*(flat[k] for k in KEYS)).numpy()
    assert (sess.run(None, feed)[0] == want).all(), "ONNX Runtime disagrees with PyTorch"
    return sess, feed


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--rounds", type=int, default=7)
    p.add_argument("--out")
    args = p.parse_args()
    torch.set_num_threads(1)
    env = make_vec_env("paper", num_envs=1, device="cpu", seed=0)
    obs, _ = env.reset()
    one = {k: v[:, :1].contiguous() for k, v in obs.items()}  # (1, 1, ...): one robot
    flat = {k: v[0] for k, v in one.items()}
    fast = FastPolicy.build_fast(5, 360, 17, seed=0)
    paper = load_policy(ROOT / "mrtanav" / "pretrained" / "policy.safetensors")
    sess, feed = onnx_session(fast, flat)
    rows: dict[str, list[float]] = {"fast_pytorch": [], "fast_onnxruntime": [], "pretrained_pytorch": []}
    for _ in range(args.rounds):
        rows["fast_pytorch"].append(per_call_us(lambda: fast.act(one)))
        rows["fast_onnxruntime"].append(per_call_us(lambda: sess.run(None, feed)))
        rows["pretrained_pytorch"].append(per_call_us(lambda: paper.act(one)))
    med = {k: round(statistics.median(v), 1) for k, v in rows.items()}
    report = {"benchmark": "fast_latency", "torch": torch.__version__, "cpu": cpu_name(), "threads": 1, "batch": 1,
              "rounds": args.rounds, "median_us": med,
              "rounds_us": {k: [round(x, 1) for x in v] for k, v in rows.items()},
              "flops_actor_forward": fast.net.flops_per_sample(backward=False) // 2,
              "targets_us": {"pytorch": 60, "onnxruntime": 30},
              "meets_targets": {"pytorch": med["fast_pytorch"] <= 60, "onnxruntime": med["fast_onnxruntime"] <= 30}}
    print(json.dumps(report, indent=2))
    if args.out:
        write_json(args.out, report)


if __name__ == "__main__":
    main()
