"""Textured sprites: a texture mapped onto an ellipse of given radii."""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from lfw.render.levels import Region
from lfw.render.protocol import Surface
from lfw.textures.procedural import SOFTNESS, poly_parts


def _edge_softness(name: str) -> float:
    parts = poly_parts(name)
    if parts is None:
        return 0.3 if name.lower() == "glow.jpg" else 0.0
    return SOFTNESS.get(parts[1], 0.5)


def warp_texture(tex: np.ndarray, region: Region, center_px, rx_px: float, ry_px: float, rotation: float) -> np.ndarray:
    """Texture mapped onto an ellipse (radii px, rotation radians) sampled on a region's grid.

    The texture's square covers [-r, r] in both axes around ``center_px``
    (continuous full-resolution pixels); bilinear, zero outside.
    """
    th, tw = tex.shape[:2]
    f = float(region.factor)
    c, s = math.cos(rotation), math.sin(rotation)
    cx, cy = center_px
    # continuous texture coords (u right, v down) -> continuous full-res pixels
    a = np.array([[c * rx_px * 2 / tw, s * ry_px * 2 / th],
                  [-s * rx_px * 2 / tw, c * ry_px * 2 / th]])
    t = np.array([cx - c * rx_px - s * ry_px, cy + s * rx_px - c * ry_px])
    # -> region sample indices: (px / f) - origin - 0.5
    origin = np.array([region.xs[0] / f - 0.5, region.ys[0] / f - 0.5])
    a_l = a / f
    t_l = t / f - origin - 0.5
    t_idx = a_l @ np.array([0.5, 0.5]) + t_l
    m = np.hstack([a_l, t_idx[:, None]]).astype(np.float64)
    h, w = region.pixels.shape[:2]
    return region.backend.warp(tex, m, w, h)


SAMPLES = 3  # canvas samples across the sprite's softest edge


@dataclass(frozen=True)
class Textured:
    """Where a texture is drawn, in pixels: the fields every sprite-like layout
    starts with (GHOSTS' and LENS_GHOSTS' sprites, IMAGE)."""

    texture: str                   # built-in texture name or image path
    center: tuple[float, float]    # px (column, row)
    radii_px: tuple[float, float]  # px: the texture's square covers [-r, r] in both axes
    rotation: float                # radians, counter-clockwise
    rgb: np.ndarray                # linear gain x colour (3,)


@dataclass(frozen=True)
class SpriteLayout(Textured):
    """One textured sprite in pixel numbers: all :func:`draw_sprite` reads."""

    softness: float                # optical edge width, fraction of the radius (quantised to 0.025)
    rim: float                     # brighter band inside the edge (quantised to 0.05)


def sprite_layout(texture: str, center_px, radii_px, rotation: float, rgb: np.ndarray,
                  softness: float = 0.0, rim: float = 0.0) -> SpriteLayout | None:
    """``texture * rgb`` on an ellipse of ``radii_px`` at ``center_px``, or None when it
    draws nothing (smaller than a quarter pixel, or black).

    ``softness`` (edge width, fraction of the radius) and ``rim`` (brighter band
    inside the edge) give a ghost an optical edge (see
    :func:`lfw.textures.library.ghost_texture`); 0 and 0 draw the texture as it is.
    """
    rx, ry = radii_px
    if rx < 0.25 or ry < 0.25 or not np.any(rgb):
        return None
    if softness > 0 or rim > 0:
        # quantised (0.025, 0.05): a few dozen cached textures per shape serve every ghost
        softness, rim = round(float(softness) * 40) / 40, round(float(rim) * 20) / 20
    return SpriteLayout(texture=texture, center=center_px, radii_px=(rx, ry), rotation=rotation, rgb=rgb,
                        softness=softness, rim=rim)


def draw_sprite(sprite: SpriteLayout, canvas: Surface) -> None:
    """Add ``texture * rgb`` on the sprite's ellipse into the canvas."""
    texture, (rx, ry), rotation = sprite.texture, sprite.radii_px, sprite.rotation
    softness, rim = sprite.softness, sprite.rim
    soft = _edge_softness(texture)
    if softness > 0 or rim > 0:
        base, extent = canvas.backend.ghost_texture(texture, softness, rim)
        rx, ry = rx * extent, ry * extent
        soft = max(soft, softness / extent)
    else:
        base = None
    feature = max(1.0, min(rx, ry) * max(soft, 0.02) * 4)
    factor = canvas.level_for(feature, SAMPLES)
    cx, cy = sprite.center
    c, s = math.cos(rotation), math.sin(rotation)
    ext_x = abs(c) * rx + abs(s) * ry
    ext_y = abs(s) * rx + abs(c) * ry
    region = canvas.region(factor, cx - ext_x, cy - ext_y, cx + ext_x, cy + ext_y)
    if region.empty:
        return
    target = 2 * max(rx, ry) / factor
    level = 0
    shape = (base if base is not None else canvas.backend.texture(texture)).shape
    while shape[0] / 2 ** (level + 1) >= 2 * target and level < 6:
        level += 1
    backend = canvas.backend
    tex = (backend.texture_mip(texture, level) if base is None
           else backend.ghost_texture_mip(texture, softness, rim, level))
    warped = warp_texture(tex, region, sprite.center, rx, ry, rotation)
    rgb = sprite.rgb.astype(np.float32)
    if warped.ndim == 2:
        for ch in np.flatnonzero(rgb):
            view = region.pixels[..., ch]
            view += warped * rgb[ch]
    else:
        region.pixels += warped * rgb
