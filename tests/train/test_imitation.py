"""Imitation of the expert: DAgger's labels are the expert's actions on the states the student
visits, the mixture executes whom it should, and the imitation loss falls on a seeded tiny run."""

import pytest
import torch

from mrtanav.env.config import load_scenario
from mrtanav.env.vec_env import BatchedEnv
from mrtanav.policies.any_n import SetPolicy
from mrtanav.policies.expert import Expert
from mrtanav.policies.set_network import SetNetworkConfig
from mrtanav.train.imitation import Collector, ImitationConfig, LabelBuffer, dagger


def _setup(envs=4, seed=3, scenario="dense-4"):
    scen = load_scenario(scenario)
    env = BatchedEnv(scen, envs, seed=seed)
    small = SetNetworkConfig(laser_width=32, width=16)  # a small student: the test is about the loop
    student = SetPolicy.build_set(scen.observation.q, scen.lidar.beams, scen.task.K, small, seed=0)
    return scen, env, student


def test_labels_are_the_experts_actions_on_the_visited_states():
    scen, env, student = _setup()
    seen = []
    col = Collector(env, Expert(scen), torch.Generator().manual_seed(0),
                    on_step=lambda s, lab, ex: seen.append((s, lab.clone(), ex.clone())))
    obs, labels = col.collect(student, 24, beta=0.0)
    # an independent expert fed the same states in the same order gives the same labels
    oracle, mem = Expert(scen), None
    for state, lab, _ in seen:
        want, mem = oracle.label(state, mem)
        assert torch.equal(want, lab)
    # beta = 0: the student drove; its greedy classes differ from the expert's on most robots
    assert sum(int((lab != ex).any(-1).sum()) for _, lab, ex in seen) > len(seen)
    # only robots that still act are labelled, and in step order
    acting = [(~s.static).reshape(-1) for s, _, _ in seen]
    assert len(labels) == sum(int(a.sum()) for a in acting) and obs["o_l"].shape[0] == len(labels)
    assert torch.equal(labels[: int(acting[0].sum())], seen[0][1].reshape(-1, 2)[acting[0]])
    seen.clear()
    col.collect(student, 8, beta=1.0)  # beta = 1: the expert drives (behaviour cloning)
    assert all(torch.equal(lab, ex) for _, lab, ex in seen)


def test_label_buffer_keeps_the_newest():
    buf = LabelBuffer(5)
    for i in range(3):
        buf.add({"x": torch.full((2, 1), float(i))}, torch.full((2, 2), i))
    assert len(buf) == 5 and buf.added == 6 and buf.labels[:, 0].tolist() == [0, 1, 1, 2, 2]


@pytest.mark.slow
def test_imitation_loss_falls_on_a_tiny_seeded_run():
    """Three rounds on dense-4: the student's cross-entropy against the expert on the states it
    visits falls from about ln 17 = 2.83 (untrained) by more than 0.5, and its agreement rises."""
    scen, env, student = _setup()
    col = Collector(env, Expert(scen), torch.Generator().manual_seed(1))
    cfg = ImitationConfig(rounds=3, steps_per_round=48, beta0=1.0, beta_decay=0.5, epochs=6, minibatch_size=128,
                          lr=3e-3)
    rec = dagger(student, col, cfg, seed=0)
    first, last = rec[0], rec[-1]
    print([(round(r["loss_on_new_states"], 3), round(r["agreement_on_new_states"], 3)) for r in rec])
    assert abs(first["loss_on_new_states"] - torch.log(torch.tensor(17.0)).item()) < 0.5
    assert last["loss_on_new_states"] < first["loss_on_new_states"] - 0.5
    assert last["agreement_on_new_states"] > first["agreement_on_new_states"]
    assert [r["beta"] for r in rec] == [1.0, 0.5, 0.25] and rec[-1]["buffer"] == sum(r["samples"] for r in rec)
