"""What every element needs to know about the flare: frame, light, globals."""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from lfw.render.frame import Frame


@dataclass(frozen=True)
class FlareContext:
    """Frame, light position and the flare's global settings.

    ``light_px`` is continuous pixels (column, row); ``light`` the same in
    units (x right, y up, origin at the frame centre).
    """

    frame: Frame
    light_px: tuple[float, float]
    color: tuple[float, float, float]
    scale: float
    intensity: float

    @property
    def light(self) -> tuple[float, float]:
        return self.frame.to_units(*self.light_px)

    @property
    def light_angle(self) -> float:
        """Angle of the light around the frame centre, radians (y up)."""
        lx, ly = self.light
        return math.atan2(ly, lx)

    def proximity(self) -> float:
        """0 with the light at the frame centre, 1 at (or beyond) the borders."""
        lx, ly = self.light
        hx, hy = self.frame.half_extent_units
        return float(min(1.0, max(abs(lx) / hx, abs(ly) / hy)))


def element_center(el: dict, ctx: FlareContext) -> tuple[float, float]:
    """Element centre in units: ``L * (1 - position * (1 - lock)) + location``."""
    lx, ly = ctx.light
    p = el["position"]
    return (lx * (1 - p * (1 - el["lock_x"])) + el["location_x"],
            ly * (1 - p * (1 - el["lock_y"])) + el["location_y"])


def axis_point(ctx: FlareContext, position: float, el: dict) -> tuple[float, float]:
    """Point at ``position`` on the light-centre axis, with the element's locks."""
    lx, ly = ctx.light
    return (lx * (1 - position * (1 - el["lock_x"])) + el["location_x"],
            ly * (1 - position * (1 - el["lock_y"])) + el["location_y"])


TAU = 2 * math.pi


def reduce_angle(angle: float) -> float:
    """An angle (radians) reduced into (-2 pi, 2 pi) in float64; unchanged if already there.

    Kernels work in float32: a large angle would lose all precision there.
    """
    return math.fmod(angle, TAU)


def element_rotation(el: dict, ctx: FlareContext) -> float:
    """Rotation in radians (counter-clockwise), plus the light angle if tracking."""
    return reduce_angle(el["rotation"] + (ctx.light_angle if el["track_target"] else 0.0))


def element_color(el: dict, ctx: FlareContext, base=(1.0, 1.0, 1.0)) -> np.ndarray:
    """Linear RGB of an element: ``color * lerp(base, global_color, use_global_color)``.

    A multiply-mix as in the add-on's node tree: with a white global colour the
    element keeps its own colour.
    """
    f = el["use_global_color"]
    c = np.asarray(el["color"][:3], np.float32)
    g = np.asarray(ctx.color, np.float32)
    b = np.asarray(base, np.float32)
    return c * (b * (1 - f) + g * f)


def element_gain(el: dict, ctx: FlareContext) -> float:
    """Element intensity x global intensity, with the proximity trigger."""
    intensity = el["intensity"]
    if el["proximity_trigger"]:
        t = ctx.proximity()
        intensity = intensity * (1 - t) + el["proximity_intensity"] * t
    return float(intensity * ctx.intensity)


def element_scale(el: dict, ctx: FlareContext) -> tuple[float, float]:
    """Element size in units (its scale times the global scale)."""
    return el["scale_x"] * ctx.scale, el["scale_y"] * ctx.scale


def gain_and_scale(el: dict, ctx: FlareContext) -> tuple[float, float, float] | None:
    """(gain, scale_x, scale_y in units), or None when the element adds no light."""
    gain = element_gain(el, ctx)
    sx, sy = element_scale(el, ctx)
    if gain <= 0 or sx <= 0 or sy <= 0:
        return None
    return gain, sx, sy


class Placement(NamedTuple):
    """Where and how bright an element is: what most layouts need first."""

    gain: float                  # linear brightness factor
    sx: float                    # scale_x, units
    sy: float                    # scale_y, units
    unit: float                  # px per unit
    center: tuple[float, float]  # px (column, row)

    @property
    def radius_px(self) -> float:
        """The smaller radius, px."""
        return min(self.sx, self.sy) * self.unit


def placement(el: dict, ctx: FlareContext, min_size_px: float = 0.0) -> Placement | None:
    """The element's :class:`Placement`, or None when it adds no light. Sizes below
    ``min_size_px`` pixels are raised to it."""
    visible = gain_and_scale(el, ctx)
    if visible is None:
        return None
    gain, sx, sy = visible
    unit = ctx.frame.unit
    if min_size_px > 0:
        sx, sy = max(sx, min_size_px / unit), max(sy, min_size_px / unit)
    return Placement(gain, sx, sy, unit, ctx.frame.to_px(*element_center(el, ctx)))


def shape_curve(v: np.ndarray, mode: int) -> np.ndarray:
    """Falloff curve on 0..1: 0 linear, 1 stepped (8 levels), 2 smoothstep, 3 smootherstep."""
    if mode == 1:
        return np.ceil(v * 8.0) / 8.0
    if mode == 2:
        return v * v * (3 - 2 * v)
    if mode == 3:
        return v * v * v * (v * (v * 6 - 15) + 10)
    return v


SPECTRUM_BINS = 4096  # the rainbow is smooth: a table lookup is within 0.2 % of the formula


def spectrum_exact(t: np.ndarray) -> np.ndarray:
    """Rainbow colour for t in 0..1 (red .. violet), linear RGB, shape t.shape + (3,)."""
    h = np.clip(t, 0.0, 1.0) * 0.8
    r = np.clip(np.abs(h * 6 - 3) - 1, 0, 1)
    g = np.clip(2 - np.abs(h * 6 - 2), 0, 1)
    b = np.clip(2 - np.abs(h * 6 - 4), 0, 1)
    return np.stack([r, g, b], axis=-1).astype(np.float32) ** 2.2


_SPECTRUM_TABLE = spectrum_exact(np.linspace(0.0, 1.0, SPECTRUM_BINS))


def spectrum(t: np.ndarray) -> np.ndarray:
    """:func:`spectrum_exact` looked up in a table (a per-pixel ``pow`` of three channels costs
    more than the rest of a RING), shape t.shape + (3,), float32."""
    index = (np.clip(t, 0.0, 1.0) * np.float32(SPECTRUM_BINS - 1) + np.float32(0.5)).astype(np.int32)
    return _SPECTRUM_TABLE[index]


def border_fade(ctx: FlareContext, detect_borders: bool, border_distance: float) -> float:
    """1 with the light inside the frame, falling to 0 ``border_distance`` units outside."""
    if not detect_borders:
        return 1.0
    lx, ly = ctx.light
    hx, hy = ctx.frame.half_extent_units
    out = max(abs(lx) - hx, abs(ly) - hy, 0.0)
    if out <= 0:
        return 1.0
    if border_distance <= 0:
        return 0.0
    t = max(0.0, 1.0 - out / border_distance)
    return float(t * t * (3 - 2 * t))
