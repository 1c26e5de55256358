"""Ghosts that look optical, DIFFRACTION over the light's size, physical presets without artefacts."""
from __future__ import annotations

import colorsys
import dataclasses

import numpy as np
import pytest

from lfw.color.srgb import linear_to_srgb
from lfw.presets import preset_path
from lfw.render import render_flare
from lfw.render.context import FlareContext
from lfw.render.elements.ghosts import ghost_layout
from lfw.render.elements.lens_ghosts import ghost_softness, lens_layout
from lfw.render.frame import Frame
from lfw.spec import load_spec, parse_spec, sample_spec

LUM = np.array([0.2126, 0.7152, 0.0722], np.float32)


def render(elements, w=256, h=144, light=(200, 40), seed=0, **globals_):
    return render_flare(sample_spec(parse_spec({"elements": elements, **globals_}), seed), w, h, light)


def hue_spread(colours) -> float:
    """Largest circular gap-free span (degrees) that holds all hues: 360 minus the biggest gap."""
    hues = sorted(colorsys.rgb_to_hsv(*np.asarray(c, float) / max(float(np.max(c)), 1e-30))[0] * 360
                  for c in colours)
    gaps = [b - a for a, b in zip(hues, hues[1:])] + [hues[0] + 360 - hues[-1]]
    return 360 - max(gaps)


def edge_width(profile: np.ndarray) -> int:
    """Samples between 10 % and 90 % of the plateau on a profile that falls from the centre outwards."""
    p = profile / profile[:3].mean()
    return int(np.argmax(p < 0.1) - np.argmax(p < 0.9))


GHOST = {"type": "GHOSTS", "ghosts_count": 1, "position": 1.0, "scale_x": 1.0, "scale_y": 1.0, "intensity": 1.0,
         "image": "Poly_circle_smt0.png", "use_global_color": 0.0, "ghosts_color_a": [1, 1, 1], "ghosts_color_b": [1, 1, 1]}


def centre_row(img):
    lum = img @ LUM
    return lum[72, 128:]  # from the frame centre (the ghost's centre) outwards


# ---------------------------------------------------------------- GHOSTS

def test_ghost_edge_softness_widens_the_edge_and_keeps_its_size():
    widths = [edge_width(centre_row(render([{**GHOST, "ghosts_softness": s}]))) for s in (0.0, 0.2, 0.5)]
    assert widths[0] <= 2 and widths[0] < widths[1] < widths[2]
    radius_px = 25.6  # 1 unit at 256 px
    assert widths[2] == pytest.approx(0.5 * radius_px * 0.8, rel=0.35)  # smoothstep 10-90 % is 0.8 x its width
    rows = [centre_row(render([{**GHOST, "ghosts_softness": s}])) for s in (0.0, 0.5)]
    half = [int(np.argmax(row < 0.5 * row[:3].mean())) for row in rows]
    assert abs(half[1] - half[0]) <= 2  # the half-level outline stays at the radius


def test_ghost_rim_brightens_a_band_inside_the_edge():
    def edge_over_centre(rim):
        row = centre_row(render([{**GHOST, "ghosts_rim": rim, "ghosts_softness": 0.1}]))
        return row[18:24].max() / row[:4].mean()
    assert edge_over_centre(1.0) > 1.5 * edge_over_centre(0.0)


def colour_jump(img) -> float:
    """Steepest change of the red share R / (R + G + B) per pixel inside a ghost (a hard fringe: ~0.4)."""
    lit = img.max(axis=2) > 0.05 * img.max()
    share = img[..., 0] / np.maximum(img.sum(axis=2), 1e-12)
    gy, gx = np.gradient(share)
    inner = lit & np.roll(lit, 1, 0) & np.roll(lit, -1, 0) & np.roll(lit, 1, 1) & np.roll(lit, -1, 1)
    return float(np.hypot(gx, gy)[inner].max())


