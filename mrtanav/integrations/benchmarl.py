"""BenchMARL task (``pip install mrtanav[benchmarl]``): run BenchMARL's algorithms on the MRTA task.

``MRTABenchMARLTask.PAPER.get_task(config={"scenario": "paper"})`` (any bundled scenario name or YAML
path in ``scenario``) gives a BenchMARL ``TaskClass`` whose environment is
:class:`~mrtanav.integrations.torchrl.MRTATorchRLEnv`: one ``agents`` group of N robots, discrete
joint actions (K^2 classes), batched and on the requested device. ``examples/benchmarl_mappo.py``
runs a short MAPPO experiment. (Named apart from the core task
:class:`mrtanav.env.tasks.mrta.MRTATask`, which is what this BenchMARL task runs.)

Evaluation. ``mrtanav eval --policy benchmarl:FILE`` (and ``make_policy("benchmarl:FILE", scenario)``)
scores a BenchMARL-trained discrete MLP actor (MAPPO, IPPO, ...) like any other policy: each robot
acts on its own observation (decentralised), deterministic actions are the argmax of the K^2 logits
(``linear * K + angular``). ``FILE`` is either

* an actor exported by :func:`export_policy` (``export_policy(experiment, "actor.safetensors")``,
  a safetensors file: the layers and, as metadata, the activation, algorithm and scenario), or
* a BenchMARL checkpoint (``<run>/checkpoints/checkpoint_<frames>.pt``, written with
  ``checkpoint_at_end`` or ``checkpoint_interval``). It is read with ``torch.load(weights_only=True)``
  (never unpickled); the activation is read from the run's CSV-logger text
  ``<run>/<run>/texts/hparams0.txt``. Without it (another logger), export the actor instead. The
  run's ``config.pkl`` is a pickle and is never read.

Only BenchMARL's ``MlpConfig`` actors (Linear layers and one activation, no norm layers) are
rebuilt; anything else is refused with the reason.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from pathlib import Path
from typing import Any

import torch
from benchmarl.environments.common import Task, TaskClass
from safetensors import safe_open
from safetensors.torch import save_file
from torchrl.data import Composite
from torchrl.envs import EnvBase

from mrtanav.env.config import ScenarioConfig
from mrtanav.env.spaces import observation_space
from mrtanav.env.task import TaskSpec
from mrtanav.integrations.gymnasium import flat_observation_space, obs_to_vector
from mrtanav.integrations.torchrl import MRTATorchRLEnv
from mrtanav.policies.base import Observation, PolicyOutput
from mrtanav.utils.files import atomic_path


class MRTABenchMARLTaskClass(TaskClass):
    """Config keys: ``scenario`` (default: the task's name in lower case with '-' for '_')."""

    def _scenario(self) -> str:
        return str(self.config.get("scenario", self.name.lower().replace("_", "-")))

    def get_env_fun(self, num_envs: int, continuous_actions: bool, seed: int | None, device: Any
                    ) -> Callable[[], EnvBase]:
        if continuous_actions:
            raise ValueError("the MRTA task has discrete actions only (Eq. 3-4); set prefer_continuous_actions=False")
        scenario = self._scenario()
        return lambda: MRTATorchRLEnv(scenario, num_envs=num_envs, seed=seed, device=device)

    def supports_continuous_actions(self) -> bool:
        return False

    def supports_discrete_actions(self) -> bool:
        return True

    def has_render(self, env: EnvBase) -> bool:
        return False

    def max_steps(self, env: EnvBase) -> int:
        return int(env.max_steps)

    def group_map(self, env: EnvBase) -> dict[str, list[str]]:
        return {"agents": [f"robot_{i}" for i in range(env.N)]}

    def observation_spec(self, env: EnvBase) -> Composite:
        spec = env.full_observation_spec_unbatched.clone()
        del spec[("agents", "active")]
        return spec

    def info_spec(self, env: EnvBase) -> Composite | None:
        return None

    def state_spec(self, env: EnvBase) -> Composite | None:
        return None

    def action_spec(self, env: EnvBase) -> Composite:
        return env.full_action_spec_unbatched

    def action_mask_spec(self, env: EnvBase) -> Composite | None:
        return None

    @staticmethod
    def env_name() -> str:
        return "mrtanav"


class MRTABenchMARLTask(Task):
    """The bundled scenarios most used for MRTA experiments (any other: ``scenario`` in the config)."""

    PAPER = None
    PAPER_RANDOM_GOALS = None
    SCALE_4 = None
    DENSE_4 = None

    @staticmethod
    def associated_class() -> type[TaskClass]:
        return MRTABenchMARLTaskClass


FORMAT = "mrtanav-benchmarl-actor/1"
ACTIVATIONS = ("Tanh", "ReLU", "ELU", "LeakyReLU", "GELU", "SiLU")
_LAYER = re.compile(r"^(\d+)\.(weight|bias)$")


def _mlp_layers(state: dict[str, Any], prefix: str, where: str) -> list[tuple[torch.Tensor, torch.Tensor]]:
    """The (weight, bias) of each Linear of a BenchMARL MLP actor, whose parameters are the
    entries ``PREFIX<i>.weight`` / ``PREFIX<i>.bias`` (i = 0, 2, 4, ...: Linear, activation, ...)."""
    found: dict[int, dict[str, torch.Tensor]] = {}
    for key, value in state.items():
        if not key.startswith(prefix) or key[len(prefix):].startswith("__"):
            continue
        m = _LAYER.match(key[len(prefix):])
        if m is None or not isinstance(value, torch.Tensor):
            raise ValueError(f"{where}: {key!r} is not a Linear layer of an MLP actor (only BenchMARL's MlpConfig "
                             "with Linear layers and no norm layers is supported)")
        found.setdefault(int(m.group(1)), {})[m.group(2)] = value.detach().to("cpu", torch.float32)
    if not found:
        raise ValueError(f"{where}: no MLP actor parameters ({prefix}<i>.weight) found")
    if sorted(found) != list(range(0, 2 * len(found), 2)) or any(len(v) != 2 for v in found.values()):
        raise ValueError(f"{where}: the actor's layers {sorted(found)} are not Linear, activation, Linear, ...")
    return [(found[i]["weight"], found[i]["bias"]) for i in sorted(found)]


class BenchMARLPolicy:
    """A BenchMARL MLP actor on the ``mrta`` task: robot n's observation (flattened as the TorchRL
    adapter does) -> K^2 logits (``linear * K + angular``); shared parameters (weights (out, in))
    or one network per robot (weights (N, out, in), BenchMARL's ``share_policy_params=False``)."""

    task = TaskSpec("mrta")
    n_goals_input = None

    def __init__(self, layers: list[tuple[torch.Tensor, torch.Tensor]], activation: str, scenario: ScenarioConfig,
                 name: str = "benchmarl", description: str | None = None, device: str | torch.device = "cpu"):
        if activation not in ACTIVATIONS:
            raise ValueError(f"activation {activation!r} is not one of {ACTIVATIONS}")
        self.dict_space = observation_space(scenario)
        d, k, n = int(flat_observation_space(self.dict_space).shape[0]), scenario.task.K, scenario.n_robots
        w0, wl = layers[0][0], layers[-1][0]
        if w0.ndim == 3 and w0.shape[0] != n:
            raise ValueError(f"the actor has one network per robot for {w0.shape[0]} robots; "
                             f"scenario {scenario.name} has {n}")
        if w0.shape[-1] != d or wl.shape[-2] != k * k:
            raise ValueError(f"the actor maps {w0.shape[-1]} inputs to {wl.shape[-2]} classes; scenario "
                             f"{scenario.name} gives {d} and needs {k * k} (K = {k}): train it on a scenario "
                             "with the same N, G, q, beams and K")
        self.layers = [(w.to(device), b.to(device)) for w, b in layers]
        self.activation = getattr(torch.nn.functional, {"Tanh": "tanh", "ReLU": "relu", "ELU": "elu",
                                                        "LeakyReLU": "leaky_relu", "GELU": "gelu",
                                                        "SiLU": "silu"}[activation])
        self.K = k
        self.name = name
        self.description = description or f"BenchMARL MLP actor ({activation})"

    def logits(self, flat: torch.Tensor) -> torch.Tensor:
        """(B, N, D) flat observations -> (B, N, K^2) logits."""
        x = flat
        for i, (w, b) in enumerate(self.layers):
            x = torch.einsum("bni,noi->bno", x, w) + b if w.ndim == 3 else x @ w.T + b
            if i < len(self.layers) - 1:
                x = self.activation(x)
        return x

    @torch.no_grad()
    def act(self, obs: Observation, deterministic: bool = True) -> PolicyOutput:
        w = self.layers[0][0]
        logits = self.logits(obs_to_vector(obs, self.dict_space).to(w.device, torch.float32))
        joint = logits.argmax(-1) if deterministic else torch.distributions.Categorical(logits=logits).sample()
        device = next(iter(obs.values())).device
        return PolicyOutput(torch.stack([joint // self.K, joint % self.K], -1).to(device))


def export_policy(experiment: Any, path: str | Path) -> Path:
    """Write the actor of a BenchMARL ``experiment`` (discrete actions, ``MlpConfig``, group
    ``agents``) as a safetensors file that ``--policy benchmarl:PATH`` loads; returns ``path``."""
    path = Path(path)
    model = experiment.model_config
    if type(model).__name__ != "MlpConfig" or model.layer_class is not torch.nn.Linear or model.norm_class is not None:
        raise ValueError(f"export_policy: only MlpConfig actors with Linear layers and no norm are supported, "
                         f"got {model!r}")
    activation = model.activation_class.__name__
    if activation not in ACTIVATIONS or model.activation_kwargs:
        raise ValueError(f"export_policy: activation {activation} {model.activation_kwargs or ''} is not one of "
                         f"{ACTIVATIONS} (default arguments)")
    if getattr(experiment, "continuous_actions", False):
        raise ValueError("export_policy: the experiment has continuous actions; the MRTA task's are discrete")
    layers = _mlp_layers(dict(experiment.policy.state_dict()), "module.0.module.0.mlp.params.", "export_policy")
    tensors = {f"layers.{2 * i}.{part}": t.contiguous() for i, (w, b) in enumerate(layers)  # numbered as BenchMARL does
               for part, t in (("weight", w), ("bias", b))}
    meta = {"format": FORMAT, "activation": activation,
            "algorithm": str(getattr(experiment, "algorithm_name", type(experiment.algorithm).__name__)),
            "scenario": str(experiment.task.config.get("scenario", ""))}
    path.parent.mkdir(parents=True, exist_ok=True)
    with atomic_path(path, suffix=".safetensors") as tmp:
        save_file(tensors, str(tmp), metadata=meta)
    return path


def _load_exported(path: Path) -> tuple[list[tuple[torch.Tensor, torch.Tensor]], str, str]:
    with safe_open(str(path), framework="pt") as f:
        meta = f.metadata() or {}
        if meta.get("format") != FORMAT:
            raise ValueError(f"{path}: not an actor written by mrtanav.integrations.benchmarl.export_policy "
                             f"(format {meta.get('format')!r}, want {FORMAT!r})")
        state = {k[len("layers."):]: f.get_tensor(k) for k in f.keys()}
    about = f"BenchMARL {meta.get('algorithm', '?')} MLP actor from {path} (trained on {meta.get('scenario') or '?'}"
    return _mlp_layers(state, "", str(path)), meta.get("activation", ""), about


def _checkpoint_activation(path: Path) -> str:
    """The actor's activation, from the run's CSV-logger text (``<run>/<run>/texts/hparams0.txt``)."""
    run = path.parent.parent
    hparams = run / run.name / "texts" / "hparams0.txt"
    if not hparams.is_file():
        raise ValueError(f"{path}: cannot tell the actor's activation: {hparams} is missing (BenchMARL writes it with "
                         "its csv logger); export the actor with mrtanav.integrations.benchmarl.export_policy("
                         "experiment, 'actor.safetensors') and pass that file")
    lines = {k.strip(): v for k, _, v in (ln.partition(":") for ln in hparams.read_text("utf-8").splitlines())}
    if lines.get("model_name", "").strip() != "mlp" or lines.get("continuous_actions", "").strip() != "False":
        raise ValueError(f"{path}: only discrete-action runs with BenchMARL's mlp model are supported ({hparams})")
    config = lines.get("model_config", "")
    m = re.search(r"'activation_class': <class 'torch\.nn\.modules\.activation\.(\w+)'>", config)
    if m is None or "'norm_class': None" not in config or "'activation_kwargs': None" not in config:
        raise ValueError(f"{path}: the actor of {hparams} is not a plain MLP "
                         f"(one activation of {ACTIVATIONS}, no norm)")
    return m.group(1)


def load_benchmarl_policy(path: str | Path, scenario: ScenarioConfig, device: str | torch.device = "cpu"
                          ) -> BenchMARLPolicy:
    """A BenchMARL actor (an :func:`export_policy` file or a checkpoint ``.pt``) as a policy, nothing unpickled."""
    path = Path(path)
    if path.suffix == ".safetensors":
        try:
            layers, activation, about = _load_exported(path)
        except (OSError, RuntimeError) as err:  # safetensors' own errors subclass these
            raise ValueError(f"{path}: not a safetensors file ({err})") from None
    else:
        try:
            state = torch.load(path, map_location="cpu", weights_only=True)
        except Exception as err:  # noqa: BLE001 - anything a hostile or broken file raises
            raise ValueError(f"{path}: not a BenchMARL checkpoint readable with torch.load(weights_only=True) "
                             f"({str(err).splitlines()[0] if str(err) else type(err).__name__})") from None
        if not isinstance(state, dict) or not isinstance(state.get("loss_agents"), dict):
            raise ValueError(f"{path}: not a BenchMARL experiment checkpoint (no 'loss_agents' entry: the group "
                             "must be 'agents')")
        layers = _mlp_layers(state["loss_agents"], "actor_network_params.module.0.mlp.params.", str(path))
        activation = _checkpoint_activation(path)
        about = f"BenchMARL MLP actor from checkpoint {path} (run {path.parent.parent.name}"
    return BenchMARLPolicy(layers, activation, scenario, name=path.stem, device=device,
                           description=f"{about}; {activation}); argmax actions")
