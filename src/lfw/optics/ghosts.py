"""Paraxial layout of two-reflection lens ghosts (after Lee & Eisemann 2013).

Every ordered pair (i < j) of reflecting surfaces (surfaces where the
index changes) gives one ghost: light enters at surface 0, reflects
backward at surface j, forward again at surface i, and reaches the sensor,
placed at the d-line paraxial back focal distance.  A ray is (y, u) with
u = tan(field angle); sensor positions are linear in u:

    y_sensor = A y0 + B u          (A, B: the ghost path's 2x2 matrix)

The beam that reaches the sensor is bounded by the clear apertures it
meets: the aperture stop (radius set by the f-number, met once or three
times) and every surface's semi_aperture.  The tightest one (smallest
footprint at the entrance) is taken as the ghost's pupil, a disk of radius
rho = r / |a| centred at y0 = -(b / a) u (a, b: matrix entrance -> that
surface, r its clear radius).  Hence centre = (B - A b / a) u and radius =
|A| rho (mm).

Energy is relative to the light entering the lens's entrance pupil (the
direct image's beam, bounded the same way): R_i R_j (product of the
transmittances of every surface passed) (rho / rho_main)^2.  While the
stop bounds both beams it does not depend on the f-number.  The ghost's
irradiance is energy / (pi radius^2).  Off-axis (non-paraxial) effects,
e.g. vignetting that grows with the field angle, are ignored.
"""

from __future__ import annotations

import functools
import math
from typing import NamedTuple

import numpy as np

from lfw.streams import stream

from .coating import MULTI_LAYER, stack_reflectance
from .lens import (
    D_LINE_NM,
    Lens,
    LensError,
    back_focal_distance,
    beyond_float_range,
    effective_focal_length,
    load_lens,
    refractive_index,
)

RGB_WAVELENGTHS = (610.0, 550.0, 465.0)
MGF2_INDEX = 1.38
COATING_DESIGN_NM = 550.0


class GhostLayout(NamedTuple):
    """Ghosts on the sensor; n = n_ghosts, w = n_wavelengths (float32 arrays).

    pairs (n, 2) int: reflecting surfaces (i, j); wavelengths (w,) nm;
    centres (n, w, 2) mm from the optical axis (x, y, same axes as the
    field angle); radii (n, w) mm; energies (n, w) fraction of the light
    entering the pupil; limits (n, w) int: surface whose clear aperture
    bounds the ghost's beam (== lens.stop_surface when the stop does);
    flipped (n, w) bool: the aperture's image is point-inverted (rotate the
    aperture shape by 180 degrees for the sprite).  pairs and wavelengths
    are shared read-only arrays.
    """

    pairs: np.ndarray
    wavelengths: np.ndarray
    centers: np.ndarray
    radii: np.ndarray
    energies: np.ndarray
    limits: np.ndarray
    flipped: np.ndarray


def thin_film_reflectance(n1, n2, wavelength_nm, coating_index: float | None = MGF2_INDEX,
                          design_nm: float = COATING_DESIGN_NM) -> np.ndarray:
    """Normal-incidence reflectance between media n1 and n2.

    An air/glass interface (one side n = 1) carries a single quarter-wave
    layer (optical thickness design_nm / 4, index `coating_index`) on the
    glass; glass/glass (cemented) interfaces and coating_index=None are bare
    Fresnel ((n1 - n2) / (n1 + n2))^2.  Same value from either side.
    """
    n1, n2, wl = np.broadcast_arrays(*(np.asarray(v, dtype=np.float64)
                                       for v in (n1, n2, wavelength_nm)))
    bare = ((n1 - n2) / (n1 + n2)) ** 2
    if coating_index is None:
        return bare
    air = np.isclose(np.minimum(n1, n2), 1.0)
    glass = np.maximum(n1, n2)
    nc = float(coating_index)
    r01 = (1.0 - nc) / (1.0 + nc)
    r12 = (nc - glass) / (nc + glass)
    phase = np.exp(-1j * np.pi * design_nm / wl)  # exp(-2i delta), delta = pi/2 at design
    coated = np.abs((r01 + r12 * phase) / (1.0 + r01 * r12 * phase)) ** 2
    return np.where(air & (n1 != n2), coated, bare)


