"""The architecture rules (docs/architecture.md) hold on the package and tools/, and the checker
catches each kind of breach in a planted package."""

from pathlib import Path

from tests.import_graph import cycles, long_code, package_graph, read_graph, render_layers, violations

ROOT = Path(__file__).resolve().parents[1]


def _graph():
    return package_graph(ROOT)


def test_package_and_tools_follow_the_rules():
    modules = _graph()
    assert len(modules) > 150 and "mrtanav.env.vec_env" in modules and "tools.results_tables" in modules
    assert violations(modules, "mrtanav") == []


def test_the_driver_imports_only_the_task_interface():
    driver = _graph()["mrtanav.env.vec_env"]
    assert not [t for t, _ in driver.imports if t.startswith("mrtanav.env.tasks")]
    assert "mrtanav.env.task" in {t for t, _ in driver.imports}


def _plant(tmp_path: Path, files: dict[str, str]) -> dict:
    for rel, text in files.items():
        path = tmp_path / "pkg" / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
    return read_graph(tmp_path / "pkg", "pkg")


def test_a_planted_cycle_is_caught(tmp_path):
    modules = _plant(tmp_path, {"__init__.py": "", "env/__init__.py": "", "env/a.py": "from pkg.env.b import f\n",
                                "env/b.py": "def f():\n    from pkg.env import a  # a function-level import\n"})
    assert cycles(modules) == [["pkg.env.a", "pkg.env.b"]]
    assert violations(modules, "pkg") == ["import cycle: pkg.env.a -> pkg.env.b"]


def test_upward_private_alias_and_sys_path_breaches_are_caught(tmp_path):
    modules = _plant(tmp_path, {
        "__init__.py": "", "sim/__init__.py": "", "env/__init__.py": "",
        "sim/world.py": "from pkg.env.task import Task\n",  # sim below env: upward
        "env/task.py": "from pkg.sim.world import _helper\nimport sys\nsys.path.insert(0, '.')\nclass Task: ...\n",
        "env/old.py": '"""Deprecated alias of pkg.env.task."""\nfrom pkg.env.task import Task\n',
        "env/user.py": "from . import old\n",  # relative import of the alias
    })
    found = "\n".join(violations(modules, "pkg"))
    assert "pkg.sim.world (sim) imports pkg.env.task (env), not a lower layer" in found
    assert "imports the private name _helper of pkg.sim.world" in found
    assert "pkg.env.task reads or edits sys.path" in found
    assert "pkg.env.user imports the deprecated alias pkg.env.old" in found
    assert "import cycle: pkg.env.task -> pkg.sim.world" in found


# files and functions allowed over the limits, each with its reason (docs/architecture.md)
LONG_CODE_EXCEPTIONS: dict[str, str] = {}


def test_files_and_functions_are_small():
    over = long_code(ROOT / "mrtanav")
    assert {k: v for k, v in over.items() if k not in LONG_CODE_EXCEPTIONS} == {}
    assert set(LONG_CODE_EXCEPTIONS) <= set(over)  # an exception that no longer applies is removed


def test_architecture_page_shows_the_current_layers():
    page = (ROOT / "docs" / "architecture.md").read_text()
    assert render_layers(_graph(), "mrtanav") in page, "regenerate: python -m tests.import_graph --write"
