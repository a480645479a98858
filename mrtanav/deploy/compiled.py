"""``mrtanav export --format pt2``: a learned policy's actor compiled ahead of time (AOTInductor).

One decision of a small network at batch 1 is bound by the fixed cost of each tensor operation
(a few microseconds each on a 2-core CPU), not by its FLOPs: eager PyTorch cannot go below the
number of operations times that cost (``benchmarks/fast_latency.py``). ``torch.export`` traces the
actor for one observation shape, TorchInductor compiles the traced graph to C++ with the weights
inside (elementwise operations fused into loops, the products called directly), and the package
``FILE.pt2`` runs it from Python (:class:`CompiledActor`) or from PyTorch's C++ runtime without
Python, as a robot's controller would.

* **One shape per package**: the batch (robots decided per call), N - 1 and G are those of the
  export's scenario and ``batch``; :class:`CompiledActor` refuses other shapes with a one-line
  error naming the expected ones (export another package for another team size).
* **The same outputs as the ONNX graph** (:mod:`mrtanav.deploy.export`): ``actions`` (M, 2) int64
  and ``logits`` (M, 2, K) for MRTA policies; the fast any-N network is compiled from its actor-only
  arithmetic (:mod:`mrtanav.policies.fast_actor`) with theta's weights as constants.
* **Parity**: the package is run on ``check`` recorded observations ``batch`` at a time against
  the eager PyTorch actor; the record ``FILE.pt2.json`` holds the max abs logit difference, the
  magnitude and whether the actions are identical (compiled arithmetic may round differently in the
  last bits: fused sums).
* **Needs a C++ compiler** when exporting (the running of a package does not); without one the
  export stops with a one-line error.
* **Trust**: a ``.pt2`` package holds a compiled shared library, that is, native code that runs
  when it is loaded; load only packages you built yourself, as you would any program. mrtanav's
  other formats (safetensors, ONNX) hold data only.
"""

from __future__ import annotations

import json
import warnings
from pathlib import Path

import numpy as np
import torch
from torch import nn

from mrtanav.deploy.export import MAX_CHECK, check_target, graph_of, record_observations
from mrtanav.env.config import ScenarioConfig, load_scenario
from mrtanav.policies.base import Policy
from mrtanav.policies.fast_actor import FastActor, lean_logits, view_sizes
from mrtanav.policies.fast_policy import FastPolicy
from mrtanav.policies.registry import make_policy
from mrtanav.utils.files import atomic_path, write_json

MAX_BATCH = 4096  # robots decided per call of one package


class _FastFrozen(nn.Module):
    """The fast any-N network's actor-only arithmetic with theta's weights as buffers."""

    def __init__(self, actor: FastActor):
        super().__init__()
        n = actor.net
        self.sizes = view_sizes(n)
        w = actor.weights()
        self.keys = list(w)
        for k, v in w.items():
            self.register_buffer(k, v.detach().clone())

    def forward(self, o_e: torch.Tensor, o_o: torch.Tensor, o_l: torch.Tensor, o_aux: torch.Tensor):  # noqa: ANN201
        w = {k: getattr(self, k) for k in self.keys}
        logits = lean_logits(w, {"o_e": o_e, "o_o": o_o, "o_l": o_l, "o_aux": o_aux}, *self.sizes)
        return logits.argmax(-1), logits


def actor_module(policy: Policy) -> tuple[nn.Module, list[str], list[str]]:
    """The eager module a package is compiled from, its input and output names (ValueError for a
    policy without a network)."""
    module, names, outs, _ = graph_of(policy)
    if isinstance(policy, FastPolicy):
        module = _FastFrozen(policy.actor).eval()
    return module, names, outs


