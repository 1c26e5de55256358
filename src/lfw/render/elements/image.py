"""IMAGE: one textured sprite on the light-centre axis.

The texture (``image``, default ``Glow.jpg``) covers an ellipse of radii
``scale_x`` x ``scale_y`` units at the element centre, rotated by
``rotation`` (radians). ``feather`` blurs it: a Gaussian of sigma
``feather`` percent of the texture width (the sprite grows by the blur, so
edges soften instead of being cut). ``fade_distance`` (units, 0 = off)
fades the sprite along the axis: full brightness on the light's side of its
centre, falling linearly to zero ``fade_distance`` units further towards
the frame centre *(guess)*.
"""
from __future__ import annotations

COMPONENT = "scattering"  # light scattered around the source

import math
from dataclasses import dataclass

import numpy as np

from lfw.render.context import element_center, element_color, element_gain, element_rotation, element_scale
from lfw.render.elements._declare import COLORED, GAIN, PLACED, SIZED, TURNED, number, texture
from lfw.render.elements._grid import offsets_px
from lfw.render.protocol import Backend, Surface
from lfw.render.sprite import Textured, warp_texture
from lfw.textures.cache import texture_cache

MAX_BLUR_SIGMA = 8.0  # px: blurs wider than this run on a texture shrunk to match (same look, bounded cost)

_OVAL = {"scale_y": 0.25}  # a round glow does not show its rotation
PROPERTIES = {
    "image": texture("Glow.jpg", "the sprite's texture: a built-in name or an image path"),
    "fade_distance": number(0.0, 0.0, 100.0, "fade past the centre along the axis; 0 = off", unit="units",
                            ui=(0.0, 10.0)),
    "feather": number(1.0, 0.0, 100.0, "edge blur, percent of the texture width", ui=(0.0, 10.0)),
}
HONOURS = GAIN + COLORED + PLACED + TURNED + SIZED
DEFAULTS = {"scale_x": 0.5, "scale_y": 0.5}
NOTES = {"rotation": {"needs": _OVAL}, "track_target": {"needs": _OVAL}}


@texture_cache  # within the shared texture budget: a user texture's padded copies are large
def feathered_texture(backend: Backend, name: str, level: int, feather: float) -> tuple[np.ndarray, float]:
    """Mip ``level`` of a texture blurred by ``feather`` percent of its width.

    Returns the padded, blurred texture and its growth factor (padded width /
    original width).
    """
    tex = backend.texture_mip(name, level)
    sigma = feather / 100.0 * tex.shape[1]
    if sigma < 0.3:
        return tex, 1.0
    if sigma > MAX_BLUR_SIGMA:  # a wide blur is smooth: blur a smaller copy (bounded cost), the warp upsamples
        k = MAX_BLUR_SIGMA / sigma
        h, w = tex.shape[:2]
        small = backend.resize(tex, max(1, round(w * k)), max(1, round(h * k)), area=True)
        sigma *= small.shape[1] / w
        tex = small
    pad = int(math.ceil(3 * sigma))
    padded = backend.pad(tex, pad, pad, pad, pad)
    blurred = backend.blur(padded, sigma)
    return blurred, padded.shape[1] / tex.shape[1]


SAMPLES = 3  # canvas samples across the sprite's softest feature


@dataclass(frozen=True)
class ImageLayout(Textured):
    """One sprite in pixel numbers: all :func:`draw` reads."""

    half_extent: tuple[float, float]  # px: half width and height of the (blurred, rotated) box
    feature_px: float                 # finest detail, px (picks the canvas level)
    feather: float                    # blur, percent of the texture width (rounded to 0.001)
    unit: float                       # px per unit
    fade_distance: float              # units; 0 = no fade along the axis
    fade_direction: tuple[float, float]  # unit vector from the light towards the frame centre (y up)


def layout(el: dict, ctx) -> ImageLayout | None:
    gain = element_gain(el, ctx)
    sx, sy = element_scale(el, ctx)
    rgb = (element_color(el, ctx) * gain).astype(np.float32)
    unit = ctx.frame.unit
    if gain <= 0 or not np.any(rgb) or sx * unit < 0.25 or sy * unit < 0.25:
        return None
    name = el["image"]
    feather = float(el["feather"])
    rx, ry = sx * unit, sy * unit
    grow = 1.0 + 6 * feather / 100.0
    # smooth sprites (soft glow or strong feather) go to a coarse level
    soft = 0.3 if name.lower() == "glow.jpg" else 0.02
    feature = max(1.0, min(rx, ry) * max(soft, feather / 100.0) * 4)
    center = ctx.frame.to_px(*element_center(el, ctx))
    rotation = element_rotation(el, ctx)
    c, s = math.cos(rotation), math.sin(rotation)
    ext_x = (abs(c) * rx + abs(s) * ry) * grow
    ext_y = (abs(s) * rx + abs(c) * ry) * grow
    dist, direction = el["fade_distance"], (0.0, 0.0)
    lx, ly = ctx.light
    norm = math.hypot(lx, ly)
    if dist <= 0 or norm < 1e-9:
        dist = 0.0
    else:
        direction = (-lx / norm, -ly / norm)
    return ImageLayout(texture=name, center=center, radii_px=(rx, ry), rotation=rotation, half_extent=(ext_x, ext_y),
                       feature_px=feature, feather=round(feather, 3), unit=unit, fade_distance=dist,
                       fade_direction=direction, rgb=rgb)


def draw(lay: ImageLayout, canvas: Surface) -> None:
    factor = canvas.level_for(lay.feature_px, SAMPLES)
    cx, cy = lay.center
    ext_x, ext_y = lay.half_extent
    region = canvas.region(factor, cx - ext_x, cy - ext_y, cx + ext_x, cy + ext_y)
    if region.empty:
        return
    rx, ry = lay.radii_px
    target = 2 * max(rx, ry) / factor
    level = 0
    base = canvas.backend.texture(lay.texture)
    while base.shape[0] / 2 ** (level + 1) >= 2 * target and level < 6:
        level += 1
    tex, growth = feathered_texture(canvas.backend, lay.texture, level, lay.feather)
    warped = warp_texture(tex, region, lay.center, rx * growth, ry * growth, lay.rotation)
    if lay.fade_distance > 0:
        fade = axis_fade(lay, *offsets_px(region, lay.center))
        warped = warped * (fade if warped.ndim == 2 else fade[..., None])
    if warped.ndim == 2:
        region.pixels += warped[..., None] * lay.rgb
    else:
        region.pixels += warped * lay.rgb


def axis_fade(lay: ImageLayout, dx: np.ndarray, dy: np.ndarray) -> np.ndarray:
    """Linear fade past the sprite centre along the light-centre axis at pixel offsets
    ``dx``, ``dy`` from the centre (x right, y up): 1 on the light's side, 0 from
    ``fade_distance`` units on."""
    ax, ay = lay.fade_direction
    along = (dx / lay.unit) * np.float32(ax) + (dy / lay.unit) * np.float32(ay)
    return np.clip(1.0 - np.maximum(along, 0.0) / np.float32(lay.fade_distance), 0.0, 1.0).astype(np.float32)
