"""The realistic presets look like a real camera's flare: measured on flare-only renders on black."""
from __future__ import annotations

import math

import numpy as np
import pytest

from lfw.color.encode import encode_srgb8
from lfw.render import render_flare
from lfw.spec import load_spec, sample_spec

REALISTIC = ("smartphone_night", "dslr_zoom_sun", "dashcam_windshield_night", "double_gauss_street")
W, H = 1024, 768
LIGHT = (300.0, 250.0)
LUMA = np.array([0.2126, 0.7152, 0.0722], np.float32)
SEEDS = range(20)

_YS, _XS = np.mgrid[0:H, 0:W]
DIST = np.hypot(_XS + 0.5 - LIGHT[0], _YS + 0.5 - LIGHT[1])


def render_night(seed, name="smartphone_night", light=LIGHT):
    return render_flare(sample_spec(load_spec(name), seed), W, H, light)


def circle_profile(lum, radius, samples=1440):
    """Luminance (bilinear) at ``samples`` directions on a circle around LIGHT; only points inside the frame."""
    theta = np.arange(samples) * (2 * math.pi / samples)
    x = LIGHT[0] + radius * np.cos(theta) - 0.5
    y = LIGHT[1] - radius * np.sin(theta) - 0.5
    inside = (x >= 0) & (x <= W - 1) & (y >= 0) & (y <= H - 1)
    x, y = x[inside], y[inside]
    x0, y0 = np.floor(x).astype(int), np.floor(y).astype(int)
    x1, y1 = np.minimum(x0 + 1, W - 1), np.minimum(y0 + 1, H - 1)
    fx, fy = x - x0, y - y0
    return (lum[y0, x0] * (1 - fx) * (1 - fy) + lum[y0, x1] * fx * (1 - fy)
            + lum[y1, x0] * (1 - fx) * fy + lum[y1, x1] * fx * fy)


@pytest.fixture(scope="module")
def night_renders():
    return {seed: render_night(seed) for seed in SEEDS}


def test_smartphone_night_core_is_saturated_for_every_seed(night_renders):
    near = DIST <= 2.0
    for seed, img in night_renders.items():
        assert encode_srgb8(img[220:280, 270:330])[near[220:280, 270:330]].min() >= 250, f"seed {seed}"


def test_smartphone_night_veiling_glare_is_a_power_law_reaching_the_far_corner(night_renders):
    radii = np.geomspace(32, 512, 12)
    rings = [(DIST >= r - 1.5) & (DIST < r + 1.5) for r in radii]
    for seed, img in night_renders.items():
        lum = img @ LUMA
        median = np.array([np.median(lum[ring]) for ring in rings])
        slope = float(np.polyfit(np.log(radii), np.log(median), 1)[0])
        assert -3.5 <= slope <= -0.5, f"seed {seed}: log-log slope {slope:.2f}"
        assert encode_srgb8(img[-1:, -1:])[0, 0].max() >= 2, f"seed {seed}: far corner black"


def test_smartphone_night_streak_stands_out_on_circles_around_the_light(night_renders):
    """120 and 200 px from the light every direction stays in the frame, so a streak at any angle is seen."""
    for seed, img in night_renders.items():
        lum = img @ LUMA
        for radius in (120, 200):
            values = circle_profile(lum, radius)
            assert values.max() >= 3 * np.median(values), f"seed {seed}, radius {radius}"


