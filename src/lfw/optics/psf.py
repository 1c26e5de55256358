"""Diffraction point-spread functions (Fraunhofer: PSF = |FFT(pupil)|^2).

Sampling: a pupil D pixels across, zero-padded to M pixels, gives a PSF
whose pixel is lambda / (M * pupil sample) radians, i.e. lambda * N * D / M
on the sensor for an f/N lens.  All conversions go through
`psf_pixel_pitch_um`.  Spectral PSFs share one output grid, sampled for
the reference wavelength (default: the shortest one, so every wavelength
is at or above its own Nyquist rate when pad_factor >= 2); longer
wavelengths are magnified by lambda / lambda_ref.
"""

from __future__ import annotations

import functools

import cv2
import numpy as np

from .aperture import ApertureSpec, defocus_phase, make_pupil, pupil_radius_px
from .cie import SRGB_LUMINANCE, band_colors, spectrum_to_linear_srgb

DEFAULT_WAVELENGTHS = tuple(float(w) for w in np.linspace(400.0, 700.0, 16))


def psf_pixel_pitch_um(f_number: float, pupil_diameter_px: float, padded_size_px: int,
                       wavelength_nm: float = 550.0) -> float:
    """Sensor size (micrometres) of one PSF pixel: lambda * N * D / M.

    Divide by the image's pixel pitch (sensor_width_mm * 1000 / width) to get
    PSF pixels per image pixel.  `wavelength_nm` is the grid's reference.
    """
    return wavelength_nm * 1e-3 * f_number * pupil_diameter_px / padded_size_px


def airy_first_zero_px(pupil_diameter_px: float, padded_size_px: int,
                       wavelength_nm: float = 550.0,
                       reference_nm: float | None = None) -> float:
    """Radius (PSF pixels) of a circular pupil's first dark ring, 1.22 lambda N.

    The grid is the one sampled for `reference_nm` (default: wavelength_nm).
    """
    ref = wavelength_nm if reference_nm is None else reference_nm
    pitch = psf_pixel_pitch_um(1.0, pupil_diameter_px, padded_size_px, ref)
    return 1.22 * wavelength_nm * 1e-3 / pitch


def pupil_diameter_px(spec: ApertureSpec) -> float:
    """Diameter D (pixels) of the spec's pupil (circumscribed circle)."""
    return 2.0 * pupil_radius_px(spec.size, spec.fill)


def psf_mono(pupil_complex: np.ndarray, pad_factor: int = 2) -> np.ndarray:
    """|fftshift(fft2(ifftshift(padded pupil)))|^2, unit sum, float32.

    The N x N pupil is centred in an M = N * pad_factor grid; the PSF
    centre is at pixel (M//2, M//2).
    """
    pupil = np.asarray(pupil_complex)
    n = pupil.shape[0]
    m = int(round(n * pad_factor))
    if pupil.ndim != 2 or pupil.shape[1] != n or m < n:
        raise ValueError(f"need a square pupil and pad_factor >= 1, "
                         f"got {pupil.shape}, {pad_factor}")
    padded = np.zeros((m, m), dtype=np.complex64)
    o = m // 2 - n // 2
    padded[o:o + n, o:o + n] = pupil
    field = np.fft.fftshift(np.fft.fft2(np.fft.ifftshift(padded)))
    psf = field.real * field.real + field.imag * field.imag  # float32
    total = psf.sum(dtype=np.float64)
    return psf / np.float32(total) if total > 0 else psf  # an opaque pupil (dust, scratches) passes no light


def _magnify(psf: np.ndarray, k: float, out_size: int) -> np.ndarray:
    """Sample psf at input = centre + k * (output - centre); energy kept.

    Bicubic interpolation: a PSF from a pupil padded >= 2x is Nyquist-
    sampled, and cubic keeps the first dark ring within ~1-2 %; its small
    overshoot below 0 is clipped."""
    ci, co = psf.shape[0] // 2, out_size // 2
    mat = np.array([[k, 0.0, ci - k * co], [0.0, k, ci - k * co]], dtype=np.float64)
    out = cv2.warpAffine(psf, mat, (out_size, out_size),
                         flags=cv2.INTER_CUBIC | cv2.WARP_INVERSE_MAP,
                         borderMode=cv2.BORDER_CONSTANT, borderValue=0.0)
    return np.maximum(out, 0.0) * np.float32(k * k)


