"""Training configs: the bundled ones are what they claim, bad values are refused by name."""

import pytest

from mrtanav.train.config import load_train_config
from mrtanav.utils.config import ConfigError


def test_paper_config_is_table_2():
    cfg = load_train_config("paper")
    p, s = cfg.ppo, cfg.scenario()
    assert (p.rollout_steps, p.lam, p.gamma, p.epochs, p.clip_eps, p.c1, p.c2, p.lr) == \
        (1100, 0.92, 0.98, 10, 0.2, 5.0, 0.01, 5e-5)
    assert (s.observation.q, s.task.T_max, s.goals.E_g, s.task.R, s.task.K) == (5, 120.0, 50, 0.2, 17)
    r = s.reward
    assert (r.r_terminal, r.w_g, r.w_oth1, r.w_oth2, r.w_t) == (15.0, 200.0, 3.5, 3.409, -5.0)
    assert (cfg.env.num_envs, s.n_robots, p.minibatch_size, cfg.network.laser_width) == (10, 2, 256, 128)
    assert p.lr_schedule == "constant" and p.max_grad_norm is None


def test_fast_config_loads():
    cfg = load_train_config("fast")
    assert cfg.name == "fast" and cfg.scenario().n_robots == 2


@pytest.mark.parametrize("data,needle", [
    ({"ppo": {"epoch": 3}}, "unknown key 'ppo.epoch'"),
    ({"ppo": {"epochs": "ten"}}, "ppo.epochs: expected an integer, got 'ten'"),
    ({"ppo": {"gamma": 1.5}}, "ppo.gamma: 1.5 is out of range; allowed [0.0, 1.0]"),
    ({"ppo": {"lr_schedule": "cosine"}}, "ppo.lr_schedule: 'cosine' is not allowed; choose one of"),
    ({"run": {"device": "tpu"}}, "run.device: 'tpu' is not allowed"),
    ({"env": {"num_envs": 0}}, "env.num_envs: 0 is out of range"),
    ({"env": {"overrides": {"T_maxx": 3}}}, "unknown override 'T_maxx'"),
    ({"env": {"scenario": "nowhere"}}, "nowhere"),
    ({"network": {"laser_width": 0}}, "network.laser_width: 0 is out of range"),
])
def test_bad_values_are_refused_by_name(data, needle):
    with pytest.raises(ConfigError) as err:
        load_train_config(data)
    assert needle in str(err.value)


def test_unknown_config_name():
    names = (r"bundled: \['any-n', 'any-n-worlds', 'fast', 'fast-any-n', 'fast-any-n-mix', 'long', 'long-stage2', "
             r"'long-stage3', 'paper'\]")
    with pytest.raises(ConfigError, match=names):
        load_train_config("papr")


def test_with_run_overrides_and_validates():
    cfg = load_train_config("fast").with_run(total_steps=1000, seed=7)
    assert (cfg.run.total_steps, cfg.run.seed) == (1000, 7)
    with pytest.raises(ConfigError, match="run.seed"):
        cfg.with_run(seed=-1)


def test_records_written_before_a_scenario_key_existed_still_load():
    """A run record lacks keys added to scenarios later (e.g. reward.progress_goal); they take their
    defaults, which keep the earlier behaviour, so old checkpoints and shipped configs still load."""
    from mrtanav.utils.config import to_dict

    cfg = load_train_config("fast").resolved()
    data = to_dict(cfg)
    del data["resolved_scenario"]["reward"]["progress_goal"]
    assert load_train_config(data).resolved_scenario["reward"] == {
        k: v for k, v in cfg.resolved_scenario["reward"].items() if k != "progress_goal"}
    data["resolved_scenario"]["reward"]["w_g"] = 1.0  # a recorded value that differs is still refused
    with pytest.raises(ConfigError, match="reward.w_g"):
        load_train_config(data)
