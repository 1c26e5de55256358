"""GLOW: radial gradient, bright core fading outward.

Value ``curve(1 - r) ** light_falloff`` where r is the elliptical distance
normalised by (scale_x, scale_y) units, rotated by ``rotation``.
"""
from __future__ import annotations

COMPONENT = "scattering"  # light scattered around the source

import math
from dataclasses import dataclass

import numpy as np

from lfw.render.context import element_color, element_rotation, placement, shape_curve
from lfw.render.elements._declare import COLORED, GAIN, PLACED, PROFILE, SIZED, TURNED
from lfw.render.elements._grid import Placed, add_rgb, offsets_px, placed_region, rotate

PROPERTIES = {}
HONOURS = GAIN + COLORED + PLACED + TURNED + SIZED + PROFILE
DEFAULTS = {"light_falloff": 2.0}
NOTES = {"rotation": {"needs": {"scale_y": 0.5}}, "track_target": {"needs": {"scale_y": 0.5}}}


SAMPLES = 4  # canvas samples across the finest feature (half the smaller radius)


@dataclass(frozen=True)
class GlowLayout(Placed):
    """One glow in pixel numbers: all :func:`draw` reads."""

    rgb: np.ndarray                   # linear gain x colour, float32 (3,)
    falloff: float                    # power of the fade (light_falloff)
    interpolation: int                # curve of the fade (shape_curve mode)


def layout(el: dict, ctx) -> GlowLayout | None:
    placed = placement(el, ctx)
    if placed is None:
        return None
    gain, sx, sy, unit, center = placed
    rotation = element_rotation(el, ctx)
    c, s = math.cos(rotation), math.sin(rotation)
    # bounding box of the rotated ellipse (a thin glow only costs its own strip)
    half_w = math.hypot(sx * c, sy * s) * unit
    half_h = math.hypot(sx * s, sy * c) * unit
    return GlowLayout(center=center, half_extent=(half_w, half_h), feature_px=min(sx, sy) * unit * 0.5, unit=unit,
                      radii=(sx, sy), rotation=rotation, rgb=element_color(el, ctx) * gain,
                      falloff=float(el["light_falloff"]), interpolation=int(el["interpolation"]))


def profile(lay: GlowLayout, dx: np.ndarray, dy: np.ndarray) -> np.ndarray:
    """Brightness (0..1) at pixel offsets ``dx``, ``dy`` from the centre (x right, y up)."""
    u, v = rotate(dx / lay.unit, dy / lay.unit, lay.rotation)
    r = np.sqrt((u / np.float32(lay.radii[0])) ** 2 + (v / np.float32(lay.radii[1])) ** 2)
    return shape_curve(np.clip(1.0 - r, 0.0, 1.0), lay.interpolation) ** np.float32(lay.falloff)


def draw(lay: GlowLayout, canvas) -> None:
    region = placed_region(canvas, lay, SAMPLES)
    if region.empty:
        return
    add_rgb(region, profile(lay, *offsets_px(region, lay.center)), lay.rgb)
