"""LIGHT_SOURCE: the clipped image of the lamp or sun itself.

A source is a small disc (radius ``scale_x`` x ``scale_y`` units, its angular
size) seen through a lens whose spread falls as a power of the distance. In
linear light the element is

    gain * (core(r) * white + bloom * halo(r) * lamp colour),
    core(r) = 1 / (1 + r^(2n)),   halo(r) = 1 / (1 + r^n),

with r the distance from the light in disc radii and n = ``light_falloff``.
The sensor clips at 1, so the saturated radius grows like
``(gain / saturation)^(1/n)`` (the halo) and, where every channel clips,
the core turns white while the halo just outside keeps the lamp's colour
(channels clip one after another). The colour comes from ``color`` and the
lamp's spectrum (``light_spectrum``, ``temperature``; see ``_lamp``). The
profile is linear in ``intensity``; the clipping happens when the image is
encoded.
"""
from __future__ import annotations

COMPONENT = "source"  # the light itself

import math
from dataclasses import dataclass

import numpy as np

from lfw import jit
from lfw.render.context import element_color, element_rotation, placement
from lfw.render.elements._declare import COLORED, GAIN, PLACED, SIZED, TURNED, number
from lfw.render.elements._grid import Placed, add_rgb, box_region, offsets_px, rotate
from lfw.render.elements._lamp import LAMP, lamp_rgb

_OVAL = {"scale_y": 0.015}  # a round disc does not show its rotation
PROPERTIES = {
    **LAMP,
    "bloom": number(1.0, 0.0, 100.0, "brightness of the coloured bloom around the white core (fraction of the "
                                     "core's peak)", ui=(0.0, 5.0)),
}
HONOURS = GAIN + COLORED + PLACED + TURNED + SIZED + ("light_falloff",)
DEFAULTS = {"scale_x": 0.03, "scale_y": 0.03, "intensity": 30.0, "light_falloff": 3.0}
NOTES = {"scale_x": {"doc": "radius of the source disc in x (its angular size)"},
         "scale_y": {"doc": "radius of the source disc in y"},
         "light_falloff": {"doc": "power n of the bloom tail"},
         "rotation": {"needs": _OVAL}, "track_target": {"needs": _OVAL}}

TAIL_FLOOR = 1e-6  # the drawn box ends where halo(r) falls below this (then fades smoothly)
MAX_REACH = 400.0  # ... but at most this many disc radii
MIN_RADIUS_PX = 0.05  # smaller discs are drawn this size (a point source still shows)
INNER = (4.0, 8.0)  # full resolution inside INNER[1] disc radii; the smooth tail beyond INNER[0]
                    # goes to a coarse level (a smooth hand-over between the two radii)


def reach(falloff: float) -> float:
    """Radius of the drawn box, in disc radii, for a bloom tail r^-falloff."""
    n = max(falloff, 0.5)
    return min(MAX_REACH, max(8.0, TAIL_FLOOR ** (-1.0 / n)))


def profiles(r: np.ndarray, falloff: float) -> tuple[np.ndarray, np.ndarray]:
    """(core, halo) at r disc radii; both 1 at r = 0 and smoothly 0 at ``reach``."""
    n = np.float32(max(falloff, 0.5))
    with np.errstate(over="ignore"):  # r^n -> inf far out (steep falloffs): the profile is 0 there
        rn = r ** n
        halo = 1.0 / (1.0 + rn)
        core = 1.0 / (1.0 + rn * rn)
    t = np.clip(r / np.float32(reach(falloff)), 0.0, 1.0)
    window = (1.0 - t * t) ** 2
    return core * window, halo * window


def _inner_weight(r: np.ndarray) -> np.ndarray:
    """1 inside INNER[0] disc radii, 0 beyond INNER[1], smooth in between."""
    t = np.clip((np.float32(INNER[1]) - r) / np.float32(INNER[1] - INNER[0]), 0.0, 1.0)
    return t * t * (3 - 2 * t)


def _draw(region, lay, part) -> None:
    if region.empty:
        return
    if lamp_draw(region, lay.center, lay.unit, lay.radii[0], lay.radii[1], lay.rotation, lay.falloff,
                 reach(lay.falloff), INNER, lay.white, lay.color, part == "outer"):
        return  # compiled: the same float32 operations as profile() and add_rgb, in one pass
    core, halo = profile(lay, *offsets_px(region, lay.center), part)
    add_rgb(region, core, lay.white)
    add_rgb(region, halo, lay.color)


