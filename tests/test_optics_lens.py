"""Physics of lens prescriptions, paraxial matrices and ghost layout."""

import json
import math

import numpy as np
import pytest

from lfw.optics import (
    back_focal_distance,
    builtin_lenses,
    effective_focal_length,
    ghost_intensities,
    ghost_matrices,
    ghost_pairs,
    layout_ghosts,
    load_lens,
    load_lens_file,
    parse_lens,
    pixel_to_field_angle,
    reflecting_surfaces,
    refractive_index,
    sensor_mm_to_pixel,
    system_matrix,
    thin_film_reflectance,
)
from lfw.optics.lens import indices

LENSES = ["double-gauss", "leica-35", "heliar"]


@pytest.fixture(scope="module", params=LENSES)
def lens(request):
    return load_lens(request.param)


# ----------------------------------------------------------- prescriptions


def test_builtin_lenses_and_aliases():
    names = builtin_lenses()
    assert {"kodak-100mm-f3.8", "leica-35mm-f1.4", "heliar-105mm-f3.5"} <= set(names)
    assert load_lens("double-gauss") == load_lens("kodak-100mm-f3.8")
    assert len(load_lens("kodak-100mm-f3.8").surfaces) == 13
    assert load_lens(str(names["leica-35mm-f1.4"])).name == load_lens("leica-35").name


@pytest.mark.parametrize("name,efl", [("kodak-100mm-f3.8", 100.1), ("leica-35mm-f1.4", 35.4),
                                      ("heliar-105mm-f3.5", 100.6)])
def test_effective_focal_lengths_of_real_lenses(name, efl):
    assert effective_focal_length(load_lens(name)) == pytest.approx(efl, rel=0.005)


def test_system_matrix_conserves_etendue_and_focuses(lens):
    for wl in (450.0, 587.6, 650.0):
        assert np.linalg.det(system_matrix(lens, wl)) == pytest.approx(1.0, abs=1e-9)
    # a ray parallel to the axis crosses it at the back focal distance
    m = system_matrix(lens)
    y, u = m @ np.array([1.0, 0.0])
    assert y + back_focal_distance(lens) * u == pytest.approx(0.0, abs=1e-9)


def test_dispersion_from_abbe_number():
    n_d, abbe = 1.517, 64.2
    n_f, n_dd, n_c = refractive_index(n_d, abbe, [486.1, 587.6, 656.3])
    assert n_dd == pytest.approx(n_d)
    assert n_f - n_c == pytest.approx((n_d - 1.0) / abbe, rel=1e-9)
    assert n_f > n_dd > n_c  # normal dispersion: blue bends more
    assert refractive_index(1.0, 0.0, 400.0) == 1.0


def test_chromatic_focal_shift_of_a_singlet():
    data = {"name": "singlet", "stop_surface": 0, "focal_length_mm": 100, "f_number": 8,
            "surfaces": [{"radius": 51.7, "thickness": 4, "n_d": 1.517, "abbe": 64.2,
                          "semi_aperture": 10},
                         {"radius": -51.7, "thickness": 95, "n_d": 1.0, "abbe": 0,
                          "semi_aperture": 10}]}
    singlet = parse_lens(data, "singlet.json")
    f_blue = effective_focal_length(singlet, 486.1)
    f_red = effective_focal_length(singlet, 656.3)
    assert f_blue < f_red
    # thin-lens estimate: relative focal spread = 1 / Abbe number
    assert (f_red - f_blue) / effective_focal_length(singlet) == pytest.approx(1 / 64.2, rel=0.03)


# ---------------------------------------------------------------- errors


def _write(tmp_path, data, name="bad-lens.json"):
    path = tmp_path / name
    path.write_text(json.dumps(data) if not isinstance(data, str) else data)
    return path


def _good():
    with builtin_lenses()["heliar-105mm-f3.5"].open() as fh:
        return json.load(fh)


def test_missing_surface_field_names_file_surface_and_field(tmp_path):
    data = _good()
    del data["surfaces"][3]["n_d"]
    with pytest.raises(ValueError) as err:
        load_lens_file(_write(tmp_path, data))
    msg = str(err.value)
    assert "bad-lens.json" in msg and "surface 3" in msg and "n_d" in msg


@pytest.mark.parametrize("field,value", [("radius", "flat"), ("thickness", -1.0),
                                         ("semi_aperture", 0), ("abbe", None)])
