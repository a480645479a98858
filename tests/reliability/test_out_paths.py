"""Output paths are checked before any work starts, for every command that writes (issue 38, item 3).

Each CLI row is one bad ``--out`` (a folder where a file is meant, a file where a folder is meant, a
name over 255 bytes, a path over 4096 bytes, a parent under ``/proc``) or one vague value made clear
(``--policy ''``, ``--seed 2**64``, ``replay --timeout nan``). A row wants exit code 2, no
"Traceback", one error line naming the option, and (for the output rows) nothing written and no
policy loaded: ``--policy`` names a file that does not exist, so a row that got past the output
check would fail on the policy instead and not name ``--out``.
"""

from __future__ import annotations

import os
import time
from pathlib import Path
from typing import Any

import pytest

from mrtanav.cli import main
from mrtanav.utils.files import NAME_MAX, NAME_SPARE, check_out_file, check_out_path

TIME_LIMIT_S = 20.0
LONG_NAME = "n" * 300  # over NAME_MAX bytes
LONG_PATH = "/".join(["p" * 200] * 21)  # 4,220 bytes, every name short enough
NO_POLICY = "{tmp}/no-such-policy.safetensors"  # a row that passed the output check would fail on this
UNDER_PROC = "/proc/mrtanav-no-such/sub"
BIG_SEED = str(2**64)