def profile(lay, dx: np.ndarray, dy: np.ndarray, part: str = "all") -> tuple[np.ndarray, np.ndarray]:
    """(core, halo) at pixel offsets ``dx``, ``dy`` from the centre (x right, y up):
    ``part`` "inner" (the full-resolution disc), "outer" (the coarse tail) or "all"."""
    u, v = rotate(dx / lay.unit, dy / lay.unit, lay.rotation)
    r = np.sqrt((u / np.float32(lay.radii[0])) ** 2 + (v / np.float32(lay.radii[1])) ** 2)
    core, halo = profiles(r, lay.falloff)
    if part == "all":
        return core, halo
    w = _inner_weight(r)
    if part == "outer":
        w = 1.0 - w
    return core * w, halo * w


SAMPLES = 8.0  # coarse-level samples across INNER[0] disc radii


@dataclass(frozen=True)
class LightSourceLayout(Placed):
    """One light source in pixel numbers: all :func:`draw` reads (:class:`Placed`'s
    ``half_extent`` is one disc radius, ``feature_px`` INNER[0] disc radii, the tail's level)."""

    reach: float                      # the drawn box, in disc radii
    falloff: float                    # power n of the bloom tail
    white: np.ndarray                 # the core's linear gain, float32 (3,)
    color: np.ndarray                # the bloom's linear gain x colour x lamp, float32 (3,); zeros: no bloom


def layout(el: dict, ctx) -> LightSourceLayout | None:
    placed = placement(el, ctx, MIN_RADIUS_PX)
    if placed is None:
        return None
    gain, sx, sy, unit, center = placed
    extent = reach(el["light_falloff"])
    rotation = element_rotation(el, ctx)
    c, s = math.cos(rotation), math.sin(rotation)
    half_w = math.hypot(sx * c, sy * s) * unit
    half_h = math.hypot(sx * s, sy * c) * unit
    color = (element_color(el, ctx) * lamp_rgb(el) * np.float32(gain * el["bloom"]) if el["bloom"] > 0
              else np.zeros(3, np.float32))
    return LightSourceLayout(center=center, half_extent=(half_w, half_h), reach=extent,
                             feature_px=min(sx, sy) * unit * INNER[0], unit=unit, radii=(sx, sy), rotation=rotation,
                             falloff=el["light_falloff"], white=np.full(3, gain, np.float32), color=color)


def draw(lay: LightSourceLayout, canvas) -> None:
    half_w, half_h = lay.half_extent
    # the disc and the start of its bloom at full resolution ...
    _draw(box_region(canvas, 1, lay.center, half_w * INNER[1], half_h * INNER[1]), lay, "inner")
    # ... the smooth tail (features >= INNER[0] disc radii) on a coarse level
    factor = canvas.level_for(lay.feature_px, SAMPLES)
    _draw(box_region(canvas, factor, lay.center, half_w * lay.reach, half_h * lay.reach), lay, "outer")


def _load():
    from lfw.render.elements import _light_source_nb
    return _light_source_nb


def lamp_draw(region, center_px, unit: float, sx: float, sy: float, rotation: float, falloff: float,
              reach: float, inner: tuple[float, float], white, color, outer: bool) -> bool:
    """LIGHT_SOURCE's disc and bloom added into ``region`` by the compiled kernels
    (:func:`_draw` is the NumPy twin: the same float32 operations in the
    same order, and the same NumPy ``r ** n``, so the same bytes); False, with
    nothing drawn, when the kernels are not in use."""
    k = jit.load(_load)
    if k is None or region.pixels.dtype != np.float32:
        return False
    f32 = np.float32
    r = np.empty(region.pixels.shape[:2], np.float32)
    k.elliptic_radius(np.ascontiguousarray(region.xs, np.float32), np.ascontiguousarray(region.ys, np.float32),
                      f32(center_px[0]), f32(center_px[1]), f32(unit), f32(math.cos(rotation)),
                      f32(math.sin(rotation)), f32(sx), f32(sy), r)
    with np.errstate(over="ignore"):  # r^n -> inf far out (steep falloffs): the profile is 0 there
        rn = r ** f32(max(falloff, 0.5))
    colored = color is not None
    k.lamp_add(region.pixels, r, rn, f32(reach), f32(inner[1]), f32(inner[1] - inner[0]), bool(outer),
               np.asarray(white, np.float32), np.asarray(color if colored else (0, 0, 0), np.float32), colored)
    return True


@jit.register_warmup
def _warm() -> None:
    k = jit.load(_load)
    plane = np.zeros((2, 2), np.float32)
    f = np.zeros((2, 2, 3), np.float32)
    for pixels in (f, np.zeros((2, 4, 3), np.float32)[:, 1:3]):  # a patch, a window of a level
        k.elliptic_radius(plane[0].copy(), plane[0].copy(), *np.ones(7, np.float32), plane)
        k.lamp_add(pixels, plane, plane, *np.ones(3, np.float32), True, f[0, 0], f[0, 0], True)
