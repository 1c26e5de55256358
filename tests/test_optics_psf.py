"""Physics of the pupil, diffraction PSF and colour code (lfw.optics)."""


import numpy as np
import pytest
from scipy.ndimage import map_coordinates, spline_filter

from lfw.optics import (
    ApertureSpec,
    add_dust,
    add_scratches,
    airy_first_zero_px,
    aperture_mask,
    band_colors,
    blackbody,
    cie_xyz_cmf,
    lamp_spectrum,
    make_pupil,
    psf_mono,
    psf_spectral,
    psf_stack,
    pupil_diameter_px,
    pupil_radius_px,
    spectrum_to_linear_srgb,
)

LUMA = np.array([0.2126, 0.7152, 0.0722])


def first_dark_ring(img, r_max=24.0):
    """Radius (px) of the first minimum of the azimuthal mean profile."""
    c = img.shape[0] // 2
    h = int(r_max) + 4
    crop = spline_filter(img[c - h:c + h + 1, c - h:c + h + 1].astype(np.float64), order=3)
    ang = np.linspace(0.0, 2.0 * np.pi, 256, endpoint=False)
    radii = np.arange(0.5, r_max, 0.05)
    rows = h + radii[:, None] * np.sin(ang)
    cols = h + radii[:, None] * np.cos(ang)
    prof = map_coordinates(crop, [rows, cols], order=3, prefilter=False).mean(axis=1)
    k = np.argmax((prof[1:-1] < prof[:-2]) & (prof[1:-1] <= prof[2:])) + 1
    return radii[k]


def count_spikes(psf):
    """Number of peaks of the angular profile of the far PSF."""
    c = psf.shape[0] // 2
    ang = np.linspace(0.0, 2.0 * np.pi, 1440, endpoint=False)
    prof = np.zeros_like(ang)
    for r in np.linspace(0.25 * c, 0.8 * c, 24):
        prof += np.log(map_coordinates(psf, [c + r * np.sin(ang), c + r * np.cos(ang)],
                                       order=1) + 1e-12)
    k = np.exp(-0.5 * (np.arange(-6, 7) / 2.0) ** 2)
    sm = np.convolve(np.concatenate([prof[-6:], prof, prof[:6]]), k / k.sum(), "same")[6:-6]
    is_max = (sm > np.roll(sm, 1)) & (sm >= np.roll(sm, -1))
    med = np.median(sm)
    return int(np.sum(is_max & (sm > med + 0.5 * (sm.max() - med))))


# ------------------------------------------------------------- aperture


@pytest.mark.parametrize("blades", [5, 6, 9])
def test_polygon_area_matches_geometry(blades):
    size = 256
    r = pupil_radius_px(size)
    area = aperture_mask(size, blades=blades, rotation=0.3).sum()
    expected = 0.5 * blades * r * r * np.sin(2 * np.pi / blades)
    assert area == pytest.approx(expected, rel=2e-3)


def test_round_blades_become_circle_and_edges_are_antialiased():
    size = 256
    r = pupil_radius_px(size)
    circle = aperture_mask(size, blades=6, roundness=1.0)
    assert circle.sum() == pytest.approx(np.pi * r * r, rel=2e-3)
    half_round = aperture_mask(size, blades=6, roundness=0.5).sum()
    assert aperture_mask(size, blades=6).sum() < half_round < circle.sum()
    partial = (circle > 0.02) & (circle < 0.98)
    assert 0 < partial.sum() < 2 * 2 * np.pi * r  # a ~1-2 px soft rim
    assert circle.dtype == np.float32


def test_dust_and_scratches_block_light_reproducibly():
    mask = aperture_mask(256)
    d1 = add_dust(mask, np.random.default_rng(1), 30, (0.02, 0.05), (0.5, 1.0))
    d2 = add_dust(mask, np.random.default_rng(1), 30, (0.02, 0.05), (0.5, 1.0))
    np.testing.assert_array_equal(d1, d2)
    assert d1.sum() < mask.sum()
    s = add_scratches(mask, np.random.default_rng(2), 5, width=0.02, opacity=1.0)
    assert s.sum() < mask.sum() and s.min() >= 0.0
    assert mask.sum() == aperture_mask(256).sum()  # inputs untouched


# ------------------------------------------------------------------ PSF


@pytest.mark.parametrize("pad", [4, 8])
def test_airy_first_dark_ring_at_1_22_lambda_n(pad):
    spec = ApertureSpec(size=64)
    psf = psf_mono(make_pupil(spec), pad)
    expected = airy_first_zero_px(pupil_diameter_px(spec), 64 * pad)
    assert first_dark_ring(psf) == pytest.approx(expected, rel=0.05)
    assert psf.sum() == pytest.approx(1.0, rel=1e-5)
    assert np.unravel_index(np.argmax(psf), psf.shape) == (32 * pad, 32 * pad)


