"""Numba kernels of LIGHT_SOURCE's disc and bloom (compiled half of
:func:`lfw.render.elements.light_source.lamp_draw`)."""
from __future__ import annotations

import numpy as np

from lfw.jit import njit


def elliptic_radius(xs, ys, cx, cy, unit, c, s, sx, sy, out):
    """out[i, j] = |(u / sx, v / sy)| with (u, v) the offset of (xs[j], ys[i]) px from
    (cx, cy) px, in units, y up, turned by the angle of cosine c and sine s (all
    float32, in the order of ``_grid.offsets_units``, ``_grid.rotate`` and NumPy)."""
    for i in range(np.uint64(ys.size)):
        dy = (cy - ys[i]) / unit
        row = out[i]
        for j in range(np.uint64(xs.size)):
            dx = (xs[j] - cx) / unit
            u = dx * c + dy * s
            v = -dx * s + dy * c
            a = u / sx
            b = v / sy
            row[j] = np.sqrt(a * a + b * b)


elliptic_radius = njit(elliptic_radius)


def lamp_add(pixels, r, rn, reach, inner_end, inner_span, outer, white, color, colored):
    """LIGHT_SOURCE's profile added into ``pixels`` (float32, the order of
    ``light_source.profiles``, ``_inner_weight`` and two ``add_rgb``): core =
    1 / (1 + rn^2) and halo = 1 / (1 + rn) windowed by (1 - (r / reach)^2)^2,
    weighted by the inner hand-over (smoothstep of (inner_end - r) / inner_span;
    1 minus it when ``outer``), times
    ``white`` and (when ``coloured``) ``colour``; rn = r ** n, from NumPy."""
    one, zero = np.float32(1.0), np.float32(0.0)
    for i in range(np.uint64(r.shape[0])):
        prow, rrow, nrow = pixels[i], r[i], rn[i]
        for j in range(np.uint64(r.shape[1])):
            x = rrow[j]
            p = nrow[j]
            halo = one / (one + p)
            core = one / (one + p * p)
            t = min(max(x / reach, zero), one)
            window = one - t * t
            window = window * window
            core = core * window
            halo = halo * window
            t = min(max((inner_end - x) / inner_span, zero), one)
            w = t * t * (np.float32(3.0) - np.float32(2.0) * t)
            if outer:
                w = one - w
            cw = core * w
            for ch in range(3):
                if white[ch] != 0:
                    prow[j, ch] += cw * white[ch]
            if colored:
                hw = halo * w
                for ch in range(3):
                    if color[ch] != 0:
                        prow[j, ch] += hw * color[ch]


lamp_add = njit(lamp_add)
