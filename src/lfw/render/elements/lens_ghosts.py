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

Optical options: ``edge_softness`` feathers each ghost's edge by a fraction
of its radius that grows with its defocus (its radius: a ghost of 1 unit
radius gets ``edge_softness``, smaller ones proportionally to the square
root of their radius, so small ghosts near focus stay crisp);
``coating_layers`` 1 uses a multi-layer coating and ``coating_spread_nm``
gives every surface its own design wavelength (seeded by ``coating_seed``),
so different surface pairs leave different residual colours;
``ghost_max_radius`` fades ghosts larger than half of it out (paraxial
optics ignores the vignetting that clips strongly defocused ghost beams).
When the red, green and blue images of a ghost differ, each channel is
drawn as two sub-images spread over its band of the spectrum and (with
``edge_softness``) the edge is at least as wide as the split, so the
colours blend instead of splitting into hard fringes.
"""
from __future__ import annotations

COMPONENT = "reflective"  # light reflected between lens surfaces (a ghost)

import math
from dataclasses import dataclass

import numpy as np

from lfw.render.context import element_color, element_gain
from lfw.render.elements._declare import COLORED, GAIN, choice, integer, lens, number, seed
from lfw.render.elements._lamp import through_coating
from lfw.render.sprite import SpriteLayout, draw_sprite, sprite_layout

PROPERTIES = {
    "aperture_blades": integer(6, 0, 32, "diaphragm blades: the ghosts' shape (3..10; others round)"),
    "aperture_roundness": number(0.0, 0.0, 1.0, "from 0.5 on the ghosts are round", probe=0.6),
    "f_number": number(0.0, 0.0, 64.0, "f-number; 0 = the lens's own", ui=(0.0, 32.0)),
    "lens": lens("double-gauss", "built-in lens name or a prescription JSON file"),
    "focal_length_mm": number(0.0, 0.0, 2000.0, "maps pixels to field angles; 0 = the lens's", unit="mm",
                              ui=(0.0, 300.0)),
    "sensor_width_mm": number(36.0, 1.0, 100.0, "sensor width (maps to the image width)", unit="mm"),
    "coating_index": number(1.38, 0.0, 3.0, "anti-reflection coating index (MgF2 1.38); <= 1: none"),
    "coating_design_nm": number(550.0, 300.0, 1000.0, "quarter-wave design wavelength", unit="nm"),
    "coating_layers": choice(0, ("single layer", "multi layer"), "anti-reflection coating"),
    "coating_spread_nm": number(0.0, 0.0, 200.0, "spread of each surface's design wavelength (colours vary "
                                                 "between ghosts)", unit="nm"),
    "coating_seed": seed("seed of the per-surface design wavelengths (with coating_spread_nm > 0)",
                         needs={"coating_spread_nm": 60.0}),
    "edge_softness": number(0.0, 0.0, 1.0, "edge feather of a 1-unit ghost, fraction of its radius; grows with "
                                           "the ghost's size"),
    "ghost_max_radius": number(40.0, 0.0, 100.0, "ghosts fade out from half this radius to it", unit="units",
                               probe=2.0),
}
HONOURS = GAIN + COLORED + ("rotation", "scale_x")
DEFAULTS = {"intensity": 1.0, "use_global_color": 1.0}
NOTES = {"scale_x": {"doc": "size of every ghost (1 = the lens's)"}, "rotation": {"doc": "turns every ghost"}}

GHOST_GAIN = 3.0e3   # pixel value per unit of (energy / area in units^2)
MIN_DENSITY = 1e-4   # ghosts fainter than this (linear light at intensity 1) are not drawn
SHAPES = {3: "triangle", 4: "square", 5: "pentagon", 6: "hexagon", 7: "heptagon", 8: "octagon",
          9: "nonagon", 10: "decagon"}


def ghost_texture(blades: int, roundness: float) -> str:
    shape = SHAPES.get(int(blades), "circle") if roundness < 0.5 else "circle"
    return f"Poly_{shape}_smt1.png"


def lens_layout(el: dict, frame, light_px):
    """(layout, pixel centres (n, 3, 2), pixel radii (n, 3)) for the element's lens and the light."""
    from lfw.optics import checked_lens, effective_focal_length, layout_ghosts, pixel_to_field_angle, sensor_mm_to_pixel
    lens = checked_lens(el["lens"])
    focal = el["focal_length_mm"] or effective_focal_length(lens)
    sensor = el["sensor_width_mm"]
    angle = pixel_to_field_angle(light_px[0], light_px[1], frame.width, frame.height, focal, sensor)
    f_number = el["f_number"] or lens.f_number
    coating = el["coating_index"] if el["coating_index"] > 1.0 else None
    layout = layout_ghosts(lens, angle, f_number, coating_index=coating,
                           coating_design_nm=el["coating_design_nm"],
                           coating="multi" if el["coating_layers"] else "single",
                           coating_spread_nm=el["coating_spread_nm"], coating_seed=el["coating_seed"])
    centers = sensor_mm_to_pixel(layout.centers, frame.width, frame.height, sensor)
    radii = layout.radii * (frame.width / sensor)
    return layout, centers, radii