def test_bad_surface_values_are_rejected(tmp_path, field, value):
    data = _good()
    data["surfaces"][2][field] = value
    with pytest.raises(ValueError, match=rf"bad-lens\.json.*surface 2.*'{field}'"):
        load_lens(str(_write(tmp_path, data)))


def test_bad_top_level_fields_and_json_are_rejected(tmp_path):
    data = _good()
    data["stop_surface"] = 42
    with pytest.raises(ValueError, match=r"bad-lens\.json.*stop_surface"):
        load_lens_file(_write(tmp_path, data))
    data = _good()
    del data["f_number"]
    with pytest.raises(ValueError, match=r"bad-lens\.json.*f_number"):
        load_lens_file(_write(tmp_path, data))
    with pytest.raises(ValueError, match=r"broken\.json.*JSON"):
        load_lens_file(_write(tmp_path, "{not json", "broken.json"))
    with pytest.raises(ValueError, match="no such lens"):
        load_lens("no-such-lens")


# ---------------------------------------------------------------- ghosts


def _exact_ghost_height(lens, pair, y0, u0, wl):
    """Exact meridional ray trace of a ghost path to the paraxial sensor."""
    s = lens.surfaces
    z_vertex = np.concatenate([[0.0], np.cumsum([t.thickness for t in s[:-1]])])
    n = indices(lens, wl)
    pos = np.array([0.0, y0])
    d = np.array([1.0, u0]) / math.hypot(1.0, u0)

    def hit(k):
        nonlocal pos
        radius = s[k].radius
        if radius == 0:
            pos = pos + (z_vertex[k] - pos[0]) / d[0] * d
            return np.array([1.0, 0.0])
        c = np.array([z_vertex[k] + radius, 0.0])
        oc = pos - c
        b, q = oc @ d, oc @ oc - radius * radius
        roots = (-b - math.sqrt(b * b - q), -b + math.sqrt(b * b - q))
        pos = min((pos + t * d for t in roots), key=lambda p: abs(p[0] - z_vertex[k]))
        return (pos - c) / abs(radius)

    def refract(normal, n1, n2):
        nonlocal d
        normal = normal if normal @ d < 0 else -normal
        cos_i, eta = -normal @ d, n1 / n2
        d = eta * d + (eta * cos_i - math.sqrt(1 - eta * eta * (1 - cos_i * cos_i))) * normal

    def reflect(normal):
        nonlocal d
        d = d - 2 * (d @ normal) * normal

    i, j = pair
    for k in range(j + 1):
        normal = hit(k)
        refract(normal, n[k], n[k + 1]) if k < j else reflect(normal)
    for k in range(j - 1, i - 1, -1):
        normal = hit(k)
        refract(normal, n[k + 1], n[k]) if k > i else reflect(normal)
    for k in range(i + 1, len(s)):
        refract(hit(k), n[k], n[k + 1])
    z_sensor = z_vertex[-1] + back_focal_distance(lens)
    return (pos + (z_sensor - pos[0]) / d[0] * d)[1]


def test_ghost_matrices_agree_with_exact_ray_tracing(lens):
    wl = 550.0
    mats = ghost_matrices(lens, (wl,))[:, 0]
    for g, pair in enumerate(ghost_pairs(lens)):
        for y0, u0 in ((1e-3, 0.0), (0.0, 1e-5), (-2e-3, 3e-5)):
            paraxial = (mats[g] @ np.array([y0, u0]))[0]
            exact = _exact_ghost_height(lens, tuple(pair), y0, u0, wl)
            scale = abs(mats[g][0, 0]) * 1e-3 + abs(mats[g][0, 1]) * 1e-5
            assert abs(exact - paraxial) < 1e-4 * scale


def test_ghost_count_is_pairs_of_reflecting_surfaces(lens):
    k = len(reflecting_surfaces(lens))
    assert lens.stop_surface not in reflecting_surfaces(lens)  # flat stop in air
    lay = layout_ghosts(lens, (0.05, 0.0))
    assert len(lay.pairs) == math.comb(k, 2)
    assert lay.centers.shape == (math.comb(k, 2), 3, 2)
    assert lay.radii.shape == lay.energies.shape == (math.comb(k, 2), 3)
    assert np.all(lay.pairs[:, 0] < lay.pairs[:, 1])
    assert lay.centers.dtype == np.float32


