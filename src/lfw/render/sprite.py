"""Textured sprites: a texture mapped onto an ellipse of given radii."""
from __future__ import annotations

import math

import cv2
import numpy as np

from lfw.textures import load_texture, texture_mip
from lfw.textures.library import _poly_parts, ghost_texture, ghost_texture_mip
from lfw.textures.procedural import SOFTNESS


def _edge_softness(name: str) -> float:
    parts = _poly_parts(name)
    if parts is None:
        return 0.3 if name.lower() == "glow.jpg" else 0.0
    return SOFTNESS.get(parts[1], 0.5)


def draw_sprite(canvas, texture: str, center_px, radii_units, rotation: float, rgb: np.ndarray,
                softness: float = 0.0, rim: float = 0.0) -> None:
    """Add ``texture * rgb`` on an ellipse of ``radii_units`` at ``center_px``.

    The texture's square covers [-r, r] in both axes; ``rotation`` in radians,
    counter-clockwise. ``softness`` (edge width, fraction of the radius) and
    ``rim`` (brighter band inside the edge) give a ghost an optical edge
    (see :func:`lfw.textures.library.ghost_texture`); 0 and 0 draw the
    texture as it is.
    """
    unit = canvas.frame.unit
    rx, ry = radii_units[0] * unit, radii_units[1] * unit
    if rx < 0.25 or ry < 0.25 or not np.any(rgb):
        return
    soft = _edge_softness(texture)
    if softness > 0 or rim > 0:
        # quantised (0.025, 0.05): a few dozen cached textures per shape serve every ghost
        softness, rim = round(float(softness) * 40) / 40, round(float(rim) * 20) / 20
        base, extent = ghost_texture(texture, softness, rim)
        rx, ry = rx * extent, ry * extent
        soft = max(soft, softness / extent)
    else:
        base = None
    feature = max(1.0, min(rx, ry) * max(soft, 0.02) * 4)
    factor = canvas.level_for(feature, 3)
    cx, cy = center_px
    c, s = math.cos(rotation), math.sin(rotation)
    ext_x = abs(c) * rx + abs(s) * ry
    ext_y = abs(s) * rx + abs(c) * ry
    region = canvas.region(factor, cx - ext_x, cy - ext_y, cx + ext_x, cy + ext_y)
    if region.empty:
        return
    target = 2 * max(rx, ry) / factor
    level = 0
    shape = (base if base is not None else load_texture(texture)).shape
    while shape[0] / 2 ** (level + 1) >= 2 * target and level < 6:
        level += 1
    tex = texture_mip(texture, level) if base is None else ghost_texture_mip(texture, softness, rim, level)
    th, tw = tex.shape[:2]
    f = float(factor)
    # continuous texture coords (u right, v down) -> continuous full-res pixels
    a = np.array([[c * rx * 2 / tw, s * ry * 2 / th],
                  [-s * rx * 2 / tw, c * ry * 2 / th]])
    t = np.array([cx - c * rx - s * ry, cy + s * rx - c * ry])
    # -> region sample indices: (px / f) - origin - 0.5
    x0 = region.xs[0] / f - 0.5
    y0 = region.ys[0] / f - 0.5
    a_l = a / f
    t_l = t / f - np.array([x0, y0]) - 0.5
    t_idx = a_l @ np.array([0.5, 0.5]) + t_l
    m = np.hstack([a_l, t_idx[:, None]]).astype(np.float64)
    h, w = region.pixels.shape[:2]
    warped = cv2.warpAffine(tex, m, (w, h), flags=cv2.INTER_LINEAR, borderMode=cv2.BORDER_CONSTANT, borderValue=0)
    rgb = rgb.astype(np.float32)
    if warped.ndim == 2:
        for ch in np.flatnonzero(rgb):
            view = region.pixels[..., ch]
            view += warped * rgb[ch]
    else:
        region.pixels += warped * rgb
