"""GHOSTS: a chain of textured discs/polygons along the light-centre axis.

Ghost i sits at axis position ``position + distance*i - random_distance *
cell(loc_seed+i)``, jittered by ``(random_x, random_y) * cell(loc_seed+1+i)``
units, scaled by ``lerp(1, |cell(scale_seed+i)|, random_scale)``, rotated by
``rotation + random_rot*pi*cell(rot_seed+i)``; its colour comes from the ramp
``ghosts_color_a .. ghosts_color_b`` at ``cell(col_seed+i)``, mixed towards
the global colour by ``use_global_color``.
"""
from __future__ import annotations

COMPONENT = "reflective"  # light reflected between lens surfaces (a ghost)

import math

import numpy as np

from lfw.noise import cell_noise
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
        })
    return ghosts


def render(el: dict, ctx, canvas) -> None:
    gain = element_gain(el, ctx)
    if gain <= 0:
        return
    for ghost in ghost_layout(el, ctx):
        rgb = element_color(el, ctx, base=ghost["base"]) * gain
        draw_sprite(canvas, el["image"], ctx.frame.to_px(*ghost["center"]), ghost["radius"],
                    ghost["rotation"], rgb)