def reflecting_surfaces(lens: Lens) -> tuple:
    """Indices of surfaces where the (d-line) index changes."""
    n = [1.0] + [s.n_d for s in lens.surfaces]
    return tuple(k for k in range(len(lens.surfaces)) if n[k] != n[k + 1])


def ghost_pairs(lens: Lens) -> np.ndarray:
    """(C(k, 2), 2) int array of reflecting-surface pairs (i, j), i < j."""
    refl = reflecting_surfaces(lens)
    pairs = [(a, b) for ia, a in enumerate(refl) for b in refl[ia + 1:]]
    return np.array(pairs, dtype=np.int64).reshape(-1, 2)


# Batched 2x2 builders: arrays of shape (w, 2, 2), one per wavelength.
def _t(d, w):
    m = np.zeros((w, 2, 2))
    m[:, 0, 0] = m[:, 1, 1] = 1.0
    m[:, 0, 1] = d
    return m


def _r(radius, n1, n2):
    m = np.zeros((n1.size, 2, 2))
    m[:, 0, 0] = 1.0
    m[:, 1, 0] = 0.0 if radius == 0 else (n1 - n2) / (n2 * radius)
    m[:, 1, 1] = n1 / n2
    return m


def _l(radius, w):
    m = np.zeros((w, 2, 2))
    m[:, 0, 0] = m[:, 1, 1] = 1.0
    m[:, 1, 0] = 0.0 if radius == 0 else 2.0 / radius
    return m


def _path(lens: Lens, n: np.ndarray, pair, sensor_mm: float):
    """Matrix entrance -> sensor, and (surface, matrix entrance -> surface)
    for every surface the path meets (before it refracts or reflects)."""
    s, w = lens.surfaces, n.shape[1]
    m = np.broadcast_to(np.eye(2), (w, 2, 2)).copy()
    hits = []
    i, j = (len(s), len(s)) if pair is None else pair
    for k in range(min(j + 1, len(s))):  # forward to j (or through), reflect at j
        if k:
            m = _t(s[k - 1].thickness, w) @ m
        hits.append((k, m))
        m = (_r(s[k].radius, n[k], n[k + 1]) if k < j else _l(s[j].radius, w)) @ m
    if pair is not None:
        for k in range(j - 1, i - 1, -1):  # backward to i (unfolded: radii flip)
            m = _t(s[k].thickness, w) @ m
            hits.append((k, m))
            m = (_r(-s[k].radius, n[k + 1], n[k]) if k > i else _l(-s[i].radius, w)) @ m
        for k in range(i + 1, len(s)):  # forward to the last surface
            m = _t(s[k - 1].thickness, w) @ m
            hits.append((k, m))
            m = _r(s[k].radius, n[k], n[k + 1]) @ m
    return _t(sensor_mm, w) @ m, hits


def _indices(lens: Lens, wl: np.ndarray) -> np.ndarray:
    return np.stack([np.ones_like(wl)] + [refractive_index(s.n_d, s.abbe, wl)
                                          for s in lens.surfaces])


def ghost_matrices(lens: Lens, wavelengths=RGB_WAVELENGTHS) -> np.ndarray:
    """(n_ghosts, n_wl, 2, 2) float64 paraxial matrices entrance -> sensor."""
    n = _indices(lens, np.atleast_1d(np.asarray(wavelengths, dtype=np.float64)))
    bfd = back_focal_distance(lens)
    return np.stack([_path(lens, n, tuple(p), bfd)[0] for p in ghost_pairs(lens)])


