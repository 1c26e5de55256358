"""lfw — Lens Flare Wizard: lens-flare training data without Blender.

Public surface::

    from lfw import load_spec, sample_spec, render_flare, composite
"""
from lfw.version import __version__  # noqa: E402
from lfw.spec import FlareTemplate, SpecError, load_spec, parse_spec, sample_spec  # noqa: E402
from lfw.render import render_flare  # noqa: E402
from lfw.color.composite import composite  # noqa: E402

__all__ = [
    "__version__", "FlareTemplate", "SpecError", "load_spec", "parse_spec",
    "sample_spec", "render_flare", "composite",
]