def test_ghost_chromatic_offset_moves_red_out_and_blue_in_along_the_axis_and_blends():
    light = (220, 30)
    ghost = {**GHOST, "position": 0.4, "scale_x": 0.4, "scale_y": 0.4}
    img = render([{**ghost, "ghosts_chroma": 0.1, "ghosts_softness": 0.3}], light=light)
    yy, xx = np.mgrid[:144, :256]
    centre = np.array([128.0, 72.0])
    cents = [np.array([(img[..., c] * xx).sum(), (img[..., c] * yy).sum()]) / img[..., c].sum() for c in range(3)]
    axis = np.array(light) - centre
    axis /= np.linalg.norm(axis)
    for c in cents:  # every colour's image on the line through the light and the centre
        d = c - centre
        assert abs(d[0] * axis[1] - d[1] * axis[0]) < 1.0
    along = [float((c - centre) @ axis) for c in cents]
    assert along[0] > along[1] > along[2]  # red outwards, blue towards the centre
    assert along[0] - along[2] > 1.5
    # the colours blend: three hard-edged copies at the same offsets step from one colour to the next
    lx, ly = Frame(256, 144).to_units(*light)
    off = np.array([lx, ly]) * 0.6 * 0.1 * 0.6
    hard = sum(render([{**ghost, "location_x": float(k * off[0]), "location_y": float(k * off[1]),
                        "ghosts_color_a": col, "ghosts_color_b": col}], light=light)
               for k, col in ((1, [1, 0, 0]), (0, [0, 1, 0]), (-1, [0, 0, 1])))
    assert colour_jump(hard) > 0.35
    assert colour_jump(img) < 0.25


def test_ghost_coatings_colour_each_ghost():
    frame = Frame(256, 144)
    ctx = FlareContext(frame, (200, 40), (1.0, 1.0, 1.0), 1.0, 1.0)

    def tints(coating, seed):
        el = sample_spec(parse_spec([{**GHOST, "ghosts_count": 8, "ghosts_coating": coating,
                                      "ghosts_random_col_seed": seed}]), 0).elements[0]
        return [g["tint"] for g in ghost_layout(el, ctx)]
    multi = tints(2, 3)
    assert hue_spread(multi) > 60  # green, blue, violet ... residuals differ between ghosts
    for colour in tints(1, 3):  # single MgF2: violet, magenta or blue, never green
        h = colorsys.rgb_to_hsv(*colour)[0] * 360
        assert 200 <= h <= 350 or h <= 10, h
    assert not np.allclose(tints(2, 3), tints(2, 4))  # drawn from the element's seed


@pytest.mark.parametrize("name", ["Poly_hexagon_smt0.png", "Poly_circle_smt1.png", "Poly_pentagon_smt2.png"])
def test_ghost_texture_without_options_is_the_addon_texture(name):
    from lfw.textures import load_texture
    from lfw.textures.library import ghost_texture
    tex, extent = ghost_texture(name, 0.0, 0.0)
    assert extent == 1.0
    np.testing.assert_allclose(tex, load_texture(name), atol=1e-6)
    soft, extent = ghost_texture(name, 0.6, 0.0)
    assert extent > 1.0 and soft.sum() * extent ** 2 == pytest.approx(tex.sum(), rel=0.06)  # same light, wider edge


def test_soft_user_texture_is_blurred(tmp_path):
    import cv2
    tex = np.zeros((64, 64), np.uint8)
    cv2.circle(tex, (32, 32), 30, 255, -1)
    path = tmp_path / "disc.png"
    cv2.imwrite(str(path), tex)
    widths = [edge_width(centre_row(render([{**GHOST, "image": str(path), "ghosts_softness": s}]))) for s in (0, 0.5)]
    assert widths[1] > widths[0] + 3


# ---------------------------------------------------------------- LENS_GHOSTS

def test_lens_ghosts_take_the_global_colour():
    """Issue 12: a red global colour left LENS_GHOSTS white."""
    el = {"type": "LENS_GHOSTS", "lens": "heliar", "f_number": 8.0}
    white = render([el], 200, 200, (150, 60))
    red = render([el], 200, 200, (150, 60), color=[1.0, 0.0, 0.0])
    assert white[..., 1].sum() > 0 and red[..., 0].sum() > 0
    assert red[..., 1].sum() == 0 and red[..., 2].sum() == 0
    np.testing.assert_allclose(red[..., 0], white[..., 0], rtol=1e-5, atol=1e-7)


def lens_el(**kw):
    return sample_spec(parse_spec([{"type": "LENS_GHOSTS", "lens": "double-gauss", "f_number": 4.0, **kw}]),
                       0).elements[0]


def brightest_colours(el, n=10):
    frame = Frame(640, 360)
    layout, _, radii = lens_layout(el, frame, (500, 100))
    density = layout.energies / np.maximum(radii, 0.5) ** 2
    order = np.argsort(-density[:, 1])[:n]
    return layout.energies[order]


