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
from dataclasses import dataclass, replace

import numpy as np

from lfw.noise import cell_noise
from lfw.render.context import element_center, element_color, element_gain, element_rotation, element_scale, shape_curve
from lfw.render.elements._declare import COLORED, GAIN, PLACED, PROFILE, SIZED, TURNED, integer, number, seed
from lfw.render.elements._grid import COMPLETION, Placed, arc_mask, box_fields, offsets_px, placed_region, rotate
from lfw.render.elements._spectrum import SPECTRUM, Tinted, add_tinted, spectrum_tint

PROPERTIES = {
    "ring_ray_count": integer(120, 0, 1000, "dashes around the ring; 0 = continuous", ui=(0.0, 300.0)),
    "ring_ray_length": number(0.4, 0.0, 1.0, "radial length of the dashes, fraction of the radius"),
    "ring_random_length": number(0.0, 0.0, 1.0, "random radial length of each dash (0 all equal .. 1)"),
    "ring_length_seed": seed("seed of the random dash lengths", needs={"ring_random_length": 0.8}),
    "ring_ray_width": number(1.0, 0.0, 1.0, "dash width, fraction of the spacing"),
    "ring_random_width": number(0.5, 0.0, 1.0, "random width of each dash (0 all equal .. 1)"),
    "ring_width_seed": seed("seed of the random dash widths"),
    "distortion": number(0.0, 0.0, 10.0, "noise warp of the radius", ui=(0.0, 2.0)),
    "noise_scale": number(1.0, 0.0, 1000.0, "angular frequency of the warp", ui=(0.0, 20.0),
                          needs={"distortion": 1.0}),
    **SPECTRUM,
    "use_spectrum": replace(SPECTRUM["use_spectrum"], default=1.0),
    **COMPLETION,
}
HONOURS = GAIN + COLORED + PLACED + TURNED + SIZED + PROFILE
DEFAULTS = {"scale_x": 0.3, "scale_y": 0.3}
NOTES = {"scale_x": {"doc": "radius in x"}, "scale_y": {"doc": "radius in y"}}


SAMPLES = 3  # canvas samples across the finest feature (a dash's width or the band)


@dataclass(frozen=True)
class RingLayout(Placed, Tinted):
    """One ring (or HOOP) in pixel numbers: all :func:`draw` reads."""

    gap_angle: float                  # radians: middle of the arc cut
    length: float                     # radial band, fraction of the radius (ring_ray_length)
    dash_widths: np.ndarray           # per dash, fraction of the spacing, float32 (n,); empty = continuous
    dash_lengths: np.ndarray          # per dash, factor of the band, float32 (n,)
    distortion: float                 # noise warp of the radius
    noise_scale: float                # angular frequency of the warp
    falloff: float                    # power of the radial profile (light_falloff)
    interpolation: int                # curve of the radial profile
    completion: float                 # fraction of the circle cut away
    completion_feather: float         # softness of the cut


def layout(el: dict, ctx) -> RingLayout | None:
    return ring_layout(el, ctx, element_center(el, ctx), element_rotation(el, ctx))


def ring_layout(el: dict, ctx, center_units, rotation, gap_angle=None) -> RingLayout | None:
    """The ring of ``el`` centred at ``center_units`` (units), turned by ``rotation``
    (radians); the cut centred on ``gap_angle`` (default: rotation - pi/2)."""
    gain = element_gain(el, ctx)
    sx, sy = element_scale(el, ctx)
    length = el["ring_ray_length"]
    if gain <= 0 or sx <= 0 or sy <= 0 or length <= 0:
        return None
    unit = ctx.frame.unit
    n = int(el["ring_ray_count"])
    band_px = length * min(sx, sy) * unit
    dash_px = el["ring_ray_width"] * 2 * math.pi * min(sx, sy) * unit / n if n > 0 else band_px
    center = ctx.frame.to_px(*center_units)
    reach = 1.0 + length / 2 + 0.1 * el["distortion"]
    j = np.arange(n)
    widths = el["ring_ray_width"] * (1 + (np.abs(cell_noise(el["ring_width_seed"] + j)) - 1) * el["ring_random_width"])
    lens = 1 + (np.abs(cell_noise(el["ring_length_seed"] + 7 * j + 3)) - 1) * el["ring_random_length"]
    return RingLayout(
        **box_fields(center, unit, (sx, sy), reach, min(band_px, dash_px), rotation),
        gap_angle=rotation - math.pi / 2 if gap_angle is None else gap_angle, length=length,
        dash_widths=np.asarray(widths, np.float32).reshape(n), dash_lengths=np.asarray(lens, np.float32).reshape(n),
        distortion=el["distortion"], noise_scale=el["noise_scale"], falloff=el["light_falloff"],
        interpolation=el["interpolation"], completion=el["circular_completion"],
        completion_feather=el["completion_feather"], rgb=element_color(el, ctx) * gain, spectrum=spectrum_tint(el))


def profile(lay: RingLayout, dx: np.ndarray, dy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(brightness, radius in ring radii) at pixel offsets ``dx``, ``dy`` from the centre (x right, y up)."""
    u, v = rotate(dx / lay.unit, dy / lay.unit, lay.rotation)
    sx, sy = lay.radii
    rho = np.sqrt((u / np.float32(sx)) ** 2 + (v / np.float32(sy)) ** 2)
    theta = np.arctan2(v, u)
    if lay.distortion > 0:
        k = lay.noise_scale
        rho = rho + np.float32(0.05 * lay.distortion) * (
            np.sin(theta * 3 * k + 1.3) * 0.6 + np.sin(theta * 7 * k + 0.4) * 0.4).astype(np.float32)
    half = np.float32(lay.length / 2)
    n = len(lay.dash_widths)
    if n > 0:
        step = 2 * math.pi / n
        kf = theta / step
        nearest = np.round(kf)
        index = nearest.astype(np.int64) % n
        a = np.abs(kf - nearest) * 2 / np.maximum(lay.dash_widths[index], 1e-4)
        across = shape_curve(np.clip(1.0 - a, 0.0, 1.0), 2)
        half_here = half * lay.dash_lengths[index]
    else:
        across = np.float32(1.0)
        half_here = half
    tri = np.clip(1.0 - np.abs(rho - 1.0) / half_here, 0.0, 1.0)
    value = shape_curve(tri, lay.interpolation) ** np.float32(max(lay.falloff, 1e-3)) * across
    value = value * arc_mask(theta + lay.rotation, lay.completion, lay.completion_feather, lay.gap_angle)
    return value, rho


def draw(lay: RingLayout, canvas) -> None:
    region = placed_region(canvas, lay, SAMPLES)
    if region.empty:
        return
    value, rho = profile(lay, *offsets_px(region, lay.center))
    half = np.float32(lay.length / 2)
    add_tinted(region, value, lay.rgb, lay.spectrum, lambda: (rho - (1.0 - half)) / (2 * half))
