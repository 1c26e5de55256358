"""Every element type: defaults, pixel properties, determinism, JSON round trip, geometry."""
from __future__ import annotations

import colorsys
import math

import numpy as np
import pytest

from lfw.color.srgb import linear_to_srgb
from lfw.render import render_flare
from lfw.render.context import FlareContext, element_center
from lfw.render.elements import ELEMENT_RENDERERS
from lfw.render.elements.ghosts import ghost_layout
from lfw.render.elements.hoop import hoop_gap_angle
from lfw.render.frame import Frame
from lfw.spec import parse_spec, sample_spec, template_to_json
from lfw.spec.properties import ELEMENT_TYPES, element_props

W, H = 160, 90
LIGHT_UNITS = (2.0, 1.0)

# per type: settings that make the element clearly visible at 160x90
VISIBLE = {
    "GLOW": {},
    "STREAKS": {},
    "GHOSTS": {"intensity": 1.0, "scale_x": 0.4, "scale_y": 0.4},
    "RING": {},
    "SHIMMER": {},
    "HOOP": {},
    "IRIS": {"intensity": 1.0, "scale_x": 0.6, "scale_y": 0.6, "iris_outline_thikness": 0.5,
             "iris_outline_opacity": 0.5, "iris_rings_opacity": 0.5, "use_spectrum": 0.5},
    "CAUSTIC": {"scale_x": 0.6, "scale_y": 0.6, "use_spectrum": 1.0},
    "IMAGE": {"feather": 5.0, "fade_distance": 0.4, "position": 0.5},
    "LENS_DIRT": {"mask_size": 2.0, "mask_feather": 2.0},
}
TYPES = sorted(ELEMENT_RENDERERS)


def light_px(w=W, h=H, units=LIGHT_UNITS):
    return Frame(w, h).to_px(*units)


def render_elements(elements, *, seed=0, w=W, h=H, light=None, **globals_):
    spec = sample_spec(parse_spec({"elements": elements, **globals_}), seed)
    return render_flare(spec, w, h, light if light is not None else light_px(w, h))


def test_every_element_type_has_a_renderer():
    missing = [t for t in ELEMENT_TYPES if t not in ELEMENT_RENDERERS]
    assert not missing, f"element types without a renderer: {missing}"


@pytest.mark.parametrize("etype", TYPES)
def test_defaults_validate_and_render(etype):
    template = parse_spec({"elements": [{"type": etype}]}, strict=True)
    spec = sample_spec(template, 0)
    assert set(element_props(etype)) <= set(spec.elements[0])
    img = render_flare(spec, W, H, light_px())
    assert img.dtype == np.float32 and img.shape == (H, W, 3)
    assert np.all(np.isfinite(img)) and img.min() >= 0


@pytest.mark.parametrize("etype", TYPES)
def test_visible_finite_nonnegative(etype):
    img = render_elements([{"type": etype, **VISIBLE.get(etype, {})}])
    assert img.dtype == np.float32 and img.shape == (H, W, 3)
    assert np.all(np.isfinite(img)) and img.min() >= 0
    assert img.max() > 0.01, f"{etype} renders nothing visible"


@pytest.mark.parametrize("etype", TYPES)
def test_linear_in_intensity(etype):
    base = {"type": etype, **VISIBLE.get(etype, {})}
    one = render_elements([{**base, "intensity": 0.5}])
    two = render_elements([{**base, "intensity": 1.5}])
    np.testing.assert_allclose(two, 3 * one, rtol=1e-4, atol=1e-6)


@pytest.mark.parametrize("etype", TYPES)
def test_same_seed_same_pixels(etype):
    el = {"type": etype, **VISIBLE.get(etype, {}), "intensity": {"uniform": [0.2, 2.0]},
          "rotation": {"uniform": [0.0, 3.0]}}
    a = render_elements([el], seed=11)
    b = render_elements([el], seed=11)
    c = render_elements([el], seed=12)
    assert np.array_equal(a, b)
    assert not np.array_equal(a, c)


@pytest.mark.parametrize("etype", TYPES)
def test_json_round_trip(etype):
    el = {"type": etype, **VISIBLE.get(etype, {}), "intensity": {"uniform": [0.5, 1.0]}, "name": "x"}
    template = parse_spec({"scale": 1.1, "elements": [el]})
    again = parse_spec(template_to_json(template))
    assert template_to_json(again) == template_to_json(template)
    a, b = sample_spec(template, 3), sample_spec(again, 3)
    assert a.elements == b.elements and a.globals == b.globals
    assert np.array_equal(render_flare(a, W, H, light_px()), render_flare(b, W, H, light_px()))


def _centroid(img):
    lum = img.sum(axis=2)
    ys, xs = np.mgrid[0:lum.shape[0], 0:lum.shape[1]]
    total = lum.sum()
    return (xs * lum).sum() / total + 0.5, (ys * lum).sum() / total + 0.5


