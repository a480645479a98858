"""One decision of a learned policy: batch 1 and per robot at batch 64 (prints JSON).

    python benchmarks/decision_latency.py [--policies pretrained long] [--repeats 7] [--out FILE]

What an evaluation or a robot pays per ``policy.act(obs, deterministic=True)``: the greedy
actor-only path (:mod:`mrtanav.policies.inference`) against the training forward that acting
used before (both trunks, value included), timed interleaved in one process. Batch 1 runs on one
thread (a robot's on-board decision); batch 64 on ``--threads`` (an evaluation step of 32 envs x
2 robots). Each figure is the median over ``repeats`` rounds of the median of ``calls`` calls.
Observations are recorded from a short ``paper-test`` run, so that the inputs are realistic.
``actor_layouts`` compares, for ``pretrained``, the actor computed with oneDNN convolutions (what
``PaperActor`` uses) and in the training forward's matmul layout (im2col + paired products).
With ``onnxruntime`` installed (``[deploy]``), the graph ``mrtanav export`` writes is timed too, at
batch 1 on one ONNX Runtime thread, interleaved with the PyTorch actor on the same observation.
"""

from __future__ import annotations

import argparse
import json
import statistics
import time
from collections.abc import Callable

import torch

from mrtanav.env.config import load_scenario
from mrtanav.eval.protocol import make_eval_env
from mrtanav.policies.base import flatten_obs
from mrtanav.policies.inference import PaperActor, actor_head, set_fast_inference
from mrtanav.policies.registry import make_policy
from mrtanav.utils.files import write_json
from mrtanav.utils.perf import cpu_name, tune_malloc

TARGET_B1_US = 100.0


class MatmulLayoutActor:
    """pi_theta alone in the training forward's layout (conv 1 by im2col, conv 2 as a paired matrix
    product, position-major laser features), for the layout comparison against ``PaperActor``."""

    def __init__(self, net):
        n, q, ch = net, net.q, 32
        d = lambda t: t.detach()  # noqa: E731
        self.n, self.q = n, q
        self.w1 = d(n.conv1_weight[0]).view(5, q, ch).transpose(0, 1).reshape(q * 5, ch).contiguous()
        w2 = d(n.conv2_weight[0])
        self.p2 = torch.cat([w2[:2 * ch], torch.cat([w2[2 * ch:], torch.zeros(ch, ch)])], 1).contiguous()
        self.b = {k: d(getattr(n, f"{k}_bias")[0, 0]) for k in ("conv1", "conv2", "laser_fc")}
        self.wl = d(n.laser_fc_weight[0]).contiguous()
        self.head = {"wo": d(n.other_fc_weight[0]).contiguous(), "bo": d(n.other_fc_bias[0, 0]),
                     "wt": d(n.trunk_fc_weight[0]).contiguous(), "bt": d(n.trunk_fc_bias[0, 0]),
                     "wh": d(n.policy_head_weight), "bh": d(n.policy_head_bias)}

    @torch.inference_mode()
    def __call__(self, obs: dict[str, torch.Tensor]) -> torch.Tensor:
        n, q, b = self.n, self.q, self.b
        m, l1, l2 = obs["o_l"].shape[0], n.L1, n.L2
        win = obs["o_l"].unfold(2, 5, 2).transpose(1, 2).reshape(m * l1, q * 5)
        h1 = torch.addmm(b["conv1"], win, self.w1).relu_().view(m, l1, 32)
        if l1 % 2:
            h1 = torch.nn.functional.pad(h1, (0, 0, 0, 1))
        z = torch.mm(h1.reshape(-1, 64), self.p2).view(m, -1, 64)
        h2 = (z[:, :l2, :32] + z[:, 1:l2 + 1, 32:]).add_(b["conv2"]).relu_()
        return actor_head(n, self.head, obs, torch.addmm(b["laser_fc"], h2.reshape(m, -1), self.wl).relu_())


def layouts(batch: int, threads: int, repeats: int, calls: int) -> dict:
    """The actor's logits through oneDNN convolutions (kept) and through the matmul layout."""
    torch.set_num_threads(threads)
    policy, _ = make_policy("pretrained", load_scenario("paper-test"))
    flat = flatten_obs(recorded_obs(policy, batch))
    kinds = {"conv1d_onednn": PaperActor(policy.net), "matmul_layout": MatmulLayoutActor(policy.net)}
    with torch.no_grad():
        ref = policy.net(flat)[0]
    for f in kinds.values():  # both compute the training forward's logits
        torch.testing.assert_close(f(flat), ref, atol=5e-5, rtol=1e-5)
    runs: dict[str, list[float]] = {k: [] for k in kinds}
    for _ in range(repeats):
        for k, f in kinds.items():
            runs[k].append(time_call(lambda f=f: f(flat), calls) * 1e6 / flat["o_l"].shape[0])
    return {"batch": flat["o_l"].shape[0], "threads": threads,
            "us_per_robot": {k: round(statistics.median(v), 1) for k, v in runs.items()}}