def checked_lens(name_or_path) -> Lens:
    """:func:`lfw.optics.lens.load_lens`, and a LensError unless every ghost path's
    ray-transfer matrix (each wavelength) is finite."""
    lens = load_lens(name_or_path)
    if not _ghost_paths_finite(lens):
        raise LensError(beyond_float_range(lens.path or lens.name))
    return lens


@functools.lru_cache(maxsize=64)
def _ghost_paths_finite(lens: Lens) -> bool:
    with np.errstate(all="ignore"):
        return bool(np.isfinite(ghost_matrices(lens)).all())


@functools.lru_cache(maxsize=64)
def _stop_height_per_entrance_height(lens: Lens) -> float:
    n = _indices(lens, np.array([D_LINE_NM]))
    return abs(_path(lens, n, None, 0.0)[1][lens.stop_surface][1][0, 0, 0])


def stop_radius_mm(lens: Lens, f_number: float) -> float:
    """Physical stop radius (mm) giving entrance pupil EFL / (2 N) (d-line)."""
    return _stop_height_per_entrance_height(lens) * effective_focal_length(lens) / (2.0 * f_number)


def _hit_arrays(lens: Lens, hits):
    """(c, w) |a|, b sign(a), sign(a) of each crossing; (c,) clear radius
    (NaN = the stop) and surface index."""
    a = np.stack([m[:, 0, 0] for _, m in hits])
    sign = np.where(a < 0, -1.0, 1.0)
    b = np.stack([m[:, 0, 1] for _, m in hits])
    clear = np.array([np.nan if k == lens.stop_surface else lens.surfaces[k].semi_aperture
                      for k, _ in hits])
    surf = np.array([k for k, _ in hits])
    return np.abs(a), b * sign, sign, clear, surf


def surface_designs(count: int, design_nm: float, spread_nm: float, seed: int) -> np.ndarray:
    """Design wavelength (nm) of each surface's coating: design_nm +- spread_nm, seeded."""
    if spread_nm <= 0:
        return np.full(count, float(design_nm))
    u = stream("coating.designs", seed).uniform(-1.0, 1.0, count)
    return float(design_nm) + float(spread_nm) * u


def surface_reflectances(lens: Lens, n: np.ndarray, wl: np.ndarray, coating_index, design_nm: float,
                         coating: str = "single", spread_nm: float = 0.0, seed: int = 0) -> np.ndarray:
    """(surfaces, w) reflectance of every surface at the wavelengths.

    coating "single": one quarter-wave layer of ``coating_index`` (None: bare
    glass); "multi": the three-layer stack of ``lfw.optics.coating``.  Each
    air/glass surface's design wavelength is ``design_nm`` spread by
    ``spread_nm`` (seeded), so different surface pairs leave different
    residual colours; cemented surfaces stay bare Fresnel.  The multi-layer
    residual varies fast with the wavelength, so each wavelength stands for
    its band (+-40 nm or half the spacing) and the band's mean is taken.
    """
    designs = surface_designs(len(lens.surfaces), design_nm, spread_nm, seed)
    rows = []
    for k in range(len(lens.surfaces)):
        n1, n2 = n[k], n[k + 1]
        if coating == "multi" and coating_index is not None and np.isclose(min(n1[0], n2[0]), 1.0) \
                and n1[0] != n2[0]:
            # each wavelength stands for its colour channel's band: average over it
            half = min(40.0, 0.5 * float(np.min(np.abs(np.diff(np.sort(wl)))))) if wl.size > 1 else 0.0
            band = wl[:, None] + np.linspace(-half, half, 5)[None, :]
            rows.append(stack_reflectance(MULTI_LAYER, np.maximum(n1, n2)[:, None], band, designs[k]).mean(1))
        else:
            rows.append(thin_film_reflectance(n1, n2, wl, coating_index, designs[k]))
    return np.stack(rows)