def test_caustic_sits_at_the_mirrored_position():
    w, h = 320, 180
    img = render_elements([{"type": "CAUSTIC", "scale_x": 0.5, "scale_y": 0.5}], w=w, h=h)
    cx, cy = _centroid(img)
    ex, ey = Frame(w, h).to_px(-LIGHT_UNITS[0], -LIGHT_UNITS[1])  # position 2 = mirrored light
    assert math.hypot(cx - ex, cy - ey) < 1.5
    assert img[int(ey), int(ex)].sum() < 1e-6  # an outline: dark in the middle


def test_caustic_shape_circle_versus_astroid():
    w, h = 320, 180
    frame = Frame(w, h)
    ex, ey = frame.to_px(-2.0, -1.0)
    r = 0.5 * frame.unit
    diag = (int(ex + r * 0.707), int(ey - r * 0.707))  # on the unit circle at 45 degrees
    circle = render_elements([{"type": "CAUSTIC", "scale_x": 0.5, "scale_y": 0.5, "caustic_shape": 0.0,
                               "caustic_thikness": 0.3}], w=w, h=h)
    astroid = render_elements([{"type": "CAUSTIC", "scale_x": 0.5, "scale_y": 0.5, "caustic_shape": 1.0,
                                "caustic_thikness": 0.3}], w=w, h=h)
    cusp = (int(ex + r * 0.98), int(ey))
    assert circle[diag[1], diag[0]].sum() > 0.05
    assert astroid[diag[1], diag[0]].sum() < 1e-3       # the astroid is pinched at 45 degrees (0.35, 0.35)
    assert astroid[cusp[1], cusp[0]].sum() > 0.05       # but reaches out to its cusps


def test_ghosts_lie_on_the_light_centre_axis():
    el = sample_spec(parse_spec({"elements": [{"type": "GHOSTS", "ghosts_count": 6, "ghosts_distance": 0.25,
                                               "ghosts_random_distance": 0.3, "position": 0.3}]}), 0).elements[0]
    frame = Frame(W, H)
    ctx = FlareContext(frame=frame, light_px=light_px(), color=(1, 1, 1), scale=1.0, intensity=1.0)
    lx, ly = LIGHT_UNITS
    layout = ghost_layout(el, ctx)
    assert len(layout) == 6
    for g in layout:
        gx, gy = g["center"]
        assert abs(gx * ly - gy * lx) < 1e-9  # collinear with (0, 0) and the light
    img = render_elements([{"type": "GHOSTS", "ghosts_count": 6, "ghosts_distance": 0.25, "ghosts_random_distance": 0.3,
                            "position": 0.3, "intensity": 1.0, "scale_x": 0.2, "scale_y": 0.2}])
    for g in layout:
        col, row = frame.to_px(*g["center"])
        if 0 <= col < W and 0 <= row < H:
            assert img[int(row), int(col)].sum() > 0.1


def test_hoop_arc_lies_past_the_centre_facing_the_light():
    w, h = 320, 180
    frame = Frame(w, h)
    el = sample_spec(parse_spec({"elements": [{"type": "HOOP"}]}), 0).elements[0]
    ctx = FlareContext(frame=frame, light_px=light_px(w, h), color=(1, 1, 1), scale=1.0, intensity=1.0)
    cx, cy = element_center(el, ctx)
    lx, ly = LIGHT_UNITS
    assert cx * lx + cy * ly < 0  # the hoop's centre is past the frame centre
    img = render_elements([{"type": "HOOP", "ring_ray_count": 0}], w=w, h=h)
    gap = hoop_gap_angle(el, ctx, (cx, cy))
    r = el["scale_x"]
    facing = frame.to_px(cx - r * math.cos(gap), cy - r * math.sin(gap))  # opposite the cut: towards the light
    cut = frame.to_px(cx + r * math.cos(gap), cy + r * math.sin(gap))
    assert img[int(facing[1]), int(facing[0])].sum() > 0.2
    assert not (0 <= cut[0] < w and 0 <= cut[1] < h) or img[int(cut[1]), int(cut[0])].sum() < 1e-3
    # the arc's light falls on the light's side of the hoop centre
    gx, gy = frame.to_units(*_centroid(img))
    assert (gx - cx) * (lx - cx) + (gy - cy) * (ly - cy) > 0


def test_border_fade_reaches_zero_at_border_distance():
    glow = [{"type": "GLOW", "scale_x": 3.0, "scale_y": 3.0}]
    frame = Frame(W, H)
    half_x = frame.half_extent_units[0]
    inside = render_elements(glow, light=frame.to_px(half_x - 0.1, 0.0), border_distance=0.5)
    inside_off = render_elements(glow, light=frame.to_px(half_x - 0.1, 0.0), detect_borders=0, border_distance=0.5)
    assert np.array_equal(inside, inside_off)
    near = render_elements(glow, light=frame.to_px(half_x + 0.25, 0.0), border_distance=0.5)
    near_off = render_elements(glow, light=frame.to_px(half_x + 0.25, 0.0), detect_borders=0)
    assert 0 < near.max() < near_off.max()
    at = render_elements(glow, light=frame.to_px(half_x + 0.5, 0.0), border_distance=0.5)
    beyond = render_elements(glow, light=frame.to_px(half_x + 0.8, 0.0), border_distance=0.5)
    assert at.max() == 0 and beyond.max() == 0
    assert render_elements(glow, light=frame.to_px(half_x + 0.8, 0.0), detect_borders=0).max() > 0


