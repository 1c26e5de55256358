"""The element types that model a real camera's flare: light source, veiling glare, smudge streaks."""
from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from lfw.color.encode import encode_srgb8
from lfw.render import render_flare
from lfw.render.elements._lamp import lamp_rgb
from lfw.spec import parse_spec, sample_spec
from lfw.spec.properties import element_props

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


# ---- helpers for radial and angular profiles ----------------------------------------------------

def radial_median(lum, light, radii):
    d = distance_map(lum.shape[1], lum.shape[0], light)
    return np.array([np.median(lum[(d >= r - 1.5) & (d < r + 1.5)]) for r in radii])


def loglog_slope(radii, values):
    return float(np.polyfit(np.log(radii), np.log(values), 1)[0])


def circle_profile(lum, light, radius, samples=1440):
    """Luminance at ``samples`` directions (radians, y up) on a circle; NaN outside the frame."""
    theta = np.arange(samples) * (2 * math.pi / samples)
    x = light[0] + radius * np.cos(theta) - 0.5
    y = light[1] - radius * np.sin(theta) - 0.5
    h, w = lum.shape
    inside = (x >= 0) & (x <= w - 1) & (y >= 0) & (y <= h - 1)
    out = np.full(samples, np.nan)
    xi, yi = x[inside], y[inside]
    x0, y0 = np.floor(xi).astype(int), np.floor(yi).astype(int)
    x1, y1 = np.minimum(x0 + 1, w - 1), np.minimum(y0 + 1, h - 1)
    fx, fy = xi - x0, yi - y0
    out[inside] = (lum[y0, x0] * (1 - fx) * (1 - fy) + lum[y0, x1] * fx * (1 - fy)
                   + lum[y1, x0] * (1 - fx) * fy + lum[y1, x1] * fx * fy)
    return theta, out



def assert_streak_stands_out(lum, light, angle, radii, tolerance_deg):
    """On each circle around the light the brightest direction is the streak's (mod pi), >= 4x the median."""
    for radius in radii:
        theta, values = circle_profile(lum, light, radius)
        ok = ~np.isnan(values)
        best = theta[ok][np.argmax(values[ok])]
        diff = (best - angle) % math.pi
        assert min(diff, math.pi - diff) < math.radians(tolerance_deg), (radius, best, angle)
        assert np.nanmax(values) >= 4 * np.nanmedian(values), radius

def luminance(img):
    return img @ np.array([0.2126, 0.7152, 0.0722], np.float32)


# ---- VEILING_GLARE ------------------------------------------------------------------------------

@pytest.mark.parametrize("n", [2.0, 2.5, 3.0])
def test_veiling_glare_falls_as_the_configured_power_of_the_distance(n):
    img = render([{"type": "VEILING_GLARE", "light_falloff": n, "scale_x": 0.1, "scale_y": 0.1,
                   "chromatic_spread": 0.0}], light=(256.0, 192.0))
    radii = np.geomspace(48, 180, 8)
    slope = loglog_slope(radii, radial_median(luminance(img), (256.0, 192.0), radii))
    assert slope == pytest.approx(-n, abs=0.12)


def test_veiling_glare_reaches_the_far_corner_and_has_no_edge():
    light = (40.0, 40.0)
    img = render([{"type": "VEILING_GLARE", "intensity": 20.0}], light=light)
    srgb = encode_srgb8(img)
    assert img[-1, -1].min() > 0 and srgb[-1, -1].max() >= 1
    lum = luminance(img)
    for ray in (lum[40, 40:], lum[40:, 40], np.diagonal(lum[40:, 40:])):
        assert np.all(np.diff(ray) <= 1e-7), "the tail must fall monotonically"
        step = ray[41:] / ray[40:-1]  # from 40 px out: (r / (r + 1))^2.5 >= 0.94 for a smooth power law
        assert step.min() >= 0.9, "no edge: neighbouring pixels never drop by more than the power law allows"


def test_veiling_glare_chromatic_spread_widens_the_red_tail():
    img = render([{"type": "VEILING_GLARE", "chromatic_spread": 0.2}], light=(256.0, 192.0))
    near, far = img[192, 256 + 30], img[192, 256 + 240]
    assert far[0] / far[2] > near[0] / near[2] > 1.0
    flat = render([{"type": "VEILING_GLARE", "chromatic_spread": 0.0}], light=(256.0, 192.0))
    np.testing.assert_allclose(flat[192, 256 + 240, 0], flat[192, 256 + 240, 2], rtol=1e-4)



