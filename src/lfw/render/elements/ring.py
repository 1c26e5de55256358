"""RING: a circle of short radial dashes around the element centre.

Radius ``scale_x`` (x) and ``scale_y`` (y) units; dashes span
``ring_ray_length`` of the radius, centred on it, with a triangular radial
profile peaking on the circle; ``ring_ray_count`` dashes (0 = continuous)
each ``ring_ray_width`` of the spacing wide; ``use_spectrum`` blends towards
a rainbow across the band, repeated ``spectrum_offset`` times, its
hue curve shaped by ``spectrum_interpolation``.
"""
from __future__ import annotations

COMPONENT = "scattering"  # light scattered around the source

import math

import numpy as np

from lfw.noise import cell_noise
from lfw.render.context import (
    element_center, element_color, element_gain, element_rotation, element_scale, shape_curve, spectrum,
)
from lfw.render.elements._grid import arc_mask, box_region, offsets_units, rotate

SPECTRUM_GAIN = 2.2  # keeps a rainbow ring about as bright as a white one


def render(el: dict, ctx, canvas) -> None:
    render_ring(el, ctx, canvas, element_center(el, ctx), element_rotation(el, ctx))


def render_ring(el: dict, ctx, canvas, center_units, rotation, gap_angle=None) -> None:
    gain = element_gain(el, ctx)
    sx, sy = element_scale(el, ctx)
    length = el["ring_ray_length"]
    if gain <= 0 or sx <= 0 or sy <= 0 or length <= 0:
        return
    unit = ctx.frame.unit
    n = int(el["ring_ray_count"])
    band_px = length * min(sx, sy) * unit
    dash_px = el["ring_ray_width"] * 2 * math.pi * min(sx, sy) * unit / n if n > 0 else band_px
    factor = canvas.level_for(min(band_px, dash_px), 3)
    center = ctx.frame.to_px(*center_units)
    reach = 1.0 + length / 2 + 0.1 * el["distortion"]
    region = box_region(canvas, factor, center, sx * unit * reach, sy * unit * reach)
    if region.empty:
        return
    dx, dy = offsets_units(region, center, unit)
    u, v = rotate(dx, dy, rotation)
    rho = np.sqrt((u / np.float32(sx)) ** 2 + (v / np.float32(sy)) ** 2)
    theta = np.arctan2(v, u)
    if el["distortion"] > 0:
        k = el["noise_scale"]
        rho = rho + np.float32(0.05 * el["distortion"]) * (
            np.sin(theta * 3 * k + 1.3) * 0.6 + np.sin(theta * 7 * k + 0.4) * 0.4).astype(np.float32)
    half = np.float32(length / 2)
    if n > 0:
        step = 2 * math.pi / n
        kf = theta / step
        nearest = np.round(kf)
        index = nearest.astype(np.int64) % n
        j = np.arange(n)
        widths = el["ring_ray_width"] * (1 + (np.abs(cell_noise(el["ring_width_seed"] + j)) - 1) * el["ring_random_width"])
        lens = 1 + (np.abs(cell_noise(el["ring_length_seed"] + 7 * j + 3)) - 1) * el["ring_random_length"]
        a = np.abs(kf - nearest) * 2 / np.maximum(widths.astype(np.float32)[index], 1e-4)
        across = shape_curve(np.clip(1.0 - a, 0.0, 1.0), 2)
        half_here = half * lens.astype(np.float32)[index]
    else:
        across = np.float32(1.0)
        half_here = half
    tri = np.clip(1.0 - np.abs(rho - 1.0) / half_here, 0.0, 1.0)
    value = shape_curve(tri, el["interpolation"]) ** np.float32(max(el["light_falloff"], 1e-3)) * across
    gap = rotation - math.pi / 2 if gap_angle is None else gap_angle
    value = value * arc_mask(theta + rotation, el["circular_completion"], el["completion_feather"], gap)
    rgb = element_color(el, ctx) * gain
    if region.empty:
        return
    s = el["use_spectrum"]
    if s > 0:
        t = np.clip((rho - (1.0 - half)) / (2 * half), 0.0, 1.0)
        t = (t * el["spectrum_offset"]) % 1.0 if el["spectrum_offset"] > 1 else t
        t = shape_curve(t, el["spectrum_interpolation"])
        rainbow = spectrum(1.0 - t) * np.float32(SPECTRUM_GAIN)
        tint = (1 - s) + s * rainbow
        region.pixels += (value[..., None] * tint) * rgb.astype(np.float32)
    else:
        region.pixels += value[..., None] * rgb.astype(np.float32)
