"""One decision of the fast any-N network (issue 35) at batch 1 on one thread (prints JSON).

    python benchmarks/fast_latency.py [--rounds 7] [--out FILE]      # make bench-fast: --rounds 21

A robot's raw observation (N = 2, paper arena: o_l 5 x 360, o_e, o_o, o_aux) to its two argmax
classes, interleaved round by round, medians:

* ``fast_pytorch``: ``FastPolicy.act`` in eager PyTorch (inference mode; the actor-only path of
  ``mrtanav/policies/fast_actor.py``, lidar min-pooled into sectors inside the decision);
* ``fast_pytorch_compiled``: the same actor compiled ahead of time (``mrtanav export --format pt2``,
  AOTInductor; ``mrtanav/deploy/compiled.py``), called from Python;
* ``fast_onnxruntime``: the graph ``mrtanav export`` writes (dynamic batch axis; the layout of
  ``mrtanav/deploy/fast_graph.py``), run by ONNX Runtime (one intra-op thread) with ``session.run``
  on numpy inputs, and ``fast_onnxruntime_iobinding`` with the inputs and the outputs bound once
  (``run_with_iobinding``: what a control loop that reuses its buffers does);
* ``fast_onnxruntime_lean_layout_iobinding``: the same, for a graph traced from the PyTorch actor's
  layout (``lean_logits``): what the layout gains; ``graph_nodes`` counts each graph's nodes after
  ONNX Runtime's optimisations;
* ``pretrained_pytorch``: the paper network's actor-only ``pretrained`` decision.
"""

from __future__ import annotations

import argparse
import io
import json
import statistics
import tempfile
import time
import warnings
from pathlib import Path

import numpy as np
import torch

from mrtanav import make_vec_env
from mrtanav.deploy.compiled import CompiledActor, compile_package
from mrtanav.deploy.export import OPSET, graph_of
from mrtanav.policies.fast_policy import FastPolicy
from mrtanav.policies.io import load_policy, save_policy
from mrtanav.utils.files import write_json
from mrtanav.utils.perf import cpu_name

ROOT = Path(__file__).resolve().parent.parent
TARGETS = {"pytorch": 60, "onnxruntime": 30}


def per_call_us(fn, n: int = 2000) -> float:  # noqa: ANN001
    for _ in range(100):
        fn()
    t0 = time.perf_counter()
    for _ in range(n):
        fn()
    return (time.perf_counter() - t0) / n * 1e6


class _LeanLayout(torch.nn.Module):
    """The PyTorch actor's layout (``lean_logits``) as a graph module: the reference layout."""

    def __init__(self, policy: FastPolicy):
        super().__init__()
        self.policy = policy

    def forward(self, o_e, o_o, o_l, o_aux):  # noqa: ANN001, ANN201
        logits = self.policy.actor.logits({"o_e": o_e, "o_o": o_o, "o_l": o_l, "o_aux": o_aux})
        return logits.argmax(-1), logits


