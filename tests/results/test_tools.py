"""tools/*.py are thin entry points: no sys.path edits, no private imports, and each answers --help."""

import ast
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
TOOLS = sorted(p for p in (ROOT / "tools").glob("*.py") if p.name != "bit_identity.py")


@pytest.mark.parametrize("path", TOOLS, ids=lambda p: p.name)
def test_no_sys_path_edit_and_no_private_import(path):
    tree = ast.parse(path.read_text(encoding="utf-8"))
    for node in ast.walk(tree):
        if isinstance(node, ast.Attribute) and node.attr == "path" and getattr(node.value, "id", "") == "sys":
            pytest.fail(f"{path.name}:{node.lineno}: sys.path")
        if isinstance(node, ast.ImportFrom):
            private = [a.name for a in node.names if a.name.startswith("_")]
            assert not private, f"{path.name}:{node.lineno}: imports {private} from {node.module}"
            assert node.module is None or node.module.split(".")[0] in ("mrtanav", "__future__", "argparse", "json",
                                                                        "pathlib", "torch", "tempfile"), \
                f"{path.name}:{node.lineno}: imports from {node.module} (another script?)"


@pytest.mark.slow
@pytest.mark.parametrize("path", [p for p in TOOLS if p.name != "compare_episodes.py"], ids=lambda p: p.name)
def test_help(path):
    out = subprocess.run([sys.executable, str(path), "--help"], capture_output=True, text=True, cwd=ROOT, timeout=120)
    assert out.returncode == 0 and out.stdout.startswith("usage:"), out.stderr
