"""STREAKS: N bright bars through the light (2N rays).

Streak i lies at angle ``pi/N*i + random_rot*pi*cell(rot_seed+10i) + rotation``
and its length factor is ``lerp(1, |cell(scale_seed+20i)|, random_scale)``.
Brightness is separable in polar coordinates, as measured on the add-on's
render: along a ray it falls as ``(REACH * length / d) ** light_falloff``
(d in units, REACH = 0.12, capped at CORE_CAP = 64 in the core) with the
last TAPER = 15 % of the ray faded out by the ``interpolation`` curve, and
across a ray as ``1 / (1 + (tan(angle) / w)**2)`` with
``w = ANGULAR * scale_y / scale_x`` (ANGULAR = 1.2), so a ray widens with
distance and leaves a faint haze between rays.
"""
from __future__ import annotations

COMPONENT = "scattering"  # light scattered around the source

import math
from dataclasses import dataclass

import numpy as np

from lfw.noise import cell_noise
from lfw.render.context import element_center, element_color, element_rotation, gain_and_scale, shape_curve
from lfw.render.elements._declare import COLORED, GAIN, PLACED, PROFILE, SIZED, TURNED, integer, number, seed
from lfw.render.elements._grid import add_rgb, box_region, offsets_px
from lfw.render.protocol import Backend

PROPERTIES = {
    "streaks_count": integer(1, 1, 30, "bars through the light (2 rays each)"),
    "random_rot": number(0.0, doc="random angle of each streak, times pi", ui=(0.0, 1.0)),
    "random_rot_seed": seed("seed of the random angles", needs={"random_rot": 0.5}),
    "random_scale": number(0.0, 0.0, 1.0, "random length of each streak (0 all equal .. 1)"),
    "random_scale_seed": seed("seed of the random lengths", needs={"random_scale": 0.5}),
}
HONOURS = GAIN + COLORED + PLACED + TURNED + SIZED + PROFILE
DEFAULTS = {"scale_x": 8.0, "scale_y": 0.4, "light_falloff": 2.0}
NOTES = {"scale_x": {"doc": "ray length"}, "scale_y": {"doc": "ray width (relative to scale_x)"},
         "interpolation": {"doc": "curve of the ray's end fade (0 = smooth here)", "needs": {"scale_x": 2.0}}}

REACH = 0.12      # (REACH * length / d) = 1 at d = 0.96 units for the default length 8
ANGULAR = 1.2     # angular half width (tan) per unit of scale_y / scale_x
CORE_CAP = 64.0   # brightest value of the HDR core
TAPER = 0.15      # the last 15 % of a ray fades out


def streak_angles(el: dict, rotation: float) -> tuple[np.ndarray, np.ndarray]:
    """Angles (radians) and length factors of the streaks."""
    n = int(el["streaks_count"])
    i = np.arange(n)
    angles = math.pi / n * i + el["random_rot"] * math.pi * cell_noise(el["random_rot_seed"] + 10 * i) + rotation
    lengths = 1.0 + (np.abs(cell_noise(el["random_scale_seed"] + 20 * i)) - 1.0) * el["random_scale"]
    # float64 reduction keeps the float32 kernels exact; a length is never negative
    return np.fmod(np.asarray(angles, float), 2 * math.pi), np.maximum(np.asarray(lengths, float), 0.0)


ANGLE_BINS = 8192      # angular table resolution (a power of two)
DISTANCE_BINS = 16384  # log-spaced radial table: neighbouring bins differ by < 0.1 % in distance
SAMPLES = 2.5  # canvas samples across a ray's angular width (at one unit from the light)


@dataclass(frozen=True)
class StreaksLayout:
    """The streaks in pixel numbers: all :func:`draw` reads."""

    center: tuple[float, float]  # px (column, row)
    reach_px: float              # px: half the drawn box (1.05 ray lengths)
    feature_px: float            # a ray's width one unit from the light, px (picks the canvas level)
    unit: float                  # px per unit
    length: float                # ray length, units (the profile's maths is in units)
    width: float                 # angular half width (tan) of a ray
    angles: np.ndarray           # radians, one per streak, float64 (n,)
    lengths: np.ndarray          # length factor of each streak, > 0, float64 (n,); none: nothing to draw
    falloff: float               # power of the fade along a ray (light_falloff)
    interpolation: int           # curve of the ray's end fade (0 = smooth)
    rgb: np.ndarray              # linear gain x colour, float32 (3,)