def onnx_runners(policy: FastPolicy, flat: dict[str, torch.Tensor], module: torch.nn.Module | None = None):  # noqa: ANN201
    """(session.run, run_with_iobinding) closures of the exported graph (or of ``module`` exported
    the same way), checked against PyTorch, and the graph's node count after ONNX Runtime's
    optimisations."""
    import onnx
    import onnxruntime as ort

    exported, names, outs, axes = graph_of(policy)
    module = exported if module is None else module
    buf = io.BytesIO()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the legacy exporter's deprecation and tracer notes
        torch.onnx.export(module, tuple(flat[k] for k in names), buf, input_names=names, output_names=outs,
                          dynamic_axes=axes, opset_version=OPSET, dynamo=False)
    opts = ort.SessionOptions()
    opts.intra_op_num_threads = opts.inter_op_num_threads = 1
    with tempfile.TemporaryDirectory() as tmp:
        opts.optimized_model_filepath = str(Path(tmp) / "optimized.onnx")
        ort.InferenceSession(buf.getvalue(), opts, providers=["CPUExecutionProvider"])
        nodes = len(onnx.load(opts.optimized_model_filepath).graph.node)
    opts = ort.SessionOptions()
    opts.intra_op_num_threads = opts.inter_op_num_threads = 1
    sess = ort.InferenceSession(buf.getvalue(), opts, providers=["CPUExecutionProvider"])
    feed = {k: flat[k].numpy() for k in names}
    with torch.inference_mode():
        want = module(*(flat[k] for k in names))[0].numpy()
    assert (sess.run(["actions"], feed)[0] == want).all(), "ONNX Runtime disagrees with PyTorch"
    bind = sess.io_binding()
    values = {k: ort.OrtValue.ortvalue_from_numpy(v) for k, v in feed.items()}  # kept alive with the binding
    for k, v in values.items():
        bind.bind_ortvalue_input(k, v)
    for name, shape, dtype in (("actions", want.shape, np.int64), ("logits", (1, 2, policy.K), np.float32)):
        bind.bind_ortvalue_output(name, ort.OrtValue.ortvalue_from_shape_and_type(list(shape), dtype))
    sess.run_with_iobinding(bind)
    assert (bind.get_outputs()[0].numpy() == want).all(), "ONNX Runtime (bound) disagrees with PyTorch"
    return (lambda: sess.run(["actions"], feed)), (lambda: sess.run_with_iobinding(bind)), values, nodes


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
    run, bound, _keep, nodes = onnx_runners(fast, flat)
    _, lean_bound, _keep_lean, lean_nodes = onnx_runners(fast, flat, _LeanLayout(fast).eval())
    with tempfile.TemporaryDirectory() as tmp:
        save_policy(Path(tmp) / "fast.safetensors", fast.net)
        t0 = time.perf_counter()
        compile_package(str(Path(tmp) / "fast.safetensors"), "paper-test", Path(tmp) / "fast.pt2", check=64)
        compile_s = time.perf_counter() - t0
        compiled = CompiledActor(Path(tmp) / "fast.pt2")
    with torch.inference_mode():
        assert torch.equal(compiled(flat)[0], fast.act(one).actions[0]), "the package disagrees with PyTorch"
    calls = {"fast_pytorch": lambda: fast.act(one), "fast_pytorch_compiled": lambda: compiled(flat),
             "fast_onnxruntime": run, "fast_onnxruntime_iobinding": bound,
             "fast_onnxruntime_lean_layout_iobinding": lean_bound,
             "pretrained_pytorch": lambda: paper.act(one)}
    rows: dict[str, list[float]] = {k: [] for k in calls}
    for _ in range(args.rounds):
        for k, fn in calls.items():
            if k == "fast_pytorch_compiled":
                with torch.inference_mode():
                    rows[k].append(per_call_us(fn))
            else:
                rows[k].append(per_call_us(fn))
    med = {k: round(statistics.median(v), 1) for k, v in rows.items()}
    report = {"benchmark": "fast_latency", "torch": torch.__version__, "cpu": cpu_name(), "threads": 1, "batch": 1,
              "rounds": args.rounds, "median_us": med,
              "rounds_us": {k: [round(x, 1) for x in v] for k, v in rows.items()},
              "compile_s": round(compile_s, 1),
              "graph_nodes": {"fast_onnxruntime": nodes, "fast_onnxruntime_lean_layout": lean_nodes},
              "flops_actor_forward": fast.net.flops_per_sample(backward=False) // 2,
              "targets_us": TARGETS,
              "meets_targets": {"pytorch": med["fast_pytorch"] <= TARGETS["pytorch"],
                                "pytorch_compiled": med["fast_pytorch_compiled"] <= TARGETS["pytorch"],
                                "onnxruntime": med["fast_onnxruntime"] <= TARGETS["onnxruntime"],
                                "onnxruntime_iobinding": med["fast_onnxruntime_iobinding"] <= TARGETS["onnxruntime"]}}
    print(json.dumps(report, indent=2))
    if args.out:
        write_json(args.out, report)


if __name__ == "__main__":
    main()