def _hue(rgb_linear):
    r, g, b = (float(v) for v in linear_to_srgb(np.asarray(rgb_linear, np.float32)))
    return colorsys.rgb_to_hsv(r, g, b)[0] * 360


@pytest.mark.parametrize("lo,hi", [(100, 140), (330, 30), (350, 10)])
def test_hsv_hue_ranges_stay_in_their_interval(lo, hi):
    template = parse_spec({"color": {"hsv": [[lo, hi], [0.6, 1.0], [0.5, 1.0]]},
                           "elements": [{"type": "GLOW", "color": {"hsv": [[lo, hi], 1.0, 1.0]}}]})
    hues = []
    for seed in range(200):
        spec = sample_spec(template, seed)
        hues += [_hue(spec.globals["color"]), _hue(spec.elements[0]["color"])]
    for h in hues:
        inside = lo - 0.5 <= h <= hi + 0.5 if lo <= hi else (h >= lo - 0.5 or h <= hi + 0.5)
        assert inside, f"hue {h:.1f} outside {lo}..{hi}"
    span = (hi - lo) % 360
    assert max(((h - lo) % 360) for h in hues if (h - lo) % 360 <= span + 1) > 0.8 * span  # the range is used


def test_proximity_trigger_at_centre_and_border():
    frame = Frame(W, H)
    base = {"type": "GLOW", "scale_x": 0.5, "scale_y": 0.5}
    trig = {**base, "proximity_trigger": 1, "proximity_intensity": 3.0}
    centre = frame.to_px(0.0, 0.0)
    np.testing.assert_allclose(render_elements([trig], light=centre), render_elements([base], light=centre), rtol=1e-6)
    border = frame.to_px(frame.half_extent_units[0], 0.0)
    np.testing.assert_allclose(render_elements([trig], light=border, detect_borders=0),
                               3.0 * render_elements([base], light=border, detect_borders=0), rtol=1e-5, atol=1e-7)
    half = frame.to_px(frame.half_extent_units[0] / 2, 0.0)
    np.testing.assert_allclose(render_elements([trig], light=half), 2.0 * render_elements([base], light=half),
                               rtol=1e-5, atol=1e-7)


def test_lens_dirt_only_near_the_light():
    w, h = 320, 180
    img = render_elements([{"type": "LENS_DIRT", "mask_size": 0.5, "mask_feather": 1.0}], w=w, h=h)
    frame = Frame(w, h)
    lum = img.sum(axis=2)
    ys, xs = np.mgrid[0:h, 0:w]
    ux, uy = frame.to_units(xs + 0.5, ys + 0.5)
    r = np.hypot(ux - LIGHT_UNITS[0], uy - LIGHT_UNITS[1])
    assert lum[r > 1.65].max() == 0  # (the mask is evaluated 4x coarser, so it may spill one coarse sample)
    assert lum[r < 1.5].max() > 0.05


def test_image_fade_distance_darkens_the_far_side():
    frame = Frame(W, H)
    el = {"type": "IMAGE", "image": ["Poly_circle_smt0.png"], "position": 0.5, "scale_x": 0.6, "scale_y": 0.6}
    plain = render_elements([el]).sum(axis=2)
    faded = render_elements([{**el, "fade_distance": 0.3}]).sum(axis=2)
    cx, cy = 1.0, 0.5  # half-way to the centre
    d = 0.4 / math.hypot(2, 1)
    near = frame.to_px(cx + 2 * d, cy + d)     # towards the light
    far = frame.to_px(cx - 2 * d, cy - d)      # towards the centre, 0.4 units past the sprite centre
    assert faded[int(near[1]), int(near[0])] == pytest.approx(plain[int(near[1]), int(near[0])], rel=1e-5)
    assert faded[int(far[1]), int(far[0])] < 1e-6 < plain[int(far[1]), int(far[0])]


def test_iris_sides_shape_the_polygon():
    from lfw.render.elements.iris import iris_field
    ang = np.linspace(0, 2 * math.pi, 721, dtype=np.float32)
    x, y = np.cos(ang), np.sin(ang)
    hexagon = iris_field(x, y, 6, 0.5, 0.0)
    circle = iris_field(x, y, 6, 5.0, 0.0)
    np.testing.assert_allclose(circle, 1.0, atol=1e-5)
    assert hexagon.max() == pytest.approx(1 / math.cos(math.pi / 6), rel=1e-3)  # edge middles inside the unit circle
    assert hexagon.min() == pytest.approx(1.0, abs=1e-3)                          # vertices on it
    bowed = iris_field(x, y, 6, 0.5, 0.3)
    assert bowed.max() < hexagon.max()
