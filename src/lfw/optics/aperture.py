"""Pupil (aperture) functions on an N x N grid.

Grid convention: arrays are [row, col]; pixel (N//2, N//2) is the optical
axis, so a centred pupil is point-symmetric and its PSF is centred too.
The pupil radius in pixels is `pupil_radius_px(size, fill)`; dust and
scratch sizes are fractions of that radius, so they do not depend on N.
Edges are anti-aliased from a signed distance d (pixels, < 0 inside):
coverage = clip(0.5 - d, 0, 1).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lfw.streams import stream


@dataclass(frozen=True)
class ApertureSpec:
    """Hashable description of a pupil (used as a cache key).

    blades: 0 = circle, else number of straight diaphragm blades (>= 3).
    roundness: 0 = straight blades, 1 = circle.  rotation: radians.
    fill: pupil radius as a fraction of the largest radius (size/2 - 1).
    dust_radius, scratch_width: fractions of the pupil radius.
    defocus_waves: quadratic phase, waves at the pupil edge (at the PSF's
    reference wavelength).  seed: seeds dust and scratches.
    """

    size: int = 256
    blades: int = 0
    roundness: float = 0.0
    rotation: float = 0.0
    fill: float = 1.0
    dust_count: int = 0
    dust_radius: tuple = (0.01, 0.04)
    dust_opacity: tuple = (0.3, 1.0)
    scratch_count: int = 0
    scratch_width: float = 0.01
    scratch_opacity: float = 0.5
    defocus_waves: float = 0.0
    seed: int = 0


def pupil_radius_px(size: int, fill: float = 1.0) -> float:
    """Pupil radius in grid pixels for an N = `size` grid."""
    if not 0.0 < fill <= 1.0:
        raise ValueError(f"fill must be in (0, 1], got {fill}")
    return fill * (size / 2.0 - 1.0)


def _grid(size: int) -> tuple[np.ndarray, np.ndarray]:
    c = np.arange(size, dtype=np.float64) - size // 2
    return c[None, :], c[:, None]  # x (col), y (row)


def _coverage(sdf: np.ndarray) -> np.ndarray:
    return np.clip(0.5 - sdf, 0.0, 1.0)


def aperture_sdf(size: int = 256, blades: int = 0, roundness: float = 0.0,
                 rotation: float = 0.0, fill: float = 1.0) -> np.ndarray:
    """Signed distance (pixels, < 0 inside) to the aperture edge, float64.

    A polygon of `blades` sides with circumradius R is blended with the
    circle of radius R: d = (1 - roundness) d_polygon + roundness d_circle.
    """
    radius = pupil_radius_px(size, fill)
    x, y = _grid(size)
    if blades != 0 and blades < 3:
        raise ValueError(f"blades must be 0 (circle) or >= 3, got {blades}")
    if not 0.0 <= roundness <= 1.0:
        raise ValueError(f"roundness must be in [0, 1], got {roundness}")
    d_circle = np.hypot(x, y) - radius
    if blades == 0 or roundness == 1.0:
        return d_circle
    apothem = radius * np.cos(np.pi / blades)
    d_poly = np.full(np.broadcast_shapes(x.shape, y.shape), -np.inf)
    for k in range(blades):
        phi = rotation + 2.0 * np.pi * k / blades
        d_poly = np.maximum(d_poly, x * np.cos(phi) + y * np.sin(phi) - apothem)
    return (1.0 - roundness) * d_poly + roundness * d_circle


def aperture_mask(size: int = 256, blades: int = 0, roundness: float = 0.0,
                  rotation: float = 0.0, fill: float = 1.0) -> np.ndarray:
    """Anti-aliased aperture transmission (size, size) float32 in [0, 1]."""
    return _coverage(aperture_sdf(size, blades, roundness, rotation, fill)).astype(np.float32)


def _random_in_disk(rng: np.random.Generator, count: int, radius: float) -> np.ndarray:
    r = radius * np.sqrt(rng.uniform(0.0, 1.0, count))
    t = rng.uniform(0.0, 2.0 * np.pi, count)
    return np.stack([r * np.cos(t), r * np.sin(t)], axis=1)


def _window(size: int, cx: float, cy: float, reach: float):
    c0 = size // 2
    r0 = int(max(np.floor(cy - reach) + c0, 0))
    r1 = int(min(np.ceil(cy + reach) + c0 + 1, size))
    q0 = int(max(np.floor(cx - reach) + c0, 0))
    q1 = int(min(np.ceil(cx + reach) + c0 + 1, size))
    x = np.arange(q0, q1, dtype=np.float64)[None, :] - c0
    y = np.arange(r0, r1, dtype=np.float64)[:, None] - c0
    return (slice(r0, r1), slice(q0, q1)), x, y


def add_dust(mask: np.ndarray, rng: np.random.Generator, count: int,
             radius_range=(0.01, 0.04), opacity_range=(0.3, 1.0),
             fill: float = 1.0) -> np.ndarray:
    """Copy of `mask` with `count` round dust specks (float32).

    Radii are fractions of the pupil radius, drawn uniformly from
    `radius_range`; opacities (0 = clear, 1 = opaque) from `opacity_range`.
    """
    out = np.array(mask, dtype=np.float32, copy=True)
    size = out.shape[0]
    pr = pupil_radius_px(size, fill)
    centers = _random_in_disk(rng, count, pr)
    radii = rng.uniform(*radius_range, count) * pr
    opac = rng.uniform(*opacity_range, count)
    for (cx, cy), rad, op in zip(centers, radii, opac):
        win, x, y = _window(size, cx, cy, rad + 1.0)
        cov = _coverage(np.hypot(x - cx, y - cy) - rad)
        out[win] *= (1.0 - op * cov).astype(np.float32)
    return out


def add_scratches(mask: np.ndarray, rng: np.random.Generator, count: int,
                  width: float = 0.01, opacity: float = 0.5,
                  fill: float = 1.0) -> np.ndarray:
    """Copy of `mask` with `count` straight scratches (float32).

    Each scratch is a segment through a random point of the pupil, random
    direction, length 0.3-1.5 pupil radii; `width` is a fraction of the
    pupil radius (at least ~1 px is resolved), `opacity` in [0, 1].
    """
    out = np.array(mask, dtype=np.float32, copy=True)
    size = out.shape[0]
    pr = pupil_radius_px(size, fill)
    centers = _random_in_disk(rng, count, pr)
    angles = rng.uniform(0.0, np.pi, count)
    halves = 0.5 * rng.uniform(0.3, 1.5, count) * pr
    half_w = 0.5 * width * pr
    for (cx, cy), ang, hl in zip(centers, angles, halves):
        win, x, y = _window(size, cx, cy, hl + half_w + 1.0)
        ux, uy = np.cos(ang), np.sin(ang)
        t = np.clip((x - cx) * ux + (y - cy) * uy, -hl, hl)
        d = np.hypot(x - cx - t * ux, y - cy - t * uy) - half_w
        out[win] *= (1.0 - opacity * _coverage(d)).astype(np.float32)
    return out


def defocus_phase(size: int, waves: float, fill: float = 1.0) -> np.ndarray:
    """exp(i 2 pi W rho^2), rho = r / pupil radius; (size, size) complex64."""
    x, y = _grid(size)
    rho2 = (x * x + y * y) / pupil_radius_px(size, fill) ** 2
    return np.exp(2j * np.pi * waves * rho2).astype(np.complex64)


def make_pupil(spec: ApertureSpec, defocus_waves: float | None = None) -> np.ndarray:
    """Complex pupil (size, size) complex64 built from `spec`.

    `defocus_waves` overrides spec.defocus_waves (used per wavelength).
    """
    mask = aperture_mask(spec.size, spec.blades, spec.roundness, spec.rotation, spec.fill)
    if spec.dust_count:
        mask = add_dust(mask, stream("aperture.dust", spec.seed), spec.dust_count, spec.dust_radius,
                        spec.dust_opacity, spec.fill)
    if spec.scratch_count:
        mask = add_scratches(mask, stream("aperture.scratches", spec.seed), spec.scratch_count,
                             spec.scratch_width, spec.scratch_opacity, spec.fill)
    waves = spec.defocus_waves if defocus_waves is None else defocus_waves
    if waves == 0.0:
        return mask.astype(np.complex64)
    return (mask * defocus_phase(spec.size, waves, spec.fill)).astype(np.complex64)
