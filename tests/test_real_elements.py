"""The element types that model a real camera's flare: light source, veiling glare, smudge streaks."""
from __future__ import annotations

import math

import numpy as np
import pytest

from lfw.colorspace import encode_srgb8
from lfw.render import render_flare
from lfw.render.elements._lamp import lamp_rgb
from lfw.spec import parse_spec, sample_spec

W, H = 512, 384
LIGHT = (200.0, 150.0)


def render(elements, w=W, h=H, light=LIGHT, seed=0, **globals_):
    spec = sample_spec(parse_spec({"elements": elements, **globals_}, strict=True), seed)
    return render_flare(spec, w, h, light)


def distance_map(w=W, h=H, light=LIGHT):
    ys, xs = np.mgrid[0:h, 0:w]
    return np.hypot(xs + 0.5 - light[0], ys + 0.5 - light[1])


# ---- LIGHT_SOURCE -------------------------------------------------------------------------------

@pytest.mark.parametrize("lamp", [0, 1, 2, 3, 4])
def test_light_source_core_is_saturated_white_for_every_lamp(lamp):
    srgb = encode_srgb8(render([{"type": "LIGHT_SOURCE", "light_spectrum": lamp, "intensity": 30.0}]))
    near = distance_map() <= 2.0
    assert near.sum() >= 12
    assert srgb[near].min() >= 250


def test_light_source_saturated_radius_grows_as_the_power_law_predicts():
    radius_px, n = 0.1 * W / 10, 3.0
    measured = []
    for gain in (100.0, 1000.0):
        img = render([{"type": "LIGHT_SOURCE", "intensity": gain, "scale_x": 0.1, "scale_y": 0.1,
                       "light_falloff": n}])
        clipped = img.max(axis=2) >= 1.0
        measured.append(math.sqrt(clipped.sum() / math.pi))
        predicted = radius_px * (gain - 1) ** (1 / n)  # gain / (1 + r^n) = 1; the core is spent by then
        assert measured[-1] == pytest.approx(predicted, rel=0.08)
    assert measured[1] > 2 * measured[0]


def test_light_source_halo_keeps_the_lamp_colour_outside_the_white_core():
    img = render([{"type": "LIGHT_SOURCE", "light_spectrum": 3, "intensity": 200.0}])
    srgb = encode_srgb8(img)
    d = distance_map()
    white = srgb.min(axis=2) >= 250
    r_white = d[white].max()
    ring = (d > r_white + 4) & (d < r_white + 10)
    rgb = img[ring].mean(axis=0)
    sodium = lamp_rgb({"light_spectrum": 3, "temperature": 0.0})
    assert rgb[0] > 1.5 * rgb[1] > 1.5 * rgb[2]
    assert rgb[1] / rgb[0] == pytest.approx(sodium[1] / sodium[0], rel=0.25)


def test_light_source_fades_smoothly_without_an_edge():
    img = render([{"type": "LIGHT_SOURCE", "intensity": 1000.0}])
    lum = img.sum(axis=2)
    row = lum[int(LIGHT[1]), int(LIGHT[0]):]
    assert np.all(np.diff(row) <= 1e-7)
    assert encode_srgb8(img).max(axis=2)[int(LIGHT[1]), int(LIGHT[0]) + 60] <= 40
