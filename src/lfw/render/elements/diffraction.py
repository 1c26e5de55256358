"""DIFFRACTION: the aperture's Fraunhofer starburst and scattering, placed at the light.

The PSF is ``|FFT(pupil)|^2`` per wavelength (16 samples over 400-700 nm,
each scaled by lambda), weighted by the light's spectrum and the CIE 1931
colour matching functions (``lfw.optics``). The pupil is a circle or an
``aperture_blades``-blade polygon (``aperture_roundness`` 0 straight .. 1
round, ``rotation`` radians) with optional dust specks and scratches.
Its grid spans ``scale_x * f_number / 8`` units from the light to the edge
(diffraction grows with the f-number); the core's peak is ``intensity``.
``source_size`` (units, the light's diameter) convolves the PSF with a disc:
a real lamp or the sun has an angular size, which washes out the Airy
rings and the dust speckle (energy is kept, so the peak drops).
PSFs are cached by their parameters, so a dataset computes each one once.
"""
from __future__ import annotations

COMPONENT = "scattering"  # light scattered around the source

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from lfw.color.srgb import luminance
from lfw.render.context import element_color, element_rotation, placement
from lfw.render.elements._declare import COLORED, GAIN, PLACED, SIZED, TURNED, integer, number, seed
from lfw.render.elements._lamp import LAMP, LAMPS
from lfw.render.protocol import Backend, Surface

PSF_SIZE = 256

_DUST = {"dust_count": 40}
_SCRATCHES = {"scratch_count": 6}
PROPERTIES = {
    "aperture_blades": integer(6, 0, 32, "diaphragm blades; 0 (or 1, 2: no polygon) = circular aperture"),
    "aperture_roundness": number(0.0, 0.0, 1.0, "0 straight blades .. 1 round"),
    "f_number": number(8.0, 0.0, 64.0, "f-number; the starburst grows with it", ui=(0.0, 32.0)),
    "dust_count": integer(0, 0, 1000, "dust specks on the pupil (scattering flare)", ui=(0.0, 200.0)),
    "dust_size": number(0.04, 0.0, 0.5, "largest speck radius, fraction of the pupil radius", needs=_DUST),
    "dust_opacity": number(0.8, 0.0, 1.0, "largest speck opacity", needs=_DUST),
    "scratch_count": integer(0, 0, 200, "scratch lines on the pupil", ui=(0.0, 50.0)),
    "scratch_width": number(0.01, 0.0, 0.2, "scratch width, fraction of the pupil radius", needs=_SCRATCHES),
    "scratch_opacity": number(0.5, 0.0, 1.0, "scratch opacity", needs=_SCRATCHES),
    "defocus": number(0.0, 0.0, 20.0, "defocus, waves at the pupil edge", ui=(0.0, 5.0)),
    "aperture_seed": seed("seed of the dust and scratches", needs=_DUST),
    **LAMP,
    "source_size": number(0.0, 0.0, 5.0, "diameter of the light's disc; washes out Airy rings and speckle "
                                         "(0 = a point)", unit="units", ui=(0.0, 1.0)),
}
HONOURS = GAIN + COLORED + PLACED + TURNED + SIZED
DEFAULTS = {"scale_x": 4.0, "scale_y": 4.0, "intensity": 400.0}
NOTES = {"scale_x": {"doc": "PSF grid half width at f/8"}, "scale_y": {"doc": "PSF grid half height at f/8"},
         "intensity": {"doc": "peak of the core (linear light)", "ui": (0.0, 1000.0)},
         "proximity_intensity": {"ui": (0.0, 1000.0)}}


@lru_cache(maxsize=32)
def cached_psf(blades: int, roundness: float, rotation: float, dust: int, dust_size: float, dust_opacity: float,
               scratches: int, scratch_width: float, scratch_opacity: float, defocus: float, seed: int,
               lamp: str, temperature: float) -> np.ndarray:
    """Spectral PSF (PSF_SIZE, PSF_SIZE, 3), linear RGB, normalised so the peak luminance is 1."""
    from lfw.optics import DEFAULT_WAVELENGTHS, ApertureSpec, blackbody, psf_spectral
    spec = ApertureSpec(size=128, blades=blades, roundness=roundness, rotation=rotation,
                        dust_count=dust, dust_radius=(dust_size / 3, dust_size),
                        dust_opacity=(dust_opacity / 2, dust_opacity), scratch_count=scratches,
                        scratch_width=scratch_width, scratch_opacity=scratch_opacity,
                        defocus_waves=defocus, seed=seed)
    spectrum = lamp if temperature <= 0 else tuple(blackbody(np.array(DEFAULT_WAVELENGTHS), temperature))
    psf = np.array(psf_spectral(spec, spectrum=spectrum, out_size=PSF_SIZE), dtype=np.float32)
    c = (np.arange(PSF_SIZE) + 0.5) / PSF_SIZE * 2 - 1
    r2 = c[None, :] ** 2 + c[:, None] ** 2
    psf *= (np.clip(1 - r2, 0, 1) ** 2)[..., None]  # fade to zero before the grid's edge
    lum = luminance(psf)
    return np.ascontiguousarray(psf / max(float(lum.max()), 1e-30))


