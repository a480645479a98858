"""Checkpoint and policy files: every header edit is caught, declared sizes are checked before any
allocation, a renamed tensor is named, older files still load."""

import hashlib
import json
import resource

import pytest
import torch
from safetensors.torch import save as st_save

from mrtanav.policies.io import POLICY_FORMAT, load_policy, save_policy
from mrtanav.policies.networks import PaperActorCritic
from mrtanav.train.checkpoint import read_checkpoint
from mrtanav.train.config import load_train_config
from mrtanav.train.trainer import Trainer
from mrtanav.utils.tensorfile import TensorFileError, read_tensors, write_tensors

SMALL = {"env": {"scenario": "paper", "num_envs": 2},
         "ppo": {"rollout_steps": 4, "epochs": 1, "minibatch_size": 8}, "run": {"total_steps": 100}}


@pytest.fixture(scope="module")
def checkpoint(tmp_path_factory):
    path = tmp_path_factory.mktemp("ck") / "checkpoint.safetensors"
    t = Trainer(load_train_config(SMALL))
    t.train_iteration()
    t.save(path)
    return path


def _edit_header(src, dst, edit):
    """Rewrite the JSON header of a safetensors file (payload untouched), as a hand edit would."""
    blob = src.read_bytes()
    n = int.from_bytes(blob[:8], "little")
    header = json.loads(blob[8:8 + n])
    edit(header["__metadata__"])
    text = json.dumps(header).encode()
    dst.write_bytes(len(text).to_bytes(8, "little") + text + blob[8 + n:])


@pytest.mark.parametrize("edit", [
    lambda m: m.update(counters=m["counters"].replace('"iteration": 1', '"iteration": 101')),
    lambda m: m.update(param_groups=m["param_groups"].replace('"eps": 1e-07', '"eps": 0.9')),
    lambda m: m.update(config=m["config"].replace("seed: 0", "seed: 7")),
], ids=["iteration", "adam-eps", "config-seed"])
def test_valid_json_header_edits_are_refused(checkpoint, tmp_path, edit):
    bad = tmp_path / "edited.safetensors"
    _edit_header(checkpoint, bad, edit)
    assert bad.read_bytes() != checkpoint.read_bytes()
    with pytest.raises(TensorFileError, match="header .* was modified or damaged"):
        read_checkpoint(bad)


def _policy_meta(**dims):
    info = {"kind": "mrta", "n_robots": 2, "n_goals": 2, "q": 5, "beams": 360, "K": 17,
            "network": {"laser_width": 128}, **dims}
    return {"policy": json.dumps(info)}


def test_declared_dimensions_are_checked_before_allocation(tmp_path):
    net = PaperActorCritic(2, 5, 360, 17)
    tensors = {f"model/{k}": v for k, v in net.state_dict().items()}
    path = tmp_path / "huge.safetensors"  # checksums valid, but it claims a net of ~17M x 2 parameters
    write_tensors(path, tensors, _policy_meta(n_robots=64, q=100, beams=4096, K=1001,
                                              network={"laser_width": 4096}), POLICY_FORMAT)
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss  # KiB
    with pytest.raises(TensorFileError, match=r"tensor model/conv1_weight has shape \(2, 25, 32\), the described "
                                              r"network needs \(2, 500, 32\)"):
        load_policy(path)
    assert resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - peak < 64 * 1024  # refused before allocating ~136 MB
    write_tensors(path, tensors, _policy_meta(beams=-5), POLICY_FORMAT)
    with pytest.raises(TensorFileError, match="policy description missing or invalid"):
        load_policy(path)
    write_tensors(path, tensors, _policy_meta(network={"laser_width": 10**9}), POLICY_FORMAT)
    with pytest.raises(TensorFileError, match="network.laser_width"):
        load_policy(path)


