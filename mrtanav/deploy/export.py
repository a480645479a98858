"""``mrtanav export``: a learned policy's actor as an ONNX graph (``pip install mrtanav[deploy]``).

The graph takes flat per-robot observations (a leading batch axis M, dynamic: one robot or many)
and returns the action and what it came from:

* MRTA policies (the paper's network, ``any-n``, ``any-n-v1``): inputs ``o_e`` (M, q, 2, G), ``o_o``
  (M, N-1, q, 2, G), ``o_l`` (M, q, beams), ``o_aux`` (M, 3); outputs ``actions`` (M, 2) int64
  (argmax of each head, Eq. 3-4) and ``logits`` (M, 2, K). For the set network (``any-n-v1``) the
  robot and goal axes (N-1 and G) are dynamic too: one file serves every team size; the fast network
  (``any-n``) is exported for the scenario's N;
* Long et al.: inputs ``o_z`` (M, frames, beams), ``o_g`` (M, 2), ``o_v`` (M, 2); outputs
  ``actions`` (M, 2), the mean clipped to the action box as the simulator applies it, and ``means``.

Parity (:func:`parity`): the exported graph is run with ONNX Runtime on observations recorded from
evaluation episodes and compared with PyTorch (max abs difference of logits / means, identical
argmax), one decision at a time as a robot runs it, and batched. The export writes ``FILE.onnx``
atomically and ``FILE.onnx.json``: the policy, its inputs, and the parity figures.
"""

from __future__ import annotations

import copy
import warnings
from pathlib import Path

import numpy as np
import torch
from torch import nn

from mrtanav.deploy.fast_graph import FastGraphActor
from mrtanav.env.config import ScenarioConfig, load_scenario
from mrtanav.env.vec_env import make_env
from mrtanav.policies.base import Policy, flatten_obs
from mrtanav.policies.fast_policy import FastPolicy
from mrtanav.policies.long import LOW, LongPolicy
from mrtanav.policies.registry import make_policy
from mrtanav.policies.set_network import SetActorCritic
from mrtanav.utils.files import atomic_path, write_json

OPSET = 17
# float32 epsilons times the magnitude of the outputs: the bound the parity figures are held to (docs/testing.md)
PARITY_ULPS = 64
# the most observations a parity check records (each is run one at a time: 100,000 take minutes; more would hang)
MAX_CHECK = 100_000


class _MRTAActor(nn.Module):
    def __init__(self, policy: Policy):
        super().__init__()
        self.net = policy.net
        self.logits = policy.net.actor_logits if isinstance(policy.net, SetActorCritic) else policy.actor

    def forward(self, o_e: torch.Tensor, o_o: torch.Tensor, o_l: torch.Tensor, o_aux: torch.Tensor):  # noqa: ANN201
        logits = self.logits({"o_e": o_e, "o_o": o_o, "o_l": o_l, "o_aux": o_aux})
        return logits.argmax(-1), logits


class _LongActor(nn.Module):
    def __init__(self, policy: LongPolicy):
        super().__init__()
        self.net = policy.net
        self.register_buffer("low", torch.tensor(LOW))

    def forward(self, o_z: torch.Tensor, o_g: torch.Tensor, o_v: torch.Tensor):  # noqa: ANN201
        mean = self.net.mean_action({"o_z": o_z, "o_g": o_g, "o_v": o_v})
        return torch.minimum(torch.maximum(mean, self.low), torch.ones_like(self.low)), mean


def graph_of(policy: Policy) -> tuple[nn.Module, list[str], list[str], dict[str, dict[int, str]]]:
    """The module to export, its input and output names and dynamic axes; ValueError for a policy
    without a network (scripted, classical)."""
    net = getattr(policy, "net", None)
    if net is None or not isinstance(net, nn.Module):
        raise ValueError(f"--policy {policy.name!r} has no network to export (only learned policies can be)")
    if isinstance(policy, LongPolicy):
        names, outs = ["o_z", "o_g", "o_v"], ["actions", "means"]
        module: nn.Module = _LongActor(policy)
        axes = {k: {0: "batch"} for k in names + outs}
    elif isinstance(policy, FastPolicy):  # its actor laid out for few graph nodes
        names, outs = ["o_e", "o_o", "o_l", "o_aux"], ["actions", "logits"]
        module = FastGraphActor(policy.actor)
        axes = {k: {0: "batch"} for k in names + outs}
    else:
        names, outs = ["o_e", "o_o", "o_l", "o_aux"], ["actions", "logits"]
        module = _MRTAActor(policy)
        axes = {k: {0: "batch"} for k in names + outs}
        if isinstance(net, SetActorCritic):  # any N and G
            axes["o_e"][3] = "goals"
            axes["o_o"].update({1: "others", 4: "goals"})
    return module.eval(), names, outs, axes


