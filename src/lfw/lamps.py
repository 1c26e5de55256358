"""Lamps in a photo: compact, very bright, clipped light sources, and their colour.

``--origin auto`` puts flares on an image's own lights. A lit wall, sunlit
leaves or a specular glint are bright too, so candidates are scored on what
makes a lamp a lamp rather than on brightness x area. A candidate is an
8-connected blob whose brightest channel is near saturation (linear >=
``CORE_LEVEL``), no larger than ``MAX_AREA_FRACTION`` of the frame; around
it lie square rings at r..2r+2, ..4r+6, ..8r+14, ..16r+30 px (r: core radius).

* **saturation**: the share of clipped channels in the core;
* **compactness**: core area over the circle of its 90th-percentile radius
  (a round lamp ~1, a ragged leaf much less; a thin streak does not count);
* **contrast**: core level over the second ring and over the darkest ring
  (geometric mean): a lamp at night is ~100x its surroundings, a lit wall ~2x;
* **halo**: how much brighter the first ring is than the second, relative to
  the core, on its darkest side (glow surrounds a lamp on every side; a
  neighbouring leaf lights one side, a lit panel around a glint none);
* **size**: cores beyond ``LAMP_RADIUS`` of the frame diagonal are less and
  less likely to be lamps (a window, a lit wall);
* **light**: core area plus the glow above the background, falling outward.

Score = product of the first five (each 0..1) x log2(1 + light) x
sqrt(log2(2 + area)). A core with no halo that is tiny (<= ``GLINT_AREA``
px) or thin (compactness < ``GLINT_COMPACTNESS``) is a specular glint and is
never a lamp. So is a core of radius under ``SMALL_CORE_RADIUS`` px unless
it has a halo and a glow in every direction (``SMALL_LAMP_GLOW``), in a dark
surround (its darker fifth <= ``SMALL_LAMP_BACKGROUND``) that is not leaf
green: teeth, a zipper, a cup handle, a leaf in daylight are glints. So is a
core with no halo in a lit or leaf-green surround (a clipped patch of a lit
surface or a leaf). A compact haloed blob beyond ``MAX_AREA_FRACTION`` still
counts: a lamp inside heavy glare clips into a large disc with glare falling
around it. A lamp's position is the centre of its core's widest part (which a
lit pole or a streak touching the core cannot move). The search runs on the image pooled to
at most ``WORK_SIZE`` px on the long side (a block is core if any of its
pixels is); positions and colours are measured at full resolution.

Positions are continuous pixels (column, row), pixel (r, c) having its centre
at (c + 0.5, r + 0.5), as everywhere in lfw. Colours are linear RGB.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import cv2
import numpy as np

from lfw.color.encode import decode_srgb8
from lfw.color.srgb import luminance, srgb8_to_linear_lut

#: Linear level (brightest channel) a pixel needs to be part of a light's core;
#: 0.9 is sRGB code ~243.
CORE_LEVEL = 0.9
#: A channel at or above this linear level (sRGB code 250) counts as clipped.
CLIP_LEVEL = 0.955
#: Blobs larger than this fraction of the frame are a white wall or an
#: overcast sky, not a light source.
MAX_AREA_FRACTION = 0.05
#: Detection works on the image pooled to at most this many px on the long side.
WORK_SIZE = 1024
#: Cores of at most this many full-resolution px without a halo are glints.
GLINT_AREA = 6
#: Halo level (0 = like the far ring, 1 = like the core) below which a tiny core is a glint.
GLINT_HALO = 0.08
#: A core with no halo and a compactness below this (a thin line of glare along
#: a panel edge or a wire) is a glint too, whatever its size.
GLINT_COMPACTNESS = 0.4
#: Halo level that counts as a full halo.
FULL_HALO = 0.15
#: Cores of a smaller radius (full-resolution px, 90th percentile) are lamps only with a
#: halo (``SMALL_LAMP_HALO``) on every side in a dark surround (a far lamp at night); in a lit scene (daylight, a
#: lit face, sunlit leaves) they are specular glints: teeth, a zipper, a cup handle, a leaf.
SMALL_CORE_RADIUS = 3.5
#: Halo level a small core needs on its darkest side to be a lamp.
SMALL_LAMP_HALO = 0.1
#: Glow (linear, above the surround's floor) a small core needs in every eighth of its second
#: ring: a lamp's glow reaches that far on every side, a glint's blur does not.
SMALL_LAMP_GLOW = 0.01
#: Level (linear, brightest channel; sRGB code ~56) that the darker fifth of a core's
#: surround (second to fourth ring) exceeds where it is lit: a glint on a surface, not a lamp.
SMALL_LAMP_BACKGROUND = 0.04
#: A small core whose first ring is greener than this times its red and its blue sits on a
#: leaf; a larger core without a halo needs a greener ring (a lamp's own light, mixed into
#: the leaves it lights, makes them less green).
SMALL_LEAF_GREEN = 1.4
LEAF_GREEN = 1.8
#: A blob larger than ``MAX_AREA_FRACTION`` still counts when it is this compact and has a
#: full halo: the clipped disc of a lamp in heavy glare, not a wall or the sky.
GLARE_COMPACTNESS = 0.7
#: Core / far-ring ratio that counts as full contrast.
FULL_CONTRAST = 10.0
#: Core radius, as a fraction of the frame diagonal, above which a core is
#: less and less likely to be a lamp (a lit wall, a window, the sky).
LAMP_RADIUS = 0.015
#: ... but never less than this many px (small frames).
MIN_LAMP_RADIUS = 5.0
#: Pixels across a core's surround that its floor, glow and greenness sample (a large core's
#: surround is read on a coarser grid).
SURROUND_SAMPLES = 64
#: Quantile (per channel) of the halo's and the background ring's pixels that gives their light.
HALO_QUANTILE = 0.1
#: Smallest measurable halo colour (linear light above the background).
MIN_HALO_LIGHT = 0.004


@dataclass(frozen=True)
class Lamp:
    """One detected light: position (continuous px), core radius (px), score, halo colour.

    ``color`` is the linear RGB of the halo just outside the clipped core
    (background removed), scaled so its largest channel is 1.
    """

    x: float
    y: float
    radius: float
    score: float
    color: tuple[float, float, float]

    def to_json(self) -> dict:
        return {"x": self.x, "y": self.y, "radius": round(self.radius, 3), "score": round(self.score, 4),
                "color": list(self.color)}


@dataclass
class _Candidates:
    """Per-blob features at working resolution (arrays indexed by candidate)."""

    label: np.ndarray
    cx: np.ndarray      # centroid, working px (continuous)
    cy: np.ndarray
    radius: np.ndarray  # enclosing radius, working px
    area: np.ndarray    # core area, full-resolution px
    score: np.ndarray
    glint: np.ndarray
    pixels: tuple           # full-resolution core pixels: rows, columns, blob label
    features: dict          # the score's factors, per candidate (for inspection)


def find_lamps(image_u8: np.ndarray, max_lamps: int = 1) -> list[Lamp]:
    """The image's lamps, best first: at most ``max_lamps`` distinct ones, possibly none.

    ``image_u8``: 8-bit sRGB, RGB (H, W, 3) or grey (H, W). Glints and large
    lit areas are never returned (see the module docstring).
    """
    if max_lamps <= 0:
        return []
    img = np.asarray(image_u8)
    if img.ndim == 2:
        img = np.repeat(img[:, :, None], 3, axis=2)
    if img.ndim != 3 or img.shape[2] < 3 or img.dtype != np.uint8 or min(img.shape[:2]) == 0:
        raise ValueError(f"find_lamps needs an 8-bit RGB image (H, W, 3), got {img.dtype} {img.shape}")
    img = img[:, :, :3]
    peak8 = np.maximum(np.maximum(img[:, :, 0], img[:, :, 1]), img[:, :, 2])
    core = peak8 >= _code(CORE_LEVEL)
    if not core.any():
        return []
    factor = max(1, math.ceil(max(core.shape) / WORK_SIZE))
    cand = _candidates(img, peak8, core, factor)
    if cand is None:
        return []
    order = sorted(range(len(cand.label)), key=lambda i: (-cand.score[i], int(cand.label[i])))
    chosen: list[int] = []
    for i in order:
        if cand.glint[i] or not cand.score[i] > 0:
            continue
        if any(math.hypot(cand.cx[i] - cand.cx[j], cand.cy[i] - cand.cy[j])
               < 2.0 * (cand.radius[i] + cand.radius[j]) + 2.0 for j in chosen):
            continue  # a piece of a lamp already chosen
        chosen.append(i)
        if len(chosen) == max_lamps:
            break
    out = []
    for i in chosen:
        x, y, r = _refine(img, cand.pixels, int(cand.label[i]))
        out.append(Lamp(x=x, y=y, radius=r, score=float(cand.score[i]), color=halo_color(img, x, y, r)))
    return out


def _code(level: float) -> int:
    """Smallest 8-bit sRGB code whose linear value is >= ``level``."""
    return int(np.searchsorted(srgb8_to_linear_lut(), np.float32(level)))


def _block_mean(a: np.ndarray, f: int) -> np.ndarray:
    """Mean over f x f blocks (float32; edge blocks padded with zeros)."""
    if f == 1:
        return a.astype(np.float32, copy=False)
    h, w = a.shape
    hh, ww = -(-h // f) * f, -(-w // f) * f
    a = np.pad(a.astype(np.float32, copy=False), ((0, hh - h), (0, ww - w)))
    return cv2.resize(a, (ww // f, hh // f), interpolation=cv2.INTER_AREA)


def _box_sum(integral: np.ndarray, x0, y0, x1, y1) -> tuple[np.ndarray, np.ndarray]:
    """(sum, pixel count) over boxes [x0, x1) x [y0, y1) (continuous px, rounded outward,
    clipped to the frame); vectorised over boxes, ``integral`` from cv2.integral."""
    h, w = integral.shape[0] - 1, integral.shape[1] - 1
    x0 = np.clip(np.floor(x0), 0, w).astype(np.int64)
    x1 = np.clip(np.ceil(x1), 0, w).astype(np.int64)
    y0 = np.clip(np.floor(y0), 0, h).astype(np.int64)
    y1 = np.clip(np.ceil(y1), 0, h).astype(np.int64)
    x1, y1 = np.maximum(x1, x0), np.maximum(y1, y0)
    s = integral[y1, x1] - integral[y0, x1] - integral[y1, x0] + integral[y0, x0]
    return s, ((x1 - x0) * (y1 - y0)).astype(np.float64)


def _ring_mean(integral, cx, cy, inner, outer) -> np.ndarray:
    """Mean over the square annulus between half-sizes ``inner`` and ``outer``."""
    s_out, a_out = _box_sum(integral, cx - outer, cy - outer, cx + outer, cy + outer)
    s_in, a_in = _box_sum(integral, cx - inner, cy - inner, cx + inner, cy + inner)
    return (s_out - s_in) / np.maximum(a_out - a_in, 1.0)


def _ring_area(integral, cx, cy, inner, outer) -> np.ndarray:
    """Pixels of the square annulus between half-sizes ``inner`` and ``outer`` inside the frame."""
    _, a_out = _box_sum(integral, cx - outer, cy - outer, cx + outer, cy + outer)
    _, a_in = _box_sum(integral, cx - inner, cy - inner, cx + inner, cy + inner)
    return np.maximum(a_out - a_in, 0.0)


def _side_means(integral, cx, cy, inner, outer) -> np.ndarray:
    """Means of the four bands (left, right, top, bottom) between half-sizes ``inner``
    and ``outer``: shape (4, n); NaN where a band lies outside the frame."""
    bands = [(cx - outer, cy - outer, cx - inner, cy + outer),   # left
             (cx + inner, cy - outer, cx + outer, cy + outer),   # right
             (cx - outer, cy - outer, cx + outer, cy - inner),   # top
             (cx - outer, cy + inner, cx + outer, cy + outer)]   # bottom
    out = []
    for x0, y0, x1, y1 in bands:
        s, a = _box_sum(integral, x0, y0, x1, y1)
        out.append(np.where(a > 0, s / np.maximum(a, 1.0), np.nan))
    return np.stack(out)


def _candidates(img, peak8, core, factor) -> _Candidates | None:
    """Blobs of the pooled core mask with their features and lamp score."""
    lut = srgb8_to_linear_lut()
    h, w = core.shape
    wh, ww = -(-h // factor), -(-w // factor)
    py, px = np.nonzero(core)                        # full-resolution core pixels
    block = (py // factor) * ww + px // factor
    w_core = np.zeros(wh * ww, np.uint8)
    w_core[block] = 1
    w_core = w_core.reshape(wh, ww)
    count, labels = cv2.connectedComponents(w_core, connectivity=8)
    if count <= 1:
        return None
    n = count
    plab = labels.ravel()[block]                     # blob of each core pixel
    area = np.bincount(plab, minlength=n).astype(np.float64)
    clipped = (img[py, px] >= _code(CLIP_LEVEL)).sum(axis=1) / 3.0
    sat = np.bincount(plab, weights=clipped, minlength=n) / np.maximum(area, 1.0)
    level = np.bincount(plab, weights=lut[peak8[py, px]], minlength=n) / np.maximum(area, 1.0)
    w_mean = _block_mean(cv2.LUT(peak8, lut), factor)
    ys, xs = np.nonzero(w_core)
    lab = labels[ys, xs]
    blocks = np.bincount(lab, minlength=n).astype(np.float64)
    cx = np.bincount(lab, weights=xs + 0.5, minlength=n) / np.maximum(blocks, 1.0)
    cy = np.bincount(lab, weights=ys + 0.5, minlength=n) / np.maximum(blocks, 1.0)
    dist = np.hypot(xs + 0.5 - cx[lab], ys + 0.5 - cy[lab])
    rmax = np.zeros(n)
    np.maximum.at(rmax, lab, dist)
    radius = rmax + 0.5
    # compactness against the 90th-percentile radius: a thin spur (a streak) does not count
    r90 = _percentile_by_label(lab, dist, n, 0.9)
    compact = np.clip(blocks / (np.pi * (r90 + 0.25) ** 2), 0.0, 1.0)
    integral = cv2.integral(w_mean.astype(np.float64))
    edges = [radius * (2.0 ** k) + 2.0 * (2.0 ** k - 1.0) for k in range(5)]  # r, 2r+2, 4r+6, 8r+14, 16r+30
    rings = np.stack([_ring_mean(integral, cx, cy, edges[k], edges[k + 1]) for k in range(4)])
    ring_px = np.stack([_ring_area(integral, cx, cy, edges[k], edges[k + 1]) for k in range(4)])
    rings = np.where(ring_px > 0, rings, np.nan)
    background = np.nanmin(np.where(np.isnan(rings), np.inf, rings), axis=0)
    background = np.where(np.isfinite(background), background, 0.0)
    # a halo surrounds the core on every side (a neighbouring leaf lights one side only)
    # and falls off outward (a lit wall around a glint does not)
    sides = _side_means(integral, cx, cy, edges[0], edges[1])
    near = np.nanmin(np.where(np.isnan(sides), np.inf, sides), axis=0)
    outer = np.where(np.isnan(rings[1]), background, rings[1])
    near = np.where(np.isfinite(near), near, outer)
    halo = np.clip((near - outer) / np.maximum(level - outer, 1e-3), 0.0, 1.0)
    local = _contrast(level, rings[1])
    wide = _contrast(level, background)
    contrast = np.sqrt(np.where(np.isnan(local), wide, local) * wide)
    # light of the core plus the glow above the background, full-resolution px x level
    # (running minimum outward: only glow that falls off counts, not a lit wall further out)
    falling = np.minimum.accumulate(np.where(np.isnan(rings), np.inf, rings), axis=0)
    glow = np.where(np.isfinite(falling), np.clip(falling - background, 0.0, None), 0.0)
    flux = area + np.sum(glow * ring_px, axis=0) * factor * factor
    haloed = np.clip(halo / FULL_HALO, 0.0, 1.0)
    core_radius = (r90 + 0.5) * factor               # full-resolution px
    lampness = (contrast * compact * (0.5 + 0.5 * sat) * (0.2 + 0.8 * haloed)
                * _size_penalty(core_radius, math.hypot(h, w)))
    score = lampness * np.log2(1.0 + flux) * np.sqrt(np.log2(2.0 + area))
    keep = np.arange(1, n)
    max_blocks = MAX_AREA_FRACTION * w_core.size
    glare_disc = (compact >= GLARE_COMPACTNESS) & (halo >= FULL_HALO)
    keep = keep[((blocks[keep] <= max_blocks) | glare_disc[keep]) & (area[keep] > 0)]
    if keep.size == 0:
        return None
    glint = (halo < GLINT_HALO) & ((area <= GLINT_AREA) | (compact < GLINT_COMPACTNESS))
    # a lit surround: even its darker pixels (the 20th percentile from the second ring to
    # the fourth) are bright; a lamp at night has dark sky between the leaves or walls it
    # lights, a glint on a face, a cup or a table has none
    small = core_radius < SMALL_CORE_RADIUS
    # the costlier surround measures, only where the cheaper tests leave the question open
    asked = ((small & (halo >= SMALL_LAMP_HALO)) | (halo < GLINT_HALO)) & ~glint & (blocks <= max_blocks)
    asked[0] = False                                 # label 0: the frame outside every core
    floor, glow = _surround(w_mean, cx, cy, edges, asked)
    lit_surround = floor > SMALL_LAMP_BACKGROUND
    green = _greenness(img, factor, cx, cy, edges, asked)
    glint |= small & ((halo < SMALL_LAMP_HALO) | (glow < SMALL_LAMP_GLOW) | lit_surround | (green > SMALL_LEAF_GREEN))
    glint |= (halo < GLINT_HALO) & (lit_surround | (green > LEAF_GREEN))  # a clipped patch of a lit surface or a leaf
    c = _Candidates(label=keep, cx=cx[keep], cy=cy[keep], radius=radius[keep], area=area[keep],
                    score=score[keep], glint=glint[keep], pixels=(py, px, plab),
                    features={"saturation": sat[keep], "compactness": compact[keep], "halo": halo[keep],
                              "contrast": contrast[keep], "light": flux[keep], "lampness": lampness[keep],
                              "r90": r90[keep], "rings": rings[:, keep].T, "background": background[keep],
                              "level": level[keep], "floor": floor[keep], "glow": glow[keep]})
    return c


def _surround(level, cx, cy, edges, which, q=0.2) -> tuple[np.ndarray, np.ndarray]:
    """Per candidate of ``which`` (0 elsewhere), from ``level`` (working px):

    * floor: the ``q`` quantile of the square annulus from the second ring to the fourth
      (``edges[1]`` to ``edges[3]``): how dark the darker part of the surround is;
    * glow: the dimmest of eight sectors of the second ring (``edges[1]`` to ``edges[2]``)
      less the floor: light that surrounds the core on every side, beyond a lens's blur.
    """
    h, w = level.shape
    floor, glow = np.zeros(len(cx)), np.zeros(len(cx))
    for i in np.flatnonzero(which):
        outer = edges[3][i]
        x0, x1 = max(0, int(cx[i] - outer)), min(w, int(math.ceil(cx[i] + outer)))
        y0, y1 = max(0, int(cy[i] - outer)), min(h, int(math.ceil(cy[i] + outer)))
        if x1 <= x0 or y1 <= y0:
            continue
        step = max(1, (x1 - x0) // SURROUND_SAMPLES)   # a large core's surround, sampled
        yy, xx = np.mgrid[y0:y1:step, x0:x1:step]
        dx, dy = xx + 0.5 - cx[i], yy + 0.5 - cy[i]
        cheb = np.maximum(np.abs(dx), np.abs(dy))
        patch = level[y0:y1:step, x0:x1:step]
        around = cheb >= edges[1][i]
        if not around.any():
            continue
        floor[i] = float(np.quantile(patch[around], q))
        ring = around & (cheb < edges[2][i])
        sector = ((np.arctan2(dy, dx) + np.pi) * (4.0 / np.pi)).astype(np.int64) % 8
        sums = np.bincount(sector[ring], weights=patch[ring], minlength=8)
        counts = np.bincount(sector[ring], minlength=8)
        seen = counts > 0
        glow[i] = float(np.min(sums[seen] / counts[seen])) - floor[i] if seen.any() else 0.0
    return floor, glow


def _greenness(img, factor, cx, cy, edges, which) -> np.ndarray:
    """Green over the larger of red and blue (linear) in the first ring around each core of
    ``which`` (0 elsewhere), measured on the full-resolution ``img``: leaf green is
    ~1.5-2.5, a lamp lights its surround in its own colour (a white or bluish LED ~1,
    sodium < 1)."""
    out = np.zeros(len(cx))
    lut = srgb8_to_linear_lut()
    h, w = img.shape[:2]
    for i in np.flatnonzero(which):
        x, y = cx[i] * factor, cy[i] * factor
        inner, outer = edges[0][i] * factor, edges[1][i] * factor
        x0, x1 = max(0, int(x - outer)), min(w, int(math.ceil(x + outer)))
        y0, y1 = max(0, int(y - outer)), min(h, int(math.ceil(y + outer)))
        if x1 <= x0 or y1 <= y0:
            continue
        step = max(1, (x1 - x0) // SURROUND_SAMPLES)
        yy, xx = np.mgrid[y0:y1:step, x0:x1:step]
        ring = np.maximum(np.abs(xx + 0.5 - x), np.abs(yy + 0.5 - y)) >= inner
        if ring.any():
            r, g, b = lut[img[y0:y1:step, x0:x1:step][ring]].mean(axis=0)
            out[i] = g / max(r, b, 1e-6)
    return out


def _size_penalty(radius_px, diagonal) -> np.ndarray:
    """1 for cores up to ``LAMP_RADIUS`` of the frame diagonal, then falling as 1 / radius**2."""
    limit = max(MIN_LAMP_RADIUS, LAMP_RADIUS * diagonal)
    return np.minimum(1.0, limit / np.maximum(radius_px, 1e-6)) ** 2


def _contrast(level, around) -> np.ndarray:
    """0.02..1: log of core level over its surroundings, 1 at ``FULL_CONTRAST``."""
    with np.errstate(invalid="ignore"):
        return np.clip(np.log(np.maximum(level, 1e-6) / (around + 2e-3)) / math.log(FULL_CONTRAST), 0.02, 1.0)


def _percentile_by_label(lab, values, n, q) -> np.ndarray:
    """Per-label ``q`` quantile (nearest rank) of ``values``; 0 for empty labels."""
    order = np.lexsort((values, lab))
    counts = np.bincount(lab, minlength=n)
    starts = np.concatenate(([0], np.cumsum(counts)[:-1]))
    out = np.zeros(n)
    have = counts > 0
    pick = starts[have] + np.floor(q * (counts[have] - 1)).astype(np.int64)
    out[have] = values[order][pick]
    return out


def _refine(img, pixels, label) -> tuple[float, float, float]:
    """Full-resolution centre (continuous px) and radius (px) of the core pixels of blob ``label``.

    A round core: its luminance-weighted centroid and enclosing radius. A core much longer
    than it is wide (a lamp whose clipped glare touches a lit pole or a streak): the
    centroid of its widest part (where the distance to its edge is within 80 % of the
    largest), and the 90th-percentile radius around it.
    """
    py, px, plab = pixels
    mine = plab == label
    ys, xs = py[mine], px[mine]
    wgt = luminance(decode_srgb8(img[ys, xs][None])[0]).astype(np.float64) + 1e-6
    x = float(np.sum(wgt * (xs + 0.5)) / wgt.sum())
    y = float(np.sum(wgt * (ys + 0.5)) / wgt.sum())
    dist = np.hypot(xs + 0.5 - x, ys + 0.5 - y)
    r = float(np.max(dist)) + 0.5
    y0, x0 = int(ys.min()), int(xs.min())
    mask = np.zeros((int(ys.max()) - y0 + 3, int(xs.max()) - x0 + 3), np.uint8)
    mask[ys - y0 + 1, xs - x0 + 1] = 1
    depth = cv2.distanceTransform(mask, cv2.DIST_L2, 5)[ys - y0 + 1, xs - x0 + 1]
    widest = float(depth.max())
    if widest >= 3.0 and r > 1.3 * (widest + 1.0):
        ridge = depth >= 0.8 * widest
        x = float(np.mean(xs[ridge] + 0.5))
        y = float(np.mean(ys[ridge] + 0.5))
        dist = np.hypot(xs + 0.5 - x, ys + 0.5 - y)
        r = min(r, float(np.quantile(dist, 0.9)) + 0.5)
    return x, y, r


def halo_color(image_u8: np.ndarray, x: float, y: float, radius: float) -> tuple[float, float, float]:
    """Linear RGB of the light around a core at (x, y) of ``radius`` px, max channel 1.

    Per channel, the lower decile of the unclipped pixels of each 1 px shell ``r + 1``
    to ``3 r + 6`` px from the centre, averaged over the shells, less the lower decile
    of a background ring (``4 r + 4`` to ``6 r + 8`` px): the lamp's glow lies all round
    it, a surface it lights (green leaves, a wall) only on some sides, so a shell's lower
    decile is the glow's, and a white LED in front of a tree it lights stays white.
    With no measurable halo (a hard-edged clipped disc) the core's own colour (white
    when it clipped).
    """
    h, w = image_u8.shape[:2]
    outer = 6.0 * radius + 8.0
    x0, x1 = max(0, int(x - outer)), min(w, int(math.ceil(x + outer)) + 1)
    y0, y1 = max(0, int(y - outer)), min(h, int(math.ceil(y + outer)) + 1)
    patch = decode_srgb8(np.ascontiguousarray(image_u8[y0:y1, x0:x1, :3])).reshape(-1, 3)
    yy, xx = np.mgrid[y0:y1, x0:x1]
    d = np.hypot(xx + 0.5 - x, yy + 0.5 - y).ravel()
    unclipped = patch.max(axis=1) < CLIP_LEVEL
    halo = unclipped & (d >= radius + 1.0) & (d <= 3.0 * radius + 6.0)
    ring = (d >= 4.0 * radius + 4.0) & (d <= outer)
    coreish = d <= radius
    rgb = None
    if halo.sum() >= 3:
        shell = np.floor(d[halo] - (radius + 1.0)).astype(np.int64)   # 1 px shells outward
        pix = patch[halo]
        light = np.zeros(3)
        for k in np.unique(shell):
            light += np.quantile(pix[shell == k], HALO_QUANTILE, axis=0)
        light /= len(np.unique(shell))
        if ring.any():
            light = light - np.quantile(patch[ring], HALO_QUANTILE, axis=0)
        light = np.clip(light, 0.0, None)
        if light.max() >= MIN_HALO_LIGHT:
            rgb = light
    if rgb is None:
        rgb = patch[coreish].mean(axis=0) if coreish.any() else np.ones(3)
    top = float(np.max(rgb))
    if not top > 0:
        return (1.0, 1.0, 1.0)
    return tuple(round(float(c) / top, 4) for c in rgb)
