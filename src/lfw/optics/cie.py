"""Colour of light: CIE 1931 colour matching, sRGB conversion, lamp spectra.

Wavelengths are in nm.  Colour matching functions use the multi-lobe
piecewise-Gaussian fit of Wyman, Sloan & Shirley (2013), "Simple Analytic
Approximations to the CIE XYZ Color Matching Functions", JCGT 2(2).

White balance: equal energy.  A flat ("white") spectrum integrated over
380-780 nm maps to linear sRGB (1, 1, 1); other spectra are relative to it.
Spectral colours outside the sRGB gamut have their negative components
clipped to 0 (hue kept, no channel goes negative) before white balance.
"""

from __future__ import annotations

import functools

import numpy as np

from lfw.color.srgb import REC709_LUMINANCE

VISIBLE_NM = (380.0, 780.0)

# (amplitude, mean nm, sigma below the mean nm, sigma above the mean nm)
_LOBES = {
    "x": ((1.056, 599.8, 37.9, 31.0), (0.362, 442.0, 16.0, 26.7), (-0.065, 501.1, 20.4, 26.2)),
    "y": ((0.821, 568.8, 46.9, 40.5), (0.286, 530.9, 16.3, 31.1)),
    "z": ((1.217, 437.0, 11.8, 36.0), (0.681, 459.0, 26.0, 13.8)),
}

# IEC 61966-2-1 (sRGB, D65 white), XYZ -> linear RGB.
XYZ_TO_LINEAR_SRGB = np.array(
    [
        [3.2406, -1.5372, -0.4986],
        [-0.9689, 1.8758, 0.0415],
        [0.0557, -0.2040, 1.0570],
    ],
    dtype=np.float64,
)

# Luminance weights of linear sRGB (row Y of the inverse matrix).
SRGB_LUMINANCE = np.array(REC709_LUMINANCE, dtype=np.float64)

_H = 6.62607015e-34  # J s
_C = 2.99792458e8  # m / s
_K = 1.380649e-23  # J / K


def _lobe(wl: np.ndarray, mu: float, s_lo: float, s_hi: float) -> np.ndarray:
    sigma = np.where(wl < mu, s_lo, s_hi)
    return np.exp(-0.5 * ((wl - mu) / sigma) ** 2)


def cie_xyz_cmf(wavelengths_nm) -> np.ndarray:
    """CIE 1931 2-degree x̄ȳz̄ at `wavelengths_nm` (nm) -> (n, 3) float64."""
    wl = np.atleast_1d(np.asarray(wavelengths_nm, dtype=np.float64))
    out = np.zeros(wl.shape + (3,), dtype=np.float64)
    for k, name in enumerate("xyz"):
        for amp, mu, s_lo, s_hi in _LOBES[name]:
            out[..., k] += amp * _lobe(wl, mu, s_lo, s_hi)
    return out


def xyz_to_linear_srgb(xyz) -> np.ndarray:
    """CIE XYZ (..., 3) -> linear sRGB (D65) (..., 3), float64, no clipping."""
    return np.asarray(xyz, dtype=np.float64) @ XYZ_TO_LINEAR_SRGB.T


def _gamut_map(rgb: np.ndarray) -> np.ndarray:
    """Clip negative components (out-of-gamut spectral colours) to 0."""
    return np.maximum(rgb, 0.0)


@functools.lru_cache(maxsize=1)
def _white_gains() -> np.ndarray:
    wl = np.arange(VISIBLE_NM[0], VISIBLE_NM[1] + 0.5, 1.0)
    rgb = _gamut_map(xyz_to_linear_srgb(cie_xyz_cmf(wl)))
    dw = np.diff(wl)[:, None]
    integral = np.sum(0.5 * (rgb[1:] + rgb[:-1]) * dw, axis=0)
    return 1.0 / integral


def rgb_cmf(wavelengths_nm) -> np.ndarray:
    """White-balanced linear-sRGB matching functions (n, 3) float64, per nm.

    Integrating them over 380-780 nm gives (1, 1, 1) (equal-energy white).
    """
    rgb = _gamut_map(xyz_to_linear_srgb(cie_xyz_cmf(wavelengths_nm)))
    return rgb * _white_gains()


def _sample_widths(wl: np.ndarray) -> np.ndarray:
    if wl.size < 2:
        return np.ones_like(wl)
    return np.abs(np.gradient(wl))