def record_observations(policy: Policy, scenario: ScenarioConfig, count: int = 1000, num_envs: int = 16,
                        seed: int = 0) -> dict[str, torch.Tensor]:
    """At least ``count`` flat robot observations from the policy's own evaluation episodes."""
    env = make_env(policy.task, scenario, num_envs=num_envs, seed=seed)
    obs, _ = env.reset(seed=seed)
    parts: list[dict[str, torch.Tensor]] = []
    total = 0
    while total < count:
        flat = flatten_obs(obs)
        parts.append({k: v.clone() for k, v in flat.items()})
        total += next(iter(flat.values())).shape[0]
        with torch.no_grad():
            obs, *_ = env.step(policy.act(obs, deterministic=True).to_env())
    return {k: torch.cat([p[k] for p in parts]) for k in parts[0]}


def _float64_reference(policy: Policy, names: list[str], obs: dict[str, torch.Tensor]) -> np.ndarray:
    """The second output (logits or means) of the training forward of a float64 copy of the
    network: the reference against which each float32 path's rounding is measured."""
    net = copy.deepcopy(policy.net).double()
    flat = {k: obs[k].double() for k in names}
    with torch.no_grad():
        if isinstance(policy, LongPolicy):
            out = net.mean_action(flat)
        elif isinstance(net, SetActorCritic):
            out = net.actor_logits(flat)
        else:
            out = net(flat)[0]
    return out.cpu().numpy()


def _top2_margin(logits: np.ndarray) -> np.ndarray:
    s = np.sort(logits, axis=-1)
    return s[..., -1] - s[..., -2]


def parity(path: str | Path, policy: Policy, obs: dict[str, torch.Tensor]) -> dict:
    """ONNX Runtime against PyTorch on ``obs``, one decision at a time (batch 1, as a robot runs
    the graph) and all at once (batch M), each also against a float64 evaluation of the same
    network.

    Reported: max abs differences of the second output (logits or means) between the runtimes
    (``max_abs_diff`` batch 1, ``max_abs_diff_batched``), PyTorch against itself across batch sizes
    (``torch_batch_vs_single``: measured, the floor any comparison of two runtimes has), each
    path's error against float64 and the reference's ``magnitude`` (max abs value), so that a test
    bounds them by a multiple of float32 epsilon times the magnitude, never by a fixed number
    (docs/testing.md). Actions: ``actions_identical`` is the raw comparison; for argmax heads,
    ``near_ties`` counts the decisions whose top-two logit margin is within ``PARITY_ULPS`` eps
    times the magnitude (where float rounding may flip the argmax), and
    ``actions_identical_beyond_ties`` compares the others only (clipped means: within the bound)."""
    import onnxruntime as ort

    module, names, _, _ = graph_of(policy)
    opts = ort.SessionOptions()
    opts.intra_op_num_threads = 1
    sess = ort.InferenceSession(str(path), opts, providers=["CPUExecutionProvider"])
    m = int(obs[names[0]].shape[0])
    got_all = sess.run(None, {k: obs[k].cpu().numpy() for k in names})
    got_one = [sess.run(None, {k: obs[k][i:i + 1].cpu().numpy() for k in names}) for i in range(m)]
    got_one = [np.concatenate([g[j] for g in got_one]) for j in range(2)]
    with torch.no_grad():
        ref_all = [t.cpu().numpy() for t in module(*(obs[k] for k in names))]
        ones = [module(*(obs[k][i:i + 1] for k in names)) for i in range(m)]
    ref_one = [np.concatenate([r[j].cpu().numpy() for r in ones]) for j in range(2)]
    ref64 = _float64_reference(policy, names, obs)
    magnitude = float(np.abs(ref64).max())
    tol = PARITY_ULPS * float(np.finfo(np.float32).eps) * magnitude
    outputs = {"onnx_single": got_one, "onnx_batched": got_all, "torch_single": ref_one, "torch_batched": ref_all}
    errors = {k: float(np.abs(v[1].astype(np.float64) - ref64).max()) for k, v in outputs.items()}
    if got_one[0].dtype.kind == "i":  # argmax heads: compare where the float64 margin is clear
        clear = _top2_margin(ref64) > 2 * tol
        beyond = all(bool(np.array_equal(v[0][clear], ref64.argmax(-1)[clear])) for v in outputs.values())
        near_ties = int((~clear).sum())
        identical = bool(np.array_equal(got_one[0], ref_one[0]) and np.array_equal(got_all[0], ref_all[0]))
    else:
        near_ties = 0
        identical = bool(max(np.abs(got_one[0] - ref_one[0]).max(), np.abs(got_all[0] - ref_all[0]).max()) <= tol)
        beyond = identical
    return {"observations": m,
            "max_abs_diff": float(np.abs(got_one[1] - ref_one[1]).max()),
            "actions_identical": identical,
            "max_abs_diff_batched": float(np.abs(got_all[1] - ref_all[1]).max()),
            "torch_batch_vs_single": float(np.abs(ref_all[1] - ref_one[1]).max()),
            "magnitude": magnitude, "error_vs_float64": errors, "bound_ulps": PARITY_ULPS,
            "near_ties": near_ties, "actions_identical_beyond_ties": beyond}


