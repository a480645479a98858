"""Long et al. (2018)'s collision-avoidance policy (the paper's first baseline, Sec. 2 and 5.3).

Network (their Fig. 3), actor and critic with separate trunks of the same shape:

* o_z (q = 3 frames, beams) -> Conv1d(3 -> 32, k 5, s 2, pad 1) -> Conv1d(32 -> 32, k 3, s 2,
  pad 1) -> flatten -> Linear(256); with our 360-beam scan the flattened size is 90 x 32 = 2880
  (Long: 512 beams over 180 degrees, 4096);
* concat [256, o_g (2), o_v (2)] -> Linear(128); ReLU after every hidden layer;
* actor: Gaussian means with a state-independent learned log-std; critic: Linear(1). Long et
  al. squash the means (v through a sigmoid into [0, 1], w through a tanh); ``squash=False``
  (our default) leaves them linear and relies on the clipping below. Deviation, measured: with
  squashed means our v head saturated at 1 within a few hundred iterations (the sigmoid's gradient
  vanishes there), so the robot never learned to slow down and arced into walls when its goal was
  behind it (docs/fidelity.md).

Actions are the normalised (v, w) the navigation environment takes
(:class:`~mrtanav.env.tasks.navigation.NavigationTask`). Training samples a ~ N(mu, sigma) and sends
it clipped to [0, 1] x [-1, 1] while PPO uses the log-probability of the unclipped sample (as in
Long et al.'s code); evaluation sends the mean, clipped. Long's observation uses the goal and nothing else
about the task: each robot needs a pre-assigned goal, so ``n_goals_input = 1`` and TAI = 0 (Eq. 14).
"""

from __future__ import annotations

import math

import torch
from torch import nn

from mrtanav.env.task import TaskSpec
from mrtanav.policies.base import Observation, PolicyOutput, batch_dims, flatten_obs
from mrtanav.policies.inference import fast_inference_enabled

FRAMES, CONV_CH, FC1, FC2 = 3, 32, 256, 128


def navigation_task(assignment: str = "index", frames: int = FRAMES, **options) -> TaskSpec:
    """The task the navigation baselines act in: pre-assigned goals by ``assignment``."""
    return TaskSpec("navigation", {"assignment": assignment, "frames": frames, **options})


def _trunk(frames: int, beams: int) -> nn.ModuleDict:
    l1 = (beams + 2 - 5) // 2 + 1
    l2 = (l1 + 2 - 3) // 2 + 1
    return nn.ModuleDict({"conv1": nn.Conv1d(frames, CONV_CH, 5, stride=2, padding=1),
                          "conv2": nn.Conv1d(CONV_CH, CONV_CH, 3, stride=2, padding=1),
                          "fc1": nn.Linear(CONV_CH * l2, FC1), "fc2": nn.Linear(FC1 + 4, FC2)})


def _features(t: nn.ModuleDict, o_z: torch.Tensor, o_g: torch.Tensor, o_v: torch.Tensor) -> torch.Tensor:
    x = torch.relu(t["conv2"](torch.relu(t["conv1"](o_z))))
    x = torch.relu(t["fc1"](x.flatten(1)))
    return torch.relu(t["fc2"](torch.cat((x, o_g, o_v), -1)))


class LongActorCritic(nn.Module):
    """Actor (Gaussian mean + log-std) and critic; see the module doc for the layers.

    Initialisation: orthogonal, gain sqrt(2) for hidden layers, 0.01 for the mean heads and 1 for
    the value head, zero biases; ``log_std`` starts at ``log_std_init``.
    """

    kind = "long"

    def __init__(self, beams: int = 360, frames: int = FRAMES, log_std_init: float = -0.5, seed: int = 0,
                 squash: bool = False):
        super().__init__()
        self.beams, self.frames, self.log_std_init, self.squash = beams, frames, log_std_init, squash
        self.actor, self.critic = _trunk(frames, beams), _trunk(frames, beams)
        self.mean = nn.Linear(FC2, 2)
        self.value_head = nn.Linear(FC2, 1)
        self.log_std = nn.Parameter(torch.full((2,), float(log_std_init)))
        gen = torch.Generator().manual_seed(seed)
        for name, m in self.named_modules():
            if isinstance(m, (nn.Linear, nn.Conv1d)):
                gain = 0.01 if name == "mean" else 1.0 if name == "value_head" else math.sqrt(2)
                nn.init.orthogonal_(m.weight, gain=gain, generator=gen)
                nn.init.zeros_(m.bias)

    def describe(self) -> dict:
        return {"kind": self.kind, "beams": self.beams, "frames": self.frames, "log_std_init": self.log_std_init,
                "squash": self.squash}

    def forward(self, obs: Observation) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
        """Means (M, 2) (in [0, 1] x [-1, 1] when squashed), log-std (2,) and values (M,)."""
        value = self.value_head(_features(self.critic, obs["o_z"], obs["o_g"], obs["o_v"])).squeeze(-1)
        return self.mean_action(obs), self.log_std, value

    def mean_action(self, obs: Observation) -> torch.Tensor:
        """The actor's means (M, 2) alone (what :meth:`forward` returns as its first output)."""
        h = self.mean(_features(self.actor, obs["o_z"], obs["o_g"], obs["o_v"]))
        return torch.stack((torch.sigmoid(h[:, 0]), torch.tanh(h[:, 1])), -1) if self.squash else h