def _ring(lum, light, r, samples=720):
    theta = np.arange(samples) * (2 * math.pi / samples)
    x = np.round(light[0] + r * np.cos(theta) - 0.5).astype(int)
    y = np.round(light[1] - r * np.sin(theta) - 0.5).astype(int)
    return lum[y, x]


def test_veiling_glare_irregularity_makes_uneven_lobes_and_keeps_the_level():
    light = (256.0, 192.0)
    base = {"type": "VEILING_GLARE", "chromatic_spread": 0.0}
    smooth = luminance(render([base], light=light))
    lobed = [luminance(render([{**base, "glare_irregularity": 0.2, "glare_seed": k}], light=light)) for k in (1, 2)]
    for r in (40, 120):
        ring, rings = _ring(smooth, light, r), [_ring(img, light, r) for img in lobed]
        assert ring.std() / ring.mean() < 0.03
        assert all(0.1 < v.std() / v.mean() < 0.4 for v in rings), [v.std() / v.mean() for v in rings]
        assert np.median(rings[0]) == pytest.approx(np.median(ring), rel=0.1)
        assert np.corrcoef(rings[0], rings[1])[0, 1] < 0.9, "another seed, other lobes"


# ---- SCATTER_STREAK -----------------------------------------------------------------------------

@pytest.mark.parametrize("angle", [0.0, 0.45, 1.3, 2.5])
def test_scatter_streak_lies_at_the_configured_angle_and_stands_out(angle):
    light = (256.0, 192.0)
    img = render([{"type": "SCATTER_STREAK", "rotation": angle},
                  {"type": "VEILING_GLARE", "intensity": 0.5}], light=light)
    assert_streak_stands_out(luminance(img), light, angle, (120, 170), tolerance_deg=1.0)


def test_scatter_streak_at_real_size_stands_out_300_and_450_px_from_the_light():
    light, angle = (300.0, 250.0), -0.35  # 1024 x 768: the streak runs down to the right, inside the frame
    img = render([{"type": "SCATTER_STREAK", "rotation": angle, "streak_haze": 0.1},
                  {"type": "VEILING_GLARE", "intensity": 1.0, "scale_x": 0.3, "scale_y": 0.3}],
                 w=1024, h=768, light=light)
    assert_streak_stands_out(luminance(img), light, angle, (300, 450), tolerance_deg=0.5)


def test_scatter_streak_fades_slowly_as_a_power_and_is_wider_near_the_light():
    light = (256.0, 192.0)
    p = 1.2
    img = render([{"type": "SCATTER_STREAK", "rotation": 0.0, "light_falloff": p, "scale_x": 4.0,
                   "scale_y": 0.06, "streak_widening": 1.0}], light=light)
    lum = luminance(img)
    row = lum[192]
    dist = np.arange(40, 130)
    slope = loglog_slope(dist, row[256 + dist])
    assert slope == pytest.approx(-p, abs=0.25)
    assert row[256 + 150] > 0.05 * row[256 + 10], "a streak fades slowly"

    def half_width(col):
        column = lum[:, col]
        return float((column >= column.max() / 2).sum())

    assert half_width(256 + 8) >= 1.4 * half_width(256 + 150)


def test_scatter_streak_spectral_spread_puts_red_and_blue_on_either_side():
    light = (256.0, 192.0)
    img = render([{"type": "SCATTER_STREAK", "rotation": 0.0, "scale_y": 0.08, "spectral_spread": 0.6}], light=light)
    column = img[:, 256 + 100]
    rows = np.arange(img.shape[0]) + 0.5
    red = (column[:, 0] * rows).sum() / column[:, 0].sum()
    blue = (column[:, 2] * rows).sum() / column[:, 2].sum()
    assert red < 192.0 < blue and blue - red > 3.0


def test_scatter_streak_balance_brightens_the_half_towards_rotation():
    light = (256.0, 192.0)
    img = render([{"type": "SCATTER_STREAK", "rotation": 0.0, "streak_balance": 0.5}], light=light)
    row = luminance(img)[192]
    right, left = row[256 + 100], row[256 - 101]  # pixel centres 100.5 px either side
    assert right / left == pytest.approx(3.0, rel=0.05)


