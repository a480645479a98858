"""Results folders that mrtanav reads back are checked whole: ``mrtanav compare DIR ...`` on a folder
whose ``results.json``, ``episodes.csv`` or ``trajectories.npz`` is damaged, and the ``runs/``
records of a stopped comparison (``*.log.npz``), are refused in one line naming the folder and the
file, never a traceback and never read as if whole (issue 38)."""

import json
import re
import shutil
import zipfile
from pathlib import Path

import numpy as np
import pytest

from mrtanav.cli import main
from mrtanav.eval.evaluated import read_folder
from mrtanav.eval.log import load_log, read_npz, save_log
from tests.eval.synthetic import synthetic_log


@pytest.fixture(scope="module")
def evaluated(tmp_path_factory) -> Path:
    """One finished ``mrtanav eval --out`` folder (4 episodes of 2 robots), copied by each test."""
    out = tmp_path_factory.mktemp("ev") / "ng"
    assert main(["eval", "--policy", "nearest-goal", "--sim-hours", "0.005", "--envs", "2", "--seed", "0",
                 "--out", str(out), "--quiet"]) == 0
    return out


@pytest.fixture()
def folder(evaluated, tmp_path) -> Path:
    return Path(shutil.copytree(evaluated, tmp_path / "run"))


def refused(capsys, run: Path, *words: str) -> str:
    """``mrtanav compare run`` exits 2 with one line naming the folder and ``words``, no traceback."""
    capsys.readouterr()
    assert main(["compare", str(run), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err and len(err.strip().splitlines()) == 1, err
    assert str(run) in err and all(w in err for w in words), err
    return err


def test_a_whole_folder_reads_back_with_its_paths(folder):
    results, log = read_folder(folder)
    assert results["method"] == "nearest-goal" and log.n_episodes == results["episodes"] == 4
    assert len(log.paths) == 4 and all(p.shape[1:] == (2, 3) for p in log.paths)


@pytest.mark.parametrize("edit, words", [
    (lambda d: d.pop("method"), ("results.json", "missing key 'method'")),
    (lambda d: d.pop("episodes"), ("results.json", "missing key 'episodes'")),
    (lambda d: d.update(episodes="4"), ("results.json", "'episodes' should be integer")),
    (lambda d: d.update(bogus=1), ("results.json", "unknown key 'bogus'")),
])
def test_results_json_lacking_a_key_or_of_a_wrong_type_is_refused(folder, capsys, edit, words):
    data = json.loads((folder / "results.json").read_text())
    edit(data)
    (folder / "results.json").write_text(json.dumps(data))
    refused(capsys, folder, *words)


@pytest.mark.parametrize("text, words", [("[1, 2]", ("results.json", "expected a JSON object, got list")),
                                         ('{"method": "x",', ("results.json", "not readable JSON")),
                                         ("", ("results.json", "not readable JSON"))])
def test_results_json_not_an_object_is_refused(folder, capsys, text, words):
    (folder / "results.json").write_text(text)
    refused(capsys, folder, *words)


def test_a_missing_metric_is_still_read_as_nan(folder):
    """A metric added after the evaluation ran: read as undefined, as before."""
    data = json.loads((folder / "results.json").read_text())
    del data["tai"], data["tai_ci95"]
    (folder / "results.json").write_text(json.dumps(data))
    assert np.isnan(read_folder(folder)[0]["tai"])


def test_episodes_csv_missing_or_truncated_is_refused(folder, capsys):
    csv = folder / "episodes.csv"
    whole = csv.read_text()
    csv.unlink()
    refused(capsys, folder, "episodes.csv", "missing")
    lines = whole.splitlines(keepends=True)
    csv.write_text("".join(lines[:-1]) + lines[-1][: len(lines[-1]) // 2])  # cut inside the last row
    refused(capsys, folder, "episodes.csv", "fewer fields than the header")
    csv.write_text("".join(lines[:-2]))  # cut at a row boundary: the last episode's rows gone
    refused(capsys, folder, "episodes.csv", "3 episodes", "results.json says 4")
    csv.write_text("".join(lines[:-1]))  # half an episode: robot 1 of the last one gone
    refused(capsys, folder, "episodes.csv", "robots 0..1")
    rows = [line.split(",") for line in lines]
    rows[1][5] = "won"  # the outcome column: an unknown name
    csv.write_text("".join(",".join(r) for r in rows))
    refused(capsys, folder, "episodes.csv", "unknown outcome or category 'won'")
    csv.write_bytes(b"\xff\xfe" * 100)
    refused(capsys, folder, "episodes.csv")
    csv.write_text(whole)
    (folder / "world.json").write_text("{nope")
    refused(capsys, folder, "world.json", "not readable JSON")


def _truncate(path: Path) -> None:
    data = path.read_bytes()
    path.write_bytes(data[: len(data) // 2])


def test_trajectories_truncated_garbage_or_inconsistent_are_refused(folder, capsys):
    npz = folder / "trajectories.npz"
    whole = npz.read_bytes()
    _truncate(npz)
    refused(capsys, folder, "trajectories.npz", "not a whole .npz archive")
    npz.write_bytes(b"garbage" * 50)
    refused(capsys, folder, "trajectories.npz", "not a whole .npz archive")
    npz.write_bytes(whole)
    with np.load(npz) as z:
        arrays = {k: z[k] for k in z.files}
    np.savez(npz, **{k: v for k, v in arrays.items() if k != "terms"})
    refused(capsys, folder, "trajectories.npz", "no array terms")
    np.savez(npz, **{**arrays, "lengths": arrays["lengths"][:-1]})
    refused(capsys, folder, "trajectories.npz", "3 episodes, but its episode log has 4")
    np.savez(npz, **{**arrays, "lengths": arrays["lengths"] + 1})
    refused(capsys, folder, "trajectories.npz", "a damaged or edited file")
    np.savez(npz, **{**arrays, "paths": np.array([object()] * 3)})
    refused(capsys, folder, "trajectories.npz", "damaged member")
    raw = bytearray(whole)  # one flipped byte inside the compressed data: its checksum fails
    raw[len(raw) // 3] ^= 0xFF
    npz.write_bytes(bytes(raw))
    refused(capsys, folder, "trajectories.npz")


def test_an_archive_declaring_a_huge_size_is_refused_before_reading(tmp_path):
    """A zip whose headers declare 3 x 4 GiB uncompressed (a zip bomb) is refused unread."""
    path = tmp_path / "bomb.npz"
    with zipfile.ZipFile(path, "w") as zf:
        for k in range(3):
            zf.writestr(f"a{k}.npy", b"x")
    raw = bytearray(path.read_bytes())
    for m in re.finditer(b"PK\x01\x02", bytes(raw)):  # each central-directory entry: uncompressed size at +24
        raw[m.start() + 24:m.start() + 28] = b"\xff\xff\xff\xfe"
    path.write_bytes(bytes(raw))
    with pytest.raises(ValueError, match=r"bomb.npz: declares 12,[0-9,]+ uncompressed bytes, more than"):
        read_npz(path, ())


def test_a_comparison_record_log_is_checked_whole(tmp_path):
    log = synthetic_log()
    save_log(log, tmp_path / "l.log.npz")
    back = load_log(tmp_path / "l.log.npz")
    assert back.n_episodes == 5 and len(back.paths) == 5 and np.array_equal(back.paths[1], log.paths[1])
    bad = tmp_path / "bad.log.npz"
    bad.write_bytes((tmp_path / "l.log.npz").read_bytes()[:300])
    with pytest.raises(ValueError, match="bad.log.npz: not an episode archive"):
        load_log(bad)
    with np.load(tmp_path / "l.log.npz") as z:
        arrays = {k: z[k] for k in z.files}
    for name, value, match in [("outcome", arrays["outcome"][:-1], "array env has shape"),
                               ("goal", arrays["goal"][:, :1], "array goal has shape"),
                               ("term_lengths", arrays["term_lengths"][:-1], "paths of 4 episodes"),
                               ("all_terms", arrays["all_terms"][:-1], "a damaged or edited file"),
                               ("meta", np.frombuffer(b"[]", np.uint8), "its metadata lacks"),
                               ("env", None, "no array env")]:
        edited = {**arrays, name: value} if value is not None else {k: v for k, v in arrays.items() if k != name}
        np.savez(bad, **edited)
        with pytest.raises(ValueError, match=f"bad.log.npz: .*{match}"):
            load_log(bad)


def test_every_np_load_in_the_package_refuses_pickles():
    root = Path(__file__).resolve().parents[2] / "mrtanav"
    calls = [(p, line) for p in root.rglob("*.py") for line in p.read_text().splitlines()
             if re.search(r"\bnp\.load\(|numpy\.load\(", line)]
    assert calls and all("allow_pickle=False" in line for _, line in calls), calls


@pytest.mark.parametrize("damage", ["record-a-list", "record-no-method", "log-truncated"])
def test_a_damaged_comparison_record_is_run_again_on_resume(tmp_path, monkeypatch, capsys, damage):
    """``compare --resume`` over a ``runs/`` record that is not whole evaluates it again, never reads it."""
    import mrtanav.eval.single as single

    out = tmp_path / "cmp"
    args = ["compare", "--methods", "random", "--sim-hours", "0.003", "--seeds", "0", "--envs", "2", "--out",
            str(out), "--quiet", "--no-paper"]
    assert main(args) == 0
    record, log = out / "runs" / "random-seed0.json", out / "runs" / "random-seed0.log.npz"
    if damage == "record-a-list":
        record.write_text("[1, 2]")
    elif damage == "record-no-method":
        record.write_text(json.dumps({k: v for k, v in json.loads(record.read_text()).items() if k != "method"}))
    else:
        _truncate(log)
    ran = []
    real = single.evaluate_one
    monkeypatch.setattr(single, "evaluate_one", lambda spec, *a, **k: ran.append(spec) or real(spec, *a, **k))
    capsys.readouterr()
    assert main([*args, "--resume"]) == 0 and ran == ["random"]
    assert "Traceback" not in capsys.readouterr().err
    assert load_log(log).n_episodes == json.loads(record.read_text())["episodes"]
