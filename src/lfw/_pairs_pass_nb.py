"""Numba kernels of the fused ``--pairs`` pass (compiled half of :mod:`lfw.pairs_pass`)."""
from __future__ import annotations

import numpy as np

from lfw.color._encode_nb import DECODE, code16, code32, code64
from lfw.io._png_nb import adler_bytes, adler_zeros
from lfw.jit import njit
from lfw.render._canvas_pass_nb import add_patch_rows, blend, row_patched, row_spans


def flare16_mask(values, width, out, row_offsets, png, mask, table, thresholds, base, shift, weights, limit):
    """One pass over a flare layer (float32 RGB pixels, flat, ``width`` per
    row): its 16-bit sRGB codes (as ``encode16_flat``) stored in ``out``
    (uint16) from ``row_offsets[y]`` for row y: with ``png`` in RGB order and
    byte-swapped (big-endian on this little-endian machine), else in BGR
    order; ``mask`` 255 where the float32 luminance ``(r * wr + g * wg) + b * wb``
    is >= ``limit``, else 0. Returns, for ``png``, the zlib Adler-32 of the
    rows as the file holds them (a filter byte 0, then the big-endian
    samples), else 1."""
    bits = values.view(np.int32)
    top = np.int32(table.size - 1)
    wr, wg, wb = weights[0], weights[1], weights[2]
    a = np.int64(1)
    b = np.int64(0)
    for y in range(row_offsets.size):
        row = row_offsets[y]
        p0 = y * width
        b += a  # the row's filter byte, 0
        for x in range(width):
            i = 3 * (p0 + x)
            lum = values[i] * wr + values[i + 1] * wg
            lum = lum + values[i + 2] * wb
            mask[p0 + x] = 255 if lum >= limit else 0
            o = row + 3 * x
            for ch in range(3):
                k = min(max((bits[i + ch] >> shift) - base, np.int32(0)), top)
                c = np.int32(table[k])
                v = values[i + ch]
                c += np.int32(v >= thresholds[c + np.int32(1)])
                if v != v:
                    c = 0
                if png:
                    out[o + ch] = ((c & 0xFF) << 8) | (c >> 8)
                    a += c >> 8
                    b += a
                    a += c & 0xFF
                    b += a
                else:
                    out[o + 2 - ch] = c
        a %= 65521  # a row is at most 65,535 bytes: no overflow in between
        b %= 65521
    return (b << 16) | a if png else np.int64(1)


flare16_mask = njit(flare16_mask)


def _pair_pixels(f, trow, onto, line, c0, c1, out16, o, png, mask, m, p0, p1,
                 table, thresholds, base, shift, wr, wg, wb, limit):
    """One row of the fused ``--pairs`` pass (``f``: the flare row, float32
    values): ``line[c0:c1]`` the composite onto ``trow`` (``onto``) or the
    flare on black; pixels [p0, p1): ``out16`` from ``o`` the 16-bit codes
    (as ``flare16_mask``) and ``mask`` from ``m`` the light core. One simple
    loop for each (faster than one loop doing all three, or than branches
    around the look-ups, which the compiler turns into selects)."""
    if onto:
        for k in range(np.uint64(c0), np.uint64(c1)):
            line[k] = code64(DECODE[trow[k]] + np.float64(f[k]))
    else:
        for k in range(np.uint64(c0), np.uint64(c1)):
            line[k] = code32(f[k])
    top = np.int32(table.size - 1)
    bits = f.view(np.int32)
    o = np.uint64(o)
    a, b = np.uint64(3 * p0), np.uint64(3 * p1)
    if png:
        for k in range(a, b):
            c = code16(f[k], bits[k], table, thresholds, base, shift, top)
            out16[o + k] = np.uint16(((c & 0xFF) << 8) | (c >> 8))
    else:
        for k in range(a, b):
            c = code16(f[k], bits[k], table, thresholds, base, shift, top)
            j = k // np.uint64(3) * np.uint64(3)
            out16[o + j + (j + np.uint64(2) - k)] = np.uint16(c)
    m = np.uint64(m)
    for x in range(np.uint64(p0), np.uint64(p1)):
        i = np.uint64(3) * x
        lum = f[i] * wr + f[i + np.uint64(1)] * wg
        lum = lum + f[i + np.uint64(2)] * wb
        mask[m + x] = 255 if lum >= limit else 0


_pair_pixels = njit(_pair_pixels)


