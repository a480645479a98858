"""The fast network's graph layout (mrtanav/deploy/fast_graph.py): the training forward's logits in
fewer ONNX nodes, with a dynamic batch."""

import io
import warnings

import numpy as np
import onnx
import onnxruntime as ort
import pytest
import torch

from mrtanav.deploy.export import OPSET, graph_of
from mrtanav.deploy.fast_graph import FastGraphActor
from mrtanav.policies.base import flatten_obs
from mrtanav.policies.fast_actor import lean_logits, view_sizes
from mrtanav.policies.fast_network import FastNetworkConfig
from mrtanav.policies.fast_policy import FastPolicy
from tests.policies.test_fast_network import _obs, _trained_like
from tests.tolerance import argmax_agreement, assert_paths_close

NAMES = ["o_e", "o_o", "o_l", "o_aux"]


def _onnx(module, flat):
    buf = io.BytesIO()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        torch.onnx.export(module, tuple(flat[k][:2] for k in NAMES), buf, input_names=NAMES,
                          output_names=["actions", "logits"], opset_version=OPSET, dynamo=False,
                          dynamic_axes={k: {0: "batch"} for k in NAMES + ["actions", "logits"]})
    return buf.getvalue()


def _held(f):
    """``f`` with goals 0 and 1 held by other robot 0 in every robot's view (free_first reorders)."""
    f = {k: v.clone() for k, v in f.items()}
    if f["o_o"].shape[1]:
        f["o_o"][:, 0, :, 0, :2] = 0.01
    return f


@pytest.mark.parametrize("cfg", [None, FastNetworkConfig(k_goals=3, k_robots=2), FastNetworkConfig(frames=5),
                                 FastNetworkConfig(k_goals=3, k_robots=2, goal_rank="free_first"),
                                 FastNetworkConfig(k_goals=3, k_robots=2, assign="sinkhorn", assign_attend=1.0),
                                 FastNetworkConfig(k_goals=3, k_robots=2, assign="sinkhorn", assign_attend=1.0,
                                                   assign_view="local")])
def test_graph_layout_gives_the_training_forwards_logits(cfg):
    net = _trained_like(cfg)
    policy = FastPolicy(net)
    for scenario in ("paper", "scale-8"):
        f = _held(flatten_obs(_obs(scenario)))
        actions, logits = FastGraphActor(policy.actor)(*(f[k] for k in NAMES))
        want = net.actor_logits(f).detach()
        assert_paths_close(want, logits, what=f"graph layout vs training forward, {scenario}")
        assert torch.equal(actions, logits.argmax(-1))
    alone = {**f, "o_o": f["o_o"][:, :0]}  # no other robot (N = 1): the unfolded branch
    _, logits = FastGraphActor(policy.actor)(*(alone[k] for k in NAMES))
    assert_paths_close(net.actor_logits(alone).detach(), logits, what="graph layout, N = 1")


def test_unused_feature_columns_stay_finite():
    """Headings near -1 would make log(h + 0.05) NaN, and 0 x NaN poisons a product: the unused
    columns are shifted (module doc)."""
    net = _trained_like()
    f = flatten_obs(_obs("paper"))
    f["o_e"][..., 1, :] = -1.0
    f["o_o"][..., 1, :] = -0.99
    _, logits = FastGraphActor(FastPolicy(net).actor)(*(f[k] for k in NAMES))
    assert torch.isfinite(logits).all()
    assert_paths_close(net.actor_logits(f).detach(), logits, what="headings at -1")


@pytest.mark.parametrize("rank", ["nearest", "free_first"])
def test_exported_graph_is_smaller_and_serves_any_batch(rank):
    net = _trained_like(FastNetworkConfig(k_goals=3, k_robots=2, goal_rank=rank))
    _check_exported_graph(net, smaller=True)


def test_exported_graph_with_the_assignment_share():
    _check_exported_graph(_trained_like(FastNetworkConfig(k_goals=3, k_robots=2, assign="sinkhorn", assign_attend=1.0)),
                          smaller=False)


def _check_exported_graph(net, smaller):
    policy = FastPolicy(net)
    f = _held(flatten_obs(_obs("scale-8")))
    module, names, _, _ = graph_of(policy)
    assert isinstance(module, FastGraphActor) and names == NAMES
    graph = _onnx(module, f)
    sess = ort.InferenceSession(graph, providers=["CPUExecutionProvider"])
    for m in (1, 5, f["o_e"].shape[0]):
        got = sess.run(None, {k: f[k][:m].numpy() for k in NAMES})
        want = lean_logits(policy.actor.weights(), {k: f[k][:m] for k in NAMES}, *view_sizes(net))
        assert_paths_close(want, got[1], what=f"ONNX graph vs the lean actor, batch {m}")
        argmax_agreement(got[1], want, what=f"actions, batch {m}")
        assert np.array_equal(got[0], got[1].argmax(-1))
    if not smaller:
        return

    class Lean(torch.nn.Module):  # the same logits laid out as the PyTorch actor computes them
        def forward(self, *xs):
            logits = lean_logits(policy.actor.weights(), dict(zip(NAMES, xs)), *view_sizes(net))
            return logits.argmax(-1), logits

    nodes = {k: sum(n.op_type != "Constant" for n in onnx.load_from_string(g).graph.node)
             for k, g in (("graph", graph), ("lean", _onnx(Lean(), f)))}
    print(nodes)
    assert nodes["graph"] < 0.75 * nodes["lean"], nodes
