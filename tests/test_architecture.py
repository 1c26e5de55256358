"""The shape of src/lfw: no import cycles, every import downward, a light spec layer.

Imports are read with ``ast`` (:mod:`tests.import_graph`): module-level and
function-level ones alike, relative ones resolved.
"""
import json
import os
import subprocess
import sys
from pathlib import Path

from tests.import_graph import LAYERS, cycles, imports, layer_of, modules, package_of, packages, upward

SRC = Path(__file__).resolve().parents[1] / "src"


def test_no_module_of_lfw_takes_part_in_an_import_cycle():
    assert cycles(imports(SRC)) == []


def test_no_part_of_lfw_takes_part_in_an_import_cycle():
    """The top-level subpackages and modules of lfw as nodes (the root ``lfw``, the facade, left out)."""
    assert cycles(packages(imports(SRC))) == []


def test_every_import_goes_to_the_same_layer_or_a_lower_one():
    assert upward(imports(SRC)) == []
    assert layer_of("lfw.jit") == 0 and layer_of("lfw") == len(LAYERS)


def test_the_dispatcher_imports_nothing_of_lfw():
    assert imports(SRC)["lfw.jit"] == set()


def loaded_by(statement: str) -> list[str]:
    """The modules a fresh interpreter holds after ``statement``."""
    env = {**os.environ, "PYTHONPATH": str(SRC)}
    code = f"import json, sys\n{statement}\nprint(json.dumps(sorted(sys.modules)))"
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout.splitlines()[-1])


def kernel_modules() -> set[str]:
    """The compiled halves (``_*_nb``) and the modules that dispatch to them."""
    names = set()
    for name, path in modules(SRC).items():
        text = path.read_text(encoding="utf-8")
        if name.rpartition(".")[2].endswith("_nb") or ("jit.load(" in text and "def _load" in text):
            names.add(name)
    return names


def test_import_lfw_spec_loads_no_opencv_numba_canvas_or_kernel():
    heavy = {"cv2", "numba", "lfw.render.canvas", "lfw.render.renderer", "lfw.render.backend"}
    kernels = kernel_modules()
    assert {"lfw.color._encode_nb", "lfw.render.canvas_pass", "lfw.pairs_pass"} <= kernels
    # element modules hold their own dispatch (jit.load) to a compiled half: those may load, the halves not
    allowed = {name for name in kernels if name.startswith("lfw.render.elements.") and not name.endswith("_nb")}
    loaded = set(loaded_by("import lfw.spec"))
    assert "lfw.spec" in loaded and "lfw.render.elements.glow" in loaded
    assert loaded & (heavy | (kernels - allowed)) == set()


def test_the_renderer_loads_what_the_spec_layer_leaves_out():
    """The check above can fail: rendering loads the canvas and OpenCV."""
    loaded = set(loaded_by("import lfw.render.renderer"))
    assert {"cv2", "lfw.render.canvas", "lfw.render.canvas_pass"} <= loaded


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