@functools.lru_cache(maxsize=64)
def _geometry(lens: Lens, wavelengths: tuple):
    """Ray-transfer coefficients of every ghost path: depend on the lens and wavelengths only."""
    wl = np.asarray(wavelengths, dtype=np.float64)
    w = wl.size
    n = _indices(lens, wl)
    bfd = back_focal_distance(lens)
    _, main_hits = _path(lens, n, None, bfd)
    main = _hit_arrays(lens, main_hits)
    pairs = ghost_pairs(lens)
    g_count = len(pairs)
    c_max = 3 * len(lens.surfaces)
    big_a = np.empty((g_count, w))
    big_b = np.empty((g_count, w))
    hit_a = np.zeros((g_count, c_max, w))  # |a| = 0: padding, never limits
    hit_b = np.zeros((g_count, c_max, w))
    hit_s = np.ones((g_count, c_max, w))
    clear = np.full((g_count, c_max), np.inf)
    surf = np.full((g_count, c_max), -1)
    passes = np.zeros((g_count, len(lens.surfaces)))  # transmissions per surface
    for g, (i, j) in enumerate(pairs):
        m, hits = _path(lens, n, (i, j), bfd)
        a, b, sg, c, k = _hit_arrays(lens, hits)
        c_n = len(k)
        hit_a[g, :c_n], hit_b[g, :c_n], hit_s[g, :c_n] = a, b, sg
        clear[g, :c_n], surf[g, :c_n] = c, k
        big_a[g], big_b[g] = m[:, 0, 0], m[:, 0, 1]
        passes[g, :j] = 1.0  # in through 0..j-1 (i included, before it reflects)
        passes[g, i + 1:j] = 3.0  # ... and back and forth between i and j
        passes[g, j + 1:] = 1.0  # out through j+1..end
    out = (pairs, wl.astype(np.float32), big_a, big_b, hit_a, hit_b, hit_s, clear, surf, passes, n, main)
    for arr in out[:-1]:
        arr.setflags(write=False)
    return out


@functools.lru_cache(maxsize=256)
def _coefficients(lens: Lens, wavelengths: tuple, coating_index, design_nm: float,
                  coating: str = "single", spread_nm: float = 0.0, seed: int = 0):
    """Everything that depends neither on field angle nor on f-number."""
    (pairs, wl32, big_a, big_b, hit_a, hit_b, hit_s, clear, surf, passes, n,
     main) = _geometry(lens, wavelengths)
    wl = np.asarray(wavelengths, dtype=np.float64)
    refl = surface_reflectances(lens, n, wl, coating_index, design_nm, coating, spread_nm, seed)
    log_t = np.log(np.maximum(1.0 - refl, 1e-300))  # (surfaces, w)
    rt = refl[pairs[:, 0]] * refl[pairs[:, 1]] * np.exp(passes @ log_t)
    rt.setflags(write=False)
    return (pairs, wl32, big_a, big_b, hit_a, hit_b, hit_s, clear, surf, rt, main)


def _pupil(a, clear, r_stop):
    """Tightest entrance footprint: radius (.., w) and winning crossing."""
    lim = np.where(np.isnan(clear), r_stop, clear)[..., None]
    with np.errstate(divide="ignore", invalid="ignore"):
        rho = np.where(a > 0, lim / a, np.inf)
    idx = np.argmin(rho, axis=-2)
    return np.take_along_axis(rho, idx[..., None, :], axis=-2)[..., 0, :], idx


