"""The renderer: sizes, where the light is, geometry, determinism, calibration."""
from pathlib import Path

import cv2
import numpy as np
import pytest

from lfw.color.encode import encode_srgb8
from lfw.compare import gray_ssim
from lfw.render import render_flare, render_flares
from lfw.render.frame import Frame
from lfw.spec import load_spec, parse_spec, sample_spec

DATA = Path(__file__).parent / "data"


def render(elements, w=96, h=64, light=(70, 20), seed=0):
    return render_flare(sample_spec(parse_spec(elements), seed), w, h, light)


def test_output_is_linear_hdr_float32_of_the_image_size(paper_specs):
    for path in paper_specs.values():
        img = render_flare(sample_spec(load_spec(path), 1), 120, 80, (90, 20))
        assert img.shape == (80, 120, 3) and img.dtype == np.float32
        assert np.isfinite(img).all() and img.min() >= 0


def test_flare_is_brightest_near_the_light(paper_specs):
    img = render_flare(sample_spec(load_spec(paper_specs["lf_spark"]), 0), 200, 120, (150, 30))
    lum = img.sum(axis=2)
    y, x = np.unravel_index(np.argmax(lum), lum.shape)
    assert abs(x - 150) <= 3 and abs(y - 30) <= 3
    assert lum[30, 150] > 20 * np.median(lum)


def test_frame_units_are_width_over_ten_with_y_up():
    f = Frame(512, 512)
    assert f.to_px(2.0, 2.0) == (358.4, 153.6)
    assert f.to_units(256, 256) == (0.0, 0.0)


def test_ghost_at_position_one_is_centred_on_the_frame():
    img = render([{"type": "GHOSTS", "ghosts_count": 1, "position": 1.0, "scale_x": 0.8, "scale_y": 0.8,
                   "image": ["Poly_circle_smt0.png"], "intensity": 1.0}], 200, 120, light=(170, 20))
    lum = img.sum(axis=2)
    ys, xs = np.nonzero(lum > 0.5 * lum.max())
    assert abs(xs.mean() - 100) < 1.0 and abs(ys.mean() - 60) < 1.0
    radius = np.sqrt((lum > 0.5 * lum.max()).sum() / np.pi)
    assert radius == pytest.approx(0.8 * 20, rel=0.1)  # 0.8 units, 1 unit = 20 px


def test_ghost_at_position_two_is_mirrored_through_the_centre():
    img = render([{"type": "GHOSTS", "ghosts_count": 1, "position": 2.0, "scale_x": 0.4, "scale_y": 0.4,
                   "image": ["Poly_hexagon_smt1.png"], "intensity": 1.0}], 200, 120, light=(170, 20))
    lum = img.sum(axis=2)
    ys, xs = np.nonzero(lum > 0.3 * lum.max())
    assert abs(xs.mean() - 30) < 1.5 and abs(ys.mean() - 100) < 1.5


def test_ghost_chain_lies_on_the_light_centre_axis():
    img = render([{"type": "GHOSTS", "ghosts_count": 5, "ghosts_distance": 0.3, "position": 0.6,
                   "scale_x": 0.15, "scale_y": 0.15, "intensity": 1.0}], 300, 200, light=(260, 30))
    mask = (img.sum(axis=2) > 0.05).astype(np.uint8)
    n, _, _, centroids = cv2.connectedComponentsWithStats(mask)
    assert n - 1 == 5
    for x, y in centroids[1:] + 0.5:  # component centroids in continuous px
        t = (x - 260) / (150 - 260)  # axis from the light (260, 30) through the centre (150, 100)
        assert abs(30 + t * (100 - 30) - y) < 1.0


def test_streaks_rays_point_along_their_angles():
    img = render([{"type": "STREAKS", "streaks_count": 1, "intensity": 1.0}], 200, 100, light=(100, 50))
    lum = img.sum(axis=2)
    assert lum[50, 160] > 20 * lum[10, 100]  # horizontal bar: bright right of the light, dark above it


def test_ring_has_its_radius_and_spectrum():
    img = render([{"type": "RING", "scale_x": 1.0, "scale_y": 1.0, "ring_ray_count": 0, "use_spectrum": 1.0,
                   "intensity": 1.0}], 200, 200, light=(100, 100))
    lum = img.sum(axis=2)
    assert lum[100, 120] > 5 * lum[100, 100] and lum[100, 120] > 5 * lum[100, 140]  # 1 unit = 20 px
    inner, outer = img[100, 117], img[100, 123]
    assert inner[2] / inner.sum() > outer[2] / outer.sum()  # blue inside, red outside


def test_output_scales_with_intensity_and_is_additive():
    one = render([{"type": "GLOW", "intensity": 0.5}])
    two = render([{"type": "GLOW", "intensity": 1.0}])
    np.testing.assert_allclose(two, 2 * one, rtol=1e-5, atol=1e-7)
    a = render([{"type": "GLOW"}])
    b = render([{"type": "STREAKS"}])
    both = render([{"type": "GLOW"}, {"type": "STREAKS"}])
    np.testing.assert_allclose(both, a + b, rtol=1e-5, atol=1e-6)


def test_same_seed_same_pixels_and_several_lights_add(paper_specs):
    t = load_spec(paper_specs["lf_delta"])
    a = render_flare(sample_spec(t, 9), 120, 80, (30, 20))
    assert np.array_equal(a, render_flare(sample_spec(t, 9), 120, 80, (30, 20)))
    b = render_flare(sample_spec(t, 9), 120, 80, (90, 60))
    both = render_flares([(sample_spec(t, 9), (30, 20)), (sample_spec(t, 9), (90, 60))], 120, 80)
    np.testing.assert_allclose(both, a + b, rtol=1e-5, atol=1e-6)


def test_global_colour_tints_and_use_global_color_mixes():
    white = render([{"type": "GLOW", "use_global_color": 1.0}])
    spec = {"color": [1.0, 0.0, 0.0], "elements": [{"type": "GLOW", "use_global_color": 1.0}]}
    red = render_flare(sample_spec(parse_spec(spec), 0), 96, 64, (70, 20))
    assert red[..., 1].max() == 0 and red[..., 0].max() == pytest.approx(white[..., 0].max())
    own = {"color": [1.0, 0.0, 0.0], "elements": [{"type": "GLOW", "use_global_color": 0.0, "color": [0, 1, 0]}]}
    green = render_flare(sample_spec(parse_spec(own), 0), 96, 64, (70, 20))
    assert green[..., 0].max() == 0 and green[..., 1].max() > 0


def test_calibration_against_flares_wizard_render(paper_specs):
    """lf_basic.json at 512x512, light at (358.4, 153.6): gray SSIM vs the add-on's own render."""
    ref = cv2.cvtColor(cv2.imread(str(DATA / "lf_basic_512_light_358_154.jpg")), cv2.COLOR_BGR2RGB)
    ours = encode_srgb8(render_flare(sample_spec(load_spec(paper_specs["lf_basic"]), 0), 512, 512, (358.4, 153.6)))
    score = gray_ssim(ours, ref)
    assert score >= 0.85, score
    assert gray_ssim(np.zeros_like(ref), ref) < 0.4  # the scale of the score: a black frame
    # the rays' colour: element colour (0.07, 1.0, 0.13) in linear light, shown in sRGB
    r, g, b = ours[153 + 60, 358].astype(float)
    assert g > 100 and 0.15 < r / g < 0.5 and 0.25 < b / g < 0.6
