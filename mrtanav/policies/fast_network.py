"""A cheap permutation-invariant pi_theta / V_phi for any N (issue 35): the any-N set network's
reading of the ``mrta`` observation, at a fraction of its cost.

It reads the same observation O = [o_e, o_o, o_l, o_aux] (paper Sec. 4.1.1) as
:mod:`mrtanav.policies.set_network`, but

* **lidar over sectors**: the last ``frames`` of the q lidar frames, each of its 360 beams
  min-pooled into ``sectors`` sectors (the nearest return of each sector; the beams are normalised
  ranges), then one Linear to ``laser_width`` (the set network: two Conv1d over q x 360 and a
  2,816 x 128 Linear, ~9 MFLOP per sample); the min-pool keeps the closest obstacle of a sector,
  which is what collision avoidance needs;
* **fewer frames**: goal features from the last ``frames`` goal frames (x_k = [d^{1..f}, h^{1..f},
  cos(pi h), sin(pi h), log(d + 0.05)], :func:`~mrtanav.policies.set_network.goal_features`);
* **a local observation** (:func:`local_view`): the ``k_goals`` goals nearest to the robot and
  the ``k_robots`` other robots nearest to it, so the cost per robot does not grow with N. The
  distance to robot j is not observed; its lower bound max_k |d_ik - d_jk| (triangle inequality:
  both robots see the same goals) ranks the others. With k covering every goal and robot the view
  *is* the full observation (same tensors);
* **goal tokens** (widths ``width``): u_jk = ReLU(W_y x_jk + W_x x_k + b) pooled by max over the
  other robots j; who holds goal k (as the set network: min_j d_jk, 1[min_j d_jk < r_occ],
  d_k - min_j d_jk); t_k = ReLU(W_t [x_k, held_k, max_j u_jk] + b_t); one DeepSets layer
  t'_k = ReLU(W_a t_k + W_b max_l t_l + b) instead of self-attention;
* **pooling**: a learned-score softmax over the goals, c = sum_k softmax_k(w . t'_k) t'_k (with
  ``assign_attend`` beta, the score gains beta log share_k: :func:`share_prior`), and
  m = max_k t'_k; trunk h = ReLU(W_h [z_l, c, m, o_aux] + b_h) (``hidden``), two K-way heads
  (Eq. 3-4) and a value.

Every pooling is a max or a softmax over the goals or the other robots, so robot i's outputs do
not depend on their order (tested), and on robot i's own observation only (decentralized). As in
the paper's network every weight has a leading dimension 2 (0 = theta, 1 = phi): actor and critic
run in the same batched products with separate weights; acting computes the theta half only.

The rollout buffer may hold the *prepared* observation (:meth:`FastActorCritic.prepare`: sectors
instead of 360 beams, the local goals and robots), ~25x fewer numbers per sample; ``forward``
accepts either form.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import torch
import torch.nn.functional as F  # noqa: N812 (the usual PyTorch alias)
from torch import nn

from mrtanav.policies.networks import orthogonal
from mrtanav.policies.set_network import OCCUPIED, goal_features
from mrtanav.sim.world import other_index
from mrtanav.utils.config import spec


@dataclass(frozen=True)
class FastNetworkConfig:
    """Sizes of the fast any-N network (module doc)."""

    sectors: int = spec(36, range=(1, 4096), doc="lidar sectors (beams min-pooled; must divide the beam count)")
    frames: int = spec(2, range=(1, 64), doc="last frames read (of the observation's q)")
    laser_width: int = spec(64, range=(1, 4096), doc="Linear after the sectors")
    width: int = spec(32, range=(2, 1024), doc="goal-token width")
    hidden: int = spec(64, range=(2, 4096), doc="trunk width")
    k_goals: int = spec(0, range=(0, 10_000), doc="goals read: the k nearest; 0 = every goal")
    k_robots: int = spec(0, range=(0, 10_000), doc="other robots read: the k nearest; 0 = every robot")
    goal_rank: str = spec("nearest", choices=("nearest", "free_first"),
                          doc="which k_goals goals are read: the nearest (first version), or the nearest "
                              "no other robot holds first (local_view; docs/fidelity.md)")
    assign: str = spec("none", choices=("none", "sinkhorn"),
                       doc="a goal feature: robot i's share of each goal in an entropic min-sum assignment of "
                           "every robot it observes (assignment_share; docs/fidelity.md), or none")
    assign_attend: float = spec(0.0, range=(0.0, 100.0),
                                doc="with assign: beta of the goal pooling's prior, softmax_k(w . t'_k + beta "
                                    "log(share_k + 1e-4)); 0: none (docs/fidelity.md)")
    assign_tau: float = spec(0.001, range=(1e-4, 10.0), doc="with assign: the Sinkhorn temperature on d^2")
    assign_view: str = spec("all", choices=("all", "local"),
                            doc="with assign: the share's robots and goals: every one robot i observes, then "
                                "restricted to the local view (all: O(N G) per robot), or the local view's "
                                "k_robots + 1 robots and k_goals goals alone (local: the same cost at any N; "
                                "equal to all while the view covers the team)")


SINKHORN_ITERS = 40  # Sinkhorn sweeps of assignment_share (each: one column and one row normalisation)
SHARE_FLOOR = 1e-4  # share_prior's floor
_ANNEAL = 0.8  # assignment_share's temperature at sweep t: max(tau, 0.8^t) on costs scaled to [0, 1]
_HELD_RANK = 1e3  # normalised distance added to a held goal's rank: beyond every free one


def _take(x: torch.Tensor, idx: torch.Tensor, dim: int) -> torch.Tensor:
    """x gathered along ``dim`` by ``idx`` (idx has x's dims up to ``dim``, size k there)."""
    shape = list(x.shape)
    view = list(idx.shape) + [1] * (x.dim() - idx.dim())
    shape[dim] = idx.shape[-1]
    return x.gather(dim, idx.view(view).expand(shape))


def assignment_share(o_e: torch.Tensor, o_o: torch.Tensor, tau: float) -> torch.Tensor:
    """Robot i's row (..., G) of an entropic min-sum assignment of the N robots it observes (itself
    first, then o_o's N-1) to the G goals, cost C_jk = (d_jk)^2 of the current frame: Sinkhorn's
    log-domain sweeps (``SINKHORN_ITERS``) on P = exp(-C / tau), each robot's row of mass 1 and
    each goal's column of mass 1, one slack row (G > N) or column (N > G) of cost 0 taking the
    surplus. As tau -> 0 the row is the indicator of robot i's goal in the min-sum assignment
    (the expert's squared-distance cost, in straight lines), computed from robot i's own observation only:
    every robot observes every d_jk, so the team agrees on it (decentralized; docs/fidelity.md).

    Observations (B, N, ...), or flat ones (M, ...) of whole worlds in order, whose robots all see
    the same d_jk (no pose noise) are all rows of one matrix per world: it is then computed once per world and
    each robot reads its row (:func:`world_distances`), N times less work, equal up to float
    rounding (the sweeps sum the same terms in another order)."""
    lead = o_e.shape[:-3]
    if len(lead) == 2 and lead[1] == o_o.shape[-4] + 1:  # (B, N, ...): the same worlds, flattened
        world = world_distances(o_e.flatten(0, 1), o_o.flatten(0, 1))
    else:
        world = world_distances(o_e, o_o) if len(lead) == 1 else None
    if world is not None:
        return sinkhorn_rows(world.square(), tau).reshape(*lead, -1)
    return sinkhorn_rows(torch.cat((o_e[..., -1:, 0, :], o_o[..., -1, 0, :]), -2).square(), tau)[..., 0, :]


def world_distances(o_e: torch.Tensor, o_o: torch.Tensor) -> torch.Tensor | None:
    """d_jk (B, N, G) of the current frame when the flat observations o_e (M, f, 2, G) and o_o
    (M, N-1, f, 2, G) are B whole worlds of N robots in order and robot i's o_o rows equal the other
    robots' own o_e rows (the simulator's robot order); None otherwise (a batch of single robots,
    a minibatch, pose noise) and while a graph is traced or exported."""
    if o_e.dim() != 4 or torch.compiler.is_compiling() or torch.compiler.is_exporting() or \
            torch.onnx.is_in_onnx_export() or torch.jit.is_tracing():
        return None
    n, m = o_o.shape[1] + 1, o_e.shape[0]
    if n < 3 or m % n:
        return None
    own = o_e[:, -1, 0, :].reshape(m // n, n, -1)  # (B, N, G)
    if not torch.equal(o_o[:, :, -1, 0, :].reshape(m // n, n, n - 1, -1), own[:, _others(n, own.device)]):
        return None
    return own


@lru_cache(maxsize=16)
def _others(n: int, device: torch.device) -> torch.Tensor:
    return other_index(n, device)


def sinkhorn_rows(c: torch.Tensor, tau: float) -> torch.Tensor:
    """Every row (..., N, G) of :func:`assignment_share`'s assignment for costs ``c`` (..., N, G)."""
    n, g = c.shape[-2], c.shape[-1]
    rows, cols = [0.0] * n, [0.0] * g  # log masses
    if g > n:
        c, rows = torch.cat((c, torch.zeros_like(c[..., :1, :])), -2), rows + [math.log(g - n)]
    elif n > g:
        c, cols = torch.cat((c, torch.zeros_like(c[..., :1])), -1), cols + [math.log(n - g)]
    log_a, log_b = c.new_tensor(rows).unsqueeze(-1), c.new_tensor(cols)
    c = c / c.amax((-2, -1), keepdim=True).clamp_min(1e-6)  # the view's scale: tau is relative
    f_dual = torch.zeros_like(c[..., :1])  # row potentials (..., N', 1); the column ones from them
    for it in range(SINKHORN_ITERS):
        eps = max(tau, _ANNEAL ** (it + 1))  # epsilon-scaling: from smooth to tau, then tau
        g_dual = -eps * torch.logsumexp((f_dual - c) / eps, -2, keepdim=True) + eps * log_b
        f_dual = -eps * torch.logsumexp((g_dual - c) / eps, -1, keepdim=True) + eps * log_a
    return ((f_dual + g_dual - c) / tau)[..., :n, :g].exp()


def share_prior(share: torch.Tensor, beta: float) -> torch.Tensor:
    """beta log(share + 1e-4): added to the goal pooling's scores (``assign_attend``), it weights
    each goal by its share to the power beta (the floor keeps an unassigned goal finite)."""
    return (share + SHARE_FLOOR).log() * beta


def local_view(o_e: torch.Tensor, o_o: torch.Tensor, k_goals: int, k_robots: int, free_first: bool = False,
               share: torch.Tensor | None = None) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor | None]:
    """The local observation (module doc): o_e (..., f, 2, G) and o_o (..., N-1, f, 2, G) restricted
    to the ``k_goals`` nearest goals and the ``k_robots`` nearest other robots (0 or at least all:
    unchanged, the same tensors). Other robots are ranked by max_k |d_ik - d_jk| over every goal
    (a lower bound of their distance), goals by robot i's current distance; with ``free_first`` the
    goals another robot holds (min_j d_jk < r_occ over *every* other robot, as the ``held`` feature)
    rank after every free one, so a robot whose free goals are all beyond the k nearest still sees
    them (with the k nearest alone, the last robots of a large team saw only held goals). A goal
    feature ``share`` (..., G) (:func:`assignment_share`) is restricted to the same goals (None
    passes through)."""
    lead = o_e.dim() - 3
    n1, g = o_o.shape[-4], o_e.shape[-1]
    mine = o_e[..., -1, 0, :]  # (..., G) robot i's current distances: the goals' rank
    d_o = o_o[..., -1, 0, :]  # (..., N-1, G) the others' current distances
    key = mine
    if free_first and 0 < k_goals < g and n1 > 0:
        held = d_o.amin(-2) < OCCUPIED  # (..., G), before the robots are restricted
        key = mine + _HELD_RANK * held.to(mine.dtype)
    if 0 < k_robots < n1:
        if torch.onnx.is_in_onnx_export():  # the exporter writes cdist's p = inf wrongly: the plain form
            lb = (d_o - mine.unsqueeze(-2)).abs().amax(-1)
        else:  # max_k |d_jk - d_ik| as an L-inf distance: no (..., N-1, G) temporary (the cost at large N)
            lb = torch.cdist(d_o.flatten(0, -3), mine.flatten(0, -2).unsqueeze(-2), p=float("inf"))
        idx = lb.view(*d_o.shape[:-1]).topk(k_robots, -1, largest=False).indices
        o_o = _take(o_o, idx, lead)
    if 0 < k_goals < g:
        idx = key.topk(k_goals, -1, largest=False).indices  # (..., k)
        o_e = o_e.gather(-1, idx[..., None, None, :].expand(*o_e.shape[:-1], k_goals))
        o_o = o_o.gather(-1, idx[..., None, None, None, :].expand(*o_o.shape[:-1], k_goals))
        share = None if share is None else share.gather(-1, idx)
    return o_e, o_o, share


def view_and_share(o_e: torch.Tensor, o_o: torch.Tensor, k_goals: int, k_robots: int, free_first: bool,
                   assign_tau: float, assign_local: bool = False
                   ) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor | None]:
    """:func:`local_view` and the share feature (None when ``assign_tau`` is 0): the share of every
    robot and goal observed, restricted to the view's goals, or (``assign_local``) the share of the
    view's robots over the view's goals (``FastNetworkConfig.assign_view``)."""
    if not assign_tau or not assign_local:
        share = assignment_share(o_e, o_o, assign_tau) if assign_tau else None
        return local_view(o_e, o_o, k_goals, k_robots, free_first, share)
    o_e, o_o, _ = local_view(o_e, o_o, k_goals, k_robots, free_first)
    return o_e, o_o, assignment_share(o_e, o_o, assign_tau)


class FastActorCritic(nn.Module):
    """pi_theta and V_phi of the module doc for ``q`` frames, ``beams`` beams and ``K`` classes per
    head; N and G are read from each observation.

    ``forward(obs)`` takes flat observations (M, ...) of one team size (raw or :meth:`prepare`-d)
    and returns logits (M, 2, K) and values (M,); ``actor_logits(obs)`` the logits alone.
    ``value_mean`` / ``value_var`` hold the running return statistics of value normalisation
    (``ppo.value_norm``; identity, 0 / 1, when it is off): values come out de-normalised.
    """

    kind = "fast"

    def __init__(self, q: int, beams: int, K: int, cfg: FastNetworkConfig | None = None, seed: int = 0):
        super().__init__()
        cfg = cfg or FastNetworkConfig()
        if beams % cfg.sectors:
            raise ValueError(f"fast_network.sectors {cfg.sectors} must divide the {beams} lidar beams")
        self.q, self.beams, self.K, self.cfg = q, beams, K, cfg
        self.frames = min(cfg.frames, q)
        self.assign = cfg.assign != "none"
        self.n_held = 3 + self.assign  # min_j d_jk, 1[held], d_k - min_j d_jk (+ robot i's share)
        f, d, lw, hd = 2 * self.frames + 3, cfg.width, cfg.laser_width, cfg.hidden
        relu, lin = math.sqrt(2), 1.0
        self.shapes = {  # name: (in, out, gain, bias); stored as (2, in, out) and (2, 1, out)
            "laser_fc": (self.frames * cfg.sectors, lw, relu, True),
            "pair_own": (f, d, relu, True), "pair_other": (f, d, relu, False),
            "token_fc": (f + self.n_held + d, d, relu, True), "set_a": (d, d, relu, True), "set_b": (d, d, relu, False),
            "score": (d, 1, lin, False), "trunk_fc": (lw + 2 * d + 3, hd, relu, True),
        }
        gen = torch.Generator().manual_seed(seed)
        for name, (n_in, n_out, gain, bias) in self.shapes.items():
            w = torch.stack([orthogonal((n_out, n_in), gain, gen).T for _ in range(2)])
            self.register_parameter(f"{name}_weight", nn.Parameter(w))
            if bias:
                self.register_parameter(f"{name}_bias", nn.Parameter(torch.zeros(2, 1, n_out)))
        self.policy_head_weight = nn.Parameter(torch.cat([orthogonal((K, hd), 0.01, gen).T for _ in range(2)], 1))
        self.policy_head_bias = nn.Parameter(torch.zeros(2 * K))
        self.value_head_weight = nn.Parameter(orthogonal((1, hd), 1.0, gen).T)
        self.value_head_bias = nn.Parameter(torch.zeros(1))
        self.register_buffer("value_mean", torch.zeros(()))
        self.register_buffer("value_var", torch.ones(()))

    def upgrade_state(self, state: dict[str, torch.Tensor]) -> dict[str, torch.Tensor]:
        """``state`` of a network without the ``assign`` feature, for this one with it: a zero weight
        row for the share column (the same policy until training moves it); others unchanged."""
        w = state.get("token_fc_weight")
        f = 2 * self.frames + 3
        if not self.assign or w is None or w.shape[1] != f + 3 + self.cfg.width:
            return state
        return {**state, "token_fc_weight": torch.cat((w[:, :f + 3], w.new_zeros(2, 1, w.shape[2]), w[:, f + 3:]), 1)}

    # ------------------------------------------------------------ observation
    def prepare(self, obs: dict[str, torch.Tensor]) -> dict[str, torch.Tensor]:
        """What the network reads of a raw observation (any leading dims): ``o_s`` (..., f, sectors)
        min-pooled lidar, ``o_e`` / ``o_o`` of the last f frames and the local goals and robots,
        ``o_aux``. A prepared observation is returned as it is."""
        if "o_s" in obs:
            return obs
        f, s = self.frames, self.cfg.sectors
        o_l = obs["o_l"][..., -f:, :]
        o_s = o_l.reshape(*o_l.shape[:-1], s, o_l.shape[-1] // s).amin(-1)
        o_e = obs["o_e"][..., -f:, :, :]
        lead = o_e.shape[:-3]
        o_o = obs.get("o_o")
        o_o = o_e.new_zeros(*lead, 0, *o_e.shape[-3:]) if o_o is None else o_o[..., -f:, :, :]
        o_e, o_o, share = view_and_share(o_e, o_o, self.cfg.k_goals, self.cfg.k_robots,
                                         self.cfg.goal_rank == "free_first",
                                         self.cfg.assign_tau if self.assign else 0.0, self.cfg.assign_view == "local")
        out = {"o_s": o_s, "o_e": o_e, "o_o": o_o, "o_aux": obs["o_aux"]}
        return out if share is None else {**out, "o_a": share}

    # ------------------------------------------------------------------ layers
    def _lin(self, name: str, x: torch.Tensor, nets: slice) -> torch.Tensor:
        """x (S, ..., in) -> (S, ..., out) with the weights of networks ``nets`` (S of them)."""
        w = getattr(self, f"{name}_weight")[nets]
        shape = x.shape
        b = getattr(self, f"{name}_bias", None)
        x3 = x.reshape(shape[0], -1, shape[-1])
        y = torch.bmm(x3, w) if b is None else torch.baddbmm(b[nets], x3, w)
        return y.view(*shape[:-1], w.shape[-1])

    def trunk(self, obs: dict[str, torch.Tensor], nets: slice = slice(0, 2)) -> torch.Tensor:
        """Hidden features (S, M, hidden) of networks ``nets`` (default both: 0 = theta, 1 = phi)."""
        p = self.prepare(obs)
        s = len(range(2)[nets])
        o_e, o_o, aux = p["o_e"], p["o_o"], p["o_aux"]
        m, n1 = o_e.shape[0], o_o.shape[1]
        feats = goal_features(torch.cat((o_e.unsqueeze(1), o_o), 1))  # (M, 1 + N-1, G, F): own first
        x, g = feats[:, 0], feats.shape[2]
        xs = x.unsqueeze(0).expand(s, *x.shape)
        if n1 > 0:
            own = self._lin("pair_own", xs, nets).unsqueeze(2)  # (S, M, 1, G, d)
            y = feats[:, 1:].unsqueeze(0).expand(s, *feats[:, 1:].shape)
            pooled = F.relu(self._lin("pair_other", y, nets) + own).amax(2)  # (S, M, G, d)
            nearest = o_o[:, :, -1, 0, :].amin(1)
            mine = o_e[:, -1, 0, :]
            cols = (nearest, (nearest < OCCUPIED).to(x.dtype), mine - nearest) + ((p["o_a"],) if self.assign else ())
            held = torch.stack(cols, -1)
        else:  # no other robot: every held feature (the share too) is 0
            pooled = x.new_zeros(s, m, g, self.cfg.width)
            held = x.new_zeros(m, g, self.n_held)
        hx = torch.cat((x, held), -1).unsqueeze(0).expand(s, m, g, x.shape[-1] + self.n_held)
        t = F.relu(self._lin("token_fc", torch.cat((hx, pooled), -1), nets))  # (S, M, G, d)
        t = F.relu(self._lin("set_a", t, nets) + self._lin("set_b", t.amax(2, keepdim=True), nets))
        score = self._lin("score", t, nets)  # (S, M, G, 1)
        if self.assign and self.cfg.assign_attend and n1 > 0:
            score = score + share_prior(p["o_a"], self.cfg.assign_attend).unsqueeze(-1)
        att = torch.softmax(score, 2)
        c = (att * t).sum(2)
        o_s = p["o_s"].reshape(m, -1).unsqueeze(0).expand(s, m, -1)
        laser = F.relu(self._lin("laser_fc", o_s, nets))
        auxs = aux.unsqueeze(0).expand(s, *aux.shape)
        return F.relu(self._lin("trunk_fc", torch.cat((laser, c, t.amax(2), auxs), -1), nets))

    def _value(self, h: torch.Tensor) -> torch.Tensor:
        v = torch.addmm(self.value_head_bias, h, self.value_head_weight).squeeze(-1)
        return v * self.value_var.sqrt() + self.value_mean

    def forward(self, obs: dict[str, torch.Tensor]) -> tuple[torch.Tensor, torch.Tensor]:
        """Logits (M, 2, K) of the two softmax heads and (de-normalised) values (M,)."""
        h = self.trunk(obs)
        logits = torch.addmm(self.policy_head_bias, h[0], self.policy_head_weight).view(-1, 2, self.K)
        return logits, self._value(h[1])

    def actor_logits(self, obs: dict[str, torch.Tensor]) -> torch.Tensor:
        """pi_theta's logits (M, 2, K) alone (the value network phi is not run)."""
        h = self.trunk(obs, slice(0, 1))
        return torch.addmm(self.policy_head_bias, h[0], self.policy_head_weight).view(-1, 2, self.K)

    def critic_value(self, obs: dict[str, torch.Tensor]) -> torch.Tensor:
        """V_phi (M,) alone (the policy network theta is not run)."""
        return self._value(self.trunk(obs, slice(1, 2))[0])

    def flops_per_sample(self, backward: bool = True, n_robots: int = 2, n_goals: int | None = None) -> int:
        """Multiply-add FLOPs (2 per MAC) of one sample's forward of both networks (+ backward: 3x)
        at team size ``n_robots`` and ``n_goals`` goals (default N), after the local view."""
        g = n_goals or n_robots
        g = min(g, self.cfg.k_goals) if self.cfg.k_goals else g
        n1 = n_robots - 1 if not self.cfg.k_robots else min(n_robots - 1, self.cfg.k_robots)
        mult = {"laser_fc": 1, "pair_own": g if n1 else 0, "pair_other": g * n1, "token_fc": g, "set_a": g,
                "set_b": 1, "score": g, "trunk_fc": 1}
        macs = sum(mult[k] * i * o for k, (i, o, _, _) in self.shapes.items()) * 2
        macs += self.cfg.hidden * (2 * self.K + 1)
        return 2 * macs * (3 if backward else 1)

    def describe(self) -> dict:
        return {"kind": self.kind, "q": self.q, "beams": self.beams, "K": self.K,
                "network": {k: getattr(self.cfg, k) for k in FastNetworkConfig.__dataclass_fields__}}
