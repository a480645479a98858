"""An independent reader of the package's import graph (the ``ast`` of every file, nothing imported).

:func:`read_graph` lists every ``import`` of a package's own modules, at module level, inside
functions and under ``TYPE_CHECKING`` alike; :func:`violations` checks the architecture rules
of docs/architecture.md against it: layers import only downward, no cycles, no other module's
private names, no ``sys.path`` edits, and no use of a "Deprecated alias" module.
"""

from __future__ import annotations

import ast
from dataclasses import dataclass, field
from pathlib import Path

# the layers, lowest first (docs/architecture.md); a module may import its own package and lower ranks
# (eval sits above train: it reads training run folders and their configs; train never imports eval)
LAYERS = {"utils": 0, "configs": 0, "scenarios": 0, "pretrained": 0, "sim": 1, "env": 2, "policies": 3,
          "train": 4, "eval": 5, "results": 6, "sweep": 7, "deploy": 7, "integrations": 7, "cli": 8,
          "": 9, "tools": 10}
ALIAS_MARK = "Deprecated alias"


@dataclass
class Module:
    name: str
    path: Path
    tree: ast.Module
    alias: bool = False
    imports: list[tuple[str, int]] = field(default_factory=list)  # (module, line)
    private: list[tuple[str, str, int]] = field(default_factory=list)  # (module, name, line)


def _module_names(root: Path, package: str) -> dict[str, Path]:
    names = {}
    for path in sorted(root.rglob("*.py")):
        parts = path.relative_to(root).with_suffix("").parts
        parts = parts[:-1] if parts[-1] == "__init__" else parts
        names[".".join((package, *parts)) if parts else package] = path
    return names


def _resolve(mod: Module, node: ast.ImportFrom, is_pkg: bool) -> str:
    if not node.level:
        return node.module or ""
    base = mod.name.split(".")
    base = base if is_pkg else base[:-1]
    base = base[: len(base) - (node.level - 1)]
    return ".".join(base + ([node.module] if node.module else []))


def _deepest(name: str, known: dict[str, Path]) -> str | None:
    while name and name not in known:
        name = name.rpartition(".")[0]
    return name or None


def read_graph(root: Path, package: str, extra: dict[str, Path] | None = None) -> dict[str, Module]:
    """Every module of ``package`` (its folder ``root``) and of ``extra`` (name -> file, e.g. tools)."""
    files = {**_module_names(root, package), **(extra or {})}
    modules = {}
    for name, path in files.items():
        tree = ast.parse(path.read_text(), str(path))
        doc = ast.get_docstring(tree) or ""
        modules[name] = Module(name, path, tree, alias=doc.startswith(ALIAS_MARK))
    for mod in modules.values():
        is_pkg = mod.path.name == "__init__.py"
        for node in ast.walk(mod.tree):
            if isinstance(node, ast.Import):
                targets = [(a.name, None) for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                base = _resolve(mod, node, is_pkg)
                targets = [(f"{base}.{a.name}" if f"{base}.{a.name}" in files else base, a.name) for a in node.names]
            else:
                continue
            for target, imported in targets:
                if not (target == package or target.startswith(package + ".")):
                    continue
                found = _deepest(target, files)
                if found and found != mod.name:
                    mod.imports.append((found, node.lineno))
                if imported and imported.startswith("_") and not imported.startswith("__") and found != mod.name:
                    mod.private.append((found or target, imported, node.lineno))
    return modules


def layer(name: str, package: str) -> str:
    """The layer key of a module: its first sub-package under ``package`` ("" for the root)."""
    if name.startswith("tools."):
        return "tools"
    parts = name.split(".")
    return parts[1] if len(parts) > 1 and parts[1] != "__main__" else ""


def cycles(modules: dict[str, Module]) -> list[list[str]]:
    """Strongly connected components with more than one module (Tarjan, iterative), aliases left out."""
    graph = {m.name: sorted({t for t, _ in m.imports if t in modules and not modules[t].alias})
             for m in modules.values() if not m.alias}
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    found = []
    for start in graph:
        if start in index:
            continue
        work = [(start, iter(graph[start]))]
        index[start] = low[start] = len(index)
        stack.append(start)
        on_stack.add(start)
        while work:
            node, children = work[-1]
            child = next(children, None)
            if child is not None:
                if child not in index:
                    index[child] = low[child] = len(index)
                    stack.append(child)
                    on_stack.add(child)
                    work.append((child, iter(graph[child])))
                elif child in on_stack:
                    low[node] = min(low[node], index[child])
                continue
            work.pop()
            if work:
                low[work[-1][0]] = min(low[work[-1][0]], low[node])
            if low[node] == index[node]:
                comp = []
                while True:
                    top = stack.pop()
                    on_stack.discard(top)
                    comp.append(top)
                    if top == node:
                        break
                if len(comp) > 1:
                    found.append(sorted(comp))
    return found


def _edits_sys_path(tree: ast.Module) -> list[int]:
    lines = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Attribute) and node.attr == "path" and isinstance(node.value, ast.Name) \
                and node.value.id == "sys":
            lines.append(node.lineno)
    return lines


