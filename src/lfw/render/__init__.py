"""Rendering: concrete spec + image size + light position -> linear HDR flare.

The names below load :mod:`lfw.render.renderer` (the canvas, OpenCV) on first
use, so that the element modules (:mod:`lfw.render.elements`) import alone.
"""
_RENDERER = ("render_canvas", "render_flare", "render_flare_layers", "render_flares", "render_flares_layers",
             "sum_layers")


def __getattr__(name: str):
    if name not in _RENDERER:
        raise AttributeError(f"module 'lfw.render' has no attribute {name!r}")
    from lfw.render import renderer
    return getattr(renderer, name)


__all__ = list(_RENDERER)
