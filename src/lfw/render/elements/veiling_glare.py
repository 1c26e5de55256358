"""VEILING_GLARE: the smooth power-law tail of light scattered around the source.

    I(r) = gain * colour / (1 + (r / r0)^n)

with r the (elliptical, rotated) distance from the element centre, r0 =
``scale_x`` x ``scale_y`` units (the knee) and n = ``light_falloff`` (real
lenses about 2-3). ``chromatic_spread`` s widens the red tail and narrows the
blue one (r0 x (1 + s), r0, r0 x (1 - s) for R, G, B). The field has no
cut-off radius: it is drawn over the whole frame on a coarse canvas level
(it is smooth), so it reaches the far corner at a low, non-zero level.
"""
from __future__ import annotations

COMPONENT = "scattering"  # light scattered around the source

import numpy as np

from lfw.render.context import element_color, element_rotation, placement
from lfw.render.elements._grid import offsets_units, rotate
from lfw.render.elements._declare import COLOURED, GAIN, PLACED, SIZED, TURNED, number
from lfw.render.elements._lamp import LAMP, lamp_rgb

_OVAL = {"scale_y": 0.1}  # a round glare does not show its rotation
PROPERTIES = {
    **LAMP,
    "chromatic_spread": number(0.1, 0.0, 0.9, "red tail wider, blue narrower: knee radius x (1 +/- spread)"),
}
HONOURS = GAIN + COLOURED + PLACED + TURNED + SIZED + ("light_falloff",)
DEFAULTS = {"scale_x": 0.2, "scale_y": 0.2, "intensity": 1.0, "light_falloff": 2.5}
NOTES = {"scale_x": {"doc": "knee radius r0 in x"}, "scale_y": {"doc": "knee radius r0 in y"},
         "light_falloff": {"doc": "power n of the tail (real lenses 2-3)"},
         "rotation": {"needs": _OVAL}, "track_target": {"needs": _OVAL}}

MIN_KNEE_PX = 0.05  # smaller knees are drawn this size


def glare_profile(r: np.ndarray, falloff: float) -> np.ndarray:
    """1 / (1 + r^n) at r knee radii (0 where r^n overflows)."""
    with np.errstate(over="ignore"):
        return 1.0 / (1.0 + r ** np.float32(falloff))


def render(el: dict, ctx, canvas) -> None:
    placed = placement(el, ctx, MIN_KNEE_PX)
    if placed is None:
        return
    gain, sx, sy, unit, center = placed
    spread = el["chromatic_spread"]  # a float (sampling makes every float property one)
    knee_px = min(sx, sy) * unit * (1 - spread)
    region = canvas.whole(canvas.level_for(knee_px, 2.0))
    if region.empty:
        return
    dx, dy = offsets_units(region, center, unit)
    u, v = rotate(dx, dy, element_rotation(el, ctx))
    r = np.sqrt((u / np.float32(sx)) ** 2 + (v / np.float32(sy)) ** 2)
    rgb = element_color(el, ctx) * lamp_rgb(el) * np.float32(gain)
    n = el["light_falloff"]
    for ch, stretch in enumerate((1 + spread, 1.0, 1 - spread)):
        if rgb[ch] != 0:
            region.pixels[..., ch] += glare_profile(r / np.float32(stretch), n) * np.float32(rgb[ch])
