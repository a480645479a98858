"""``mrtanav export --format pt2``: the AOTInductor package of a learned actor against eager PyTorch."""

import shutil

import pytest
import torch

from mrtanav.cli import main
from mrtanav.deploy.compiled import CompiledActor, compile_package
from mrtanav.deploy.export import record_observations
from mrtanav.env.config import load_scenario
from mrtanav.policies.fast_network import FastNetworkConfig
from mrtanav.policies.fast_policy import FastPolicy
from mrtanav.policies.io import save_policy
from mrtanav.policies.registry import make_policy
from tests.tolerance import argmax_agreement, assert_paths_close, bound

needs_compiler = pytest.mark.skipif(shutil.which("c++") is None and shutil.which("g++") is None,
                                    reason="AOTInductor compiles C++: no c++ / g++ on this machine")


def _fast_file(tmp_path):
    """A fast any-N policy file with weights away from their initial values (logits of a few units)."""
    policy = FastPolicy.build_fast(5, 360, 17, FastNetworkConfig(k_goals=3, k_robots=2), seed=1)
    gen = torch.Generator().manual_seed(8)
    with torch.no_grad():
        for p in policy.net.parameters():
            p.add_(0.2 * torch.randn(p.shape, generator=gen))
    save_policy(tmp_path / "fast.safetensors", policy.net)
    return str(tmp_path / "fast.safetensors")


@pytest.mark.slow
@needs_compiler
def test_package_matches_eager_torch_and_refuses_other_shapes(tmp_path):
    spec = _fast_file(tmp_path)
    out = tmp_path / "fast.pt2"
    rec = compile_package(spec, "scale-4", out, batch=2, check=64)
    p = rec["parity"]
    assert p["observations"] == 64 and p["batch"] == 2 and isinstance(p["actions_identical"], bool)
    assert p["magnitude"] > 0.5  # not vacuous: logits of a few units
    assert p["max_abs_diff"] <= bound(torch.tensor([p["magnitude"]]))
    assert rec["inputs"]["o_o"] == [2, 3, 5, 2, 4]  # N - 1 = 3 others, G = 4 goals (the local view is inside)
    # loaded from disk (its record), on observations of other episodes, against the policy's own act()
    actor = CompiledActor(out)
    sc = load_scenario("scale-4")
    policy, _ = make_policy(spec, sc)
    obs = record_observations(policy, sc, 32, num_envs=2, seed=5)
    got, want = [], []
    for i in range(0, 32, 2):
        x = {k: v[i:i + 2] for k, v in obs.items()}
        actions, logits = actor(x)
        assert torch.equal(actions, logits.argmax(-1))  # the package's actions are its own logits' argmax
        got.append(logits)
        want.append(policy.actor(x))
    got, want = torch.cat(got), torch.cat(want)
    assert_paths_close(want, got, what="package vs eager actor logits")
    argmax_agreement(got, want, what="package vs eager actions")  # identical beyond near-ties
    with pytest.raises(ValueError, match=r"o_e has shape \(1, 5, 2, 4\); this package was compiled for \(2, 5, 2, 4\)"):
        actor({k: v[:1] for k, v in obs.items()})
    with pytest.raises(ValueError, match="observation has no 'o_l'"):
        actor({k: v[:2] for k, v in obs.items() if k != "o_l"})


def test_refusals(tmp_path, capsys):
    spec = _fast_file(tmp_path)
    with pytest.raises(ValueError, match="has no network to export"):
        compile_package("hungarian-orca", "paper-test", tmp_path / "h.pt2")
    with pytest.raises(ValueError, match="--batch must be an integer in"):
        compile_package(spec, "paper-test", tmp_path / "h.pt2", batch=0)
    with pytest.raises(ValueError, match="must end in .pt2"):
        compile_package(spec, "paper-test", tmp_path / "h.onnx")
    with pytest.raises(ValueError, match="no such package"):
        CompiledActor(tmp_path / "missing.pt2")
    (tmp_path / "bad.pt2").write_bytes(b"x")
    (tmp_path / "bad.pt2.json").write_text("[1]")
    with pytest.raises(ValueError, match="not a package record"):
        CompiledActor(tmp_path / "bad.pt2")
    assert main(["export", "--policy", spec, "--out", str(tmp_path / "a.onnx"), "--batch", "2"]) == 2
    assert "--batch is for --format pt2" in capsys.readouterr().err
    assert main(["export", "--policy", spec, "--format", "pt2", "--out", str(tmp_path / "a.onnx")]) == 2
    assert ".pt2" in capsys.readouterr().err
