"""ONNX export: ONNX Runtime against PyTorch on recorded evaluation observations."""

import json

import numpy as np
import onnxruntime as ort
import pytest
import torch

from mrtanav.cli import main
from mrtanav.deploy.export import export, graph_of, record_observations
from mrtanav.env.config import load_scenario
from mrtanav.policies.registry import make_policy
from tests.tolerance import EPS32, ULPS, argmax_agreement, assert_paths_close, bound


@pytest.mark.slow
@pytest.mark.parametrize("spec, scen", [("pretrained", "paper-test"), ("long", "paper-test"), ("any-n-v1", "dense-4")])
def test_export_matches_torch_on_recorded_observations(tmp_path, spec, scen):
    """Every path (ONNX Runtime and PyTorch, batch 1 and batched) within ULPS float32 epsilons of a
    float64 evaluation, relative to the outputs' magnitude; actions identical wherever the float64
    top-two margin is clear of that bound; near-ties and PyTorch's disagreement with itself are
    reported, not asserted (docs/testing.md)."""
    rec = export(spec, scen, tmp_path / "p.onnx", check=1000)
    p = rec["parity"]
    assert p["observations"] >= 1000 and p["actions_identical_beyond_ties"] and p["bound_ulps"] == ULPS
    limit = bound(np.array([p["magnitude"]]))
    assert all(0.0 <= e <= limit for e in p["error_vs_float64"].values()), (p["error_vs_float64"], limit)
    # two paths each within the bound of float64 are within twice it of each other
    assert max(p["max_abs_diff"], p["max_abs_diff_batched"], p["torch_batch_vs_single"]) <= 2 * limit
    print(f"{spec}: errors vs float64 in eps * {p['magnitude']:.3g}:",
          {k: round(e / (EPS32 * p["magnitude"]), 2) for k, e in p["error_vs_float64"].items()},
          f"torch batch vs single {p['torch_batch_vs_single']:.3g}, near-ties {p['near_ties']}")
    assert json.loads((tmp_path / "p.onnx.json").read_text())["parity"] == p


def test_any_n_graph_serves_other_team_sizes(tmp_path):
    export("any-n-v1", "dense-4", tmp_path / "a.onnx", check=0)
    sess = ort.InferenceSession(str(tmp_path / "a.onnx"), providers=["CPUExecutionProvider"])
    for scen in ("scale-2", "dense-6"):  # N - 1 and G differ from the export's
        sc = load_scenario(scen)
        policy, _ = make_policy("any-n-v1", sc)
        obs = record_observations(policy, sc, 64, num_envs=4)
        module, names, _, _ = graph_of(policy)
        got = sess.run(None, {k: obs[k].numpy() for k in names})
        with torch.no_grad():
            ref = module(*(obs[k] for k in names))
        assert_paths_close(got[1], ref[1], what=f"ONNX vs torch logits on {scen}")
        argmax_agreement(got[1], ref[1], what=f"ONNX vs torch actions on {scen}")
        assert np.array_equal(got[0], got[1].argmax(-1))  # the graph's actions are its own logits' argmax


def test_cli_and_refusals(tmp_path, capsys):
    assert main(["export", "--policy", "long", "--out", str(tmp_path / "l.onnx"), "--check", "64", "--quiet"]) == 0
    assert "actions identical: True" in capsys.readouterr().out
    assert main(["export", "--policy", "nearest-goal", "--out", str(tmp_path / "n.onnx")]) == 2
    assert "no network to export" in capsys.readouterr().err
    assert main(["export", "--policy", "pretrained", "--out", str(tmp_path / "p.pt")]) == 2
    assert "must end in .onnx" in capsys.readouterr().err


def test_fast_network_graph_matches_its_actor(tmp_path):
    """The fast any-N network is exported from its actor-only path (mrtanav/policies/fast_actor.py)."""
    from tests.deploy.test_compiled import _fast_file

    rec = export(_fast_file(tmp_path), "scale-4", tmp_path / "f.onnx", check=256)
    p = rec["parity"]
    assert p["actions_identical_beyond_ties"] and p["magnitude"] > 0.5
    limit = bound(np.array([p["magnitude"]]))
    assert all(0.0 <= e <= limit for e in p["error_vs_float64"].values()), (p["error_vs_float64"], limit)