def violations(modules: dict[str, Module], package: str, layers: dict[str, int] = LAYERS) -> list[str]:
    """Every broken rule, one line each (empty: the graph is clean)."""
    out = []
    for mod in modules.values():
        if mod.alias:
            continue
        here = layer(mod.name, package)
        if here not in layers:
            out.append(f"{mod.name}: sub-package {here!r} has no layer in LAYERS")
            continue
        for target, line in mod.imports:
            if target not in modules:
                continue
            there = layer(target, package)
            if modules[target].alias:
                out.append(f"{mod.path}:{line}: {mod.name} imports the deprecated alias {target}")
            elif there != here and layers.get(there, 99) >= layers[here]:
                out.append(f"{mod.path}:{line}: {mod.name} ({here or 'root'}) imports {target} "
                           f"({there or 'root'}), not a lower layer")
        for target, name, line in mod.private:
            out.append(f"{mod.path}:{line}: {mod.name} imports the private name {name} of {target}")
        for line in _edits_sys_path(mod.tree):
            out.append(f"{mod.path}:{line}: {mod.name} reads or edits sys.path")
    out += [f"import cycle: {' -> '.join(c)}" for c in cycles(modules)]
    return out


def layer_edges(modules: dict[str, Module], package: str) -> dict[tuple[str, str], int]:
    """How many imports go from each layer to each other layer (aliases left out)."""
    edges: dict[tuple[str, str], int] = {}
    for mod in modules.values():
        if mod.alias or mod.name.startswith("tools."):
            continue
        for target, _ in mod.imports:
            if target in modules and not modules[target].alias:
                a, b = layer(mod.name, package), layer(target, package)
                if a != b:
                    edges[a, b] = edges.get((a, b), 0) + 1
    return edges


def render_layers(modules: dict[str, Module], package: str, layers: dict[str, int] = LAYERS) -> str:
    """A Mermaid flowchart of the layers and of which layer imports which (counts left out, so that
    the picture changes only when the architecture does)."""
    present = sorted({layer(m.name, package) for m in modules.values()
                      if not m.alias and not m.name.startswith("tools.")}, key=lambda n: (layers.get(n, 99), n))
    node = {name: name or "root" for name in present}
    lines = ["```mermaid", "flowchart BT"]
    for name in present:
        label = f"{package}/{name}" if name else f"{package} (root)"
        lines.append(f'  {node[name]}["{label}"]')
    for a, b in sorted(layer_edges(modules, package), key=lambda e: (layers[e[0]], e)):
        lines.append(f"  {node[a]} --> {node[b]}")
    lines.append("```")
    return "\n".join(lines)


def long_code(root: Path, max_file: int = 400, max_function: int = 60) -> dict[str, int]:
    """Files over ``max_file`` lines and functions over ``max_function`` lines (``def`` to its
    last line), as ``path`` / ``path::function`` -> lines."""
    found = {}
    for path in sorted(root.rglob("*.py")):
        text = path.read_text()
        rel = path.relative_to(root.parent).as_posix()
        if len(text.splitlines()) > max_file:
            found[rel] = len(text.splitlines())
        for node in ast.walk(ast.parse(text)):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                size = node.end_lineno - node.lineno + 1
                if size > max_function:
                    found[f"{rel}::{node.name}"] = size
    return found


PAGE_TOOL = "python -m tests.import_graph --write"


def package_graph(repo: Path) -> dict[str, Module]:
    """The graph of ``repo``'s package and its tools/ scripts."""
    tools = {f"tools.{p.stem}": p for p in sorted((repo / "tools").glob("*.py"))}
    return read_graph(repo / "mrtanav", "mrtanav", tools)


if __name__ == "__main__":  # regenerate the layer picture of docs/architecture.md
    import sys

    from mrtanav.results.markdown import splice
    from mrtanav.utils.files import write_text

    repo = Path(__file__).resolve().parents[1]
    page = repo / "docs" / "architecture.md"
    text = splice(page.read_text(), "layers", render_layers(package_graph(repo), "mrtanav"), PAGE_TOOL, page)
    if "--write" in sys.argv[1:]:
        write_text(page, text)
    else:
        print(text)