def test_smartphone_night_streaks_take_any_angle():
    """Over 72 seeds the brightest direction 60 px from the light (folded into 0-180 degrees,
    the streak runs both ways) hits every 15-degree bin: no rotation window is left out."""
    template = load_spec("smartphone_night")
    theta = np.arange(720) * (2 * math.pi / 720)
    bins = set()
    for seed in range(72):
        lum = render_flare(sample_spec(template, seed), 160, 160, (80.0, 80.0)) @ LUMA
        x = np.clip(np.round(80 + 60 * np.cos(theta) - 0.5).astype(int), 0, 159)
        y = np.clip(np.round(80 - 60 * np.sin(theta) - 0.5).astype(int), 0, 159)
        bins.add(int(math.degrees(theta[int(np.argmax(lum[y, x]))]) % 180 // 15))
    assert bins == set(range(12)), f"15-degree bins never hit: {sorted(set(range(12)) - bins)}"


def test_smartphone_night_has_a_ghost_in_some_frames_only():
    from lfw.color.encode import encode_srgb8 as encode
    from lfw.render.renderer import render_flare_layers
    template = load_spec("smartphone_night")
    w, h = 256, 192
    seen = 0
    for seed in range(60):
        layers = render_flare_layers(sample_spec(template, seed), w, h, (75.0, 62.0))
        total = layers["source"] + layers["scattering"] + layers["reflective"]
        added = encode(total).astype(int) - encode(total - layers["reflective"]).astype(int)
        seen += (added.max(axis=2) >= 3).sum() >= 5
    assert 0.2 * 60 <= seen <= 0.7 * 60, f"a visible ghost in {seen} of 60 samples"


# ---- lights outside the frame -------------------------------------------------------------------

@pytest.mark.parametrize("name", ["default", "smartphone_night"])
def test_a_random_origin_never_gives_a_near_black_sample(name):
    from lfw.dataset.plan import GenOptions
    from lfw.dataset.sample import render_arrays
    template = load_spec(name)
    w, h = 160, 120
    for seed in range(60):
        rendered = render_arrays(template, None, w, h, seed, GenOptions())
        x, y = rendered.sample.origins[0]
        image = rendered.out.image
        light_in_frame = 0 <= x < w and 0 <= y < h and image[int(y), int(x)].max() >= 250
        assert image.mean() > 1.0 or light_in_frame, f"{name} seed {seed}: near-black, light at {x:.0f},{y:.0f}"
        assert rendered.sample.record()["fades"][0] > 0.3


@pytest.mark.parametrize("seed", [0, 3, 7])
def test_a_light_just_outside_still_casts_glare_into_the_frame(seed):
    srgb = encode_srgb8(render_night(seed, light=(-60.0, 250.0)))  # 0.6 units left of the frame
    left = srgb[150:350, :40].mean()
    assert left > 10, f"veiling glare reaches in from the left border ({left:.1f})"
    assert srgb[150:350, :40].mean() > srgb[150:350, 400:440].mean(), "and falls off away from the light"


def test_the_log_says_when_the_papers_border_fade_leaves_no_flare(paper_specs):
    from lfw.dataset.plan import GenOptions
    from lfw.dataset.sample import render_arrays
    template = load_spec(str(paper_specs["lf_basic"]))
    faded = None
    for seed in range(200):
        rendered = render_arrays(template, None, 160, 120, seed, GenOptions())
        x, y = rendered.sample.origins[0]
        if x > 160 + 8:  # more than 0.5 units right of the frame: beyond the add-on's 0.25 units
            faded = rendered
            break
    assert faded is not None
    assert faded.sample.record()["fades"] == [0.0] and faded.out.image.max() == 0


# ---- every realistic preset ---------------------------------------------------------------------

@pytest.mark.parametrize("name", REALISTIC)
def test_realistic_preset_shows_the_light_itself_and_a_glare_tail(name):
    template = load_spec(name, strict=True)
    types = {el.type for el in template.elements}
    assert {"LIGHT_SOURCE", "VEILING_GLARE"} <= types
    if name == "double_gauss_street":
        assert {"LENS_GHOSTS", "DIFFRACTION"} <= types
    w, h, light = 512, 384, (150.0, 125.0)
    d = np.hypot(_XS[:h, :w] + 0.5 - light[0], _YS[:h, :w] + 0.5 - light[1])
    for seed in range(5):
        img = render_flare(sample_spec(template, seed), w, h, light)
        srgb = encode_srgb8(img)
        assert srgb[d <= 1.5].min() >= 250, f"{name} seed {seed}: the light's core is not clipped"
        lum = img @ LUMA
        far = [np.median(lum[(d >= r - 2) & (d < r + 2)]) for r in (60, 120, 240)]
        assert far[0] > far[1] > far[2] > 0, f"{name} seed {seed}: glare must fall smoothly and reach far"
        assert lum[-1, -1] > 0


def test_double_gauss_street_shows_its_six_blade_starburst():
    """The 6-blade stop's diffraction spikes stand out of the glare: 30 px from the lamp the
    angular profile's sixth harmonic carries >= 4 % of its mean (a round glow: ~0; it was <= 1.2 %)."""
    template = load_spec("double_gauss_street")
    w, h, light = 512, 384, (200.0, 180.0)
    theta = np.arange(1440) * (2 * math.pi / 1440)
    x = np.round(light[0] + 30 * np.cos(theta) - 0.5).astype(int)
    y = np.round(light[1] - 30 * np.sin(theta) - 0.5).astype(int)
    for seed in range(5):
        lum = render_flare(sample_spec(template, seed), w, h, light) @ LUMA
        spectrum = np.abs(np.fft.rfft(lum[y, x]))
        assert spectrum[6] >= 0.04 * spectrum[0], f"seed {seed}: sixth harmonic {spectrum[6] / spectrum[0]:.3f}"
