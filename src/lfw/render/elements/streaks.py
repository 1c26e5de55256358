"""STREAKS: N bright bars through the light (2N rays).

Streak i lies at angle ``pi/N*i + random_rot*pi*cell(rot_seed+10i) + rotation``
and its length factor is ``lerp(1, |cell(scale_seed+20i)|, random_scale)``.
Brightness is separable in polar coordinates, as measured on the add-on's
render: along a ray it falls as ``(0.115 * length / d) ** light_falloff``
(d in units) and across a ray as ``1 / (1 + (tan(angle) / w)**2)`` with
``w = 1.5 * scale_y / scale_x``, so a ray widens with distance and leaves a
faint haze between rays.
"""
from __future__ import annotations

COMPONENT = "scattering"  # light scattered around the source

import math

import numpy as np

from lfw.noise import cell_noise
from lfw.render.context import (
    gain_and_scale, element_center, element_color, element_rotation, shape_curve,
)
from lfw.render.elements._grid import add_rgb, box_region, offsets_units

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
    return np.asarray(angles, float), np.asarray(lengths, float)


def render(el: dict, ctx, canvas) -> None:
    visible = gain_and_scale(el, ctx)
    if visible is None:
        return
    gain, sx, sy = visible
    rgb = element_color(el, ctx) * gain
    frame = ctx.frame
    unit = frame.unit
    w = max(1e-4, ANGULAR * sy / sx)
    factor = canvas.level_for(w * unit, 2.5)
    center = frame.to_px(*element_center(el, ctx))
    reach_px = sx * unit * 1.05
    region = box_region(canvas, factor, center, reach_px, reach_px)
    if region.empty:
        return
    dx, dy = offsets_units(region, center, unit)
    d2 = dx * dx + dy * dy
    eps = 0.5 * factor / unit
    d = np.sqrt(np.maximum(d2, eps * eps)).astype(np.float32)
    p = el["light_falloff"]
    angles, lengths = streak_angles(el, element_rotation(el, ctx))
    if np.allclose(lengths, lengths[0]):
        # Separable: one angular profile (a table over the angle) times one radial profile.
        theta = np.arctan2(dy, dx)
        table = angular_table(angles, w)
        index = ((theta + np.float32(math.pi)) * np.float32(len(table) / (2 * math.pi)) + np.float32(0.5)).astype(np.int32)
        index &= len(table) - 1  # the angle is periodic: -pi and +pi share a bin
        total = table[index] * _radial(d, sx * lengths[0], p, el["interpolation"])
    else:
        # (REACH * length / d) ** p = (REACH * length) ** p * d ** -p: one power per pixel.
        inv_w2 = np.float32(1.0 / (w * w))
        with np.errstate(over="ignore", divide="ignore"):
            d_pow = d ** np.float32(-p)
        total = None
        for angle, length in zip(angles, lengths):
            c, s = np.float32(math.cos(angle)), np.float32(math.sin(angle))
            u = dx * c + dy * s
            v = dy * c - dx * s
            u2 = u * u
            g = u2 / (u2 + v * v * inv_w2 + np.float32(1e-12)) * _radial(d, sx * length, p, el["interpolation"], d_pow)
            total = g if total is None else total + g
    add_rgb(region, total, rgb)


def angular_table(angles: np.ndarray, w: float, bins: int = 8192) -> np.ndarray:
    """Sum over streaks of ``1 / (1 + (tan(theta - angle) / w)**2)`` at ``bins``
    angles ``-pi + 2 pi k / bins`` (``bins`` a power of two)."""
    theta = -math.pi + 2 * math.pi * np.arange(bins) / bins
    total = np.zeros(bins)
    for angle in angles:
        c, s = np.cos(theta - angle), np.sin(theta - angle)
        total += c * c / (c * c + s * s / (w * w) + 1e-30)
    return total.astype(np.float32)


def _radial(d: np.ndarray, length: float, falloff: float, interpolation: int,
            d_pow: np.ndarray | None = None) -> np.ndarray:
    """Brightness along a ray at distance d (units) for a streak of half-length ``length``
    (``d_pow``: ``d ** -falloff``, shared by the rays of one element)."""
    if d_pow is None or length <= 0:
        base = np.minimum((np.float32(REACH * length) / d) ** np.float32(falloff), np.float32(CORE_CAP))
    else:
        base = np.minimum(d_pow * np.float32((REACH * length) ** falloff), np.float32(CORE_CAP))
    t = np.clip((1.0 - d / np.float32(length)) / np.float32(TAPER), 0.0, 1.0)
    return base * shape_curve(t, interpolation if interpolation else 2)