def disc_kernel(radius: float) -> np.ndarray:
    """Anti-aliased disc of ``radius`` samples, unit sum, float32."""
    n = int(math.ceil(radius)) + 1
    yy, xx = np.mgrid[-n:n + 1, -n:n + 1]
    k = np.clip(radius + 0.5 - np.hypot(xx, yy), 0.0, 1.0).astype(np.float32)
    return k / k.sum()


@lru_cache(maxsize=32)
def source_psf(backend: Backend, key: tuple, radius: float) -> np.ndarray:
    """``cached_psf(*key)`` convolved with a disc of ``radius`` PSF samples (the light's size)."""
    psf = cached_psf(*key)
    if radius < 0.5:
        return psf
    out = backend.convolve(psf, disc_kernel(radius))
    np.maximum(out, 0.0, out=out)  # filter2D filters large kernels by DFT: rounding leaves values of -1e-16
    out.setflags(write=False)
    return out


def psf_key(el: dict, lamp: str) -> tuple:
    """Quantised arguments of :func:`cached_psf` for an element (its PSF at rotation 0: the
    image is rotated when drawn).

    Continuous parameters are quantised (roundness 0.05, temperature 100 K, dust and
    scratch sizes 0.01, defocus 0.25 waves), so a preset with ranges re-uses a handful
    of PSFs instead of computing one FFT stack per sample.
    """
    blades = int(el["aperture_blades"])
    blades = blades if blades >= 3 else 0  # 1 or 2 blades cannot close a polygon: a circular aperture
    return (blades, round(el["aperture_roundness"] * 20) / 20, 0.0,
                      int(el["dust_count"]), round(el["dust_size"], 2), round(el["dust_opacity"], 2),
                      int(el["scratch_count"]), round(el["scratch_width"], 2), round(el["scratch_opacity"], 2),
                      round(el["defocus"] * 4) / 4, int(el["aperture_seed"]), lamp,
                      round(el["temperature"] / 100) * 100.0)


SAMPLES = 3  # canvas samples across 4 PSF samples


@dataclass(frozen=True)
class DiffractionLayout:
    """The starburst in pixel numbers: all :func:`draw` reads."""

    center: tuple[float, float]      # px (column, row)
    half_grid_px: tuple[float, float]  # px from the centre to the PSF grid's edge, in x and y
    rotation: float                  # radians, counter-clockwise
    psf_key: tuple                   # quantised arguments of cached_psf (numbers and the lamp's name)
    source_radius: float             # the light's disc radius, PSF samples (quantised to 0.5)
    feature_px: float                # four PSF samples, px (picks the canvas level)
    rgb: np.ndarray                  # linear gain x colour, float32 (3,)


def layout(el: dict, ctx) -> DiffractionLayout | None:
    placed = placement(el, ctx)
    if placed is None:
        return None
    gain, sx, sy, unit, center = placed
    reach = max(el["f_number"], 0.1) / 8.0
    rx, ry = sx * reach * unit, sy * reach * unit  # px from the centre to the grid's edge
    px_per_sample = 2 * min(rx, ry) / PSF_SIZE
    source_radius = el["source_size"] / 2 * unit / px_per_sample
    lamp = LAMPS[int(el["light_spectrum"]) % len(LAMPS)]
    return DiffractionLayout(center=center, half_grid_px=(rx, ry), rotation=element_rotation(el, ctx),
                             psf_key=psf_key(el, lamp),
                             # a disc wider than the PSF grid only blurs it into a blob: capped, so a tiny
                             # element's kernel stays small
                             source_radius=round(min(source_radius, PSF_SIZE) * 2) / 2, feature_px=px_per_sample * 4,
                             rgb=(element_color(el, ctx) * gain).astype(np.float32))


def draw(lay: DiffractionLayout, canvas: Surface) -> None:
    rx, ry = lay.half_grid_px
    psf = source_psf(canvas.backend, lay.psf_key, lay.source_radius)
    cx, cy = lay.center
    factor = canvas.level_for(lay.feature_px, SAMPLES)
    r = max(rx, ry)
    region = canvas.region(factor, cx - r, cy - r, cx + r, cy + r)
    if region.empty:
        return
    f = float(factor)
    # PSF sample u (centre u + 0.5) -> pixel (cx, cy) + R D (u + 0.5 - S/2), R: counter-clockwise on screen
    c, s = math.cos(lay.rotation), math.sin(lay.rotation)
    rot = np.array([[c, s], [-s, c]])
    scale = np.diag([2 * rx / PSF_SIZE, 2 * ry / PSF_SIZE])
    a = rot @ scale / f
    origin = np.array([region.xs[0] / f - 0.5, region.ys[0] / f - 0.5])
    t = (np.array([cx, cy]) + rot @ scale @ np.full(2, 0.5 - PSF_SIZE / 2)) / f - 0.5 - origin
    m = np.hstack([a, t[:, None]])
    h, w = region.pixels.shape[:2]
    warped = canvas.backend.warp(psf, m, w, h)
    region.pixels += warped * lay.rgb