# (id, argv, files to create first ({name: "dir" | text}), substrings the error line must all contain)
CASES: list[tuple[str, list[str], dict[str, str], tuple[str, ...]]] = [
    # export: a file ending in .onnx (and FILE.onnx.json beside it)
    ("export-out-is-folder", ["export", "--policy", NO_POLICY, "--out", "{tmp}/g.onnx"], {"g.onnx": "dir"},
     ("--out", "is a folder")),
    ("export-out-json-is-folder", ["export", "--policy", NO_POLICY, "--out", "{tmp}/g.onnx"],
     {"g.onnx.json": "dir"}, ("--out", "is a folder")),
    ("export-out-name-too-long", ["export", "--policy", NO_POLICY, "--out", "{tmp}/" + LONG_NAME + ".onnx"], {},
     ("--out", "bytes long")),
    ("export-out-path-too-long", ["export", "--policy", NO_POLICY, "--out", "{tmp}/" + LONG_PATH + "/g.onnx"], {},
     ("--out", "4096")),
    ("export-out-under-proc", ["export", "--policy", NO_POLICY, "--out", UNDER_PROC + "/g.onnx"], {},
     ("--out", "cannot write")),
    ("export-out-parent-is-file", ["export", "--policy", NO_POLICY, "--out", "{tmp}/taken.txt/g.onnx"],
     {"taken.txt": "x\n"}, ("--out", "not a folder")),
    ("export-out-grandparent-is-file", ["export", "--policy", NO_POLICY, "--out", "{tmp}/taken.txt/sub/g.onnx"],
     {"taken.txt": "x\n"}, ("--out", "is a file, not a folder")),
    ("export-out-wrong-suffix", ["export", "--policy", NO_POLICY, "--out", "{tmp}/g.txt"], {}, ("--out", ".onnx")),
    ("export-policy-empty", ["export", "--policy", "", "--out", "{tmp}/g.onnx"], {}, ("--policy must not be empty",)),
    ("export-seed-2-64", ["export", "--policy", NO_POLICY, "--out", "{tmp}/g.onnx", "--seed", BIG_SEED], {},
     ("--seed", "2**63 - 1")),
    # play: a .gif or .mp4 file
    ("play-out-is-folder", ["play", "--policy", NO_POLICY, "--out", "{tmp}/v.gif"], {"v.gif": "dir"},
     ("--out", "is a folder")),
    ("play-out-name-too-long", ["play", "--policy", NO_POLICY, "--out", "{tmp}/" + LONG_NAME + ".gif"], {},
     ("--out", "bytes long")),
    ("play-out-path-too-long", ["play", "--policy", NO_POLICY, "--out", "{tmp}/" + LONG_PATH + "/v.gif"], {},
     ("--out", "4096")),
    ("play-out-under-proc", ["play", "--policy", NO_POLICY, "--out", UNDER_PROC + "/v.gif"], {},
     ("--out", "cannot write")),
    ("play-policy-empty", ["play", "--policy", "", "--out", "{tmp}/v.gif"], {}, ("--policy must not be empty",)),
    ("play-seed-2-64", ["play", "--policy", NO_POLICY, "--out", "{tmp}/v.gif", "--seed", BIG_SEED], {},
     ("--seed", "2**63 - 1")),
    # replay: a CSV file
    ("replay-out-is-folder", ["replay", "{tmp}/bag", "--policy", "{tmp}/no.onnx", "--out", "{tmp}/c.csv"],
     {"c.csv": "dir"}, ("--out", "is a folder")),
    ("replay-out-name-too-long", ["replay", "{tmp}/bag", "--policy", "{tmp}/no.onnx", "--out",
                                  "{tmp}/" + LONG_NAME + ".csv"], {}, ("--out", "bytes long")),
    ("replay-out-under-proc", ["replay", "{tmp}/bag", "--policy", "{tmp}/no.onnx", "--out", UNDER_PROC + "/c.csv"],
     {}, ("--out", "cannot write")),
    ("replay-policy-empty", ["replay", "{tmp}/bag", "--policy", "", "--out", "{tmp}/c.csv"], {},
     ("--policy must not be empty",)),
    ("replay-timeout-nan", ["replay", "{tmp}/bag", "--policy", "{tmp}/no.onnx", "--out", "{tmp}/c.csv",
                            "--timeout", "nan"], {}, ("--timeout",)),
    ("replay-timeout-0", ["replay", "{tmp}/bag", "--policy", "{tmp}/no.onnx", "--out", "{tmp}/c.csv",
                          "--timeout", "0"], {}, ("--timeout",)),
    ("replay-timeout-inf", ["replay", "{tmp}/bag", "--policy", "{tmp}/no.onnx", "--out", "{tmp}/c.csv",
                            "--timeout", "inf"], {}, ("--timeout",)),
    # compare: a folder
    ("compare-out-is-file", ["compare", "{tmp}/run", "--out", "{tmp}/taken.txt"], {"taken.txt": "x\n"},
     ("--out", "not a folder")),
    ("compare-methods-out-is-file", ["compare", "--methods", "nearest-goal", "--out", "{tmp}/taken.txt"],
     {"taken.txt": "x\n"}, ("--out", "not a folder")),
    ("compare-out-name-too-long", ["compare", "{tmp}/run", "--out", "{tmp}/" + LONG_NAME], {},
     ("--out", "bytes long")),
    ("compare-out-under-proc", ["compare", "{tmp}/run", "--out", UNDER_PROC], {}, ("--out", "cannot write")),
    ("compare-methods-empty", ["compare", "--methods", "", "--seeds", "0"], {}, ("--methods",)),
    ("compare-seeds-2-64", ["compare", "--methods", "nearest-goal", "--seeds", BIG_SEED], {},
     ("--seeds", "2**63 - 1")),
    # sweep and sweep-report: folders
    ("sweep-out-is-file", ["sweep", "{tmp}/spec.yaml", "--out", "{tmp}/taken.txt"], {"taken.txt": "x\n"},
     ("--out", "not a folder")),
    ("sweep-out-path-too-long", ["sweep", "{tmp}/spec.yaml", "--out", "{tmp}/" + LONG_PATH], {}, ("--out", "4096")),
    ("sweep-out-under-proc", ["sweep", "{tmp}/spec.yaml", "--out", UNDER_PROC], {}, ("--out", "cannot write")),
    ("sweep-seeds-2-64", ["sweep", "{tmp}/spec.yaml", "--out", "{tmp}/sw", "--seeds", BIG_SEED], {},
     ("--seeds", "2**63 - 1")),
    ("sweep-report-out-is-file", ["sweep-report", "{tmp}/sw", "--out", "{tmp}/taken.txt"], {"taken.txt": "x\n"},
     ("--out", "not a folder")),
    ("sweep-report-default-out-is-file", ["sweep-report", "{tmp}/sw"], {"sw/report": "x\n"},
     ("--out", "not a folder")),
    ("sweep-report-out-under-proc", ["sweep-report", "{tmp}/sw", "--out", UNDER_PROC], {}, ("--out", "cannot write")),
    # the other commands that take --seed share its range
    ("eval-seed-2-64", ["eval", "--policy", "nearest-goal", "--out", "{tmp}/ev", "--seed", BIG_SEED], {},
     ("--seed", "2**63 - 1")),
]


