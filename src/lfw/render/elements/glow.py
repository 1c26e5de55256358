"""GLOW: radial gradient, bright core fading outward.

Value ``curve(1 - r) ** light_falloff`` where r is the elliptical distance
normalised by (scale_x, scale_y) units, rotated by ``rotation``.
"""
from __future__ import annotations

COMPONENT = "scattering"  # light scattered around the source

import math

import numpy as np

from lfw.render.context import (
    placement, element_color, element_rotation, shape_curve,
)
from lfw.render.elements._declare import COLOURED, GAIN, PLACED, PROFILE, SIZED, TURNED
from lfw.render.elements._grid import add_rgb, box_region, offsets_units, rotate

PROPERTIES = {}
HONOURS = GAIN + COLOURED + PLACED + TURNED + SIZED + PROFILE
DEFAULTS = {"light_falloff": 2.0}
NOTES = {"rotation": {"needs": {"scale_y": 0.5}}, "track_target": {"needs": {"scale_y": 0.5}}}


def render(el: dict, ctx, canvas) -> None:
    placed = placement(el, ctx)
    if placed is None:
        return
    gain, sx, sy, unit, center = placed
    factor = canvas.level_for(min(sx, sy) * unit * 0.5, 4)
    rotation = element_rotation(el, ctx)
    c, s = math.cos(rotation), math.sin(rotation)
    # bounding box of the rotated ellipse (a thin glow only costs its own strip)
    half_w = math.hypot(sx * c, sy * s) * unit
    half_h = math.hypot(sx * s, sy * c) * unit
    region = box_region(canvas, factor, center, half_w, half_h)
    if region.empty:
        return
    dx, dy = offsets_units(region, center, unit)
    u, v = rotate(dx, dy, rotation)
    r = np.sqrt((u / np.float32(sx)) ** 2 + (v / np.float32(sy)) ** 2)
    value = shape_curve(np.clip(1.0 - r, 0.0, 1.0), el["interpolation"]) ** np.float32(el["light_falloff"])
    add_rgb(region, value, element_color(el, ctx) * gain)
