"""Stable-Baselines3 on the adapter: SB3's checker, a seeded PPO run that learns, dead steps
dropped from the update, and the trained model evaluated by mrtanav (Python and ``sb3:`` spec)."""

import numpy as np
import pytest
from stable_baselines3 import PPO
from stable_baselines3.common.env_checker import check_env as sb3_check_env

from mrtanav.env.config import load_scenario
from mrtanav.eval.run import evaluate
from mrtanav.integrations.gymnasium import MRTAJointEnv, MRTAVectorEnv
from mrtanav.integrations.sb3 import ActiveRolloutBuffer, SB3Policy, SB3VecEnv, load_sb3_zip, make_sb3_env
from mrtanav.policies.registry import make_policy
from tests.conftest import fixed_scenario


def _ppo(venv, seed=0):
    return PPO("MlpPolicy", venv, n_steps=32, batch_size=128, n_epochs=2, seed=seed, device="cpu",
               rollout_buffer_class=ActiveRolloutBuffer, rollout_buffer_kwargs={"venv": venv},
               policy_kwargs={"net_arch": [32]})


def test_sb3_checker_passes_on_the_joint_view():
    sb3_check_env(MRTAJointEnv("paper", seed=0), warn=False)


def _greedy_reward_per_step(model, scen, steps=400):
    """The mean reward per robot-step of the model's deterministic actions on 8 seeded worlds."""
    venv = SB3VecEnv(MRTAVectorEnv(scen, num_worlds=8, seed=123))
    obs, total = venv.reset(), 0.0
    for _ in range(steps):
        obs, r, _, _ = venv.step(model.predict(obs, deterministic=True)[0])
        total += float(np.sum(r))
    return total / (steps * 8)


@pytest.mark.slow
def test_ppo_learns_and_its_model_evaluates(tmp_path):
    """A seeded easy setting (one robot, one random goal, 30 s episodes): 24,576 steps of SB3's PPO
    raise the greedy policy's reward per step from about -2.2 to -1.3 (seeds 0 and 1 here: +0.88 and
    +1.09). The margin asked, +0.4, is out of reach of a learner that does not learn (no update
    gives exactly +0; a wrong-signed update lowers it)."""
    easy = load_scenario("scale-2", n_robots=1, n_goals=1, T_max=30.0)
    venv = SB3VecEnv(MRTAVectorEnv(easy, num_worlds=8, seed=0))
    model = PPO("MlpPolicy", venv, n_steps=64, batch_size=256, n_epochs=4, seed=0, device="cpu", learning_rate=1e-3,
                rollout_buffer_class=ActiveRolloutBuffer, rollout_buffer_kwargs={"venv": venv},
                policy_kwargs={"net_arch": [64]})
    before = _greedy_reward_per_step(model, easy)
    model.learn(total_timesteps=24_576)
    after = _greedy_reward_per_step(model, easy)
    print(f"SB3 PPO greedy reward per step: {before:.3f} -> {after:.3f}")
    assert np.isfinite(model.logger.name_to_value["train/value_loss"])
    assert after >= before + 0.4
    scen = easy
    res = evaluate(SB3Policy(model, scen, name="sb3-ppo"), scen, 0.02, tmp_path / "py", num_envs=2, seed=0)
    assert res["method"] == "sb3-ppo" and res["episodes"] >= 1 and (tmp_path / "py" / "report.html").is_file()
    model.save(tmp_path / "model.zip")
    loaded = load_sb3_zip(tmp_path / "model.zip", scen)  # never unpickled: weights_only + plain JSON
    obs = np.random.default_rng(0).uniform(-1, 1, (16, venv.observation_space.shape[0])).astype(np.float32)
    np.testing.assert_array_equal(loaded.policy.predict(obs, deterministic=True)[0],
                                  model.predict(obs, deterministic=True)[0])
    policy, about = make_policy(f"sb3:{tmp_path / 'model.zip'}", scen)
    assert isinstance(policy, SB3Policy) and "Stable-Baselines3" in about


def test_dead_steps_never_reach_the_update():
    # robot 0 parks at once; robot 1 drives: every step after the first, robot 0's slot is dead
    scen = fixed_scenario([(-1.0, 0.0, 0.0), (1.5, 1.5, 0.0)], [(-0.9, 0.0), (-1.5, -1.5)], T_max=20.0)
    venv = SB3VecEnv(MRTAVectorEnv(scen, num_worlds=2, seed=0))
    model = _ppo(venv)
    model.learn(total_timesteps=32 * 4)
    buf = model.rollout_buffer
    assert buf.active.shape == (32, 4)
    assert buf.active_samples < 32 * 4  # some samples are dead
    n = sum(len(batch.actions) for batch in buf.get(batch_size=16))
    assert n == buf.active_samples
    flat_active = buf.active.swapaxes(0, 1).reshape(-1)  # the order of swap_and_flatten (env-major)
    assert not flat_active.all()


def test_sb3_spec_errors_are_clear(tmp_path):
    scen = load_scenario("paper-test")
    with pytest.raises(ValueError, match="no such file"):
        make_policy(f"sb3:{tmp_path / 'missing.zip'}", scen)
    bad = tmp_path / "bad.zip"
    bad.write_bytes(b"not a zip")
    with pytest.raises(ValueError, match="not a Stable-Baselines3 model zip"):
        make_policy(f"sb3:{bad}", scen)


def test_sb3s_own_ppo_runs_on_gym_make_and_on_make_sb3_env():
    """What an SB3 user types first: ``PPO("MlpPolicy", env)`` with no other argument, on the
    registered joint view (centralised) and on :func:`make_sb3_env` (one shared policy per robot)."""
    import gymnasium

    env = gymnasium.make("mrtanav/MRTA-v0", scenario="paper-test")
    model = PPO("MlpPolicy", env, n_steps=64, batch_size=64, n_epochs=1, seed=0, device="cpu")
    model.learn(256)
    assert model.num_timesteps >= 256
    venv = make_sb3_env("paper-test", num_worlds=2, seed=0)
    assert isinstance(venv, SB3VecEnv) and venv.num_envs == 4
    model = PPO("MlpPolicy", venv, n_steps=64, batch_size=64, n_epochs=1, seed=0, device="cpu",
                rollout_buffer_class=ActiveRolloutBuffer, rollout_buffer_kwargs={"venv": venv})
    model.learn(256)
    assert model.num_timesteps >= 256


def test_a_gymnasium_vector_env_is_refused_by_sb3_itself():
    """Why make_sb3_env exists: SB3 takes its own VecEnv or a gymnasium.Env, never a Gymnasium VectorEnv."""
    with pytest.raises(ValueError, match="not a Gymnasium environment"):
        PPO("MlpPolicy", MRTAVectorEnv("paper-test", num_worlds=1, seed=0), device="cpu")
