"""Rendering: concrete spec + image size + light position -> linear HDR flare."""
from lfw.render.renderer import (
    render_canvas, render_flare, render_flare_layers, render_flares, render_flares_layers, sum_layers,
)

__all__ = ["render_canvas", "render_flare", "render_flare_layers", "render_flares", "render_flares_layers",
           "sum_layers"]