def ghost_softness(el: dict, r_units: float) -> float:
    """Edge width (fraction of the radius) of a ghost of ``r_units``: grows with its defocus."""
    return float(min(0.9, el["edge_softness"] * math.sqrt(max(r_units, 0.0))))


def size_fade(el: dict, r_units: np.ndarray) -> np.ndarray:
    """1 up to half of ``ghost_max_radius``, smoothly 0 at it."""
    m = el["ghost_max_radius"]
    t = np.clip((m - r_units) / (0.5 * m), 0.0, 1.0) if m > 0 else np.zeros_like(r_units)
    return t * t * (3 - 2 * t)


# each channel's sub-images: (weight, fraction of the way from green towards that channel's image)
CHANNEL_SAMPLES = {0: ((0.5, 0.5), (0.5, 1.0)), 1: ((0.5, 0.25), (0.5, -0.25)), 2: ((0.5, 0.5), (0.5, 1.0))}


def _sub_image(centers, radii, ch: int, t: float):
    """Centre (px) and radius part of the way from the green image to channel ``ch``'s (green: t < 0 towards blue)."""
    other = ch if ch != 1 else (0 if t > 0 else 2)
    t = abs(t)
    c = centers[1] * (1 - t) + centers[other] * t
    r = radii[1] * (1 - t) + radii[other] * t
    return (float(c[0]), float(c[1])), float(r)


@dataclass(frozen=True)
class LensGhostsLayout:
    """The lens's ghosts in pixel numbers: one sprite per ghost (per spectral sub-image
    where its colours split), in drawing order; all :func:`draw` reads."""

    sprites: tuple[SpriteLayout, ...]


def layout(el: dict, ctx) -> LensGhostsLayout | None:
    gain = element_gain(el, ctx)
    if gain <= 0:
        return None
    frame = ctx.frame
    layout, centers, radii = lens_layout(el, frame, ctx.light_px)
    unit = frame.unit
    texture = ghost_texture(el["aperture_blades"], el["aperture_roundness"])
    tint = element_color(el, ctx)
    size_k = el["scale_x"] * ctx.scale
    n_wl = min(3, layout.radii.shape[1])
    sprites = []

    def add(center, r_units: float, rotation: float, rgb: np.ndarray, soft: float) -> None:
        sprites.append(sprite_layout(texture, center, (r_units * unit, r_units * unit), rotation, rgb, soft))

    for g in range(len(layout.pairs)):
        r_units = np.maximum(radii[g, :n_wl] / unit * size_k, 0.5 / unit)
        density = GHOST_GAIN * layout.energies[g, :n_wl] / (math.pi * r_units * r_units)
        if n_wl == 3 and tint.min() < tint.max():  # a coloured lamp: its spectrum through the coating
            values = gain * through_coating(tint, density) * size_fade(el, r_units)
        else:
            values = gain * density * tint[:n_wl] * size_fade(el, r_units)
        keep = (density >= MIN_DENSITY) & (r_units <= 40) & (size_fade(el, r_units) > 0)
        if not keep.any() or not values.any():
            continue
        rotation = el["rotation"] + (math.pi if layout.flipped[g, 1 % n_wl] else 0.0)
        soft = ghost_softness(el, float(r_units.mean()))
        spread = np.ptp(centers[g, :n_wl], axis=0).max() + np.ptp(radii[g, :n_wl])
        if keep.all() and spread < max(0.75, 0.02 * float(radii[g, :n_wl].mean())):  # colours coincide: one sprite
            rgb = np.zeros(3, np.float32)
            rgb[:n_wl] = values
            cx, cy = centers[g, 1 % n_wl]
            add((float(cx), float(cy)), float(r_units.mean()), rotation, rgb, soft)
            continue
        if el["edge_softness"] > 0:  # an edge at least as wide as the colour split, so the colours blend
            soft = max(soft, min(0.9, float(spread) / max(float(radii[g, :n_wl].mean()), 1e-6)))
        if n_wl < 3:
            for ch in np.flatnonzero(keep):
                rgb = np.zeros(3, np.float32)
                rgb[ch] = values[ch]
                add(tuple(map(float, centers[g, ch])), float(r_units[ch]), rotation, rgb, soft)
            continue
        for ch in np.flatnonzero(keep & (values > 0)):
            for weight, t in CHANNEL_SAMPLES[ch]:
                c, r = _sub_image(centers[g], r_units, ch, t)
                rgb = np.zeros(3, np.float32)
                rgb[ch] = values[ch] * weight
                add(c, r, rotation, rgb, soft)
    sprites = tuple(s for s in sprites if s is not None)
    return LensGhostsLayout(sprites) if sprites else None


def draw(lay: LensGhostsLayout, canvas) -> None:
    for sprite in lay.sprites:
        draw_sprite(sprite, canvas)