def _make(tmp: Path, files: dict[str, str]) -> None:
    for name, content in files.items():
        path = tmp / name
        path.parent.mkdir(parents=True, exist_ok=True)
        if content == "dir":
            path.mkdir()
        else:
            path.write_text(content)


def _listing(tmp: Path) -> set[str]:
    return {str(p.relative_to(tmp)) for p in tmp.rglob("*")}


@pytest.mark.parametrize("case", CASES, ids=[c[0] for c in CASES])
def test_cli_refuses_bad_out_path(case: tuple, tmp_path: Path, capsys, monkeypatch) -> None:
    _, argv, files, want = case
    _make(tmp_path, files)
    before = _listing(tmp_path)
    monkeypatch.chdir(tmp_path)
    argv = [a.replace("{tmp}", str(tmp_path)) for a in argv] + (["--quiet"] if argv[0] not in ("sweep-report",)
                                                                  else [])
    code: Any = None
    t0 = time.monotonic()
    try:
        code = main(argv)
    except SystemExit as exc:  # argparse errors
        code = exc.code
    elapsed = time.monotonic() - t0
    out, err = capsys.readouterr()
    assert "Traceback" not in out + err
    assert code == 2, f"exit code {code!r}, stderr {err.strip()[-300:]!r}"
    errors = [ln for ln in err.splitlines() if "error:" in ln]
    assert len(errors) == 1, err
    assert all(w in errors[0] for w in want), f"{errors[0]!r} does not name {want}"
    assert len(errors[0]) < 400
    assert _listing(tmp_path) == before, "something was written before the refusal"
    assert elapsed < TIME_LIMIT_S


# ------------------------------------------------------------------------------ the helper itself
def test_check_out_file_accepts_good_paths_and_creates_nothing(tmp_path: Path) -> None:
    longest = "a" * (NAME_MAX - NAME_SPARE - len(".onnx")) + ".onnx"
    for path in (tmp_path / "g.onnx", tmp_path / "new" / "deeper" / "g.onnx", tmp_path / longest):
        assert check_out_file(path, "--out", (".onnx",)) == path
    (tmp_path / "old.onnx").write_text("x")
    check_out_file(tmp_path / "old.onnx", "--out", (".onnx",))  # an existing file is replaced later
    assert check_out_path(tmp_path / "folder", "--out", "folder") == tmp_path / "folder"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["old.onnx"]


def test_check_out_file_names_the_option(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match="^--video: an empty file name"):
        check_out_file("  ", "--video")
    with pytest.raises(ValueError, match="--out must end in .gif or .mp4"):
        check_out_file(tmp_path / "v.GIFF", "--out", (".gif", ".mp4"))
    assert check_out_file(tmp_path / "v.GIF", "--out", (".gif", ".mp4"))  # suffixes compare in lower case
    with pytest.raises(ValueError, match="kind"):
        check_out_path(tmp_path, "--out", "socket")


@pytest.mark.skipif(os.geteuid() == 0, reason="root ignores folder permissions: no read-only folder to test")
def test_check_out_file_refuses_a_read_only_folder(tmp_path: Path) -> None:
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o555)
    try:
        with pytest.raises(ValueError, match="cannot write"):
            check_out_file(ro / "sub" / "g.onnx", "--out")
    finally:
        ro.chmod(0o755)


@pytest.mark.parametrize("command", ["eval", "demo"])
def test_an_empty_policy_is_named_in_eval_and_demo(tmp_path, capsys, command):
    from mrtanav.cli import main

    with pytest.raises(SystemExit) as exit_info:
        main([command, "--policy", "", "--out", str(tmp_path / "o")])
    err = capsys.readouterr().err
    assert exit_info.value.code == 2 and "--policy must not be empty" in err and "Traceback" not in err
