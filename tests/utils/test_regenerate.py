import pytest

from mrtanav.utils.files import regenerate


def test_check_names_stale_files_and_write_fixes_them(tmp_path):
    a, b = tmp_path / "a.md", tmp_path / "b.md"
    a.write_text("old\n")
    b.write_text("same\n")
    docs = {a: "new\n", b: "same\n"}
    with pytest.raises(SystemExit, match=r"out of date \(run python tool.py --write\): a.md$"):
        regenerate(docs, "check", "tool.py", tmp_path)
    regenerate(docs, "write", "tool.py", tmp_path)
    assert a.read_text() == "new\n" and b.read_text() == "same\n"
    regenerate(docs, "check", "tool.py", tmp_path)  # nothing stale: returns
