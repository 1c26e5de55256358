"""IRIS: an aperture-shaped polygon with a brighter rim, outline and inner rings.

The shape is a field ``f`` that is 1 on the edge (0 at the centre), in
units of the radius ``scale_x`` / ``scale_y`` (circumradius, units):

* ``iris_count`` sides; a vertex points along ``rotation`` + pi/2;
* ``iris_blades`` bows every edge outward (> 0) or inward (< 0) by
  ``blades`` x half the edge length at its middle;
* ``iris_roundness`` blends the polygon towards its circumcircle:
  0.5 = sharp polygon .. 5 = circle (linear in between) *(guess)*;
* ``iris_feather``: width of the soft edge, fraction of the radius, shaped by
  ``interpolation``;
* fill ``0.55 + 0.45 f**4`` (brighter rim), plus an outline band of
  ``iris_outline_thikness`` x 0.25 radius at ``iris_outline_opacity``, plus
  ``iris_rings_count`` concentric copies of the edge at ``iris_rings_opacity``;
* ``use_spectrum`` blends towards a rainbow from centre to edge, repeated
  ``spectrum_offset`` times; ``circular_completion`` cuts an arc.
"""
from __future__ import annotations

COMPONENT = "reflective"  # light reflected between lens surfaces (a ghost)

import math
from dataclasses import dataclass

import numpy as np

from lfw.render.context import element_color, element_rotation, placement, shape_curve
from lfw.render.elements._declare import COLORED, GAIN, PLACED, SIZED, TURNED, integer, number
from lfw.render.elements._grid import COMPLETION, Placed, arc_mask, box_fields, offsets_px, placed_region, rotate
from lfw.render.elements._spectrum import SPECTRUM, Tinted, add_tinted, spectrum_tint

OUTLINE_WIDTH = 0.25  # outline band width (fraction of the radius) at thickness 1

PROPERTIES = {
    "iris_count": integer(6, 3, 200, "sides", ui=(3.0, 24.0)),
    "iris_roundness": number(1.5, 0.5, 5.0, "0.5 sharp polygon .. 5 circle"),
    "iris_blades": number(0.0, -0.5, 0.5, "edge curvature: > 0 bows edges out, < 0 in"),
    "iris_feather": number(0.1, 0.0, 1.0, "soft edge width, fraction of the radius"),
    "iris_outline_thikness": number(0.0, 0.0, 1.0, "outline width (1 = a quarter of the radius)",
                                    needs={"iris_outline_opacity": 1.0}),
    "iris_outline_opacity": number(0.0, 0.0, 1.0, "outline brightness added to the rim",
                                   needs={"iris_outline_thikness": 0.5}),
    "iris_rings_count": integer(8, 0, 100, "concentric inner rings", needs={"iris_rings_opacity": 1.0}),
    "iris_rings_opacity": number(0.0, 0.0, 1.0, "brightness of the inner rings"),
    **SPECTRUM,
    **COMPLETION,
}
HONOURS = GAIN + COLORED + PLACED + TURNED + SIZED + ("interpolation",)
DEFAULTS = {"scale_x": 0.15, "scale_y": 0.15, "position": 1.3, "intensity": 0.1}
NOTES = {"scale_x": {"doc": "circumradius in x"}, "scale_y": {"doc": "circumradius in y"},
         "interpolation": {"doc": "curve of the soft edge"}}


def iris_field(x: np.ndarray, y: np.ndarray, sides: int, roundness: float, blades: float) -> np.ndarray:
    """Shape field of the iris at normalised coordinates (radius 1): 1 on the edge.

    ``x``, ``y`` are in radii, a vertex points along +y.
    """
    rho = np.sqrt(x * x + y * y)
    theta = np.arctan2(y, x) - np.float32(math.pi / 2)
    sector = np.float32(2 * math.pi / sides)
    local = (theta + sector / 2) % sector - sector / 2  # -pi/n..pi/n, 0 at an edge middle
    half = math.pi / sides
    apothem = np.float32(math.cos(half))
    h = np.float32(math.sin(half))  # half edge length
    t = rho * np.sin(local)
    across = rho * np.cos(local)
    if blades != 0:
        across = across - np.float32(blades) * h * (1 - (t / h) ** 2)
    f_poly = across / apothem
    w = float(np.clip((roundness - 0.5) / 4.5, 0.0, 1.0))
    if w <= 0:
        return f_poly.astype(np.float32)
    return (f_poly * np.float32(1 - w) + rho * np.float32(w)).astype(np.float32)


