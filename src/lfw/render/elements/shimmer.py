"""SHIMMER: a dense starburst of fine rays of random length around the light.

Two layers of ``shimmer_complexity`` rays, the second offset by pi/count and
at half brightness. Ray j of a layer reaches ``scale_x * (1 - shimmer_length
* |cell(seed + j)|)`` units; across a ray the profile is
``curve2(1 - a) ** (3 * shimmer_width)`` with a in 0..1 between rays.
"""
from __future__ import annotations

COMPONENT = "scattering"  # light scattered around the source

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from lfw import jit
from lfw.noise import cell_noise
from lfw.render.context import element_center, element_color, element_gain, element_rotation, element_scale, shape_curve
from lfw.render.elements._declare import COLORED, CURVES, GAIN, PLACED, PROFILE, TURNED, choice, integer, number, seed
from lfw.render.elements._grid import COMPLETION, add_rgb, arc_mask, box_region, offsets_px

PROPERTIES = {
    "shimmer_complexity": integer(16, 3, 1000, "rays per layer", ui=(3.0, 200.0)),
    "shimmer_width": number(1.0, 1.0, 100.0, "ray sharpness", ui=(1.0, 20.0)),
    "shimmer_length": number(0.5, 0.0, 1.0, "random ray length"),
    "shimmer_length_seed": seed("seed of the random ray lengths"),
    "shimmer_speed": number(0.0, doc="animation speed", ui=(0.0, 10.0),
                            inert="animation only: a still image has no speed"),
    "interpolation2": choice(0, CURVES, "ray profile curve across a ray"),
    **COMPLETION,
}
HONOURS = GAIN + COLORED + PLACED + TURNED + ("scale_x",) + PROFILE
NOTES = {"scale_x": {"doc": "ray length"}}

LAYER_GAINS = (1.0, 0.5)
PROFILE_BINS = 16384  # profile tables over 0..1


@lru_cache(maxsize=64)
def profile_table(mode: int, power: float) -> np.ndarray:
    """``shape_curve(v, mode) ** power`` at ``PROFILE_BINS`` points v = 0..1, float32."""
    v = np.linspace(0.0, 1.0, PROFILE_BINS)
    return (shape_curve(v, int(mode)) ** float(power)).astype(np.float32)


SAMPLES = 1.5  # canvas samples across the finest feature (a ray's core)


@dataclass(frozen=True)
class ShimmerLayout:
    """One shimmer in pixel numbers: all :func:`draw` reads."""

    center: tuple[float, float]  # px (column, row)
    reach_px: float              # px: the longest ray (half the drawn box)
    feature_px: float            # a ray's core width, px (picks the canvas level)
    unit: float                  # px per unit
    rotation: float              # radians, counter-clockwise: the first ray
    inv_reach: np.ndarray        # per layer and ray, 1 / ray length in units, float32 (2, rays)
    falloff: float               # power of the fade along a ray (light_falloff)
    interpolation: int           # curve along a ray
    sharpness: float             # power of the profile across a ray (3 x shimmer_width, >= 1)
    interpolation2: int          # curve across a ray
    completion: float            # fraction of the circle cut away
    completion_feather: float    # softness of the cut
    rgb: np.ndarray              # linear gain x colour, float32 (3,)


def layout(el: dict, ctx) -> ShimmerLayout | None:
    gain = element_gain(el, ctx)
    sx, _ = element_scale(el, ctx)
    if gain <= 0 or sx <= 0:
        return None
    unit = ctx.frame.unit
    n = int(el["shimmer_complexity"])
    sharp = max(1.0, 3.0 * el["shimmer_width"])
    spacing_px = 2 * math.pi / n * 0.4 * sx * unit
    center = ctx.frame.to_px(*element_center(el, ctx))
    inv_reach = np.empty((len(LAYER_GAINS), n), np.float32)
    for layer in range(len(LAYER_GAINS)):
        lengths = 1.0 - el["shimmer_length"] * np.abs(cell_noise(el["shimmer_length_seed"] + np.arange(n) + 1000 * layer))
        inv_reach[layer] = (1.0 / np.maximum(sx * lengths, 1e-9)).astype(np.float32)
    return ShimmerLayout(center=center, reach_px=sx * unit, feature_px=spacing_px / math.sqrt(sharp), unit=unit,
                         rotation=element_rotation(el, ctx), inv_reach=inv_reach, falloff=el["light_falloff"],
                         interpolation=el["interpolation"], sharpness=sharp, interpolation2=el["interpolation2"],
                         completion=el["circular_completion"], completion_feather=el["completion_feather"],
                         rgb=element_color(el, ctx) * gain)


