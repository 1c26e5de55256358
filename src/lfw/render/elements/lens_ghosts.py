"""LENS_GHOSTS: reflection ghosts of a real lens prescription (paraxial optics).

Every pair of reflecting surfaces makes one ghost (C(k, 2) for k surfaces).
For each, ``lfw.optics.layout_ghosts`` gives, from ray-transfer matrices at a
red, a green and a blue wavelength, the ghost's centre and radius on the
sensor as functions of the light's field angle and the f-number, and its
energy from Fresnel reflectances with a single-layer anti-reflection
coating. The ghost takes the aperture's shape (``aperture_blades``); its
brightness is its energy spread over its area, so a bigger ghost is dimmer.
The lens's focal length (or ``focal_length_mm``) and ``sensor_width_mm``
map the light's pixel position to the field angle.
"""
from __future__ import annotations

COMPONENT = "reflective"  # light reflected between lens surfaces (a ghost)

import math

import numpy as np

from lfw.render.context import element_gain
from lfw.render.sprite import draw_sprite

GHOST_GAIN = 3.0e3   # pixel value per unit of (energy / area in units^2)
MIN_DENSITY = 1e-4   # ghosts fainter than this (linear light at intensity 1) are not drawn
SHAPES = {3: "triangle", 4: "square", 5: "pentagon", 6: "hexagon", 7: "heptagon", 8: "octagon",
          9: "nonagon", 10: "decagon"}


def ghost_texture(blades: int, roundness: float) -> str:
    shape = SHAPES.get(int(blades), "circle") if roundness < 0.5 else "circle"
    return f"Poly_{shape}_smt1.png"


def lens_layout(el: dict, frame, light_px):
    """(layout, pixel centres (n, 3, 2), pixel radii (n, 3)) for the element's lens and the light."""
    from lfw.optics import (effective_focal_length, layout_ghosts, load_lens, pixel_to_field_angle,
                            sensor_mm_to_pixel)
    lens = load_lens(el["lens"])
    focal = el["focal_length_mm"] or effective_focal_length(lens)
    sensor = el["sensor_width_mm"]
    angle = pixel_to_field_angle(light_px[0], light_px[1], frame.width, frame.height, focal, sensor)
    f_number = el["f_number"] or lens.f_number
    coating = el["coating_index"] if el["coating_index"] > 1.0 else None
    layout = layout_ghosts(lens, angle, f_number, coating_index=coating,
                           coating_design_nm=el["coating_design_nm"])
    centres = sensor_mm_to_pixel(layout.centres, frame.width, frame.height, sensor)
    radii = layout.radii * (frame.width / sensor)
    return layout, centres, radii


def render(el: dict, ctx, canvas) -> None:
    gain = element_gain(el, ctx)
    if gain <= 0:
        return
    frame = ctx.frame
    layout, centres, radii = lens_layout(el, frame, ctx.light_px)
    unit = frame.unit
    texture = ghost_texture(el["aperture_blades"], el["aperture_roundness"])
    tint = np.asarray(el["color"][:3], np.float32)
    size_k = el["scale_x"] * ctx.scale
    n_wl = min(3, layout.radii.shape[1])
    for g in range(len(layout.pairs)):
        r_units = np.maximum(radii[g, :n_wl] / unit * size_k, 0.5 / unit)
        density = GHOST_GAIN * layout.energies[g, :n_wl] / (math.pi * r_units * r_units)
        values = gain * density * tint[:n_wl]
        keep = (density >= MIN_DENSITY) & (r_units <= 40)
        if not keep.any():
            continue
        rotation = el["rotation"] + (math.pi if layout.flipped[g, 1 % n_wl] else 0.0)
        spread = np.ptp(centres[g, :n_wl], axis=0).max() + np.ptp(radii[g, :n_wl])
        if keep.all() and spread < max(0.75, 0.02 * float(radii[g, :n_wl].mean())):  # colours coincide: one sprite
            rgb = np.zeros(3, np.float32)
            rgb[:n_wl] = values
            cx, cy = centres[g, 1 % n_wl]
            draw_sprite(canvas, texture, (float(cx), float(cy)), (float(r_units.mean()),) * 2, rotation, rgb)
            continue
        for ch in np.flatnonzero(keep):
            rgb = np.zeros(3, np.float32)
            rgb[ch] = values[ch]
            cx, cy = centres[g, ch]
            draw_sprite(canvas, texture, (float(cx), float(cy)), (float(r_units[ch]),) * 2, rotation, rgb)