def compile_package(policy_spec: str, scenario: str | ScenarioConfig, out: str | Path, batch: int = 1,
                    check: int = 256, seed: int = 0) -> dict:
    """Compile ``policy_spec``'s actor (sized for ``scenario``, ``batch`` robots per call) into
    ``out`` (.pt2) and check it on ``check`` recorded observations; returns the record written to
    ``out.json``."""
    out = check_target(out, ".pt2", {"--check": (check, 0, MAX_CHECK), "--batch": (batch, 1, MAX_BATCH)})
    scen = scenario if isinstance(scenario, ScenarioConfig) else load_scenario(scenario)
    policy, about = make_policy(policy_spec, scen, seed=seed)
    module, names, outs = actor_module(policy)
    for p in module.parameters():
        p.requires_grad_(False)
    obs = record_observations(policy, scen, max(check, batch), seed=seed)
    example = tuple(obs[k][:batch].contiguous() for k in names)
    with atomic_path(out, suffix=".pt2") as tmp, warnings.catch_warnings(), torch.inference_mode():
        warnings.simplefilter("ignore")
        try:
            program = torch.export.export(module, example)
            torch._inductor.aoti_compile_and_package(program, package_path=str(tmp))
        except Exception as exc:  # noqa: BLE001 - no compiler, an unsupported operation: one line
            first = (str(exc).strip().splitlines() or [type(exc).__name__])[0]
            raise RuntimeError(f"compiling {policy_spec!r} with AOTInductor failed (it needs a C++ compiler, "
                               f"e.g. g++): {first[:300]}") from None
    inputs = {k: list(v.shape) for k, v in zip(names, example)}
    record = {"policy": policy_spec, "description": about, "scenario": scen.name, "format": "pt2",
              "torch": torch.__version__, "inputs": inputs, "outputs": outs,
              "parity": parity(CompiledActor(out, inputs), module, names, obs, batch) if check else None}
    write_json(Path(str(out) + ".json"), record)
    return record


def parity(actor: CompiledActor, module: nn.Module, names: list[str], obs: dict[str, torch.Tensor], batch: int
           ) -> dict:
    """The package against the eager module on ``obs``, ``batch`` observations per call (the last
    partial batch is left out: a package has one shape)."""
    m = int(obs[names[0]].shape[0]) // batch * batch
    diff, identical, magnitude = 0.0, True, 0.0
    with torch.inference_mode():
        for i in range(0, m, batch):
            x = {k: obs[k][i:i + batch].contiguous() for k in names}
            got = actor(x)
            want = module(*(x[k] for k in names))
            diff = max(diff, float((got[1] - want[1]).abs().max()))
            magnitude = max(magnitude, float(want[1].abs().max()))
            identical &= bool(torch.equal(got[0], want[0]))
    return {"observations": m, "batch": batch, "max_abs_diff": diff, "magnitude": magnitude,
            "actions_identical": identical}


class CompiledActor:
    """A ``.pt2`` package of :func:`compile_package`: ``actor(obs)`` -> its outputs (tensors) for a
    dict of flat observations of the package's shapes (``inputs``, or read from ``FILE.pt2.json``)."""

    def __init__(self, path: str | Path, inputs: dict[str, list[int]] | None = None):
        path = Path(path)
        if not path.is_file():
            raise ValueError(f"{path}: no such package")
        self.record: dict | None = None
        if inputs is None:
            rec = Path(str(path) + ".json")
            try:
                self.record = json.loads(rec.read_text())
                inputs = self.record["inputs"]
                self.inputs = {str(k): tuple(int(s) for s in v) for k, v in inputs.items()}
            except (OSError, ValueError, KeyError, TypeError, AttributeError) as exc:
                raise ValueError(f"{rec}: not a package record of mrtanav export --format pt2 ({exc})") from None
        else:
            self.inputs = {k: tuple(v) for k, v in inputs.items()}
        self._model = torch._inductor.aoti_load_package(str(path))

    def __call__(self, obs: dict[str, torch.Tensor | np.ndarray]) -> tuple[torch.Tensor, ...]:
        args = []
        for k, shape in self.inputs.items():
            if k not in obs:
                raise ValueError(f"observation has no {k!r} (the package reads {', '.join(self.inputs)})")
            x = torch.as_tensor(obs[k], dtype=torch.float32)
            if tuple(x.shape) != shape:
                raise ValueError(f"{k} has shape {tuple(x.shape)}; this package was compiled for {shape} "
                                 "(export one for this team size and batch)")
            args.append(x.contiguous())
        return tuple(self._model(*args))


def main_record(record: dict) -> str:
    p = record["parity"]
    shapes = ", ".join(f"{k} {tuple(v)}" for k, v in record["inputs"].items())
    check = "" if p is None else (f"; parity on {p['observations']} recorded observations ({p['batch']} per call): "
                                  f"max |package - eager torch| = {p['max_abs_diff']:.2e} (logits up to "
                                  f"{p['magnitude']:.3g}), actions identical: {p['actions_identical']}")
    return f"compiled {record['policy']} ({shapes} -> {', '.join(record['outputs'])}){check}"