def layout_ghosts(lens: Lens, field_angle_xy, f_number: float | None = None,
                  wavelengths=RGB_WAVELENGTHS, coating_index: float | None = MGF2_INDEX,
                  coating_design_nm: float = COATING_DESIGN_NM, coating: str = "single",
                  coating_spread_nm: float = 0.0, coating_seed: int = 0) -> GhostLayout:
    """Ghost centres, radii and energies on the sensor for one light.

    field_angle_xy: (2,) radians (x, y) of the light (see
    pixel_to_field_angle); f_number: defaults to the lens's; wavelengths in
    nm; coating "single" or "multi" with per-surface design wavelengths
    spread by coating_spread_nm (see surface_reflectances).  Per-lens work
    is cached.
    """
    f_number = lens.f_number if f_number is None else float(f_number)
    if f_number <= 0:
        raise ValueError(f"f_number must be > 0, got {f_number}")
    wl = tuple(float(v) for v in np.atleast_1d(wavelengths))
    ci = None if coating_index is None else float(coating_index)
    (pairs, wls, big_a, big_b, hit_a, hit_b, hit_s, clear, surf, rt,
     main) = _coefficients(lens, wl, ci, float(coating_design_nm), str(coating),
                           float(coating_spread_nm), int(coating_seed))
    r_stop = stop_radius_mm(lens, f_number)
    rho_main, _ = _pupil(main[0], main[3], r_stop)  # (w,)
    rho, idx = _pupil(hit_a, clear, r_stop)  # (g, w)
    a = np.take_along_axis(hit_a, idx[:, None, :], axis=1)[:, 0, :]
    b = np.take_along_axis(hit_b, idx[:, None, :], axis=1)[:, 0, :]
    sign = np.take_along_axis(hit_s, idx[:, None, :], axis=1)[:, 0, :]
    gain = big_b - big_a * b / a  # sensor mm per unit tan(angle)
    u = np.tan(np.asarray(field_angle_xy, dtype=np.float64).reshape(2))
    return GhostLayout(
        pairs=pairs,
        wavelengths=wls,
        centers=(gain[:, :, None] * u).astype(np.float32),
        radii=(np.abs(big_a) * rho).astype(np.float32),
        energies=(rt * (rho / rho_main) ** 2).astype(np.float32),
        limits=np.take_along_axis(surf, idx, axis=1),
        flipped=(big_a * sign) < 0,
    )


def ghost_intensities(radii, energies, min_radius_mm: float = 1e-3) -> np.ndarray:
    """Irradiance (energy per mm^2) = energy / (pi r^2), r >= min_radius_mm."""
    r = np.maximum(np.asarray(radii, dtype=np.float64), min_radius_mm)
    return (np.asarray(energies, dtype=np.float64) / (math.pi * r * r)).astype(np.float32)


def pixel_to_field_angle(px, py, width: int, height: int, focal_length_mm: float,
                         sensor_width_mm: float = 36.0) -> np.ndarray:
    """Field angle (radians, (..., 2)) of a light imaged at pixel (px, py).

    Pixel coordinates are continuous, (0, 0) = top-left corner of the image,
    centre (width / 2, height / 2); square pixels, the sensor width maps to
    the image width.  Axes follow the image (x right, y down), and the angle
    is defined so the direct image lands at (px, py): tan(angle) =
    sensor offset / focal_length_mm (use effective_focal_length(lens)).
    """
    mm_per_px = sensor_width_mm / float(width)
    x = (np.asarray(px, dtype=np.float64) - width / 2.0) * mm_per_px
    y = (np.asarray(py, dtype=np.float64) - height / 2.0) * mm_per_px
    return np.stack(np.broadcast_arrays(np.arctan(x / focal_length_mm),
                                        np.arctan(y / focal_length_mm)), axis=-1)


def sensor_mm_to_pixel(xy_mm, width: int, height: int,
                       sensor_width_mm: float = 36.0) -> np.ndarray:
    """Sensor position(s) (..., 2) mm -> pixel (column, row), same frame as
    pixel_to_field_angle.  Divide a radius in mm by sensor_width_mm / width."""
    xy = np.asarray(xy_mm, dtype=np.float64)
    px_per_mm = float(width) / sensor_width_mm
    return np.stack([xy[..., 0] * px_per_mm + width / 2.0,
                     xy[..., 1] * px_per_mm + height / 2.0], axis=-1)
