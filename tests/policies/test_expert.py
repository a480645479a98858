"""The ``expert`` (mrtanav/policies/expert.py) by behaviour, in hand-made worlds:

* a two-robot corridor swap and a four-robot door crossing that ``hungarian-orca`` (straight-line
  Hungarian assignment fixed at the start) cannot finish and the expert finishes;
* a jam resolved by a goal exchange alone (periodic re-assignment off, crossing targets forced);
* the expert's goals stay unique at every step, its actions are class indices of the action set
  and respect the acceleration limits, and it labels states it never drove into.
"""

import dataclasses

import torch

from mrtanav.env.config import load_scenario
from mrtanav.env.privileged import PrivilegedState, privileged_state
from mrtanav.env.vec_env import BatchedEnv
from mrtanav.policies.expert import Expert, ExpertConfig, ExpertMemory, ExpertPolicy
from mrtanav.policies.registry import make_policy

ARENA = {"xmin": -2.0, "xmax": 2.0, "ymin": -1.0, "ymax": 1.0, "wall_thickness": 0.15}


def _world(name: str, arena: dict, boxes: list, starts: list, goals: list, t_max: float) -> dict:
    return {"name": name, "description": "hand-made test world", "n_robots": len(starts),
            "geometry": {"arena": arena, "boxes": boxes}, "task": {"T_max": t_max},
            "starts": {"mode": "fixed", "poses": starts}, "goals": {"mode": "fixed", "positions": goals, "E_g": 1},
            "lidar": {"noise_std": 0.0}}


def corridor_swap(t_max: float = 60.0):
    """Two 0.9 m corridors (too narrow for two robots side by side) joined by a 0.8 m one. Each
    goal lies straight across the dividing wall from the *other* robot's start, so the straight-
    line Hungarian assignment sends both robots round through the junction, head-on."""
    return load_scenario(_world("corridor-swap", ARENA, [[-0.4, 0.0, 1.6, 0.1]],
                                [[-1.5, 0.55, 0.0], [0.0, -0.55, 0.0]], [[-1.5, -0.55], [0.0, 0.55]], t_max))


def straight_corridor(t_max: float = 60.0):
    """One 0.8 m corridor, a robot near each end facing the other, a goal behind each robot."""
    arena = {"xmin": -2.0, "xmax": 2.0, "ymin": -0.4, "ymax": 0.4, "wall_thickness": 0.15}
    return load_scenario(_world("straight-corridor", arena, [], [[-1.0, 0.0, 0.0], [1.0, 0.0, 3.14159]],
                                [[-1.6, 0.0], [1.6, 0.0]], t_max))


def door_crossing(t_max: float = 60.0):
    """Two rooms joined by a 0.6 m door at the top of the wall between them; every goal lies
    straight across the wall from a robot of the other room, so the straight-line Hungarian sends
    all four robots through the door, two each way."""
    arena = {"xmin": -2.0, "xmax": 2.0, "ymin": -1.5, "ymax": 1.5, "wall_thickness": 0.15}
    starts = [[-0.45, -1.1, 0.0], [-0.45, -0.6, 0.0], [0.45, 0.1, 3.14159], [0.45, 0.6, 3.14159]]
    goals = [[0.45, -1.1], [0.45, -0.6], [-0.45, 0.1], [-0.45, 0.6]]
    return load_scenario(_world("door-crossing", arena, [[0.0, -0.3, 0.1, 1.2]], starts, goals, t_max))


def _play(policy_name: str, scenario, steps: int | None = None, check=None) -> str:
    """Run one episode of ``policy_name``; its outcome ("success", "collision", "timeout")."""
    policy, _ = make_policy(policy_name, scenario)
    env = BatchedEnv(scenario, num_envs=1, seed=0, task=policy.task)
    obs, _ = env.reset(seed=0)
    with torch.inference_mode():
        for _ in range(steps or env.max_steps):
            out = policy.act(obs)
            if check is not None:
                check(env, policy, out.actions)
            obs, _, _, _, info = env.step(out.actions)
            if "episode" in info:
                return {0: "success", 1: "collision", 2: "timeout"}[int(info["episode"]["outcome"][0])]
    return "running"


def test_corridor_swap_hungarian_orca_times_out_expert_finishes():
    sc = corridor_swap()
    assert _play("hungarian-orca", sc) == "timeout"
    assert _play("expert", sc) == "success"


def test_door_crossing_hungarian_orca_times_out_expert_finishes():
    sc = door_crossing()
    assert _play("hungarian-orca", sc) == "timeout"
    assert _play("expert", sc) == "success"


def test_a_jam_is_resolved_by_a_goal_exchange():
    # periodic re-assignment off: only a stall (step 4 of the expert) can change a target. Forced to
    # the crossing targets, the two robots meet head-on in the corridor; the jam swaps their goals
    # (TSWAP's exchange) and each drives back to the goal behind it.
    sc = straight_corridor()
    expert = Expert(sc, ExpertConfig(reassign_every=100000))
    env = BatchedEnv(sc, num_envs=1, seed=0, task="mrta")
    env.reset(seed=0)
    mem = ExpertMemory.fresh(privileged_state(env))
    mem.target = torch.tensor([[1, 0]])  # robot 0 -> the far goal behind robot 1, and vice versa
    mem.clock = 1  # not due: only the jam re-assigns
    swapped = False
    with torch.inference_mode():
        for _ in range(env.max_steps):
            actions, mem = expert.label(privileged_state(env), mem)
            swapped |= bool((mem.target == torch.tensor([[0, 1]])).all())
            _, _, _, _, info = env.step(actions)
            if "episode" in info:
                break
    assert swapped
    assert int(info["episode"]["outcome"][0]) == 0  # success


