"""CAUSTIC: a thin bright outline between a circle and an astroid (four cusps).

The curve is the superellipse ``|x|**q + |y|**q = 1`` with
``q = 2 / (1 + 2 * caustic_shape)``: shape 0 is a circle (q = 2), shape 1 the
astroid ``x = cos**3 t, y = sin**3 t`` (q = 2/3), in radii ``scale_x``,
``scale_y`` (units) around the element centre, which sits at the mirrored
position (``position`` 2 by default). The line is ``caustic_thikness`` x the
radius wide; across it brightness falls as ``(1 - |d| / half) **
light_falloff``; light gathers at the cusps (up to 2.5x at shape 1).
``use_spectrum`` blends the line towards a rainbow from inside to outside,
repeated ``spectrum_offset`` times.
"""
from __future__ import annotations

COMPONENT = "reflective"  # light reflected between lens surfaces (a ghost)

from dataclasses import dataclass

import numpy as np

from lfw.render.context import element_color, element_rotation, placement, shape_curve
from lfw.render.elements._declare import COLORED, GAIN, PLACED, PROFILE, SIZED, TURNED, number
from lfw.render.elements._grid import Placed, box_fields, offsets_px, placed_region, rotate
from lfw.render.elements._spectrum import SPECTRUM, Tinted, add_tinted, spectrum_tint

CUSP_GAIN = 1.5

PROPERTIES = {
    "caustic_shape": number(0.5, 0.0, 1.0, "0 circle .. 1 astroid (X)"),
    "caustic_thikness": number(0.1, 0.0, 1.0, "line width, fraction of the radius"),
    **SPECTRUM,
}
HONOURS = GAIN + COLORED + PLACED + TURNED + SIZED + PROFILE
DEFAULTS = {"scale_x": 0.05, "scale_y": 0.05, "position": 2.0}
NOTES = {"scale_x": {"doc": "radius in x"}, "scale_y": {"doc": "radius in y"},
         "light_falloff": {"doc": "power of the fade across the line"}}


def caustic_distance(x: np.ndarray, y: np.ndarray, shape: float) -> np.ndarray:
    """Approximate signed distance (in radii) to the caustic curve; < 0 inside."""
    q = np.float32(2.0 / (1.0 + 2.0 * shape))
    ax = np.maximum(np.abs(x), np.float32(1e-6))
    ay = np.maximum(np.abs(y), np.float32(1e-6))
    px, py = ax ** q, ay ** q
    F = (px + py) ** (1 / q)
    # |grad F| = F**(1-q) * sqrt(|x|**(2q-2) + |y|**(2q-2))
    grad = F ** (1 - q) * np.sqrt(px * px / (ax * ax) + py * py / (ay * ay))
    return ((F - 1.0) / np.maximum(grad, np.float32(1e-6))).astype(np.float32)


SAMPLES = 3  # canvas samples across the line


@dataclass(frozen=True)
class CausticLayout(Placed, Tinted):
    """One caustic in pixel numbers: all :func:`draw` reads."""

    radius_px: float                  # the smaller radius, px
    shape: float                      # 0 circle .. 1 astroid
    thickness: float                  # line width, fraction of the radius
    falloff: float                    # power of the fade across the line
    interpolation: int                # curve of the fade


def layout(el: dict, ctx) -> CausticLayout | None:
    placed = placement(el, ctx)
    thick = el["caustic_thikness"]
    if placed is None or placed.radius_px < 0.5 or thick <= 0:
        return None
    gain, sx, sy, unit, center = placed
    r_px = placed.radius_px
    reach = 1.0 + thick + 2.0 / r_px
    return CausticLayout(**box_fields(center, unit, (sx, sy), reach, max(thick * r_px, 1.0), element_rotation(el, ctx)),
                         radius_px=r_px, shape=float(np.clip(el["caustic_shape"], 0.0, 1.0)), thickness=thick,
                         falloff=el["light_falloff"], interpolation=el["interpolation"],
                         rgb=element_color(el, ctx) * gain, spectrum=spectrum_tint(el))


def profile(lay: CausticLayout, dx: np.ndarray, dy: np.ndarray, spacing_px: float = 1.0):
    """(brightness, place across the line 0..1 as a function) at pixel offsets ``dx``, ``dy``
    from the centre (x right, y up), sampled every ``spacing_px`` pixels (the line is
    never thinner than 1.5 samples)."""
    u, v = rotate(dx / lay.unit, dy / lay.unit, lay.rotation)
    x, y = u / np.float32(lay.radii[0]), v / np.float32(lay.radii[1])
    shape, thick = lay.shape, lay.thickness
    d = caustic_distance(x, y, shape)
    px = spacing_px / lay.radius_px  # one sample, in radii
    half = max(thick / 2, px * 0.75)
    value = np.clip(1.0 - np.abs(d) / np.float32(half), 0.0, 1.0)
    value = shape_curve(value, lay.interpolation) ** np.float32(max(lay.falloff, 1e-3))
    value = value * np.float32(min(1.0, (thick / 2) / half))
    if shape > 0:
        cusp = np.abs(x * x - y * y) / np.maximum(x * x + y * y, np.float32(1e-12))  # |cos 2 theta|
        value = value * (np.float32(1.0) + np.float32(CUSP_GAIN * shape) * cusp ** 6)
    return value, lambda: d / np.float32(2 * half) + 0.5


def draw(lay: CausticLayout, canvas) -> None:
    region = placed_region(canvas, lay, SAMPLES)
    if region.empty:
        return
    value, across = profile(lay, *offsets_px(region, lay.center), region.factor)
    add_tinted(region, value, lay.rgb, lay.spectrum, across)
