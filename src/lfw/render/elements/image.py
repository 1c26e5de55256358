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
from functools import lru_cache

import cv2
import numpy as np

from lfw.render.context import element_center, element_color, element_gain, element_rotation, element_scale
from lfw.textures import load_texture, texture_mip

MAX_BLUR_SIGMA = 8.0  # px: blurs wider than this run on a texture shrunk to match (same look, bounded cost)


@lru_cache(maxsize=64)
def feathered_texture(name: str, level: int, feather: float) -> tuple[np.ndarray, float]:
    """Mip ``level`` of a texture blurred by ``feather`` percent of its width.

    Returns the padded, blurred texture and its growth factor (padded width /
    original width).
    """
    tex = texture_mip(name, level)
    sigma = feather / 100.0 * tex.shape[1]
    if sigma < 0.3:
        return tex, 1.0
    if sigma > MAX_BLUR_SIGMA:  # a wide blur is smooth: blur a smaller copy (bounded cost), the warp upsamples
        k = MAX_BLUR_SIGMA / sigma
        h, w = tex.shape[:2]
        small = cv2.resize(tex, (max(1, round(w * k)), max(1, round(h * k))), interpolation=cv2.INTER_AREA)
        sigma *= small.shape[1] / w
        tex = small
    pad = int(math.ceil(3 * sigma))
    padded = cv2.copyMakeBorder(tex, pad, pad, pad, pad, cv2.BORDER_CONSTANT, value=0)
    blurred = cv2.GaussianBlur(padded, (0, 0), sigma)
    return blurred, padded.shape[1] / tex.shape[1]


def warp_texture(tex: np.ndarray, region, center_px, rx_px: float, ry_px: float, rotation: float) -> np.ndarray:
    """Texture mapped onto an ellipse (radii px, rotation radians) sampled on a region's grid."""
    th, tw = tex.shape[:2]
    f = float(region.factor)
    c, s = math.cos(rotation), math.sin(rotation)
    cx, cy = center_px
    a = np.array([[c * rx_px * 2 / tw, s * ry_px * 2 / th],
                  [-s * rx_px * 2 / tw, c * ry_px * 2 / th]])
    t = np.array([cx - c * rx_px - s * ry_px, cy + s * rx_px - c * ry_px])
    origin = np.array([region.xs[0] / f - 0.5, region.ys[0] / f - 0.5])
    a_l = a / f
    t_l = t / f - origin - 0.5
    t_idx = a_l @ np.array([0.5, 0.5]) + t_l
    m = np.hstack([a_l, t_idx[:, None]]).astype(np.float64)
    h, w = region.pixels.shape[:2]
    return cv2.warpAffine(tex, m, (w, h), flags=cv2.INTER_LINEAR, borderMode=cv2.BORDER_CONSTANT, borderValue=0)


def render(el: dict, ctx, canvas) -> None:
    gain = element_gain(el, ctx)
    sx, sy = element_scale(el, ctx)
    rgb = (element_color(el, ctx) * gain).astype(np.float32)
    unit = ctx.frame.unit
    if gain <= 0 or not np.any(rgb) or sx * unit < 0.25 or sy * unit < 0.25:
        return
    name = el["image"]
    feather = float(el["feather"])
    base = load_texture(name)
    rx, ry = sx * unit, sy * unit
    grow = 1.0 + 6 * feather / 100.0
    # smooth sprites (soft glow or strong feather) go to a coarse level
    soft = 0.3 if name.lower() == "glow.jpg" else 0.02
    feature = max(1.0, min(rx, ry) * max(soft, feather / 100.0) * 4)
    factor = canvas.level_for(feature, 3)
    center = ctx.frame.to_px(*element_center(el, ctx))
    rotation = element_rotation(el, ctx)
    c, s = math.cos(rotation), math.sin(rotation)
    ext_x = (abs(c) * rx + abs(s) * ry) * grow
    ext_y = (abs(s) * rx + abs(c) * ry) * grow
    region = canvas.region(factor, center[0] - ext_x, center[1] - ext_y, center[0] + ext_x, center[1] + ext_y)
    if region.empty:
        return
    target = 2 * max(rx, ry) / factor
    level = 0
    while base.shape[0] / 2 ** (level + 1) >= 2 * target and level < 6:
        level += 1
    tex, growth = feathered_texture(name, level, round(feather, 3))
    warped = warp_texture(tex, region, center, rx * growth, ry * growth, rotation)
    fade = _axis_fade(el, ctx, region, center)
    if fade is not None:
        warped = warped * (fade if warped.ndim == 2 else fade[..., None])
    if warped.ndim == 2:
        region.pixels += warped[..., None] * rgb
    else:
        region.pixels += warped * rgb


def _axis_fade(el: dict, ctx, region, center_px):
    """Linear fade past the sprite centre along the light-centre axis, or None."""
    dist = el["fade_distance"]
    if dist <= 0:
        return None
    lx, ly = ctx.light
    norm = math.hypot(lx, ly)
    if norm < 1e-9:
        return None
    ax, ay = -lx / norm, -ly / norm  # unit vector from the light towards the centre (y up)
    unit = ctx.frame.unit
    dx = ((region.xs - center_px[0]) / unit)[None, :]
    dy = ((center_px[1] - region.ys) / unit)[:, None]
    along = dx * np.float32(ax) + dy * np.float32(ay)
    return np.clip(1.0 - np.maximum(along, 0.0) / np.float32(dist), 0.0, 1.0).astype(np.float32)
