"""The shape of src/lfw: no import cycles, every import downward, a light spec layer.

Imports are read with ``ast`` (:mod:`tests.import_graph`): module-level and
function-level ones alike, relative ones resolved.
"""
from pathlib import Path

from tests.import_graph import LAYERS, cycles, imports, modules, package_of, packages, upward

SRC = Path(__file__).resolve().parents[1] / "src"


def test_no_module_of_lfw_takes_part_in_an_import_cycle():
    assert cycles(imports(SRC)) == []


def test_every_part_of_lfw_has_a_layer():
    parts = {package_of(name) for name in modules(SRC) if name != "lfw"}
    placed = {name for layer in LAYERS for name in layer}
    assert parts <= placed, sorted(parts - placed)


def test_the_graph_reader_sees_function_level_and_relative_imports(tmp_path):
    """The checks above can fail: a lazy import inside a function and a relative
    import each count as an edge, and two modules importing each other are a cycle."""
    pkg = tmp_path / "lfw"
    (pkg / "sub").mkdir(parents=True)
    (pkg / "__init__.py").write_text("")
    (pkg / "sub" / "__init__.py").write_text("from . import b\n")
    (pkg / "sub" / "a.py").write_text("def f():\n    from lfw.sub.b import g\n    return g\n")
    (pkg / "sub" / "b.py").write_text("from .a import f\nfrom .. import jit\n")
    (pkg / "jit.py").write_text("import lfw.sub.a\n")
    graph = imports(tmp_path)
    assert graph["lfw.sub.a"] == {"lfw.sub.b"}
    assert graph["lfw.sub.b"] == {"lfw.sub.a", "lfw.jit"}
    assert graph["lfw.sub"] == {"lfw.sub.b"}
    assert cycles(graph) == [["lfw.jit", "lfw.sub.a", "lfw.sub.b"]]
    assert cycles(packages(graph)) == [["lfw.jit", "lfw.sub"]]
    assert upward({"lfw.jit": {"lfw.render.canvas"}, "lfw.render.canvas": {"lfw.jit"}}) == [
        ("lfw.jit", "lfw.render.canvas")]