def test_a_renamed_tensor_is_named(checkpoint, tmp_path):
    tensors, meta = read_tensors(checkpoint, "mrtanav-checkpoint-v3")
    key = next(k for k in tensors if k.endswith("/exp_avg_sq"))
    tensors[key.replace("exp_avg_sq", "exp_avg_sq_renamed")] = tensors.pop(key)
    path = tmp_path / "renamed.safetensors"
    write_tensors(path, tensors, {k: v for k, v in meta.items() if k not in ("format", "sha256", "sha256_file")},
                  "mrtanav-checkpoint-v3")
    t = Trainer(load_train_config(SMALL))
    want = rf"{path}: checkpoint does not fit .*{key.split('/', 1)[1]}.* is missing"
    with pytest.raises(TensorFileError, match=want):
        t.restore(read_checkpoint(path))
    tensors, meta = read_tensors(checkpoint, "mrtanav-checkpoint-v3")
    tensors["model/conv9_weight"] = tensors.pop("model/conv1_weight")
    write_tensors(path, tensors, {k: v for k, v in meta.items() if k not in ("format", "sha256", "sha256_file")},
                  "mrtanav-checkpoint-v3")
    with pytest.raises(TensorFileError, match="tensor model/conv1_weight is missing"):
        load_policy(path)


def test_files_of_the_previous_format_still_load(tmp_path):
    """A v1 policy file (payload checksum only, as the shipped files were) loads unchanged."""
    net = PaperActorCritic(2, 5, 360, 17, seed=3)
    data = {f"model/{k}": v.contiguous() for k, v in net.state_dict().items()}
    payload = st_save(data)[8 + int.from_bytes(st_save(data)[:8], "little"):]
    meta = {**_policy_meta(), "format": "mrtanav-policy-v1", "sha256": hashlib.sha256(payload).hexdigest()}
    path = tmp_path / "old.safetensors"
    path.write_bytes(st_save(data, metadata=meta))
    assert all(torch.equal(v, net.state_dict()[k]) for k, v in load_policy(path).net.state_dict().items())
    save_policy(tmp_path / "new.safetensors", net)  # written in the current format, with the header checksum
    assert "sha256_file" in read_tensors(tmp_path / "new.safetensors", POLICY_FORMAT)[1]


def _relabel(tensors, meta, path, fmt):
    """Write ``tensors`` and ``meta`` under format ``fmt``, checksums recomputed (a careful forgery)."""
    write_tensors(path, tensors, {k: v for k, v in meta.items() if k not in ("format", "sha256", "sha256_file")}, fmt)
    return path


def test_a_checkpoint_relabelled_as_a_policy_is_refused(checkpoint, tmp_path):
    """The format changed to a policy's and every checksum recomputed: the structure gives it away,
    and the message names what is off. The checkpoint itself still loads as a policy."""
    tensors, meta = read_tensors(checkpoint, "mrtanav-checkpoint-v3")
    bad = _relabel(tensors, meta, tmp_path / "relabelled.safetensors", POLICY_FORMAT)
    with pytest.raises(TensorFileError, match=rf"{bad}: labelled {POLICY_FORMAT} but holds tensor env/.* tensors that "
                                              "are not network weights in all; optimizer or environment state"):
        load_policy(bad)
    model = {k: v for k, v in tensors.items() if k.startswith("model/")}  # the other sections dropped too
    _relabel(model, meta, bad, POLICY_FORMAT)
    with pytest.raises(TensorFileError, match=f"labelled {POLICY_FORMAT} but holds checkpoint metadata 'counters'"):
        load_policy(bad)
    load_policy(checkpoint)  # a checkpoint, labelled as one, is still a valid --policy


def test_a_policy_must_hold_exactly_the_networks_tensors(checkpoint, tmp_path):
    path = tmp_path / "policy.safetensors"
    net = PaperActorCritic(2, 5, 360, 17, seed=4)
    save_policy(path, net)
    tensors, meta = read_tensors(path, POLICY_FORMAT)
    _relabel({**tensors, "model/extra_weight": torch.zeros(3)}, meta, path, POLICY_FORMAT)
    with pytest.raises(TensorFileError, match="unexpected tensor model/extra_weight for this network"):
        load_policy(path)
    ck_tensors, ck_meta = read_tensors(checkpoint, "mrtanav-checkpoint-v3")
    stray = _relabel({**ck_tensors, "extra/x": torch.zeros(1)}, ck_meta, tmp_path / "ck.safetensors",
                     "mrtanav-checkpoint-v3")
    with pytest.raises(TensorFileError, match=r"tensor 'extra/x' is in none of a checkpoint's sections "
                                              r"\(model/, optim/, env/, rng/\)"):
        read_checkpoint(stray)
    no_model = {k: v for k, v in ck_tensors.items() if not k.startswith("model/")}
    _relabel(no_model, ck_meta, stray, "mrtanav-checkpoint-v3")
    with pytest.raises(TensorFileError, match="a checkpoint without network weights"):
        read_checkpoint(stray)
