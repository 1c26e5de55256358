"""lfw — Lens Flare Wizard: lens-flare training data without Blender.

Public surface::

    from lfw import load_spec, sample_spec, render_flare, composite

``render_flare`` and ``composite`` load the renderer (OpenCV, the kernels) on
first use: ``import lfw.spec`` stays light.
"""
from lfw.spec import FlareTemplate, SpecError, load_spec, parse_spec, sample_spec
from lfw.version import __version__


def __getattr__(name: str):
    if name == "render_flare":
        from lfw.render.renderer import render_flare
        return render_flare
    if name == "composite":
        from lfw.color.composite import composite
        return composite
    raise AttributeError(f"module 'lfw' has no attribute {name!r}")


__all__ = [
    "__version__", "FlareTemplate", "SpecError", "load_spec", "parse_spec",
    "sample_spec", "render_flare", "composite",
]