def check_target(out: str | Path, suffix: str, integers: dict[str, tuple[object, int, int]]) -> Path:
    """``out`` as a Path, refused in one line unless it ends in ``suffix`` inside an existing
    folder; each ``integers`` entry (name: (value, low, high)) refused unless an integer in range."""
    for name, (value, low, high) in integers.items():
        if isinstance(value, bool) or not isinstance(value, int) or not low <= value <= high:
            raise ValueError(f"{name} must be an integer in [{low}, {high}], got {value!r}")
    out = Path(out)
    if out.suffix != suffix:
        raise ValueError(f"--out must end in {suffix}, got {out.name!r}")
    if not out.parent.is_dir():
        raise ValueError(f"--out {out}: no such folder {out.parent}")
    return out


def export(policy_spec: str, scenario: str | ScenarioConfig, out: str | Path, check: int = 1000, seed: int = 0
           ) -> dict:
    """Export ``policy_spec`` (sized for ``scenario``) to ``out`` and check parity on ``check``
    recorded observations (0: no check); returns the record written next to it."""
    out = check_target(out, ".onnx", {"--check": (check, 0, MAX_CHECK)})
    try:
        import onnx  # noqa: F401
    except ImportError:
        raise ValueError("export needs onnx and onnxruntime (pip install 'mrtanav[deploy]')") from None
    scen = scenario if isinstance(scenario, ScenarioConfig) else load_scenario(scenario)
    policy, about = make_policy(policy_spec, scen, seed=seed)
    module, names, outs, axes = graph_of(policy)
    for p in module.parameters():
        p.requires_grad_(False)
    obs = record_observations(policy, scen, max(check, 1), seed=seed)
    example = tuple(obs[k][:2] for k in names)
    with atomic_path(out, suffix=".onnx") as tmp, warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the TorchScript exporter's deprecation notices
        torch.onnx.export(module, example, str(tmp), input_names=names, output_names=outs, dynamic_axes=axes,
                          opset_version=OPSET, dynamo=False)
    record = {"policy": policy_spec, "description": about, "scenario": scen.name, "opset": OPSET,
              "inputs": {k: ["batch" if i == 0 else axes[k].get(i, int(s)) for i, s in enumerate(obs[k].shape)]
                         for k in names}, "outputs": outs,
              "parity": parity(out, policy, obs) if check else None}
    write_json(Path(str(out) + ".json"), record)
    return record


def main_record(record: dict) -> str:
    p = record["parity"]
    check = "" if p is None else (f"; parity on {p['observations']} recorded observations: max |ONNX - torch| = "
                                  f"{p['max_abs_diff']:.2e} per decision ({p['max_abs_diff_batched']:.2e} batched; "
                                  f"torch against itself across batch sizes: {p['torch_batch_vs_single']:.2e}), "
                                  f"actions identical: {p['actions_identical']}")
    return f"exported {record['policy']} ({', '.join(record['inputs'])} -> {', '.join(record['outputs'])}){check}"