def test_on_axis_light_centres_every_ghost(lens):
    lay = layout_ghosts(lens, (0.0, 0.0))
    assert np.all(lay.centers == 0.0)
    assert np.all(lay.radii > 0.0) and np.all(lay.energies > 0.0)


def test_ghosts_lie_on_the_line_through_centre_and_light(lens):
    angle = np.array([0.06, -0.035])
    c = layout_ghosts(lens, angle).centers.astype(np.float64)
    light = np.tan(angle)  # direction of the light's direct image from the centre
    cross = c[..., 0] * light[1] - c[..., 1] * light[0]
    assert np.max(np.abs(cross)) <= 1e-5 * np.max(np.abs(c)) * np.linalg.norm(light)


def test_ghost_offset_is_linear_and_on_both_sides(lens):
    one = layout_ghosts(lens, (0.01, 0.0)).centers[..., 0].astype(np.float64)
    two = layout_ghosts(lens, (0.02, 0.0)).centers[..., 0].astype(np.float64)
    np.testing.assert_allclose(two, 2.0 * one, rtol=1e-3)
    ratio = one / (effective_focal_length(lens) * math.tan(0.01))  # direct image = 1
    assert np.any(ratio > 0.05) and np.any(ratio < -0.05)


def test_ghost_colours_shift_with_wavelength(lens):
    lay = layout_ghosts(lens, (0.05, 0.0), wavelengths=(650.0, 450.0))
    spread = np.abs(lay.centers[:, 0, 0] - lay.centers[:, 1, 0])
    assert np.max(spread) > 1e-3  # mm: dispersion separates the colours


def test_ghost_energy_does_not_depend_on_its_size(lens):
    a = layout_ghosts(lens, (0.03, 0.02), f_number=8.0)
    b = layout_ghosts(lens, (0.03, 0.02), f_number=16.0)
    stop_bound = (a.limits == lens.stop_surface) & (b.limits == lens.stop_surface)
    assert stop_bound.sum() >= len(a.pairs)  # most ghosts, stopped down
    np.testing.assert_allclose(b.radii[stop_bound], 0.5 * a.radii[stop_bound], rtol=1e-5)
    np.testing.assert_allclose(b.energies[stop_bound], a.energies[stop_bound], rtol=1e-5)
    flux_a = ghost_intensities(a.radii, a.energies, 0.0) * np.pi * a.radii.astype(float) ** 2
    flux_b = ghost_intensities(b.radii, b.energies, 0.0) * np.pi * b.radii.astype(float) ** 2
    np.testing.assert_allclose(flux_b[stop_bound], flux_a[stop_bound], rtol=1e-4)
    # a ghost is far fainter than the direct image
    assert np.all(a.energies < 0.01)


def test_coating_cancels_reflection_at_its_design_wavelength():
    glass = 1.38**2  # ideal single layer: n_coating = sqrt(n_glass)
    r = thin_film_reflectance(1.0, glass, [450.0, 550.0, 700.0], 1.38, 550.0)
    assert r[1] < 1e-12 and r[0] > r[1] and r[2] > r[1]
    bare = thin_film_reflectance(1.0, 1.52, 550.0, None)
    assert bare == pytest.approx(((1.52 - 1) / (1.52 + 1)) ** 2)
    coated = thin_film_reflectance(1.52, 1.0, 550.0)  # MgF2, either side
    assert 0.005 < coated < 0.5 * bare
    assert thin_film_reflectance(1.52, 1.62, 550.0) == pytest.approx(((0.1) / 3.14) ** 2)


def test_pixel_mapping_puts_the_direct_image_on_the_light():
    lens = load_lens("double-gauss")
    f = effective_focal_length(lens)
    w, h = 1024, 683
    px, py = 900.0, 100.0
    angle = pixel_to_field_angle(px, py, w, h, f)
    m = system_matrix(lens)
    direct = (m[0, 1] + back_focal_distance(lens) * m[1, 1]) * np.tan(angle)  # y0 = 0 ray
    np.testing.assert_allclose(sensor_mm_to_pixel(direct, w, h), [px, py], atol=1e-6)
    np.testing.assert_allclose(pixel_to_field_angle(w / 2, h / 2, w, h, f), 0.0)
