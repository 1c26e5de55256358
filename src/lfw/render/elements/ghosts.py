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
from ``ghosts_random_col_seed``, times the element's colour (the light's; a
saturated, narrow-band lamp keeps its own hue: ``_lamp.through_coating``).
``ghosts_center_x`` / ``ghosts_center_y`` move the optical centre off the
frame centre (units): the chain then lies on the line through the light and
that point (axis position 1 is the optical centre, 2 the light mirrored
through it), as in a phone whose lens is not centred on the sensor.
"""
from __future__ import annotations

COMPONENT = "reflective"  # light reflected between lens surfaces (a ghost)

import math
from dataclasses import dataclass

import numpy as np

from lfw.noise import cell_noise
from lfw.optics.coating import ghost_tint
from lfw.render.context import axis_point, element_color, element_gain, element_rotation, element_scale, reduce_angle
from lfw.render.elements._declare import (
    COLORED,
    GAIN,
    PLACED,
    SIZED,
    TURNED,
    choice,
    color,
    integer,
    number,
    offset,
    seed,
    texture,
)
from lfw.render.elements._lamp import through_coating
from lfw.render.sprite import SpriteLayout, draw_sprite, sprite_layout

_POLYGON = {"image": "Poly_hexagon_smt1.png"}  # a round ghost does not show its rotation
_RAMP = {"use_global_color": 0.0}  # the global colour replaces the ramp (a multiply-mix)
PROPERTIES = {
    "image": texture("Poly_circle_smt1.png", "texture of every ghost: a built-in name or an image path"),
    "ghosts_count": integer(10, 1, 30, "ghosts in the chain"),
    "ghosts_distance": offset(0.2, "spacing along the axis, in axis positions", unit="", ui=(-1.0, 1.0)),
    "ghosts_random_distance": offset(0.0, "random shift along the axis, in axis positions", unit="",
                                     ui=(0.0, 2.0)),
    "ghosts_random_x": offset(0.0, "random x jitter", ui=(0.0, 2.0)),
    "ghosts_random_y": offset(0.0, "random y jitter", ui=(0.0, 2.0)),
    "ghosts_random_loc_seed": seed("seed of the position jitter", needs={"ghosts_random_distance": 0.5}),
    "ghosts_random_col_seed": seed("seed of each ghost's place on the colour ramp", needs=_RAMP),
    "ghosts_color_a": color((0.02, 0.98, 0.115, 1.0), "colour ramp start (with use_global_color < 1)", needs=_RAMP),
    "ghosts_color_b": color((0.002, 0.192, 1.0, 1.0), "colour ramp end (with use_global_color < 1)", needs=_RAMP),
    "ghosts_softness": number(0.0, 0.0, 1.0, "edge feather, fraction of the ghost's radius; up to the texture's own "
                                             "(smt1 0.18, smt2 0.5) = the texture's edge",
                              needs={"image": "Poly_circle_smt0.png"}),
    "ghosts_rim": number(0.0, 0.0, 2.0, "extra brightness of a band inside the edge (built-in shapes; 1 doubles it)"),
    "ghosts_chroma": number(0.0, 0.0, 0.5, "red / blue images shifted along the axis, fraction of the ghost's "
                                           "distance from the centre"),
    "ghosts_center_x": offset(0.0, "optical centre's x offset from the frame centre: the ghosts lie on the line "
                                   "through the light and it", ui=(-1.0, 1.0)),
    "ghosts_center_y": offset(0.0, "optical centre's y offset from the frame centre", ui=(-1.0, 1.0)),
    "ghosts_coating": choice(0, ("colour ramp", "single layer", "multi layer"),
                             "ghost colours: the ramp, or the residual of an MgF2 single layer or a "
                             "multi-layer coating"),
    "random_rot": number(0.0, doc="random rotation of each ghost, times pi", ui=(0.0, 1.0), needs=_POLYGON),
    "random_rot_seed": seed("seed of the random rotations", needs={**_POLYGON, "random_rot": 0.5}),
    "random_scale": number(0.0, 0.0, 1.0, "random size of each ghost (0 all equal .. 1)"),
    "random_scale_seed": seed("seed of the random sizes", needs={"random_scale": 0.5}),
}
HONOURS = GAIN + COLORED + PLACED + TURNED + SIZED
DEFAULTS = {"scale_x": 0.15, "scale_y": 0.15, "position": 1.25, "intensity": 0.1}
NOTES = {"rotation": {"needs": _POLYGON}, "track_target": {"needs": _POLYGON},
         "position": {"doc": "axis position of the first ghost"}}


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
        if el["ghosts_center_x"] or el["ghosts_center_y"]:  # the axis runs through the optical centre
            cx += pos * (1 - el["lock_x"]) * el["ghosts_center_x"]
            cy += pos * (1 - el["lock_y"]) * el["ghosts_center_y"]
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
    """(channel, dx, dy) in units of each spectral sub-image of a ghost at ``center`` (units),
    shifted along the line from the optical centre."""
    k = el["ghosts_chroma"]
    x, y = center[0] - el["ghosts_center_x"], center[1] - el["ghosts_center_y"]
    return [(ch, x * k * t, y * k * t) for ch, ts in enumerate(CHROMA_SAMPLES) for t in ts]


@dataclass(frozen=True)
class GhostsLayout:
    """The chain in pixel numbers: one sprite per ghost (per spectral sub-image with
    ``ghosts_chroma``), in drawing order; all :func:`draw` reads."""

    sprites: tuple[SpriteLayout, ...]


def layout(el: dict, ctx) -> GhostsLayout | None:
    gain = element_gain(el, ctx)
    if gain <= 0:
        return None
    soft, rim = el["ghosts_softness"], el["ghosts_rim"]
    frame = ctx.frame
    unit = frame.unit
    sprites = []
    for ghost in ghost_layout(el, ctx):
        if ghost["tint"] is None:
            rgb = element_color(el, ctx, base=ghost["base"]) * gain
        else:  # the light's colour through the coating's residual reflectance
            rgb = through_coating(element_color(el, ctx), ghost["tint"]) * gain
        cx, cy = ghost["center"]
        radii_px = (ghost["radius"][0] * unit, ghost["radius"][1] * unit)
        if el["ghosts_chroma"] == 0:
            sprites.append(sprite_layout(el["image"], frame.to_px(cx, cy), radii_px, ghost["rotation"], rgb,
                                         soft, rim))
            continue
        for ch, dx, dy in chroma_offsets(el, ctx, (cx, cy)):
            one = np.zeros(3, np.float32)
            one[ch] = rgb[ch] / len(CHROMA_SAMPLES[ch])
            sprites.append(sprite_layout(el["image"], frame.to_px(cx + dx, cy + dy), radii_px,
                                         ghost["rotation"], one, soft, rim))
    sprites = tuple(s for s in sprites if s is not None)
    return GhostsLayout(sprites) if sprites else None


def draw(lay: GhostsLayout, canvas) -> None:
    for sprite in lay.sprites:
        draw_sprite(sprite, canvas)
