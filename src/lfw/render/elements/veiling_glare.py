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

from lfw.render.context import element_center, element_color, element_rotation, gain_and_scale
from lfw.render.elements._grid import offsets_units, rotate
from lfw.render.elements._lamp import lamp_rgb

MIN_KNEE_PX = 0.05  # smaller knees are drawn this size


def glare_profile(r: np.ndarray, falloff: float) -> np.ndarray:
    """1 / (1 + r^n) at r knee radii (0 where r^n overflows)."""
    with np.errstate(over="ignore"):
        return 1.0 / (1.0 + r ** np.float32(falloff))


def render(el: dict, ctx, canvas) -> None:
    visible = gain_and_scale(el, ctx)
    if visible is None:
        return
    gain, sx, sy = visible
    unit = ctx.frame.unit
    sx, sy = max(sx, MIN_KNEE_PX / unit), max(sy, MIN_KNEE_PX / unit)
    center = ctx.frame.to_px(*element_center(el, ctx))
    spread = float(el["chromatic_spread"])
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
