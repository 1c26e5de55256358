"""VEILING_GLARE: the smooth power-law tail of light scattered around the source.

    I(r) = gain * colour / (1 + (r / r0)^n)

with r the (elliptical, rotated) distance from the element centre, r0 =
``scale_x`` x ``scale_y`` units (the knee) and n = ``light_falloff`` (real
lenses about 2-3). ``chromatic_spread`` s widens the red tail and narrows the
blue one (r0 x (1 + s), r0, r0 x (1 - s) for R, G, B). The field has no
cut-off radius: it is drawn over the whole frame on a coarse canvas level
(it is smooth), so it reaches the far corner at a low, non-zero level.
``glare_irregularity`` g makes the knee depend on the direction,
r0 x (1 + g x n(angle)) with n smooth angular noise of a few lobes from
``glare_seed``: a real lens's glare is not a perfect radial gradient.
"""
from __future__ import annotations

COMPONENT = "scattering"  # light scattered around the source

import math
from dataclasses import dataclass

import numpy as np

from lfw.noise import wave_noise
from lfw.render.context import element_color, element_rotation, placement
from lfw.render.elements._declare import COLORED, GAIN, PLACED, SIZED, TURNED, number, seed
from lfw.render.elements._grid import offsets_px, rotate
from lfw.render.elements._lamp import LAMP, lamp_rgb

_OVAL = {"scale_y": 0.1}  # a round glare does not show its rotation
PROPERTIES = {
    **LAMP,
    "chromatic_spread": number(0.1, 0.0, 0.9, "red tail wider, blue narrower: knee radius x (1 +/- spread)"),
    "glare_irregularity": number(0.0, 0.0, 0.5, "the knee radius varies with direction by this fraction (a few "
                                                "soft lobes instead of a perfect radial gradient)"),
    "glare_seed": seed("seed of the irregularity's lobes", needs={"glare_irregularity": 0.3}),
}
HONOURS = GAIN + COLORED + PLACED + TURNED + SIZED + ("light_falloff",)
DEFAULTS = {"scale_x": 0.2, "scale_y": 0.2, "intensity": 1.0, "light_falloff": 2.5}
NOTES = {"scale_x": {"doc": "knee radius r0 in x"}, "scale_y": {"doc": "knee radius r0 in y"},
         "light_falloff": {"doc": "power n of the tail (real lenses 2-3)"},
         "rotation": {"needs": _OVAL}, "track_target": {"needs": _OVAL}}

MIN_KNEE_PX = 0.05  # smaller knees are drawn this size
LOBES = (2, 3, 5)   # angular frequencies of the irregularity (lobes around the light)


def glare_profile(r: np.ndarray, falloff: float) -> np.ndarray:
    """1 / (1 + r^n) at r knee radii (0 where r^n overflows)."""
    with np.errstate(over="ignore"):
        return 1.0 / (1.0 + r ** np.float32(falloff))


SAMPLES = 2.0  # canvas samples across the (smallest) knee


@dataclass(frozen=True)
class VeilingGlareLayout:
    """One veiling glare in pixel numbers: all :func:`draw` reads (it covers the whole frame)."""

    center: tuple[float, float]  # px (column, row)
    feature_px: float            # the smallest knee radius, px (picks the canvas level)
    unit: float                  # px per unit
    knee: tuple[float, float]    # knee radii r0, units (the profile's maths is in units)
    rotation: float              # radians, counter-clockwise
    falloff: float               # power n of the tail
    spread: float                # chromatic spread: R, G, B knees x (1 + s, 1, 1 - s)
    rgb: np.ndarray              # linear gain x colour x lamp, float32 (3,)
    irregularity: float = 0.0    # the knee varies with direction by this fraction
    seed: int = 0                # seed of the lobes' phases


def layout(el: dict, ctx) -> VeilingGlareLayout | None:
    placed = placement(el, ctx, MIN_KNEE_PX)
    if placed is None:
        return None
    gain, sx, sy, unit, center = placed
    spread = el["chromatic_spread"]  # a float (sampling makes every float property one)
    return VeilingGlareLayout(center=center, feature_px=min(sx, sy) * unit * (1 - spread), unit=unit, knee=(sx, sy),
                              rotation=element_rotation(el, ctx), falloff=el["light_falloff"], spread=spread,
                              rgb=element_color(el, ctx) * lamp_rgb(el) * np.float32(gain),
                              irregularity=float(el["glare_irregularity"]), seed=int(el["glare_seed"]) % 2 ** 31)


def profile(lay: VeilingGlareLayout, dx: np.ndarray, dy: np.ndarray, channel: int) -> np.ndarray:
    """Brightness of colour ``channel`` (0 red .. 2 blue) at pixel offsets ``dx``, ``dy``
    from the centre (x right, y up), before the gain."""
    return glare_profile(_knee_radii(lay, dx, dy) / np.float32(_stretch(lay)[channel]), lay.falloff)


def _knee_radii(lay: VeilingGlareLayout, dx, dy) -> np.ndarray:
    u, v = rotate(dx / lay.unit, dy / lay.unit, lay.rotation)
    u, v = u / np.float32(lay.knee[0]), v / np.float32(lay.knee[1])
    r = np.sqrt(u * u + v * v)
    if lay.irregularity > 0:
        r /= 1.0 + np.float32(lay.irregularity) * lobes(np.arctan2(v, u), lay.seed)
    return r


def lobes(angle: np.ndarray, seed: int) -> np.ndarray:
    """Smooth angular noise in -1..1 (a few soft lobes around the light) at ``angle`` (radians), from ``seed``."""
    return wave_noise(angle, [2 * math.pi / n for n in LOBES], seed, (13, 1))


def _stretch(lay: VeilingGlareLayout) -> tuple[float, float, float]:
    return 1 + lay.spread, 1.0, 1 - lay.spread


def draw(lay: VeilingGlareLayout, canvas) -> None:
    region = canvas.whole(canvas.level_for(lay.feature_px, SAMPLES))
    if region.empty:
        return
    r = _knee_radii(lay, *offsets_px(region, lay.center))
    for ch, stretch in enumerate(_stretch(lay)):
        if lay.rgb[ch] != 0:
            region.pixels[..., ch] += glare_profile(r / np.float32(stretch), lay.falloff) * np.float32(lay.rgb[ch])
