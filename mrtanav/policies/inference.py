"""Actor-only forward of the paper's network for acting: pi_theta without V_phi (Sec. 4.3).

Evaluation takes each head's argmax (Sec. 4.1.2) and never reads the value, yet
:meth:`PaperActorCritic.forward` evaluates both trunks (it is laid out for PPO's update, where
both are needed). :class:`PaperActor` computes the policy logits only, with a layout measured
for inference on a CPU (``benchmarks/decision_latency.py``, 2-core AMD EPYC, torch 2.13):

* the two convolutions as ``F.conv1d`` on the channel-major scan (oneDNN): at batch 64 about 2x
  faster than the im2col / paired-matmul formulation that training uses; at batch 1 the same;
* the laser Linear with its input rows permuted once from position-major (training layout) to
  channel-major, so that the conv output is flattened without a transpose copy;
* the actor's weight views (theta, index 0 of every stacked trunk weight) are re-laid out once
  and cached; the cache is rebuilt whenever a parameter changes in place (an optimizer step bumps
  its version counter), so a policy evaluated during training always uses its current weights.

The arithmetic is the same as the training forward up to float rounding (a few float32 epsilons
times the logits' magnitude; ``tests/policies/test_inference.py`` checks the logits against the
training forward within that bound, and the decisions of evaluation episodes wherever the top-two
margin is clear of it: a near-tie may flip, so whole episodes are not compared). Training never
uses it: rollouts sample through the full forward, and the quick evaluations during training act
inside :func:`training_forward`, so checkpoints and training records are bit-identical to what
they were before this path existed.
"""

from __future__ import annotations

import contextlib
from collections.abc import Iterator

import torch
import torch.nn.functional as F  # noqa: N812 (the usual PyTorch alias)

from mrtanav.policies.networks import CONV1_K, CONV1_S, CONV2_K, CONV2_S, CONV_CH, PaperActorCritic

_ENABLED = True


def set_fast_inference(enabled: bool) -> bool:
    """Switch the actor-only path on or off for every policy (returns the previous setting).

    Off, acting evaluates the full training forward; used by the tests that compare the two."""
    global _ENABLED
    previous, _ENABLED = _ENABLED, bool(enabled)
    return previous


def fast_inference_enabled() -> bool:
    return _ENABLED


@contextlib.contextmanager
def training_forward() -> Iterator[None]:
    """Act through the training forward inside the block (the quick evaluations of a training
    run use it, so that its records do not depend on this module: where two logits of a head
    are within float rounding of each other, e.g. in a freshly initialised network, the two
    paths may pick different argmax classes)."""
    previous = set_fast_inference(False)
    try:
        yield
    finally:
        set_fast_inference(previous)


class PaperActor:
    """pi_theta's logits (M, 2, K) from flat observations, reading ``net``'s current weights."""

    def __init__(self, net: PaperActorCritic):
        self.net = net
        self._params = list(net.parameters())
        self._key: tuple | None = None
        self._w: dict[str, torch.Tensor] = {}

    def _version(self) -> tuple:
        return tuple([p._version for p in self._params] + [p.data_ptr() for p in self._params])

    def _weights(self) -> dict[str, torch.Tensor]:
        key = self._version()
        if key == self._key:
            return self._w
        n, q, ch = self.net, self.net.q, CONV_CH
        # conv 1: training stores (k, c) window rows -> Conv1d weight (out, c, k)
        w1 = n.conv1_weight[0].view(CONV1_K, q, ch).permute(2, 1, 0).contiguous()
        w2 = n.conv2_weight[0].view(CONV2_K, ch, ch).permute(2, 1, 0).contiguous()
        # laser Linear: input rows position-major (j, c) -> channel-major (c, j)
        wl = n.laser_fc_weight[0].view(n.L2, ch, -1).transpose(0, 1).reshape(n.L2 * ch, -1).contiguous()
        self._w = {
            "w1": w1, "b1": n.conv1_bias[0, 0].contiguous(), "w2": w2, "b2": n.conv2_bias[0, 0].contiguous(),
            "wl": wl, "bl": n.laser_fc_bias[0, 0].contiguous(),
            "wo": n.other_fc_weight[0].contiguous(), "bo": n.other_fc_bias[0, 0].contiguous(),
            "wt": n.trunk_fc_weight[0].contiguous(), "bt": n.trunk_fc_bias[0, 0].contiguous(),
            "wh": n.policy_head_weight.detach(), "bh": n.policy_head_bias.detach(),
        }
        self._key = key
        return self._w

    @torch.inference_mode()
    def __call__(self, obs: dict[str, torch.Tensor]) -> torch.Tensor:
        w, n = self._weights(), self.net
        o_l = obs["o_l"]
        h1 = F.conv1d(o_l, w["w1"], w["b1"], stride=CONV1_S).relu_()  # (M, 32, L1)
        h2 = F.conv1d(h1, w["w2"], w["b2"], stride=CONV2_S).relu_()  # (M, 32, L2)
        return actor_head(n, w, obs, torch.addmm(w["bl"], h2.flatten(1), w["wl"]).relu_())


def actor_head(net: PaperActorCritic, w: dict[str, torch.Tensor], obs: dict[str, torch.Tensor],
               laser: torch.Tensor) -> torch.Tensor:
    """Logits (M, 2, K) from the laser features (M, laser_width): the shared per-robot Linear on
    o_o, the trunk Linear on [laser, o_o features, o_e, o_aux] and the two heads (weights ``w``:
    ``wo, bo, wt, bt, wh, bh``, theta's)."""
    # shapes by flatten / -1 only (no reads of the batch size), so that an exported ONNX graph has
    # no shape arithmetic: a dozen fewer nodes per decision
    parts = [laser]
    if net.n_robots > 1:
        others = obs["o_o"].reshape(-1, w["wo"].shape[0])  # (M (N-1), q 2 G)
        parts.append(torch.addmm(w["bo"], others, w["wo"]).relu_().view(-1, (net.n_robots - 1) * w["wo"].shape[1]))
    parts += [obs["o_e"].flatten(1), obs["o_aux"].flatten(1)]
    h = torch.addmm(w["bt"], torch.cat(parts, -1), w["wt"]).relu_()
    return torch.addmm(w["bh"], h, w["wh"]).view(-1, 2, net.K)