def test_scatter_streak_count_and_spread():
    from lfw.render.elements.scatter_streak import streak_angles
    el = {"streak_count": 3, "streak_angle_spread": 0.4, "streak_seed": 5}
    angles = streak_angles(el, 0.7)
    assert angles[0] == pytest.approx(0.7) and len(set(np.round(angles, 6))) == 3
    assert np.all(np.abs(angles - 0.7) <= 0.4 + 1e-9)


def test_scatter_streak_haze_is_a_soft_wider_glow_around_the_line():
    light = (256.0, 192.0)
    base = {"type": "SCATTER_STREAK", "rotation": 0.0, "scale_y": 0.04}
    plain = luminance(render([base], light=light))[:, 256 + 100]
    hazy = luminance(render([{**base, "streak_haze": 0.2}], light=light))[:, 256 + 100]
    assert hazy[192] == pytest.approx(plain[192] * 1.2, rel=0.05)
    off = 192 + 15  # 7 streak widths away: nothing without haze, a soft glow with it
    assert plain[off] < 1e-4 * plain[192] and hazy[off] > 0.05 * hazy[192]


def fwhm_across(lum, col):
    """Full width at half maximum (px) of a column's profile across a horizontal streak."""
    column = lum[:, col]
    return float((column >= column.max() / 2).sum())


def test_scatter_streak_wedge_widens_it_away_from_the_light():
    light = (100.0, 192.0)
    base = {"type": "SCATTER_STREAK", "rotation": 0.0, "scale_y": 0.06, "streak_widening": 0.0}
    wedge = luminance(render([{**base, "streak_wedge": 0.05}], light=light))
    plain = luminance(render([base], light=light))
    near, far = fwhm_across(wedge, 100 + 40), fwhm_across(wedge, 100 + 160)
    assert far >= 1.3 * near and far >= 2.0 * fwhm_across(plain, 100 + 160)
    assert fwhm_across(plain, 100 + 160) <= fwhm_across(plain, 100 + 40) + 1
    assert wedge[192, 100 + 160] == pytest.approx(plain[192, 100 + 160], rel=0.05), "the peak keeps the fade"


def test_scatter_streak_irregularity_varies_it_along_its_length_by_seed():
    light = (100.0, 192.0)
    base = {"type": "SCATTER_STREAK", "rotation": 0.0, "scale_y": 0.04}
    plain = luminance(render([base], light=light))[192, 120:400]
    rough = [luminance(render([{**base, "streak_irregularity": 0.5, "streak_seed": k}], light=light))[192, 120:400]
             for k in (1, 2)]
    ratio = rough[0] / plain
    assert ratio.std() > 0.05 and ratio.max() <= 1.6 and ratio.min() >= 0.4
    assert not np.allclose(rough[0], rough[1], rtol=0.02), "another seed, another pattern"



def test_scatter_streak_striation_is_fine_rays_that_fan_out_from_the_light():
    """Across the streak: several fine lines instead of one smooth bump, at the same place
    in half widths at 80 and 240 px from the light (the lines fan out with the wedge)."""
    light = (40.0, 192.0)
    base = {"type": "SCATTER_STREAK", "rotation": 0.0, "scale_y": 0.01, "streak_widening": 0.0,
            "streak_wedge": 0.12, "streak_seed": 3}
    lined = luminance(render([{**base, "streak_striation": 0.8}], light=light))
    smooth = luminance(render([base], light=light))

    def peaks(column):
        c = column[150:235]
        return int(((c[1:-1] > c[:-2]) & (c[1:-1] >= c[2:]) & (c[1:-1] > 0.05 * c.max())).sum())

    assert peaks(smooth[:, 40 + 240]) == 1
    assert peaks(lined[:, 40 + 240]) >= 3
    # the pattern in half widths is the same near and far: resample both onto z = v / width
    z = np.linspace(-1.5, 1.5, 61)
    rows = np.arange(H) + 0.5 - light[1]
    shapes = []
    for a in (80, 240):
        half = 0.01 * W / 10 + 0.12 * a  # the half width there, px
        ratio = lined[:, int(light[0]) + a] / np.maximum(smooth[:, int(light[0]) + a], 1e-9)
        shapes.append(np.interp(z * half, rows, ratio))
    assert np.corrcoef(shapes[0], shapes[1])[0, 1] > 0.9