@pytest.mark.parametrize("blades,spikes", [(5, 10), (6, 6), (7, 14), (8, 8)])
def test_straight_blades_make_2n_spikes_for_odd_n_and_n_for_even(blades, spikes):
    psf = psf_mono(make_pupil(ApertureSpec(size=128, blades=blades, rotation=0.2)), 4)
    assert count_spikes(psf) == spikes


def test_psf_size_scales_with_wavelength():
    spec = ApertureSpec(size=64)
    stack = psf_stack(spec, (400.0, 700.0), out_size=256, pad_factor=4)
    z400, z700 = first_dark_ring(stack[0]), first_dark_ring(stack[1])
    assert z700 / z400 == pytest.approx(7.0 / 4.0, rel=0.05)
    d = pupil_diameter_px(spec)
    assert z700 == pytest.approx(airy_first_zero_px(d, 256, 700.0, reference_nm=400.0), rel=0.05)


def test_defocus_spreads_the_psf():
    sharp = psf_mono(make_pupil(ApertureSpec(size=64)), 4)
    blurred = psf_mono(make_pupil(ApertureSpec(size=64, defocus_waves=2.0)), 4)
    assert blurred.max() < 0.3 * sharp.max()
    assert blurred.sum() == pytest.approx(1.0, rel=1e-5)


def test_spectral_psf_energy_colour_and_chromatic_spread():
    spec = ApertureSpec(size=128, blades=6)
    img = psf_spectral(spec, out_size=256)
    assert img.shape == (256, 256, 3) and img.dtype == np.float32
    assert img.min() >= 0.0
    assert float(np.sum(img @ LUMA)) == pytest.approx(1.0, rel=1e-4)
    # white light: every channel carries about the same energy
    np.testing.assert_allclose(img.sum(axis=(0, 1)), 1.0, rtol=0.05)
    # red diffracts wider than blue: larger mean radius within the core
    yy, xx = np.mgrid[:256, :256] - 128
    rr = np.hypot(xx, yy)
    core = rr < 40
    mean_r = [(img[..., c] * rr)[core].sum() / img[..., c][core].sum() for c in range(3)]
    assert mean_r[0] > mean_r[1] > mean_r[2]


def test_spectral_psf_keeps_the_lamp_colour():
    spec = ApertureSpec(size=64)
    sodium = psf_spectral(spec, spectrum="sodium", out_size=128).sum(axis=(0, 1))
    assert sodium[0] > sodium[1] > sodium[2]  # orange
    weights = lamp_spectrum("tungsten", np.linspace(400, 700, 16))
    warm = psf_spectral(spec, spectrum=weights, out_size=128).sum(axis=(0, 1))
    assert warm[0] > warm[1] > warm[2]


def test_spectral_psf_is_cached_and_read_only():
    # its speed is measured in benchmarks/bench_optics.py, not asserted here
    spec = ApertureSpec(size=256, blades=7, rotation=0.1, seed=12345)
    first = psf_spectral(spec)
    again = psf_spectral(spec)
    assert again is first and not first.flags.writeable


# ---------------------------------------------------------------- colour


def test_luminous_efficiency_peaks_near_555_nm():
    wl = np.arange(380.0, 781.0, 1.0)
    xyz = cie_xyz_cmf(wl)
    assert abs(wl[np.argmax(xyz[:, 1])] - 555.0) <= 3.0
    assert abs(wl[np.argmax(xyz[:, 2])] - 447.0) <= 5.0  # short-wave cone region
    assert xyz.min() > -0.1


def test_white_spectrum_is_neutral_and_spectral_colours_have_hue():
    wl = np.arange(380.0, 781.0, 2.0)
    np.testing.assert_allclose(spectrum_to_linear_srgb(wl, 1.0).sum(axis=0), 1.0, atol=0.02)
    np.testing.assert_allclose(band_colors(np.linspace(400, 700, 16)).sum(axis=0), 1.0,
                               rtol=1e-4)
    rgb = spectrum_to_linear_srgb([450.0, 530.0, 620.0], 1.0)
    assert np.argmax(rgb[0]) == 2 and np.argmax(rgb[1]) == 1 and np.argmax(rgb[2]) == 0
    assert rgb.min() >= 0.0


def test_blackbody_wien_peak_and_colour_temperature():
    wl = np.arange(300.0, 3000.0, 1.0)
    for t in (2856.0, 6504.0):
        peak = wl[np.argmax(blackbody(wl, t))]
        assert peak == pytest.approx(2.8977719e6 / t, abs=2.0)
    wl = np.linspace(400, 700, 16)
    warm = band_colors(wl, "tungsten").sum(axis=0)
    cool = band_colors(wl, "d65").sum(axis=0)
    assert warm[2] / warm[0] < cool[2] / cool[0]