SAMPLES = 3  # canvas samples across the finest feature (edge, outline or ring)


@dataclass(frozen=True)
class IrisLayout(Placed, Tinted):
    """One iris in pixel numbers: all :func:`draw` reads."""

    radius_px: float                  # the smaller radius, px
    sides: int                        # polygon sides
    roundness: float                  # 0.5 sharp polygon .. 5 circle
    blades: float                     # edge curvature
    feather: float                    # soft edge, fraction of the radius
    outline: float                    # outline band, fraction of the radius (0 = none)
    outline_opacity: float
    rings: int                        # inner rings (0 = none)
    rings_opacity: float
    interpolation: int                # curve of the soft edge
    completion: float                 # fraction of the circle cut away
    completion_feather: float         # softness of the cut


def layout(el: dict, ctx) -> IrisLayout | None:
    placed = placement(el, ctx)
    if placed is None or placed.radius_px < 0.25:
        return None
    gain, sx, sy, unit, center = placed
    r_px, feather = placed.radius_px, el["iris_feather"]
    outline = el["iris_outline_thikness"] * OUTLINE_WIDTH if el["iris_outline_opacity"] > 0 else 0.0
    rings = int(el["iris_rings_count"]) if el["iris_rings_opacity"] > 0 else 0
    feature = feather * r_px
    if outline > 0:
        feature = min(feature, outline * r_px)
    if rings > 0:
        feature = min(feature, r_px / (rings + 1) / 2)
    reach = 1.0 + max(0.0, el["iris_blades"]) + 0.05
    return IrisLayout(**box_fields(center, unit, (sx, sy), reach, max(feature, 1.0), element_rotation(el, ctx)),
                      radius_px=r_px, sides=int(el["iris_count"]), roundness=el["iris_roundness"], blades=el["iris_blades"],
                      feather=feather, outline=outline, outline_opacity=el["iris_outline_opacity"], rings=rings,
                      rings_opacity=el["iris_rings_opacity"], interpolation=el["interpolation"],
                      completion=el["circular_completion"], completion_feather=el["completion_feather"],
                      rgb=element_color(el, ctx) * gain, spectrum=spectrum_tint(el))


def profile(lay: IrisLayout, dx: np.ndarray, dy: np.ndarray, spacing_px: float = 1.0):
    """(brightness, place centre .. edge 0..1) at pixel offsets ``dx``, ``dy`` from the
    centre (x right, y up), sampled every ``spacing_px`` pixels (the edge is never
    sharper than one sample)."""
    rotation = lay.rotation
    u, v = rotate(dx / lay.unit, dy / lay.unit, rotation)
    x, y = u / np.float32(lay.radii[0]), v / np.float32(lay.radii[1])
    f = iris_field(x, y, lay.sides, lay.roundness, lay.blades)
    px = spacing_px / lay.radius_px  # one sample, in radii
    edge = max(lay.feather, px)
    cover = np.clip((1.0 - f) / np.float32(edge) + np.float32(0.5 * px / edge), 0.0, 1.0)
    cover = shape_curve(cover, lay.interpolation)
    fc = np.minimum(f, 1.0)
    value = cover * (np.float32(0.55) + np.float32(0.45) * fc ** 4)
    outline, rings = lay.outline, lay.rings
    if outline > 0:
        half = max(outline / 2, px / 2)
        band = np.clip(1.0 - np.abs(f - np.float32(1.0 - outline / 2)) / np.float32(half), 0.0, 1.0)
        value = value + np.float32(lay.outline_opacity) * band * np.float32(min(1.0, outline / 2 / half))
    if rings > 0:
        wave = np.float32(0.5) - np.float32(0.5) * np.cos(np.float32(2 * math.pi * (rings + 1)) * fc)
        value = value + np.float32(lay.rings_opacity) * wave ** 6 * cover
    if lay.completion > 0:
        theta = np.arctan2(v, u) + np.float32(rotation)
        value = value * arc_mask(theta, lay.completion, lay.completion_feather, rotation - math.pi / 2)
    return value, fc


def draw(lay: IrisLayout, canvas) -> None:
    region = placed_region(canvas, lay, SAMPLES)
    if region.empty:
        return
    value, fc = profile(lay, *offsets_px(region, lay.center), region.factor)
    add_tinted(region, value, lay.rgb, lay.spectrum, lambda: fc)