def recorded_obs(policy, batch: int, seed: int = 0) -> dict[str, torch.Tensor]:
    """``batch`` robot observations (B = ceil(batch / N) envs) after 20 steps of the policy."""
    scenario = load_scenario("paper-test")
    envs = -(-batch // scenario.n_robots)
    env = make_eval_env(policy, scenario, envs, "cpu", seed)
    obs, _ = env.reset(seed=seed)
    for _ in range(20):
        obs = env.step(policy.act(obs).to_env())[0]
    if batch == 1:  # one robot's own observation (contiguous, as a deployed robot builds it)
        return {k: v[:1, :1].contiguous() for k, v in obs.items()}
    return obs


def time_call(fn: Callable[[], object], calls: int) -> float:
    """Median seconds of ``calls`` calls of ``fn``."""
    ts = []
    for _ in range(calls):
        t0 = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t0)
    return statistics.median(ts)


def measure(spec: str, batch: int, threads: int, repeats: int, calls: int) -> dict:
    torch.set_num_threads(threads)
    policy, _ = make_policy(spec, load_scenario("paper-test"))
    obs = recorded_obs(policy, batch)
    robots = next(iter(obs.values())).shape[:2].numel()
    runs: dict[str, list[float]] = {"actor_only": [], "training_forward": []}
    for _ in range(repeats):  # interleaved: both paths see the same machine state
        for name, fast in (("actor_only", True), ("training_forward", False)):
            set_fast_inference(fast)
            for _ in range(5):
                policy.act(obs)
            runs[name].append(time_call(lambda: policy.act(obs), calls) * 1e6 / robots)
    set_fast_inference(True)
    med = {k: round(statistics.median(v), 1) for k, v in runs.items()}
    return {"policy": spec, "batch": robots, "threads": threads, "us_per_robot": med,
            "runs_us_per_robot": {k: [round(x, 1) for x in v] for k, v in runs.items()},
            "speedup": round(med["training_forward"] / med["actor_only"], 2)}


def onnx_runtime(spec: str, repeats: int, calls: int) -> dict | None:
    """Batch 1 on one thread: ONNX Runtime on the exported graph against the PyTorch actor (us)."""
    try:
        import onnxruntime as ort
    except ImportError:
        return None
    import tempfile
    from pathlib import Path

    from mrtanav.deploy.export import export, graph_of

    torch.set_num_threads(1)
    policy, _ = make_policy(spec, load_scenario("paper-test"))
    obs = recorded_obs(policy, 1)
    module, names, _, _ = graph_of(policy)
    flat = flatten_obs(obs)
    with tempfile.TemporaryDirectory() as td:
        path = Path(td) / "p.onnx"
        export(spec, "paper-test", path, check=0)
        opts = ort.SessionOptions()
        opts.intra_op_num_threads = opts.inter_op_num_threads = 1
        sess = ort.InferenceSession(str(path), opts, providers=["CPUExecutionProvider"])
        feed = {k: flat[k].numpy() for k in names}
        runs: dict[str, list[float]] = {"onnxruntime": [], "torch_actor": []}
        for _ in range(repeats):
            for name, fn in (("onnxruntime", lambda: sess.run(["actions"], feed)),
                             ("torch_actor", lambda: policy.act(obs))):
                for _ in range(5):
                    fn()
                runs[name].append(time_call(fn, calls) * 1e6)
    med = {k: round(statistics.median(v), 1) for k, v in runs.items()}
    return {"policy": spec, "batch": 1, "threads": 1, "us": med, "runs_us": {k: [round(x, 1) for x in v]
                                                                             for k, v in runs.items()}}


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--policies", nargs="+", default=["pretrained", "long"])
    p.add_argument("--repeats", type=int, default=7)
    p.add_argument("--calls", type=int, default=200)
    p.add_argument("--threads", type=int, default=2, help="threads for batch 64 (batch 1 uses one)")
    p.add_argument("--out", help="also write the JSON here")
    args = p.parse_args()
    tune_malloc()
    results = []
    for spec in args.policies:
        results.append(measure(spec, 1, 1, args.repeats, args.calls))
        results.append(measure(spec, 64, args.threads, args.repeats, max(20, args.calls // 8)))
    layout = [layouts(1, 1, args.repeats, args.calls),
              layouts(64, args.threads, args.repeats, max(20, args.calls // 8))]
    b1 = next(r for r in results if r["policy"] == "pretrained" and r["batch"] == 1) \
        if "pretrained" in args.policies else None
    ort_runs = [r for r in (onnx_runtime(spec, args.repeats, args.calls) for spec in args.policies) if r] or None
    report = {"benchmark": "decision_latency", "torch": torch.__version__, "cpu": cpu_name(), "repeats": args.repeats,
              "results": results, "actor_layouts": layout, "onnxruntime": ort_runs,
              **({} if ort_runs else {"onnxruntime_note": "onnxruntime not installed (pip install 'mrtanav[deploy]')"}),
              "target_b1_us": TARGET_B1_US,
              "meets_target": None if b1 is None else b1["us_per_robot"]["actor_only"] <= TARGET_B1_US,
              "meets_target_onnxruntime": None if not ort_runs else all(r["us"]["onnxruntime"] <= TARGET_B1_US
                                                                         for r in ort_runs)}
    print(json.dumps(report, indent=1))
    if args.out:
        write_json(args.out, report)


if __name__ == "__main__":
    main()