@functools.lru_cache(maxsize=64)
def _psf_stack(spec: ApertureSpec, wavelengths: tuple, out_size: int, pad_factor: int,
               reference_nm: float) -> np.ndarray:
    stack = np.empty((len(wavelengths), out_size, out_size), dtype=np.float32)
    mask = make_pupil(spec, 0.0)
    mono = psf_mono(mask, pad_factor) if spec.defocus_waves == 0.0 else None
    for i, wl in enumerate(wavelengths):
        if spec.defocus_waves != 0.0:  # a fixed path difference: waves scale as 1 / lambda
            waves = spec.defocus_waves * reference_nm / wl
            mono = psf_mono(mask * defocus_phase(spec.size, waves, spec.fill), pad_factor)
        stack[i] = _magnify(mono, reference_nm / wl, out_size)
    stack.setflags(write=False)
    return stack


def _norm_wavelengths(wavelengths) -> tuple:
    wl = tuple(float(w) for w in np.atleast_1d(np.asarray(wavelengths, dtype=np.float64)))
    if not wl or min(wl) <= 0:
        raise ValueError(f"wavelengths must be positive nm, got {wavelengths!r}")
    return wl


def psf_stack(spec: ApertureSpec, wavelengths=DEFAULT_WAVELENGTHS, out_size: int = 256,
              pad_factor: int = 2, reference_nm: float | None = None) -> np.ndarray:
    """Per-wavelength PSFs (n_wl, out_size, out_size) float32, read-only.

    Wavelength lambda is drawn lambda / reference_nm times larger than the
    reference PSF (default reference: the shortest wavelength); each layer
    has unit energy before cropping to out_size.  Cached.
    """
    wl = _norm_wavelengths(wavelengths)
    ref = min(wl) if reference_nm is None else float(reference_nm)
    return _psf_stack(spec, wl, int(out_size), int(pad_factor), ref)


@functools.lru_cache(maxsize=64)
def _psf_spectral(spec, wavelengths, spectrum, out_size, pad_factor, reference_nm):
    stack = _psf_stack(spec, wavelengths, out_size, pad_factor, reference_nm)
    if isinstance(spectrum, str):
        colors = band_colors(wavelengths, spectrum)
    else:
        colors = spectrum_to_linear_srgb(wavelengths, spectrum)
    n, h, w = stack.shape
    img = (stack.reshape(n, h * w).T @ colors.astype(np.float32)).reshape(h, w, 3)
    lum = float(np.sum(img.astype(np.float64) @ SRGB_LUMINANCE))
    if lum <= 0.0 and stack.any():
        raise ValueError("spectrum has no visible energy at these wavelengths")
    lum = lum if lum > 0.0 else 1.0  # an opaque pupil: a black PSF
    img = (img / lum).astype(np.float32)
    img.setflags(write=False)
    return img


def psf_spectral(spec: ApertureSpec, wavelengths=DEFAULT_WAVELENGTHS, spectrum="white",
                 out_size: int = 256, pad_factor: int = 2,
                 reference_nm: float | None = None) -> np.ndarray:
    """Colour PSF (out_size, out_size, 3) float32 linear sRGB, read-only.

    `spectrum`: a lamp name (see cie.lamp_spectrum; each wavelength gets the
    colour of its band, see cie.band_colors) or a sequence of spectral
    power densities at `wavelengths`.  Normalised to unit total luminance
    (sum of 0.2126 R + 0.7152 G + 0.0722 B over the image = 1); the colour
    of the light is kept (white balance: equal energy -> grey).  Cached:
    repeated calls with equal arguments return the same array.
    """
    wl = _norm_wavelengths(wavelengths)
    ref = min(wl) if reference_nm is None else float(reference_nm)
    if not isinstance(spectrum, str):
        spectrum = tuple(float(s) for s in np.broadcast_to(np.asarray(spectrum, float), (len(wl),)))
    return _psf_spectral(spec, wl, spectrum, int(out_size), int(pad_factor), ref)
