"""HOOP: a large partial chromatic arc shifted past the frame centre.

Same parameters and kernel as RING (see :func:`lfw.render.elements.ring.ring_layout`).
The hoop's centre sits on the light-centre axis (``position`` 1.5 by default:
half-way past the centre, on the side away from the light) and its arc
turns with the light: the cut (``circular_completion`` of the circle) is
centred on the direction from the hoop centre towards the light plus
``rotation`` (pi by default), so what remains is the arc facing the light,
sweeping across the middle of the frame *(guess on geometry)*.
"""
from __future__ import annotations

COMPONENT = "reflective"  # light reflected between lens surfaces (a ghost)

import math

from lfw.render.context import element_center, element_rotation, reduce_angle
from lfw.render.elements import ring
from lfw.render.elements.ring import RingLayout, draw, ring_layout  # noqa: F401 - HOOP draws with RING's kernel

PROPERTIES = ring.PROPERTIES
HONOURS = ring.HONOURS
DEFAULTS = {"scale_x": 2.0, "scale_y": 2.0, "position": 1.5, "rotation": 3.141592653589793,
            "circular_completion": 0.55, "completion_feather": 0.4, "ring_ray_length": 0.12}
NOTES = {**ring.NOTES, "rotation": {"doc": "the cut's angle from the direction towards the light"}}


def hoop_gap_angle(el: dict, ctx, center_units) -> float:
    """World angle (radians, counter-clockwise) at the middle of the hoop's cut."""
    lx, ly = ctx.light
    cx, cy = center_units
    towards_light = math.atan2(ly - cy, lx - cx) if (lx, ly) != (cx, cy) else ctx.light_angle
    return reduce_angle(towards_light + el["rotation"])


def layout(el: dict, ctx) -> RingLayout | None:
    center = element_center(el, ctx)
    return ring_layout(el, ctx, center, element_rotation(el, ctx), gap_angle=hoop_gap_angle(el, ctx, center))