def gaussian_log_prob(actions: torch.Tensor, mean: torch.Tensor, log_std: torch.Tensor) -> torch.Tensor:
    """log N(a; mu, sigma) summed over the two action dims (M,)."""
    z = (actions - mean) * torch.exp(-log_std)
    return (-0.5 * z.pow(2) - log_std - 0.5 * math.log(2 * math.pi)).sum(-1)


def gaussian_entropy(log_std: torch.Tensor, m: int) -> torch.Tensor:
    """Entropy (M,) of the diagonal Gaussian: sum(log sigma + 0.5 log(2 pi e))."""
    return (log_std + 0.5 * math.log(2 * math.pi * math.e)).sum().expand(m)


LOW = (0.0, -1.0)  # the action box: v in [0, 1] (no reversing, Long et al.), w in [-1, 1]


def clip_actions(a: torch.Tensor) -> torch.Tensor:
    low = torch.tensor(LOW, device=a.device)
    return torch.minimum(torch.maximum(a, low), torch.ones_like(low))


class LongPolicy:
    """Long et al.'s policy behind the common interface (continuous actions, pre-assigned goals)."""

    name = "long"
    n_goals_input = 1

    def __init__(self, net: LongActorCritic, generator: torch.Generator | None = None, assignment: str = "index",
                 task: TaskSpec | None = None, name: str | None = None):
        """``task`` (default: the navigation task with goals pre-assigned by ``assignment``)."""
        self.net, self.generator = net, generator
        self.task = task or navigation_task(assignment, net.frames)
        self.name = name or type(self).name

    @classmethod
    def build(cls, beams: int = 360, seed: int = 0, device: str | torch.device = "cpu",
              log_std_init: float = -0.5, squash: bool = False, task: TaskSpec | None = None) -> LongPolicy:
        net = LongActorCritic(beams, FRAMES, log_std_init, seed=seed, squash=squash).to(device)
        gen = torch.Generator(device=device)
        gen.manual_seed(seed)
        return cls(net, gen, task=task)

    @property
    def device(self) -> torch.device:
        return self.net.log_std.device

    def act(self, obs: Observation, deterministic: bool = True) -> PolicyOutput:
        if deterministic and fast_inference_enabled():
            return self._act_mean(obs)
        return self._act_full(obs, deterministic)

    @torch.inference_mode()
    def _act_mean(self, obs: Observation) -> PolicyOutput:
        """Evaluation: the actor's mean, clipped (no critic; ``log_prob``, ``entropy``, ``value`` None)."""
        b, n = batch_dims(obs)
        mean = self.net.mean_action(flatten_obs(obs)).view(b, n, 2)
        return PolicyOutput(actions=mean, env_actions=clip_actions(mean))

    @torch.no_grad()
    def _act_full(self, obs: Observation, deterministic: bool) -> PolicyOutput:
        b, n = batch_dims(obs)
        mean, log_std, value = self.net(flatten_obs(obs))
        if deterministic:
            actions = mean
        else:
            noise = torch.randn(mean.shape, generator=self.generator, device=mean.device)
            actions = mean + noise * log_std.exp()
        log_prob = gaussian_log_prob(actions, mean, log_std)
        return PolicyOutput(actions=actions.view(b, n, 2), log_prob=log_prob.view(b, n),
                            entropy=gaussian_entropy(log_std, b * n).view(b, n), value=value.view(b, n),
                            env_actions=clip_actions(actions).view(b, n, 2))

    @torch.no_grad()
    def value(self, obs: Observation) -> torch.Tensor:
        b, n = batch_dims(obs)
        return self.net(flatten_obs(obs))[2].view(b, n)

    def evaluate(self, flat_obs: Observation, actions: torch.Tensor
                 ) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
        """With gradients: log pi(a|O), entropy and V(O) (M,) for the stored (unclipped) samples."""
        mean, log_std, value = self.net(flat_obs)
        return gaussian_log_prob(actions, mean, log_std), gaussian_entropy(log_std, mean.shape[0]), value