def canvas_pair_rows(wide, ri0, ri1, rw0, rw1, box, level, quiet, patch_data, patch_index, target, onto, out_u8,
                     out16, row_offsets, png, png_bytes, mask, table, thresholds, base, shift, weights, limit):
    """``canvas_rows``'s flare, then in the same pass per row what ``--pairs``
    writes of it: the composite onto ``target`` (``onto``; else the flare
    encoded on black) in ``out_u8``, the 16-bit codes and the light-core mask
    exactly as ``flare16_mask`` gives them for the float layer (``out16`` from
    ``row_offsets[y]``, PNG order when ``png``), and, for ``png``, the zlib
    Adler-32 of the rows as the file holds them (``png_bytes``: the file's
    bytes; else 1 is returned).

    Columns where both coarse rows stay below ``level`` (from either end;
    rows without a patch) are left out: pass half the smallest value with a
    16-bit code above 0, so that there the codes and mask are 0, as for the
    exact layer; the composite (or encode) also leaves out those below
    ``quiet`` (``canvas_pass.trim_level()``, as ``canvas_rows``): the target's
    codes there (0 on black).
    """
    H = out_u8.shape[0]
    W3 = out_u8.shape[1]
    W = W3 // 3
    f = np.zeros(W3, np.float32)
    y0, y1, x0, x1 = box[0], box[1], box[2], box[3]
    n = wide.shape[0]
    first = np.empty(n, np.int64)
    last = np.empty(n, np.int64)
    first8 = np.empty(n, np.int64)
    last8 = np.empty(n, np.int64)
    if y1 > y0 and x1 > x0:
        row_spans(wide, x0 * 3, x1 * 3, level, first, last)
        row_spans(wide, x0 * 3, x1 * 3, quiet, first8, last8)
    wr, wg, wb = weights[0], weights[1], weights[2]
    a = np.uint64(1)
    b = np.uint64(0)
    for y in range(H):
        lo, hi = W3, 0
        lo8, hi8 = W3, 0
        b0, b1 = rw0[y], rw1[y]
        w0, w1 = wide[ri0[y]], wide[ri1[y]]
        patched = row_patched(patch_index, y)
        if y0 <= y < y1 and x0 < x1:
            if patched:
                lo, hi = x0 * 3, x1 * 3
                lo8, hi8 = lo, hi
            else:
                lo = min(first[ri0[y]], first[ri1[y]])
                hi = max(last[ri0[y]], last[ri1[y]])
                lo8 = min(first8[ri0[y]], first8[ri1[y]])
                hi8 = max(last8[ri0[y]], last8[ri1[y]])
        if lo < hi:  # whole pixels
            lo, hi = lo // 3 * 3, (hi + 2) // 3 * 3
            blend(w0, w1, b0, b1, f, lo, hi)
        plo, phi = add_patch_rows(patch_index, patch_data, y, f, W3, 0)
        lo, hi = min(lo, plo), max(hi, phi)
        lo8, hi8 = min(lo8, plo), max(hi8, phi)
        p0, p1 = (lo // 3, hi // 3) if lo < hi else (0, 0)
        c0, c1 = (lo8, hi8) if lo8 < hi8 else (0, 0)
        line = out_u8[y]
        trow = target[y] if onto else target[0]
        o = row_offsets[y]
        if onto:
            line[:c0] = trow[:c0]
            line[c1:] = trow[c1:]
        else:
            line[:c0] = 0
            line[c1:] = 0
        out16[o:o + p0 * 3] = 0
        out16[o + p1 * 3:o + W3] = 0
        mask[y * W:y * W + p0] = 0
        mask[y * W + p1:(y + 1) * W] = 0
        if p0 < p1:
            _pair_pixels(f, trow, onto, line, c0, c1, out16, o, png, mask, y * W, p0, p1,
                         table, thresholds, base, shift, wr, wg, wb, limit)
            f[p0 * 3:p1 * 3] = 0.0
        if png:  # the row in the file: its filter byte (0), zeros, the codes, zeros
            a, b = adler_zeros(1 + 6 * p0, a, b)
            if p0 < p1:
                a, b = adler_bytes(png_bytes, 2 * (o + p0 * 3), 6 * (p1 - p0), a, b)
            a, b = adler_zeros(6 * (W - p1), a, b)
    return np.int64((b << np.uint64(16)) | a) if png else np.int64(1)


canvas_pair_rows = njit(canvas_pair_rows)