def spectrum_to_linear_srgb(wavelengths_nm, weights) -> np.ndarray:
    """Per-wavelength linear-sRGB contributions (n, 3) float32.

    `weights` is spectral power density (relative, per nm) at each sample;
    each sample stands for a band as wide as the local sample spacing (1 nm
    for a single sample).  Summing the rows gives the spectrum's colour; a
    flat spectrum densely sampled over 380-780 nm sums to about (1, 1, 1)
    (equal-energy white balance).
    """
    wl = np.atleast_1d(np.asarray(wavelengths_nm, dtype=np.float64))
    w = np.broadcast_to(np.asarray(weights, dtype=np.float64), wl.shape)
    return (rgb_cmf(wl) * (w * _sample_widths(wl))[:, None]).astype(np.float32)


def blackbody(wavelengths_nm, temperature_k: float) -> np.ndarray:
    """Planck spectral radiance, relative (1.0 at 560 nm), float64."""
    if temperature_k <= 0:
        raise ValueError(f"temperature must be > 0 K, got {temperature_k}")

    def planck(wl_nm):
        lam = np.asarray(wl_nm, dtype=np.float64) * 1e-9
        x = _H * _C / (lam * _K * temperature_k)
        return 1.0 / (lam**5 * np.expm1(x))

    return planck(wavelengths_nm) / planck(560.0)


def _gauss(wl: np.ndarray, mu: float, sigma: float) -> np.ndarray:
    return np.exp(-0.5 * ((wl - mu) / sigma) ** 2)


def _led(wl: np.ndarray) -> np.ndarray:
    # Blue InGaN die (~450 nm) plus broad YAG phosphor band (~555-600 nm).
    return _gauss(wl, 450.0, 10.0) + 0.55 * np.exp(
        -0.5 * ((wl - 565.0) / np.where(wl < 565.0, 35.0, 60.0)) ** 2
    )


_LAMPS = {
    "white": lambda wl: np.ones_like(wl),
    "d65": lambda wl: blackbody(wl, 6504.0),
    "tungsten": lambda wl: blackbody(wl, 2856.0),
    "sodium": lambda wl: _gauss(wl, 589.0, 8.0),
    "led": _led,
}

LAMP_NAMES = tuple(_LAMPS)


def lamp_spectrum(name: str, wavelengths_nm) -> np.ndarray:
    """Relative spectral power (n,) float64 of a named lamp.

    Names: "white" (flat, equal energy), "d65" (blackbody 6504 K stand-in),
    "tungsten" (blackbody 2856 K, CIE illuminant A), "sodium" (peak at
    589 nm, sigma 8 nm), "led" (450 nm blue peak + broad phosphor band).
    """
    try:
        fn = _LAMPS[name.lower()]
    except (KeyError, AttributeError):
        raise ValueError(f"unknown lamp {name!r}; choose one of {LAMP_NAMES}") from None
    return fn(np.atleast_1d(np.asarray(wavelengths_nm, dtype=np.float64)))


def band_colors(wavelengths_nm, spectrum="white", step_nm: float = 1.0) -> np.ndarray:
    """Linear-sRGB colour (n, 3) float32 of each wavelength sample's band.

    The visible range 380-780 nm is cut into bands at the midpoints between
    samples (outer bands reach 380 / 780 nm); each band's colour is the
    integral of spectrum x colour matching over the band on a `step_nm`
    grid, so narrow lines are never missed.  `spectrum` is a lamp name or a
    callable wavelength_nm -> power.  A "white" spectrum sums to (1, 1, 1).
    """
    wl = np.atleast_1d(np.asarray(wavelengths_nm, dtype=np.float64))
    order = np.argsort(wl)
    ws = wl[order]
    edges = np.concatenate(
        [[min(VISIBLE_NM[0], ws[0])], 0.5 * (ws[1:] + ws[:-1]), [max(VISIBLE_NM[1], ws[-1])]]
    )
    fine = np.arange(edges[0], edges[-1] + 0.5 * step_nm, step_nm)
    power = lamp_spectrum(spectrum, fine) if isinstance(spectrum, str) else np.asarray(
        spectrum(fine), dtype=np.float64
    )
    dens = rgb_cmf(fine) * power[:, None] * step_nm
    # trapezoid weights on the fine grid, split between bands at the edges
    wts = np.full(fine.shape, 1.0)
    wts[0] = wts[-1] = 0.5
    band = np.clip(np.searchsorted(edges, fine, side="right") - 1, 0, ws.size - 1)
    out_sorted = np.zeros((ws.size, 3), dtype=np.float64)
    np.add.at(out_sorted, band, dens * wts[:, None])
    out = np.empty_like(out_sorted)
    out[order] = out_sorted
    return out.astype(np.float32)
