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

import numpy as np

from lfw.render.context import placement, element_color, element_rotation, shape_curve
from lfw.render.elements._declare import COLOURED, GAIN, PLACED, PROFILE, SIZED, TURNED, number
from lfw.render.elements._grid import box_region, offsets_units, rotate
from lfw.render.elements._spectrum import SPECTRUM, add_tinted

CUSP_GAIN = 1.5

PROPERTIES = {
    "caustic_shape": number(0.5, 0.0, 1.0, "0 circle .. 1 astroid (X)"),
    "caustic_thikness": number(0.1, 0.0, 1.0, "line width, fraction of the radius"),
    **SPECTRUM,
}
HONOURS = GAIN + COLOURED + PLACED + TURNED + SIZED + PROFILE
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


def render(el: dict, ctx, canvas) -> None:
    placed = placement(el, ctx)
    if placed is None:
        return
    gain, sx, sy, unit, center = placed
    r_px = min(sx, sy) * unit
    thick = el["caustic_thikness"]
    if r_px < 0.5 or thick <= 0:
        return
    factor = canvas.level_for(max(thick * r_px, 1.0), 3)
    reach = 1.0 + thick + 2.0 / r_px
    region = box_region(canvas, factor, center, sx * unit * reach, sy * unit * reach)
    if region.empty:
        return
    dx, dy = offsets_units(region, center, unit)
    u, v = rotate(dx, dy, element_rotation(el, ctx))
    x, y = u / np.float32(sx), v / np.float32(sy)
    shape = float(np.clip(el["caustic_shape"], 0.0, 1.0))
    d = caustic_distance(x, y, shape)
    px = factor / r_px  # one sample, in radii
    half = max(thick / 2, px * 0.75)
    profile = np.clip(1.0 - np.abs(d) / np.float32(half), 0.0, 1.0)
    profile = shape_curve(profile, el["interpolation"]) ** np.float32(max(el["light_falloff"], 1e-3))
    value = profile * np.float32(min(1.0, (thick / 2) / half))
    if shape > 0:
        cusp = np.abs(x * x - y * y) / np.maximum(x * x + y * y, np.float32(1e-12))  # |cos 2 theta|
        value = value * (np.float32(1.0) + np.float32(CUSP_GAIN * shape) * cusp ** 6)
    add_tinted(region, value, element_color(el, ctx) * gain, el, lambda: d / np.float32(2 * half) + 0.5)
