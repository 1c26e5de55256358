"""The import graph of a source tree's ``lfw`` package, read with ``ast``.

Every ``import`` and ``from ... import`` counts, at module level or inside a
function (a lazy import that breaks a cycle is still a cycle); relative
imports are resolved. An edge goes to the most specific module named
(``from lfw.io import pngstore`` -> ``lfw.io.pngstore``; ``from lfw.io import
X`` for a name X -> ``lfw.io``); a package's ``__init__`` run on the way is
not counted (Python's own, not the code's choice).

Run as a script to print the figures of a tree: ``python tests/import_graph.py src``.
"""
from __future__ import annotations

import ast
import sys
from pathlib import Path


def modules(src: Path) -> dict[str, Path]:
    """Dotted name -> file of every module of ``src/lfw`` (a package by its ``__init__``)."""
    out = {}
    for path in sorted((src / "lfw").rglob("*.py")):
        parts = list(path.relative_to(src).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = path
    return out


def _base(name: str, path: Path, level: int, module: str | None) -> str:
    """The absolute module a relative ``from`` names."""
    package = name.split(".") if path.name == "__init__.py" else name.split(".")[:-1]
    if level > 1:
        package = package[:len(package) - (level - 1)]
    return ".".join(package + ([module] if module else []))


def imports(src: Path) -> dict[str, set[str]]:
    """Module -> the lfw modules it imports (anywhere in its file)."""
    known = modules(src)
    graph: dict[str, set[str]] = {name: set() for name in known}
    for name, path in known.items():
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"), str(path))):
            targets = []
            if isinstance(node, ast.Import):
                targets = [alias.name for alias in node.names]
            elif isinstance(node, ast.ImportFrom):
                base = _base(name, path, node.level, node.module) if node.level else (node.module or "")
                for alias in node.names:
                    full = f"{base}.{alias.name}"
                    targets.append(full if full in known else base)
            for target in targets:
                while target and target not in known:  # `import lfw.a.b` of a name in a module
                    target = target.rpartition(".")[0]
                if target.startswith("lfw") and target != name:
                    graph[name].add(target)
    return graph


def package_of(module: str) -> str:
    """The top-level part of lfw a module belongs to (``lfw.render.canvas`` -> ``lfw.render``)."""
    parts = module.split(".")
    return ".".join(parts[:2])


def packages(graph: dict[str, set[str]]) -> dict[str, set[str]]:
    """The graph between lfw's top-level subpackages and modules (the root ``lfw`` left out:
    it is the public facade, above everything)."""
    out: dict[str, set[str]] = {}
    for a, targets in graph.items():
        if a == "lfw":
            continue
        pa = package_of(a)
        out.setdefault(pa, set())
        for b in targets:
            if b != "lfw" and package_of(b) != pa:
                out[pa].add(package_of(b))
    return out


#: The layers of lfw, lowest first: a module may import only from its own layer
#: or lower ones (the top-level subpackages and modules of lfw; the root ``lfw``,
#: the public facade, stands above them all). The older names of moved
#: modules are listed where they stood, for measuring an older tree.
LAYERS = (
    ("lfw.jit", "lfw.errors", "lfw.streams", "lfw.noise", "lfw.suggest", "lfw.tempdirs", "lfw.origins",
     "lfw.presets", "lfw.bufferpool", "lfw.version"),
    ("lfw.io", "lfw.atomicio", "lfw.imagelimits", "lfw.imageio", "lfw.pngstore", "lfw.pngruns", "lfw.exr"),
    ("lfw.color", "lfw.colorspace", "lfw.composite"),
    ("lfw.optics", "lfw.textures"),
    ("lfw.render", "lfw.sensor"),
    ("lfw.spec",),
    ("lfw.lamps", "lfw.lights", "lfw.pairs_pass", "lfw._pairs_pass_nb"),
    ("lfw.pipeline", "lfw.options", "lfw.generate", "lfw.preview", "lfw.compare", "lfw.dataset", "lfw.augment", "lfw.demo"),
    ("lfw.torch", "lfw.albumentations", "lfw.editor", "lfw.cli"),
)


def layer_of(module: str) -> int:
    """The index in :data:`LAYERS` of a module's part of lfw (the root: above all)."""
    if module == "lfw":
        return len(LAYERS)
    part = package_of(module)
    for rank, names in enumerate(LAYERS):
        if part in names:
            return rank
    raise KeyError(f"{part} is in no layer of LAYERS")


def upward(graph: dict[str, set[str]]) -> list[tuple[str, str]]:
    """Every import (module, imported module) from a lower layer into a higher one."""
    return sorted((a, b) for a, targets in graph.items() for b in targets if layer_of(b) > layer_of(a))


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one node (Tarjan), each sorted."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    found = []
    counter = [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in sorted(graph.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            part = []
            while True:
                w = stack.pop()
                on.discard(w)
                part.append(w)
                if w == v:
                    break
            if len(part) > 1:
                found.append(sorted(part))

    sys.setrecursionlimit(max(10000, sys.getrecursionlimit()))
    for v in sorted(graph):
        if v not in index:
            visit(v)
    return sorted(found)


def main(argv: list[str]) -> None:
    src = Path(argv[1] if len(argv) > 1 else "src")
    graph = imports(src)
    module_cycles = cycles(graph)
    package_cycles = cycles(packages(graph))
    print(f"modules: {len(graph)}, import edges: {sum(map(len, graph.values()))}")
    print(f"module SCCs with a cycle: {len(module_cycles)}, modules in them: {sum(map(len, module_cycles))}")
    for part in module_cycles:
        print("   ", " ".join(part))
    print(f"package SCCs with a cycle: {len(package_cycles)}")
    for part in package_cycles:
        print("   ", " ".join(part))
    up = upward(graph)
    print(f"upward imports: {len(up)}")
    for a, b in up:
        print(f"    {a} -> {b}")


if __name__ == "__main__":
    main(sys.argv)