def test_goals_unique_actions_in_the_class_set_and_within_acceleration_limits():
    sc = load_scenario("dense-8", T_max=40.0, robot_lin_acc_max=0.5, robot_ang_acc_max=1.0)
    k, dt = sc.task.K, sc.task.dt
    v_step, w_step = 2 * sc.robot.v_scale / k, 2 * sc.robot.w_scale / k  # one class apart
    prev: list[torch.Tensor] = []

    def check(env, policy, actions):
        assert actions.dtype == torch.long and actions.shape == (env.B, env.N, 2)
        assert int(actions.min()) >= 0 and int(actions.max()) < k
        tgt, moving = policy.memory.target, env.acting
        for b in range(env.B):  # a test oracle, not the expert's hot path
            mine = tgt[b][moving[b] & (tgt[b] >= 0)].tolist()
            assert len(mine) == len(set(mine)), "two robots drive to one goal"
            held = set(env.parked_goal[b][env.parked_goal[b] >= 0].tolist())
            assert not held & set(mine), "a robot drives to a held goal"
        cmd = (2 * actions.float() + 1) / k - 1
        vel = env.sim.velocity
        gap_v = (cmd[..., 0] * sc.robot.v_scale - vel[..., 0]).abs()
        gap_w = (cmd[..., 1] * sc.robot.w_scale - vel[..., 1]).abs()
        act = env.acting
        assert bool((gap_v[act] <= sc.robot.lin_acc_max * dt + v_step + 1e-5).all())
        assert bool((gap_w[act] <= sc.robot.ang_acc_max * dt + w_step + 1e-5).all())
        prev.append(actions)

    policy, _ = make_policy("expert", sc)
    env = BatchedEnv(sc, num_envs=4, seed=3, task=policy.task)
    obs, _ = env.reset(seed=3)
    with torch.inference_mode():
        for _ in range(120):
            out = policy.act(obs)
            check(env, policy, out.actions)
            obs, *_ = env.step(out.actions)
    assert len(prev) == 120


def test_labels_any_state_from_the_observation_or_the_env():
    # a state the expert never drove into (random actions), labelled from the env and from the obs
    sc = load_scenario("clutter-4")
    policy = ExpertPolicy(sc)
    env = BatchedEnv(sc, num_envs=3, seed=1, task=policy.task)
    obs, _ = env.reset(seed=1)
    gen = torch.Generator().manual_seed(0)
    with torch.inference_mode():
        for _ in range(10):
            obs, *_ = env.step(torch.randint(0, sc.task.K, (3, sc.n_robots, 2), generator=gen))
        a_env, _ = Expert(sc).label(privileged_state(env))
        a_obs, _ = Expert(sc).label(PrivilegedState.from_obs(obs))
    assert torch.equal(a_env, a_obs)
    assert a_env.shape == (3, sc.n_robots, 2)


def test_runs_under_the_realistic_options_without_collisions():
    # latency 1 period (the pose is predicted through the queued command), acceleration limits,
    # pose and lidar noise (the expert reads the true state): no collision in 150 periods
    sc = load_scenario("dense-4-realistic")
    policy = ExpertPolicy(sc)
    env = BatchedEnv(sc, num_envs=4, seed=2, task=policy.task)
    obs, _ = env.reset(seed=2)
    assert "s_queue" in obs
    with torch.inference_mode():
        for _ in range(150):
            obs, _, _, _, info = env.step(policy.act(obs).actions)
            assert int(info["collision"].max()) == 0


def test_movers_are_carried_over_the_queued_commands_like_the_robots():
    """By hand: with one queued period (latency_steps 1) a mover at (1, 1) at (0.5, -0.2) m/s is
    planned against at (1 + 0.5 dt, 1 - 0.2 dt), a cylinder stays; without a queue nothing moves."""
    sc = load_scenario("movers-2-realistic")
    policy = ExpertPolicy(sc)
    env = BatchedEnv(sc, num_envs=1, seed=0, task=policy.task)
    env.reset(seed=0)
    s = privileged_state(env)
    assert s.queue is not None and s.queue.shape[2] == 1
    circles = torch.tensor([[[1.0, 1.0, 0.3, 0.5, -0.2], [0.0, -1.0, 0.2, 0.0, 0.0]]])
    s = dataclasses.replace(s, circles=circles)
    expert = Expert(sc)
    dt = expert.dt
    ahead = expert._movers_ahead(s)
    assert torch.allclose(ahead[0, 0], torch.tensor([1.0 + 0.5 * dt, 1.0 - 0.2 * dt, 0.3, 0.5, -0.2]), rtol=0,
                          atol=4 * torch.finfo(torch.float32).eps)
    assert torch.equal(ahead[0, 1], circles[0, 1])
    assert torch.equal(expert._movers_ahead(dataclasses.replace(s, queue=None)), circles)
