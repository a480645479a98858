"""``compare --methods ... --out DIR`` never writes into earlier results unless asked."""

from mrtanav.cli import main


def test_non_empty_out_needs_overwrite(tmp_path, capsys):
    out = tmp_path / "cmp"
    out.mkdir()
    (out / "table.md").write_text("earlier results\n")
    args = ["compare", "--methods", "random", "--sim-hours", "0.005", "--seeds", "0", "--envs", "2", "--out",
            str(out), "--quiet"]
    assert main(args) == 2
    assert "is not empty; pass --overwrite" in capsys.readouterr().err
    assert (out / "table.md").read_text() == "earlier results\n"
    assert main([*args, "--overwrite"]) == 0
    assert "random" in (out / "table.md").read_text()
