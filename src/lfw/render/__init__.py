"""Rendering: concrete spec + image size + light position -> linear HDR flare."""
from lfw.render.renderer import render_canvas, render_flare, render_flares

__all__ = ["render_canvas", "render_flare", "render_flares"]
