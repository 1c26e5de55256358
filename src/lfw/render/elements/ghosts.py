"""GHOSTS: a chain of textured discs/polygons along the light-centre axis.

Ghost i sits at axis position ``position + distance*i - random_distance *
cell(loc_seed+i)``, jittered by ``(random_x, random_y) * cell(loc_seed+1+i)``
units, scaled by ``lerp(1, |cell(scale_seed+i)|, random_scale)``, rotated by
``rotation + random_rot*pi*cell(rot_seed+i)``; its colour comes from the ramp
``ghosts_color_a .. ghosts_color_b`` at ``cell(col_seed+i)``, mixed towards
the global colour by ``use_global_color``.

Optical options (all 0 by default, the add-on's look): ``ghosts_softness``
feathers the edge over that fraction of the radius, ``ghosts_rim``
brightens a band inside the edge, ``ghosts_chroma`` displaces the red and
blue images along the axis by that fraction of the ghost's distance from
the frame centre (red outwards, each channel spread over its band of the
spectrum so the colours blend), and ``ghosts_coating`` 1 / 2 replaces the
ramp by the residual colour of a single MgF2 layer (violet, magenta, blue)
or of a multi-layer coating (green, amber, violet, ...), drawn per ghost
from ``ghosts_random_col_seed``, times the element's colour (the light's).
"""
from __future__ import annotations

COMPONENT = "reflective"  # light reflected between lens surfaces (a ghost)

import math

import numpy as np

from lfw.noise import cell_noise
from lfw.optics.coating import ghost_tint
from lfw.render.context import (
    axis_point, element_color, element_gain, element_rotation, element_scale, reduce_angle,
)
from lfw.render.sprite import draw_sprite


def ghost_layout(el: dict, ctx) -> list[dict]:
    """Centre (units), radii (units), rotation and colour of every ghost."""
    n = int(el["ghosts_count"])
    sx, sy = element_scale(el, ctx)
    rot0 = element_rotation(el, ctx)
    seed = el["ghosts_random_loc_seed"]
    ca = np.asarray(el["ghosts_color_a"][:3], np.float32)
    cb = np.asarray(el["ghosts_color_b"][:3], np.float32)
    ghosts = []
    for i in range(n):
        pos = el["position"] + el["ghosts_distance"] * i - el["ghosts_random_distance"] * cell_noise(seed + i)
        cx, cy = axis_point(ctx, pos, el)
        jitter = cell_noise(seed + 1 + i)
        cx += el["ghosts_random_x"] * jitter
        cy += el["ghosts_random_y"] * jitter
        k = 1.0 + (abs(cell_noise(el["random_scale_seed"] + i)) - 1.0) * el["random_scale"]
        t = (cell_noise(el["ghosts_random_col_seed"] + i) + 1.0) / 2.0
        ghosts.append({
            "center": (cx, cy), "radius": (sx * k, sy * k),
            "rotation": reduce_angle(rot0 + el["random_rot"] * math.pi * cell_noise(el["random_rot_seed"] + i)),
            "base": ca * (1 - t) + cb * t,
            "tint": coating_color(int(el["ghosts_coating"]), el["ghosts_random_col_seed"] + i)
            if el["ghosts_coating"] else None,
        })
    return ghosts


# design wavelength (nm) range of each coating's surfaces; glass index range
COATING_DESIGNS = {1: ("single", 510.0, 590.0), 2: ("multi", 460.0, 540.0)}
GLASS_INDEX = (1.5, 1.8)
# spectral sub-images per channel: offsets in units of ghosts_chroma (red +, blue -)
CHROMA_SAMPLES = ((0.3, 0.9), (-0.3, 0.3), (-0.9, -0.3))


def coating_color(coating: int, seed: int) -> np.ndarray:
    """Residual colour (max channel 1) of a ghost reflected by two coated surfaces, from the seed."""
    kind, lo, hi = COATING_DESIGNS[coating]
    u = [(cell_noise(seed * 4 + k + 7919) + 1.0) / 2.0 for k in range(4)]
    designs = (lo + (hi - lo) * u[0], lo + (hi - lo) * u[1])
    glass = tuple(GLASS_INDEX[0] + (GLASS_INDEX[1] - GLASS_INDEX[0]) * v for v in u[2:])
    return ghost_tint(kind, designs, glass)


def chroma_offsets(el: dict, ctx, center) -> list[tuple[int, float, float]]:
    """(channel, dx, dy) in units of each spectral sub-image of a ghost at ``center`` (units)."""
    k = el["ghosts_chroma"]
    return [(ch, center[0] * k * t, center[1] * k * t) for ch, ts in enumerate(CHROMA_SAMPLES) for t in ts]


def render(el: dict, ctx, canvas) -> None:
    gain = element_gain(el, ctx)
    if gain <= 0:
        return
    soft, rim = el["ghosts_softness"], el["ghosts_rim"]
    for ghost in ghost_layout(el, ctx):
        if ghost["tint"] is None:
            rgb = element_color(el, ctx, base=ghost["base"]) * gain
        else:  # the light's colour through the coating's residual reflectance
            rgb = element_color(el, ctx) * ghost["tint"] * gain
        cx, cy = ghost["center"]
        if el["ghosts_chroma"] == 0:
            draw_sprite(canvas, el["image"], ctx.frame.to_px(cx, cy), ghost["radius"],
                        ghost["rotation"], rgb, soft, rim)
            continue
        for ch, dx, dy in chroma_offsets(el, ctx, (cx, cy)):
            one = np.zeros(3, np.float32)
            one[ch] = rgb[ch] / len(CHROMA_SAMPLES[ch])
            draw_sprite(canvas, el["image"], ctx.frame.to_px(cx + dx, cy + dy), ghost["radius"],
                        ghost["rotation"], one, soft, rim)
