"""tools/label_fit.py: a student fits labels that are a function of its observation, the held-out
scores are counted right, and a file without samples is refused."""

import pytest
import torch
from safetensors.torch import save_file

from mrtanav.train.dagger_run import DAGGER_FORMAT, labelled_samples
from mrtanav.utils.tensorfile import TensorFileError, write_tensors
from tests.scripts import load_script


def _samples(n: int, seed: int = 0) -> tuple[dict[str, torch.Tensor], torch.Tensor]:
    """Prepared observations shaped as a dense-8 DAgger stage's (k_goals 8, k_robots 7) whose linear
    label is 16 where the previous linear command is positive, else 0, and angular label always 8."""
    g = torch.Generator().manual_seed(seed)
    obs = {"o_aux": torch.rand(n, 3, generator=g) * 2 - 1, "o_e": torch.rand(n, 2, 2, 8, generator=g),
           "o_o": torch.rand(n, 7, 2, 2, 8, generator=g), "o_s": torch.rand(n, 2, 36, generator=g)}
    labels = torch.stack((torch.where(obs["o_aux"][:, 1] > 0, 16, 0), torch.full((n,), 8)), 1)
    return obs, labels


def test_a_learnable_labelling_is_fitted_and_scored(tmp_path):
    tool = load_script("tools/label_fit.py")
    obs, labels = _samples(4000)
    tensors = {**{f"buffer/obs/{k}": v for k, v in obs.items()}, "buffer/labels": labels}
    write_tensors(tmp_path / "d.safetensors", tensors, {}, DAGGER_FORMAT)
    got_obs, got_labels = labelled_samples(tmp_path / "d.safetensors")
    assert torch.equal(got_labels, labels) and set(got_obs) == set(obs)
    r = tool.probe(got_obs, got_labels, 16, 32, epochs=6, k_goals=8, k_robots=7, minibatch=128)
    assert r["held_out_samples"] == 400 and r["fit_samples"] == 3600
    last = r["curve"][-1]
    assert last["agree_angular"] > 0.99 and last["agree_linear"] > max(0.75, r["curve"][0]["agree_linear"])
    assert last["agree_both"] <= min(last["agree_linear"], last["agree_angular"])
    assert last["agree_both"] <= last["within_one_class_both"]
    assert r["curve"][-1]["loss"] < r["curve"][0]["loss"]


def test_scores_by_hand():
    tool = load_script("tools/label_fit.py")

    class Fixed(torch.nn.Module):  # logits that pick classes (3, 5), (4, 5), (0, 0)
        def actor_logits(self, obs):
            lg = torch.zeros(3, 2, 17)
            for i, (a, b) in enumerate([(3, 5), (4, 5), (0, 0)]):
                lg[i, 0, a] = lg[i, 1, b] = 10.0
            return lg

    labels = torch.tensor([[3, 5], [3, 5], [9, 0]])  # both right; linear one class off; linear far off
    s = tool.scores(Fixed(), {"o_aux": torch.zeros(3, 3)}, labels)
    assert (s["agree_linear"], s["agree_angular"], s["agree_both"]) == (round(1 / 3, 4), 1.0, round(1 / 3, 4))
    assert s["within_one_class_both"] == round(2 / 3, 4)


def test_refuses_a_file_without_samples(tmp_path):
    write_tensors(tmp_path / "d.safetensors", {"model/x": torch.zeros(1)}, {}, DAGGER_FORMAT)
    with pytest.raises(TensorFileError, match="no labelled samples"):
        labelled_samples(tmp_path / "d.safetensors")
    save_file({"buffer/labels": torch.zeros(1)}, str(tmp_path / "other.safetensors"))  # not a DAgger file
    with pytest.raises(TensorFileError):
        labelled_samples(tmp_path / "other.safetensors")
