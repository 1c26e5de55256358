"""LENS_DIRT: a full-frame dirt texture revealed only near the light.

The texture (``image``, default ``Lens_Dirt_1.png``) is scaled to cover the
whole frame (aspect kept, centred). A soft mask around the element centre
(the light at ``position`` 0) shows it: 1 within ``mask_size`` units, then
falling to 0 over ``mask_feather`` more units as ``curve(t) ** 2``
(``interpolation``; 0 means smooth step here, so the edge never shows).
``scale_x`` / ``scale_y`` stretch the mask (``rotation`` turns it), so the
global flare scale grows the lit area.
"""
from __future__ import annotations

COMPONENT = "scattering"  # light scattered around the source

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from lfw.render.context import element_center, element_color, element_gain, element_rotation, element_scale, shape_curve
from lfw.render.elements._declare import COLORED, GAIN, PLACED, SIZED, TURNED, number, texture
from lfw.render.elements._grid import rotate
from lfw.render.levels import LEVELS, Region
from lfw.render.protocol import Backend, Surface

_OVAL = {"scale_y": 0.5}  # a round mask does not show its rotation
PROPERTIES = {
    "image": texture("Lens_Dirt_1.png", "dirt texture: a built-in name or an image path"),
    "mask_size": number(1.0, 0.0, 100.0, "radius of the fully lit area around the light", unit="units",
                        ui=(0.0, 10.0)),
    "mask_feather": number(5.0, 0.0, 100.0, "soft fade beyond mask_size", unit="units", ui=(0.0, 20.0)),
}
HONOURS = GAIN + COLORED + PLACED + TURNED + SIZED + ("interpolation",)
NOTES = {"scale_x": {"doc": "stretch of the mask in x"}, "scale_y": {"doc": "stretch of the mask in y"},
         "rotation": {"needs": _OVAL}, "track_target": {"needs": _OVAL},
         "interpolation": {"doc": "curve of the mask's fade (0 = smooth here)"}}


@lru_cache(maxsize=8)
def frame_texture(backend: Backend, name: str, width: int, height: int) -> np.ndarray:
    """Texture ``name`` covering a ``width`` x ``height`` grid (aspect kept, centred crop), float32."""
    tex = backend.texture(name)
    th, tw = tex.shape[:2]
    k = max(width / tw, height / th)
    w, h = max(width, int(math.ceil(tw * k))), max(height, int(math.ceil(th * k)))
    big = backend.resize(tex, w, h, area=k < 1)
    x0, y0 = (w - width) // 2, (h - height) // 2
    return np.ascontiguousarray(big[y0:y0 + height, x0:x0 + width], dtype=np.float32)


def dirt_level(canvas: Surface, tex_width: int) -> int:
    """Coarsest canvas level that still has about one sample per texel."""
    best = 1
    for f in LEVELS:
        if canvas.frame.width / f >= 0.9 * tex_width and canvas.frame.width / f >= 48:
            best = f
    return best


def mask_profile(r: np.ndarray, size: float, feather: float, interpolation: int) -> np.ndarray:
    """Mask value at distance ``r`` (units): 1 inside ``size``, 0 beyond ``size + feather``, ``curve(t)**2`` between."""
    if feather <= 0:
        return (r <= size).astype(np.float32)
    t = np.clip(1.0 - (r - np.float32(size)) / np.float32(feather), 0.0, 1.0)
    m = shape_curve(t, interpolation if interpolation else 2)
    return (m * m).astype(np.float32)


@dataclass(frozen=True)
class LensDirtLayout:
    """The dirt in pixel numbers: all :func:`draw` reads."""

    texture: str                  # built-in texture name or image path (covers the frame)
    center: tuple[float, float]   # px (column, row): the mask's centre
    reach_px: float               # px: half the drawn box (the mask's outer edge)
    unit: float                   # px per unit
    stretch: tuple[float, float]  # the mask's stretch in x and y (scale_x, scale_y x global scale)
    rotation: float               # radians, counter-clockwise
    size: float                   # units: fully lit radius
    feather: float                # units: soft fade beyond it
    interpolation: int            # curve of the fade (0 = smooth)
    rgb: np.ndarray               # linear gain x colour, float32 (3,)


def layout(el: dict, ctx) -> LensDirtLayout | None:
    gain = element_gain(el, ctx)
    sx, sy = element_scale(el, ctx)
    rgb = (element_color(el, ctx) * gain).astype(np.float32)
    size, feather = el["mask_size"], el["mask_feather"]
    if gain <= 0 or not np.any(rgb) or sx <= 0 or sy <= 0 or size + feather <= 0:
        return None
    unit = ctx.frame.unit
    reach = (size + feather) * max(sx, sy) * unit
    center = ctx.frame.to_px(*element_center(el, ctx))
    return LensDirtLayout(texture=el["image"], center=center, reach_px=reach, unit=unit, stretch=(sx, sy),
                          rotation=element_rotation(el, ctx), size=size, feather=feather,
                          interpolation=el["interpolation"], rgb=rgb)


def draw(lay: LensDirtLayout, canvas: Surface) -> None:
    factor = dirt_level(canvas, canvas.backend.texture(lay.texture).shape[1])
    cx, cy = lay.center
    reach = lay.reach_px
    region = canvas.region(factor, cx - reach, cy - reach, cx + reach, cy + reach)
    if region.empty:
        return
    frame = canvas.frame
    tex = frame_texture(canvas.backend, lay.texture, math.ceil(frame.width / factor), math.ceil(frame.height / factor))
    j0 = int(round(region.xs[0] / factor - 0.5))
    i0 = int(round(region.ys[0] / factor - 0.5))
    h, w = region.pixels.shape[:2]
    patch = tex[i0:i0 + h, j0:j0 + w]
    mask = mask_on(lay, region)
    rgb = lay.rgb
    if patch.ndim == 2:
        value = patch * mask
        for ch in range(3):
            if rgb[ch] != 0:
                region.pixels[..., ch] += value * rgb[ch]
    else:
        region.pixels += patch * (mask[..., None] * rgb)


def mask_on(lay: LensDirtLayout, region: Region) -> np.ndarray:
    """The soft mask on a region's grid; evaluated 4x coarser when it is smooth, then upsampled."""
    unit = lay.unit
    sx, sy = lay.stretch
    center = lay.center
    h, w = region.pixels.shape[:2]
    sub = 4 if lay.feather * min(sx, sy) * unit / region.factor >= 16 and h >= 8 and w >= 8 else 1
    xs = region.xs if sub == 1 else (region.xs[0] - region.factor / 2) + (np.arange(-(-w // sub)) + 0.5) * region.factor * sub
    ys = region.ys if sub == 1 else (region.ys[0] - region.factor / 2) + (np.arange(-(-h // sub)) + 0.5) * region.factor * sub
    dx = ((xs.astype(np.float32) - center[0]) / unit)[None, :]
    dy = ((center[1] - ys.astype(np.float32)) / unit)[:, None]
    u, v = rotate(dx, dy, lay.rotation)
    r = np.sqrt((u / np.float32(sx)) ** 2 + (v / np.float32(sy)) ** 2)
    m = mask_profile(r, lay.size, lay.feather, lay.interpolation)
    if sub > 1:
        m = region.backend.resize(m, m.shape[1] * sub, m.shape[0] * sub)[:h, :w]
    return np.ascontiguousarray(m, dtype=np.float32)
