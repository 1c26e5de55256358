"""Coordinate helpers shared by the element modules."""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from lfw.render.elements._declare import number
from lfw.render.levels import Region
from lfw.render.protocol import Surface

COMPLETION = {  # read by arc_mask's callers
    "circular_completion": number(0.0, 0.0, 1.0, "fraction of the circle cut away"),
    "completion_feather": number(0.0, 0.0, 1.0, "softness of the cut", needs={"circular_completion": 0.5}),
}


@dataclass(frozen=True)
class Placed:
    """Where a box-shaped element sits, in pixels: the fields every such layout
    starts with (GLOW, RING, HOOP, IRIS, CAUSTIC, LIGHT_SOURCE add their own)."""

    center: tuple[float, float]       # px (column, row)
    half_extent: tuple[float, float]  # px: half width and height of the drawn box
    feature_px: float                 # finest detail, px (picks the canvas level)
    unit: float                       # px per unit
    radii: tuple[float, float]        # the shape's radii, units (the profile's maths is in units)
    rotation: float                   # radians, counter-clockwise


def box_fields(center, unit: float, radii, reach: float, feature_px: float, rotation: float) -> dict:
    """:class:`Placed`'s fields for a shape of ``radii`` (units) at ``center`` (px),
    drawn out to ``reach`` radii (the box), finest detail ``feature_px``."""
    sx, sy = radii
    return {"center": center, "half_extent": (sx * unit * reach, sy * unit * reach), "feature_px": feature_px,
            "unit": unit, "radii": (sx, sy), "rotation": rotation}


def offsets_px(region: Region, center_px: tuple[float, float]):
    """Offsets of a region's sample centres from ``center_px``, in pixels (x right, y up).

    Returns ``dx`` with shape (1, w) and ``dy`` with shape (h, 1) (float32); a kernel
    divides by its layout's ``unit`` (px per unit) for offsets in units.
    """
    return (region.xs - center_px[0])[None, :], (center_px[1] - region.ys)[:, None]


def box_region(canvas: Surface, factor: int, center_px, half_w_px: float, half_h_px: float) -> Region:
    cx, cy = center_px
    return canvas.region(factor, cx - half_w_px, cy - half_h_px, cx + half_w_px, cy + half_h_px)


def placed_region(canvas: Surface, lay: Placed, samples: int) -> Region:
    """The canvas window of ``lay``'s box, at the level that gives ``samples``
    samples across its finest detail (``region.factor`` is that level)."""
    return box_region(canvas, canvas.level_for(lay.feature_px, samples), lay.center, *lay.half_extent)


def rotate(dx, dy, angle: float):
    """Coordinates in a frame rotated by ``angle`` (radians, counter-clockwise)."""
    c, s = math.cos(angle), math.sin(angle)
    return dx * c + dy * s, -dx * s + dy * c


def add_rgb(region: Region, value: np.ndarray, rgb: np.ndarray) -> None:
    """region += value[..., None] * rgb (in place, float32; the backend's ``add_rgb``)."""
    if region.empty:
        return
    region.backend.add_rgb(region.pixels, value, rgb)


def arc_mask(theta: np.ndarray, completion: float, feather: float, gap_angle: float) -> np.ndarray | float:
    """Angular mask cutting ``completion`` of the circle around ``gap_angle`` (radians)."""
    if completion <= 0:
        return 1.0
    rel = np.abs((theta - gap_angle + np.pi) % (2 * np.pi) - np.pi) / np.pi  # 0 at gap centre, 1 opposite
    edge = max(feather, 1e-3)
    t = np.clip((rel - completion) / edge + 0.5, 0.0, 1.0)
    return t * t * (3 - 2 * t)
