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

# float32 rounding at logits up to ~30 (4 ulps). The differences depend on the CPU's kernels: pretrained
# was 7.6e-6 per decision on one machine and 1.14e-5 on another, as far as PyTorch moves between batch
# sizes there (docs/deploy.md)
TOL = 2e-5


@pytest.mark.parametrize("spec, scen, tol", [("pretrained", "paper-test", TOL), ("long", "paper-test", TOL),
                                             ("any-n", "dense-4", TOL)])
def test_export_matches_torch_on_recorded_observations(tmp_path, spec, scen, tol):
    rec = export(spec, scen, tmp_path / "p.onnx", check=1000)
    p = rec["parity"]
    assert p["observations"] >= 1000 and p["actions_identical"] and p["max_abs_diff"] <= tol  # per decision
    assert p["max_abs_diff_batched"] <= TOL and 0.0 <= p["torch_batch_vs_single"] <= TOL
    assert json.loads((tmp_path / "p.onnx.json").read_text())["parity"] == p


def test_any_n_graph_serves_other_team_sizes(tmp_path):
    export("any-n", "dense-4", tmp_path / "a.onnx", check=0)
    sess = ort.InferenceSession(str(tmp_path / "a.onnx"), providers=["CPUExecutionProvider"])
    for scen in ("scale-2", "dense-6"):  # N - 1 and G differ from the export's
        sc = load_scenario(scen)
        policy, _ = make_policy("any-n", sc)
        obs = record_observations(policy, sc, 64, num_envs=4)
        module, names, _, _ = graph_of(policy)
        got = sess.run(None, {k: obs[k].numpy() for k in names})
        with torch.no_grad():
            ref = module(*(obs[k] for k in names))
        assert np.array_equal(got[0], ref[0].numpy()) and np.abs(got[1] - ref[1].numpy()).max() <= TOL


def test_cli_and_refusals(tmp_path, capsys):
    assert main(["export", "--policy", "long", "--out", str(tmp_path / "l.onnx"), "--check", "64", "--quiet"]) == 0
    assert "actions identical: True" in capsys.readouterr().out
    assert main(["export", "--policy", "nearest-goal", "--out", str(tmp_path / "n.onnx")]) == 2
    assert "no network to export" in capsys.readouterr().err
    assert main(["export", "--policy", "pretrained", "--out", str(tmp_path / "p.pt")]) == 2
    assert "must end in .onnx" in capsys.readouterr().err
