"""Typed, validated training configuration (YAML under ``configs/``; bundled: ``paper``, ``fast``).

Symbols follow the paper's Table 2: ``rollout_steps`` is T^th, ``lam`` is lambda, ``gamma``,
``epochs`` E, ``clip_eps`` epsilon, ``c1``, ``c2`` and ``lr`` l_r. The environment constants of
Table 2 (q, T_max, E_g, r_terminal, w_g, w_oth1, w_oth2, w_t, R) are scenario values, set in the
``env.overrides`` mapping on top of a bundled or custom scenario.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from mrtanav.env.assignment import MODES
from mrtanav.env.config import ScenarioConfig, load_scenario
from mrtanav.env.tasks.navigation import NavigationRewardConfig
from mrtanav.policies.fast_network import FastNetworkConfig
from mrtanav.policies.methods import METHODS, get_method, trainable_methods
from mrtanav.policies.networks import NetworkConfig
from mrtanav.policies.set_network import SetNetworkConfig
from mrtanav.policies.shield_tables import ShieldConfig
from mrtanav.sim.accel import resolve_compile
from mrtanav.utils.config import ConfigError, from_dict, spec, to_dict
from mrtanav.utils.yamlio import parse_yaml, read_yaml_file

CONFIG_DIR = Path(__file__).resolve().parent.parent / "configs"


@dataclass(frozen=True)
class MixGroupConfig:
    """One more group of environments trained on at the same time (``env.mix``): its scenario,
    its own overrides (on top of ``env.overrides``) and how many environments it runs."""

    scenario: str = spec("paper", doc="bundled scenario name or YAML path")
    overrides: dict[str, Any] = spec(default_factory=dict, doc="flat scenario overrides for this group only")
    num_envs: int = spec(10, range=(1, 1_000_000))


@dataclass(frozen=True)
class EnvConfig:
    """Which scenario to train on, and how many environments run in parallel. ``mix`` adds groups
    of other scenarios (e.g. other team sizes) that every iteration collects from as well (methods
    whose network takes any N only)."""

    scenario: str = spec("paper", doc="bundled scenario name or YAML path")
    overrides: dict[str, Any] = spec(default_factory=dict, doc="flat scenario overrides (q, T_max, E_g, ...)")
    num_envs: int = spec(10, range=(1, 1_000_000))
    compile: bool | None = spec(None, doc="torch.compile the lidar scan: true, false or null (by size: from "
                                        "2^18 readings per scan; mrtanav.sim.accel)")
    assignment: str = spec("index", choices=MODES, doc="method long only: goal pre-assignment")
    navigation_reward: NavigationRewardConfig = field(default_factory=NavigationRewardConfig)
    mix: list[MixGroupConfig] = spec(default_factory=list, doc="more scenario groups trained on at once (any-n)")


@dataclass(frozen=True)
class PPOConfig:
    """PPO, Algorithm 1 (Sec. 4.2, Table 2)."""

    rollout_steps: int = spec(1100, range=(1, 1_000_000), doc="T^th: steps per env per iteration")
    gamma: float = spec(0.98, range=(0.0, 1.0))
    lam: float = spec(0.92, range=(0.0, 1.0), doc="GAE lambda")
    epochs: int = spec(10, range=(1, 1000), doc="E")
    clip_eps: float = spec(0.2, range=(0.0, 10.0), doc="epsilon of the clipped surrogate")
    c1: float = spec(5.0, range=(0.0, 1e6), doc="value loss weight")
    c2: float = spec(0.01, range=(0.0, 1e6), doc="entropy bonus weight")
    lr: float = spec(5e-5, range=(0.0, 1.0), doc="Adam learning rate l_r")
    lr_schedule: str = spec("constant", choices=("constant", "linear"), doc="linear: decay to lr_final")
    lr_final: float = spec(0.0, range=(0.0, 1.0), doc="learning rate at the last iteration (linear)")
    adam_eps: float = spec(1e-7, range=(0.0, 1.0), doc="Adam epsilon (authors' Keras default)")
    minibatch_size: int = spec(256, range=(1, 10_000_000))
    microbatch_size: int = spec(128, range=(1, 10_000_000),
                                doc="compute chunk inside a minibatch (gradients accumulated; speed only)")
    max_grad_norm: float | None = spec(None, range=(0.0, 1e9), doc="global gradient-norm clip; null = off")
    reward_scale: float = spec(1.0, range=(1e-9, 1e9), doc="rewards are multiplied by this for learning")
    bootstrap_truncated: bool = spec(True, doc="bootstrap V(final obs) at T_max time-outs")
    shield: bool = spec(False, doc="act and learn behind the action shield: masked joint logits (docs/shield.md); "
                                   "discrete methods only")
    shield_penalty: float = spec(0.0, range=(0.0, 1e6), doc="with shield: reward - this where the shield vetoed "
                                                            "the policy's own first choice")
    shield_imitation: float = spec(0.0, range=(0.0, 1e3), doc="with shield: loss + this x -log(the unmasked "
                                   "policy's probability of the admissible classes), so the policy learns "
                                   "to need the shield less (docs/shield.md)")
    value_norm: bool = spec(False, doc="normalise the value targets by running return statistics (MAPPO's "
                                       "ValueNorm); networks with value_mean / value_var buffers only")
    value_norm_decay: float = spec(0.9, range=(0.0, 1.0), doc="with value_norm: weight of the old statistics "
                                                                "per iteration")
    ref_kl: float = spec(0.0, range=(0.0, 1e3), doc="weight of KL(pi || pi_ref) in the loss, pi_ref = the frozen "
                                                     "run.init_from policy (e.g. a distilled one); needs init_from")
    ref_kl_final: float = spec(0.0, range=(0.0, 1e3), doc="the weight at the run's end (linear from ref_kl, as the "
                                                           "learning rate decays)")


@dataclass(frozen=True)
class RunConfig:
    """Budget, seed, device and bookkeeping."""

    total_steps: int = spec(20_000_000, range=(1, 10**13), doc="robot-steps (samples) to collect")
    seed: int = spec(0, range=(0, 2**63 - 1))
    device: str = spec("cpu", choices=("cpu", "cuda", "auto"))
    threads: int | None = spec(None, range=(1, 1024),
                               doc="CPU threads; null = mrtanav's default (1 or $MRTANAV_THREADS, docs/threads.md)")
    checkpoint_every: int = spec(10, range=(1, 10**9), doc="iterations between checkpoints")
    init_from: str | None = spec(None, doc="start from these weights (a policy or checkpoint file); optimizer fresh")
    init_exclude: list[str] = spec(default_factory=list,
                                   doc="with init_from: parameter-name prefixes left at their fresh initialisation")
    init_only: list[str] = spec(default_factory=list,
                                doc="with init_from: copy only parameters with these name prefixes (they must exist "
                                    "with the same shapes in both networks; e.g. the lidar encoder of another kind)")


@dataclass(frozen=True)
class LongNetworkConfig:
    """Long et al.'s network (method ``long``): the actor's mean heads and initial log-std."""

    squash: bool = spec(False, doc="sigmoid / tanh means as Long et al. (true) or linear means, clipped (false)")
    log_std_init: float = spec(-0.5, range=(-10.0, 5.0))


@dataclass(frozen=True)
class TrainConfig:
    name: str = spec("custom")
    description: str = spec("")
    method: str = spec("mrta", doc="a registered method (mrtanav.policies.methods): mrta = the paper's networks on "
                                   "the MRTA task; long = Long et al., pre-assigned goals")
    env: EnvConfig = field(default_factory=EnvConfig)
    ppo: PPOConfig = field(default_factory=PPOConfig)
    network: NetworkConfig = field(default_factory=NetworkConfig)
    long_network: LongNetworkConfig = field(default_factory=LongNetworkConfig)
    set_network: SetNetworkConfig = field(default_factory=SetNetworkConfig)
    fast_network: FastNetworkConfig = field(default_factory=FastNetworkConfig)
    run: RunConfig = field(default_factory=RunConfig)
    # the action shield that ppo.shield and a DAgger stage's imitation.shield act behind (docs/shield.md);
    # evaluation behind the same settings: --baseline-config FILE with a shield: section
    shield: ShieldConfig = field(default_factory=ShieldConfig)
    resolved_scenario: dict[str, Any] | None = spec(
        None, doc="every value of the scenario this run trains on (written when a run starts); when given, the "
                  "named scenario with its overrides must still resolve to exactly these values")
    resolved_mix: list[dict[str, Any]] | None = spec(
        None, doc="the same for every env.mix group (written when a run starts)")

    def __post_init__(self) -> None:
        if self.ppo.shield_imitation > 0 and not self.ppo.shield:
            raise ConfigError(f"ppo.shield_imitation: {self.ppo.shield_imitation} needs ppo.shield: true (it is the "
                              "unmasked policy's mass on the classes the shield admits)")
        if self.method not in trainable_methods():
            raise ConfigError(f"method: {self.method!r} is not a registered method; choose one of "
                              f"{trainable_methods()}")

    def scenario(self) -> ScenarioConfig:
        """The validated scenario with ``env.overrides`` applied."""
        return _scenario_with(self.env.scenario, self.env.overrides, "env")

    def mix_scenarios(self) -> list[ScenarioConfig]:
        """The validated scenario of every ``env.mix`` group (``env.overrides``, then its own)."""
        return [_scenario_with(g.scenario, {**self.env.overrides, **g.overrides}, f"env.mix[{i}]")
                for i, g in enumerate(self.env.mix)]

    def groups(self) -> list[tuple[ScenarioConfig, int]]:
        """(scenario, environments) of every group the trainer runs: the main one, then ``env.mix``."""
        return [(self.scenario(), self.env.num_envs)] + [
            (scen, g.num_envs) for scen, g in zip(self.mix_scenarios(), self.env.mix)]

    def resolved(self) -> TrainConfig:
        """This config with ``resolved_scenario`` (and ``resolved_mix``) filled in and
        ``env.compile`` decided (what run records store)."""
        scen = self.scenario()
        compile_ = resolve_compile(self.env.compile, self.env.num_envs, scen.n_robots, scen.lidar.beams)
        mix = [to_dict(s) for s in self.mix_scenarios()] or None
        return replace(self, resolved_scenario=to_dict(scen), resolved_mix=mix, env=replace(self.env, compile=compile_))

    def method_object(self):  # noqa: ANN201 - a mrtanav.policies.methods.Method
        return get_method(self.method)

    def with_run(self, **changes: Any) -> TrainConfig:
        """A copy with ``run`` fields replaced (``None`` values are ignored), validated."""
        run = {k: v for k, v in changes.items() if v is not None}
        return from_dict(TrainConfig, {**to_dict(self), "run": {**to_dict(self.run), **run}})


def _scenario_with(name: str, overrides: dict[str, Any], where: str) -> ScenarioConfig:
    """Scenario ``name`` with ``overrides``; an error names ``<where>.scenario`` or ``<where>.overrides``."""
    try:
        base = load_scenario(name)
    except ConfigError as err:
        raise ConfigError(f"{where}.scenario: {err}") from None
    try:
        return load_scenario(base, **overrides)
    except ConfigError as err:
        raise ConfigError(f"{where}.overrides: {err}") from None


def config_names() -> list[str]:
    return sorted(p.stem for p in CONFIG_DIR.glob("*.yaml"))


def read_train_config_data(config: str | Path) -> dict[str, Any]:
    """The raw mapping of a bundled config name or YAML path (``name`` defaults to the file's stem)."""
    path = Path(config)
    if not path.suffix and (CONFIG_DIR / f"{config}.yaml").exists():
        path = CONFIG_DIR / f"{config}.yaml"
    if not path.exists():
        raise ConfigError(f"training config {str(config)!r} is neither a file nor a bundled name; "
                          f"bundled: {config_names()}")
    data = read_yaml_file(path, "training config")
    data.setdefault("name", path.stem)
    return data


def parse_set(item: str) -> tuple[str, Any]:
    """``--set key=value``: the key and the value read as YAML (numbers such as ``3e-4`` included)."""
    key, sep, text = item.partition("=")
    key = key.strip()
    if not sep or not key:
        raise ConfigError(f"--set {item!r}: expected key=value, e.g. ppo.lr=3e-4")
    for number in (int, float):
        try:
            return key, number(text)
        except ValueError:
            pass
    return key, parse_yaml(text, f"--set {key}") if text.strip() else text


def apply_sets(data: dict[str, Any], items: list[str]) -> dict[str, Any]:
    """``data`` (a config mapping) with each ``--set a.b.c=value`` applied; the keys and values
    are validated afterwards like the YAML's (an unknown key is refused naming it)."""
    return set_keys(data, dict(parse_set(item) for item in items), "--set")


def set_keys(data: dict[str, Any], values: dict[str, Any], where: str = "set") -> dict[str, Any]:
    """A copy of ``data`` with every dotted key of ``values`` (``ppo.lr``) set; validated later."""
    out = copy.deepcopy(data)
    for key, value in values.items():
        node, parts = out, str(key).split(".")
        for i, part in enumerate(parts[:-1]):
            node = node.setdefault(part, {})
            if not isinstance(node, dict):
                raise ConfigError(f"{where} {key}: {'.'.join(parts[:i + 1])} is not a section")
        node[parts[-1]] = copy.deepcopy(value)
    return out


def load_train_config(config: str | Path | dict | TrainConfig) -> TrainConfig:
    """Load a training config by bundled name (``paper``, ``fast``), YAML path or dict; the
    scenario and its overrides are validated too."""
    if isinstance(config, TrainConfig):
        cfg = config
    else:
        cfg = from_dict(TrainConfig, config if isinstance(config, dict) else read_train_config_data(config))
    scen = cfg.scenario()  # validate the scenario and overrides now, not at the first step
    if cfg.resolved_scenario is not None and _filled(cfg.resolved_scenario) != to_dict(scen):
        from mrtanav.train.diff import differences

        diff = differences(_filled(cfg.resolved_scenario), to_dict(scen), "resolved_scenario.", ("recorded", "now"))
        raise ConfigError(f"env.scenario {cfg.env.scenario!r} no longer resolves to the recorded resolved_scenario: "
                          + "; ".join(diff[:4]))
    _check_mix(cfg, scen)
    if cfg.ppo.microbatch_size > cfg.ppo.minibatch_size:
        cfg = replace(cfg, ppo=replace(cfg.ppo, microbatch_size=cfg.ppo.minibatch_size))
    return cfg


def _filled(recorded: dict[str, Any]) -> dict[str, Any]:
    """A recorded resolved scenario with the keys added to scenarios since it was written set to
    their defaults (each new key's default keeps the earlier behaviour), so old records still match."""
    try:
        return to_dict(from_dict(ScenarioConfig, recorded))
    except ConfigError as err:
        raise ConfigError(f"resolved_scenario: {err}") from None


def _check_mix(cfg: TrainConfig, main: ScenarioConfig) -> None:
    """``env.mix`` needs an any-N method, groups that share q, beams and K, and its record to match."""
    if not cfg.env.mix:
        if cfg.resolved_mix:
            raise ConfigError("resolved_mix is recorded but env.mix is empty")
        return
    if not cfg.method_object().any_n:
        raise ConfigError(f"env.mix: method {cfg.method!r} has a network of fixed N; mixing scenarios needs "
                          f"an any-N method ({sorted(k for k, m in METHODS.items() if m.any_n)})")
    mix = cfg.mix_scenarios()
    key = (main.observation.q, main.lidar.beams, main.task.K)
    for i, scen in enumerate(mix):
        if (scen.observation.q, scen.lidar.beams, scen.task.K) != key:
            raise ConfigError(f"env.mix[{i}]: scenario {scen.name!r} has (q, beams, K) = "
                              f"{(scen.observation.q, scen.lidar.beams, scen.task.K)}; the main scenario has {key}")
    if cfg.resolved_mix is not None and [_filled(r) for r in cfg.resolved_mix] != [to_dict(s) for s in mix]:
        raise ConfigError("env.mix no longer resolves to the recorded resolved_mix (a scenario file changed)")