def _ghost_centroid(img):
    lum = luminance(img)
    ys, xs = np.mgrid[0:img.shape[0], 0:img.shape[1]]
    return float((lum * (xs + 0.5)).sum() / lum.sum()), float((lum * (ys + 0.5)).sum() / lum.sum())


def test_ghosts_center_puts_the_mirrored_ghost_through_the_optical_centre():
    light = (200.0, 150.0)  # W x H = 512 x 384: frame centre (256, 192), 51.2 px per unit
    ghost = {"type": "GHOSTS", "ghosts_count": 1, "position": 2.0, "scale_x": 0.1, "scale_y": 0.1, "intensity": 1.0}
    x, y = _ghost_centroid(render([ghost], light=light))
    assert (x, y) == (pytest.approx(312.0, abs=0.5), pytest.approx(234.0, abs=0.5))
    x, y = _ghost_centroid(render([{**ghost, "ghosts_center_x": 0.5, "ghosts_center_y": -0.25}], light=light))
    # the light mirrored through the optical centre (256 + 25.6, 192 + 12.8) px
    assert (x, y) == (pytest.approx(2 * 281.6 - 200.0, abs=0.5), pytest.approx(2 * 204.8 - 150.0, abs=0.5))


@pytest.mark.parametrize("coating", [1, 2])
def test_ghost_coating_colour_is_the_lamps_through_the_coating(coating):
    """A white lamp's ghost takes the coating's residual colour; a sodium lamp's stays orange
    (a narrow-band lamp can only make ghosts of its own colour), a warm lamp's lies between."""
    from lfw.render.elements.ghosts import coating_color
    sodium, warm = (1.0, 0.22, 0.02), (1.0, 0.6, 0.35)
    for seed in range(12):
        ghost = {"type": "GHOSTS", "ghosts_count": 1, "position": 2.0, "scale_x": 0.2, "scale_y": 0.2,
                 "ghosts_coating": coating, "ghosts_random_col_seed": seed, "use_global_color": 1.0}
        white = render([ghost]).reshape(-1, 3).sum(axis=0)
        orange = render([ghost], color=list(sodium)).reshape(-1, 3).sum(axis=0)
        between = render([ghost], color=list(warm)).reshape(-1, 3).sum(axis=0)
        assert np.all(np.isfinite(orange)) and orange[0] > orange[1] > orange[2], f"seed {seed}: not orange"
        tint = coating_color(coating, seed)
        assert white / white.max() == pytest.approx(tint / tint.max(), abs=2e-3)
        assert orange / orange.max() == pytest.approx(np.array(sodium), abs=0.08), f"seed {seed}: sodium's hue"
        assert between[0] >= between[2], f"seed {seed}: bluer than red on a warm lamp"


# ---- any valid values: finite, non-negative light -------------------------------------------------


REAL_TYPES = ("LIGHT_SOURCE", "VEILING_GLARE", "SCATTER_STREAK")
_SOFT_CAP = {"intensity": 200.0, "scale_x": 12.0, "scale_y": 2.0, "streak_seed": 10_000}


@st.composite
def real_element(draw):
    etype = draw(st.sampled_from(REAL_TYPES))
    el = {"type": etype}
    common = ("intensity", "scale_x", "scale_y", "light_falloff", "rotation", "position")
    for name, prop in element_props(etype).items():
        if name not in common and name in element_props("GLOW"):
            continue  # the other common properties work as for every element
        if prop.kind == "float":
            lo = prop.lo if prop.lo is not None else -10.0
            hi = min(prop.hi if prop.hi is not None else 10.0, _SOFT_CAP.get(name, 1e9))
            el[name] = draw(st.floats(lo, hi, allow_nan=False))
        elif prop.kind in ("int", "enum"):
            lo = int(prop.lo or 0)
            hi = int(min(prop.hi if prop.hi is not None else 100, _SOFT_CAP.get(name, 1e9)))
            el[name] = draw(st.integers(lo, hi))
    return el


@settings(max_examples=40, deadline=None, database=None)
@given(el=real_element(), x=st.floats(-60, 160), y=st.floats(-60, 120))
def test_real_elements_render_finite_nonnegative_light_for_any_valid_values(el, x, y):
    spec = sample_spec(parse_spec({"elements": [el]}, strict=True), 0)
    img = render_flare(spec, 96, 64, (x, y))
    assert img.shape == (64, 96, 3) and img.dtype == np.float32
    assert np.all(np.isfinite(img)) and img.min() >= 0