def test_lens_ghost_colours_vary_between_surface_pairs_with_per_surface_coatings():
    same = brightest_colours(lens_el())
    assert hue_spread(same) < 20  # one quarter-wave design everywhere: every ghost the same lilac
    varied = brightest_colours(lens_el(coating_spread_nm=60.0, coating_seed=2))
    assert hue_spread(varied) > 60
    multi = brightest_colours(lens_el(coating_layers=1, coating_spread_nm=60.0, coating_seed=2))
    assert hue_spread(multi) > 30
    # multi-layer coatings reflect far less than a single layer
    assert lens_layout(lens_el(coating_layers=1), Frame(640, 360), (500, 100))[0].energies.sum() < \
        0.3 * lens_layout(lens_el(), Frame(640, 360), (500, 100))[0].energies.sum()


def test_lens_ghost_edge_softness_grows_with_defocus():
    el = lens_el(edge_softness=0.4)
    radii = [0.05, 0.2, 0.5, 1.0, 2.0]
    widths = [ghost_softness(el, r) * r for r in radii]  # edge width in units
    fractions = [ghost_softness(el, r) for r in radii]
    assert all(b > a for a, b in zip(widths, widths[1:]))
    assert all(b >= a for a, b in zip(fractions, fractions[1:])) and fractions[0] < 0.1
    # and on the pixels: a soft ghost layer has gentler edges for the same light
    sharp = render([{"type": "LENS_GHOSTS", "lens": "heliar", "f_number": 8.0}], 320, 320, (260, 60))
    soft = render([{"type": "LENS_GHOSTS", "lens": "heliar", "f_number": 8.0, "edge_softness": 0.6}], 320, 320, (260, 60))

    def steepness(img):
        lum = img @ LUM
        gy, gx = np.gradient(lum)
        return np.percentile(np.hypot(gx, gy), 99.9) / lum.max()
    assert steepness(soft) < 0.7 * steepness(sharp)
    assert soft.sum() == pytest.approx(sharp.sum(), rel=0.1)  # softness moves light, it does not add any


def test_lens_ghost_max_radius_fades_big_ghosts():
    base = {"type": "LENS_GHOSTS", "lens": "leica-35", "f_number": 2.0}
    full = render([base], 320, 180, (250, 40))
    capped = render([{**base, "ghost_max_radius": 1.0}], 320, 180, (250, 40))
    assert capped.sum() < full.sum()
    assert (capped.max(axis=2) > 1e-3).mean() < (full.max(axis=2) > 1e-3).mean()


# ---------------------------------------------------------------- DIFFRACTION over the source's size

def radial_profile(img, centre, r_max):
    lum = img @ LUM
    yy, xx = np.mgrid[:lum.shape[0], :lum.shape[1]]
    r = np.hypot(xx + 0.5 - centre[0], yy + 0.5 - centre[1])
    return np.array([lum[(r >= a) & (r < a + 1)].mean() for a in range(r_max)])


def ring_contrast(profile, start=2):
    """How far the profile climbs back above its running minimum (0 for a monotone fall)."""
    p = profile[start:]
    return float(np.max(p / np.maximum(np.minimum.accumulate(p), 1e-12) - 1))


def test_source_size_washes_out_airy_rings_and_keeps_the_energy():
    el = {"type": "DIFFRACTION", "aperture_blades": 0, "f_number": 16.0, "scale_x": 2.0, "scale_y": 2.0,
          "light_spectrum": 3}  # sodium: nearly one wavelength, the rings show
    point = render([el], 256, 256, (128, 128))
    lamp = render([{**el, "source_size": 0.15}], 256, 256, (128, 128))
    assert ring_contrast(radial_profile(point, (128, 128), 100)) > 0.1
    assert ring_contrast(radial_profile(lamp, (128, 128), 100)) < 0.02
    assert lamp.sum() == pytest.approx(point.sum(), rel=0.06)  # (the point's sharp peak resamples a little off)
    assert lamp.max() < point.max()  # the same light over a disc: a lower peak