def layout(el: dict, ctx) -> StreaksLayout | None:
    visible = gain_and_scale(el, ctx)
    if visible is None:
        return None
    gain, sx, sy = visible
    unit = ctx.frame.unit
    w = max(1e-4, ANGULAR * sy / sx)
    center = ctx.frame.to_px(*element_center(el, ctx))
    reach_px = sx * unit * 1.05
    angles, lengths = streak_angles(el, element_rotation(el, ctx))
    keep = lengths > 1e-6
    return StreaksLayout(center=center, reach_px=reach_px, feature_px=w * unit, unit=unit, length=sx, width=w,
                         angles=angles[keep], lengths=lengths[keep], falloff=el["light_falloff"],
                         interpolation=el["interpolation"], rgb=element_color(el, ctx) * gain)


def profile(lay: StreaksLayout, dx: np.ndarray, dy: np.ndarray, spacing_px: float, backend: Backend) -> np.ndarray:
    """Brightness at pixel offsets ``dx``, ``dy`` from the centre (x right, y up), sampled
    every ``spacing_px`` pixels (the core is capped within half a sample)."""
    unit = lay.unit
    dx, dy = dx / unit, dy / unit
    d2 = dx * dx + dy * dy
    eps = 0.5 * spacing_px / unit
    d = np.sqrt(np.maximum(d2, eps * eps)).astype(np.float32)
    p, sx, w = lay.falloff, lay.length, lay.width
    angles, lengths = lay.angles, lay.lengths
    theta = np.arctan2(dy, dx)
    if np.allclose(lengths, lengths[0]):
        # Separable: one angular profile (a table over the angle) times one radial profile.
        table = angular_table(angles, w)
        return table[_angle_index(theta, len(table))] * _radial(d, sx * lengths[0], p, lay.interpolation)
    # A sum of separable terms, each one angular and one radial table lookup per pixel
    # (the radial table is log-spaced in d): the cost stays bounded with 30 streaks.
    a_index = _angle_index(theta, ANGLE_BINS)
    d_index, d_grid = _log_distance_index(d, eps, float(d.max()))
    a_tables = [angular_table(np.array([angle]), w, ANGLE_BINS) for angle in angles]
    r_tables = [_radial(d_grid, sx * length, p, lay.interpolation).astype(np.float32) for length in lengths]
    return backend.table_product_sum(a_index, d_index, a_tables, r_tables)  # compiled: one pass


def draw(lay: StreaksLayout, canvas) -> None:
    factor = canvas.level_for(lay.feature_px, SAMPLES)
    region = box_region(canvas, factor, lay.center, lay.reach_px, lay.reach_px)
    if region.empty or not len(lay.lengths):
        return
    add_rgb(region, profile(lay, *offsets_px(region, lay.center), factor, region.backend), lay.rgb)
def _angle_index(theta: np.ndarray, bins: int) -> np.ndarray:
    """Table bin of each angle (radians, -pi..pi); -pi and +pi share a bin."""
    index = ((theta + np.float32(math.pi)) * np.float32(bins / (2 * math.pi)) + np.float32(0.5)).astype(np.int32)
    index &= bins - 1
    return index


def _log_distance_index(d: np.ndarray, d_min: float, d_max: float):
    """(bin of each distance, bin centre distances): ``DISTANCE_BINS`` bins log-spaced over [d_min, d_max]."""
    lo, hi = math.log(d_min), math.log(max(d_max, d_min * 1.0001))
    k = (DISTANCE_BINS - 1) / (hi - lo)
    index = ((np.log(d) - np.float32(lo)) * np.float32(k) + np.float32(0.5)).astype(np.int32)
    np.clip(index, 0, DISTANCE_BINS - 1, out=index)
    grid = np.exp(lo + np.arange(DISTANCE_BINS) / k).astype(np.float32)
    return index, grid


def angular_table(angles: np.ndarray, w: float, bins: int = ANGLE_BINS) -> np.ndarray:
    """Sum over streaks of ``1 / (1 + (tan(theta - angle) / w)**2)`` at ``bins``
    angles ``-pi + 2 pi k / bins`` (``bins`` a power of two)."""
    theta = -math.pi + 2 * math.pi * np.arange(bins) / bins
    total = np.zeros(bins)
    for angle in angles:
        c, s = np.cos(theta - angle), np.sin(theta - angle)
        total += c * c / (c * c + s * s / (w * w) + 1e-30)
    return total.astype(np.float32)


def _radial(d: np.ndarray, length: float, falloff: float, interpolation: int) -> np.ndarray:
    """Brightness along a ray at distance d (units) for a streak of half-length ``length``."""
    ratio = np.maximum(np.float32(REACH * length) / d, np.float32(0.0))  # a power of a negative base is NaN
    with np.errstate(over="ignore"):  # the core overflows to inf before the cap
        base = np.minimum(ratio ** np.float32(falloff), np.float32(CORE_CAP))
    t = np.clip((1.0 - d / np.float32(length)) / np.float32(TAPER), 0.0, 1.0)
    return base * shape_curve(t, interpolation if interpolation else 2)