def profile(lay: ShimmerLayout, dx: np.ndarray, dy: np.ndarray) -> np.ndarray:
    """Brightness at pixel offsets ``dx``, ``dy`` from the centre (x right, y up)."""
    dx, dy = dx / lay.unit, dy / lay.unit
    d = np.sqrt(dx * dx + dy * dy)
    theta = np.arctan2(dy, dx)
    rotation = lay.rotation
    n = lay.inv_reach.shape[1]
    step = 2 * math.pi / n
    total = np.zeros(d.shape, np.float32)
    # Both profiles are functions of one value in 0..1: looked up in tables (bounded cost at 1000 rays).
    radial_table = profile_table(lay.interpolation, max(lay.falloff, 1e-3))
    across_table = profile_table(lay.interpolation2, lay.sharpness)
    last = np.float32(PROFILE_BINS - 1)
    layers = [(np.float32(rotation + layer * step / 2), lay.inv_reach[layer], np.float32(layer_gain))
              for layer, layer_gain in enumerate(LAYER_GAINS)]
    if not ray_layers(theta, d, layers, radial_table, across_table, np.float32(1 / step), last, total):
        for layer, layer_gain in enumerate(LAYER_GAINS):  # NumPy (the compiled pass does the same in one)
            offset = rotation + layer * step / 2
            k = (theta - np.float32(offset)) * np.float32(1 / step)
            nearest = np.round(k)
            a = np.abs(k - nearest)  # 0 on a ray, 0.5 half way to the next
            index = nearest.astype(np.int32) % n
            inv_reach = lay.inv_reach[layer][index]
            v = np.clip(np.float32(1.0) - d * inv_reach, 0.0, 1.0)
            radial = radial_table[(v * last + np.float32(0.5)).astype(np.int32)]
            across = across_table[((np.float32(1.0) - np.float32(2.0) * a) * last + np.float32(0.5)).astype(np.int32)]
            total += np.float32(layer_gain) * radial * across
    total *= arc_mask(theta, lay.completion, lay.completion_feather, rotation - math.pi / 2)
    return total


def draw(lay: ShimmerLayout, canvas) -> None:
    region = box_region(canvas, canvas.level_for(lay.feature_px, SAMPLES), lay.center, lay.reach_px, lay.reach_px)
    if region.empty:
        return
    add_rgb(region, profile(lay, *offsets_px(region, lay.center)), lay.rgb)


def _load():
    from lfw.render.elements import _shimmer_nb
    return _shimmer_nb


def ray_layers(theta: np.ndarray, d: np.ndarray, layers, radial_table: np.ndarray, across_table: np.ndarray,
               inv_step, last, total: np.ndarray) -> bool:
    """SHIMMER's ray layers added into ``total`` by the compiled kernel (the NumPy
    loop in :func:`render` is its twin: the same float32 operations, the same
    bytes); ``layers``: (offset, 1 / reach per ray, gain) each. False, with nothing
    added, when the kernels are not in use."""
    k = jit.load(_load)
    if k is None or not layers:
        return False
    shape = total.shape
    offsets = np.array([o for o, _, _ in layers], np.float32)
    inv_reach = np.stack([r for _, r, _ in layers]).astype(np.float32)
    k.ray_layers(jit.plane(theta, shape, np.float32), jit.plane(d, shape, np.float32), offsets, inv_reach,
                 np.array([g for _, _, g in layers], np.float32), np.ascontiguousarray(radial_table, np.float32),
                 np.ascontiguousarray(across_table, np.float32), np.float32(inv_step), np.float32(last), total)
    return True


@jit.register_warmup
def _warm() -> None:
    f = np.zeros((2, 2), np.float32)
    ray_layers(f, f, [(np.float32(0), np.ones(3, np.float32), np.float32(1))],
               np.ones(4, np.float32), np.ones(4, np.float32), 1.0, 1.0, f.copy())
