"""TorchRL adapter (``pip install mrtanav[torchrl]``): the batched env as a TorchRL ``EnvBase``.

TensorDicts with batch size ``(B,)`` on the env's device, one group ``agents`` of the N robots
(the layout of VMAS, so BenchMARL's multi-agent algorithms run on it unchanged):

* ``("agents", "observation")`` (B, N, D): each robot's observation, flattened as the Gymnasium
  adapter does (:func:`~mrtanav.integrations.gymnasium.obs_to_vector`);
* ``("agents", "active")`` (B, N) bool: the robot acts (it has not parked on a goal yet);
* ``("agents", "action")`` (B, N) long in [0, K^2): the joint class ``linear * K + angular``
  of Eq. 3-4 (one categorical, as BenchMARL's discrete algorithms expect); an integer dtype
  (float or bool actions are refused, never truncated);
* ``("agents", "reward")`` (B, N, 1); ``done`` / ``terminated`` / ``truncated`` (B, 1) per world
  (collision or every robot parked: terminated; ``T_max``: truncated).

A parked robot's action is ignored and its reward is 0 until its world ends (``active`` is
False); unlike our PPO and the SB3 bridge, generic TorchRL/BenchMARL losses still see those steps
(as with VMAS agents, which never leave). The simulator resets finished worlds at once; the next
``reset()`` with a ``"_reset"`` mask hands out those first observations (only finished worlds can
be reset one by one; a reset of every world starts them all afresh).
"""

from __future__ import annotations

import torch
from tensordict import TensorDict, TensorDictBase
from torchrl.data import Bounded, Categorical, Composite, Unbounded
from torchrl.envs import EnvBase

from mrtanav.env.checks import check_integer_tensor
from mrtanav.env.config import ScenarioConfig, load_scenario
from mrtanav.env.vec_env import BatchedEnv
from mrtanav.integrations.gymnasium import flat_observation_space, obs_to_vector


class MRTATorchRLEnv(EnvBase):
    """``MRTATorchRLEnv("paper", num_envs=32, seed=0, device="cpu")``."""

    def __init__(self, scenario: str | ScenarioConfig | dict = "paper", num_envs: int = 8, seed: int | None = None,
                 device: str | torch.device = "cpu"):
        scen = scenario if isinstance(scenario, ScenarioConfig) else load_scenario(scenario)
        super().__init__(device=device, batch_size=torch.Size([num_envs]))
        self.scenario = scen
        self.env = BatchedEnv(scen, num_envs, device, seed=seed)
        self.B, self.N, self.K = self.env.B, self.env.N, scen.task.K
        self.max_steps = self.env.max_steps
        self.dict_space = self.env.single_observation_space
        flat = flat_observation_space(self.dict_space)
        b, n, dev = self.B, self.N, self.device
        low = torch.as_tensor(flat.low, device=dev).expand(b, n, -1)
        high = torch.as_tensor(flat.high, device=dev).expand(b, n, -1)
        self.observation_spec = Composite(
            agents=Composite(observation=Bounded(low.clone(), high.clone(), shape=low.shape, dtype=torch.float32,
                                                 device=dev),
                             active=Categorical(2, shape=(b, n), dtype=torch.bool, device=dev), shape=(b, n)),
            shape=(b,))
        self.action_spec = Composite(
            agents=Composite(action=Categorical(self.K * self.K, shape=(b, n), dtype=torch.long, device=dev),
                             shape=(b, n)), shape=(b,))
        self.reward_spec = Composite(agents=Composite(reward=Unbounded(shape=(b, n, 1), device=dev), shape=(b, n)),
                                     shape=(b,))
        flag = Categorical(2, shape=(b, 1), dtype=torch.bool, device=dev)
        self.done_spec = Composite(done=flag.clone(), terminated=flag.clone(), truncated=flag.clone(), shape=(b,))
        self._seed = seed
        self._started = False
        self._fresh: dict[str, torch.Tensor] | None = None  # first observations of worlds reset within step()
        self._finished = torch.zeros(b, dtype=torch.bool, device=dev)

    def _out(self, obs: dict[str, torch.Tensor]) -> TensorDict:
        b, n = self.B, self.N
        return TensorDict({"agents": TensorDict({"observation": obs_to_vector(obs, self.dict_space).float(),
                                                 "active": self.env.acting}, batch_size=(b, n))},
                          batch_size=(b,), device=self.device)

    def _reset(self, tensordict: TensorDictBase | None = None, **kwargs) -> TensorDictBase:
        mask = None if tensordict is None else tensordict.get("_reset", None)
        partial = mask is not None and self._started and not bool(mask.all())
        if partial:
            want = mask.reshape(self.B)
            if bool((want & ~self._finished).any()):
                raise ValueError("only finished worlds can be reset one by one; reset every world instead")
            out = self._out(self.env.observe())
            self._finished &= ~want
        else:
            obs, _ = self.env.reset(seed=self._seed if not self._started else None)
            self._started = True
            self._finished.zero_()
            out = self._out(obs)
        flags = torch.zeros(self.B, 1, dtype=torch.bool, device=self.device)
        out.update({"done": flags, "terminated": flags.clone(), "truncated": flags.clone()})
        return out

    def _step(self, tensordict: TensorDictBase) -> TensorDictBase:
        a = tensordict.get(("agents", "action"))
        if a.shape != (self.B, self.N):
            raise ValueError(f"('agents', 'action') must have shape ({self.B}, {self.N}), got {tuple(a.shape)}")
        a = check_integer_tensor(a, "('agents', 'action')")  # 3.7 or True is never truncated to a class
        if bool(((a < 0) | (a >= self.K * self.K)).any()):
            raise ValueError(f"('agents', 'action') must be joint classes in [0, {self.K * self.K})")
        active = self.env.acting
        obs, reward, terminated, truncated, info = self.env.step(torch.stack([a // self.K, a % self.K], -1))
        out = self._out(obs)
        if "done_envs" in info:  # report the finished worlds' last observation; keep their first one for reset
            idx = info["done_envs"]
            final = obs_to_vector(info["final_obs"], self.dict_space).float()
            out.get("agents").get("observation")[idx] = final
            out.get("agents").get("active")[idx] = active[idx] & ~info["robot_done"][idx]
            self._finished[idx] = True
        out.set(("agents", "reward"), reward.unsqueeze(-1).float())
        done = (terminated | truncated).unsqueeze(-1)
        out.update({"done": done, "terminated": terminated.unsqueeze(-1), "truncated": truncated.unsqueeze(-1)})
        return out

    def _set_seed(self, seed: int | None) -> None:
        self._seed = seed
        self._started = False