def test_source_size_washes_out_dust_speckle():
    el = {"type": "DIFFRACTION", "aperture_blades": 0, "f_number": 6.0, "scale_x": 3.0, "scale_y": 3.0,
          "light_spectrum": 3, "dust_count": 60, "dust_size": 0.05, "scratch_count": 3}

    def speckle(img):
        lum = img @ LUM
        yy, xx = np.mgrid[:256, :256]
        r = np.hypot(xx + 0.5 - 128, yy + 0.5 - 128)
        return np.median([lum[(r >= a) & (r < a + 2)].std() / lum[(r >= a) & (r < a + 2)].mean()
                          for a in range(12, 50, 3)])
    point = speckle(render([el], 256, 256, (128, 128)))
    lamp = speckle(render([{**el, "source_size": 0.3}], 256, 256, (128, 128)))
    assert lamp < 0.6 * point


# ---------------------------------------------------------------- physical presets

def preset(name):
    return load_spec(preset_path(name))


@pytest.mark.parametrize("name", ["physical_sun", "physical_night_lamp"])
def test_physical_presets_have_no_veil_over_the_frame(name):
    """The ghosts' layer lights little of the frame (it lit 70-100 % above sRGB 16 before)."""
    fractions = []
    for seed in range(8):
        spec = sample_spec(preset(name), seed)
        ghosts = dataclasses.replace(spec, elements=[e for e in spec.elements if e["type"] == "LENS_GHOSTS"])
        img = render_flare(ghosts, 320, 180, (110, 60))
        fractions.append(float((linear_to_srgb(np.clip(img, 0, 1)).max(axis=2) * 255 > 16).mean()))
    assert np.median(fractions) < 0.2 and max(fractions) < 0.4, fractions


@pytest.mark.parametrize("name", ["physical_sun", "physical_night_lamp"])
def test_physical_presets_draw_soft_varied_ghosts_from_an_extended_light(name):
    seen = [sample_spec(preset(name), seed).elements for seed in range(6)]
    for els in seen:
        by_type = {e["type"]: e for e in els}
        assert by_type["DIFFRACTION"]["source_size"] > 0
        assert by_type["LENS_GHOSTS"]["edge_softness"] > 0
    assert len({by_type["LENS_GHOSTS"]["coating_seed"] for by_type in
                ({e["type"]: e for e in els} for els in seen)}) > 1


@pytest.mark.parametrize("name", ["default", "golden_hour", "anamorphic_blue", "hoop_and_ring"])
def test_hoop_arcs_differ_between_seeds(name):
    def hoop(seed):
        el = next(e for e in sample_spec(preset(name), seed).elements if e["type"] == "HOOP")
        return el["position"], el["circular_completion"], el["ring_ray_length"]
    assert len({hoop(s) for s in range(6)}) == 6


def test_smartphone_ghost_sits_at_the_point_mirrored_through_the_centre():
    """GHOSTS ``position`` 2 is the point symmetry of a phone lens, soft and chromatic options included."""
    light = (200, 40)
    img = render([{**GHOST, "position": 2.0, "scale_x": 0.3, "scale_y": 0.3, "ghosts_softness": 0.4,
                   "ghosts_rim": 0.5, "ghosts_chroma": 0.05, "ghosts_coating": 1}], light=light)
    lum = img @ LUM
    yy, xx = np.mgrid[:144, :256]
    cx, cy = (lum * xx).sum() / lum.sum() + 0.5, (lum * yy).sum() / lum.sum() + 0.5
    assert (cx, cy) == pytest.approx((256 - light[0], 144 - light[1]), abs=0.75)


@pytest.mark.parametrize("kw", [{}, {"edge_softness": 0.5, "coating_layers": 1, "coating_spread_nm": 50.0}])
@pytest.mark.parametrize("light", [(250.0, 70.0), (80.0, 240.0)])  # on the diagonals: the frame clips symmetrically
def test_rendered_lens_ghosts_are_centred_on_the_light_centre_line(kw, light):
    light = np.array(light)
    img = render([{"type": "LENS_GHOSTS", "lens": "heliar", "f_number": 8.0, "aperture_blades": 0, **kw}],
                 320, 320, tuple(light))
    yy, xx = np.mgrid[:320, :320]
    centre = np.array([160.0, 160.0])
    axis = (light - centre) / np.linalg.norm(light - centre)
    across = (xx + 0.5 - centre[0]) * axis[1] - (yy + 0.5 - centre[1]) * axis[0]  # distance from the line
    for c in range(3):  # each colour's ghosts: centroid on the line through the light and the centre
        assert abs((img[..., c] * across).sum() / img[..., c].sum()) < 1.0
