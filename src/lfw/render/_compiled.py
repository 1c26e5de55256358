"""Numba kernels behind :mod:`lfw.render.kernels` (imported only through it).

Single-threaded (``parallel=False``: safe to fork), cached on disk. Every
kernel has a NumPy twin in ``kernels`` doing the same float32 arithmetic in
the same order; the encode is the exact table look-up of
:func:`lfw.colorspace.srgb8_code_tables`.
"""
from __future__ import annotations

import os
import tempfile

import numba
import numpy as np

CHUNK = 4096  # values per scratch chunk of the flat kernels (stays in L1)


def _jit(fn):
    """``njit(cache=True)``; when no cache folder is writable, a private temporary one."""
    try:
        return numba.njit(cache=True, nogil=True)(fn)
    except RuntimeError:  # numba: "no locator available" (read-only install, no writable home)
        numba.config.CACHE_DIR = os.path.join(tempfile.gettempdir(), f"lfw-numba-{os.getuid()}")
        return numba.njit(cache=True, nogil=True)(fn)


def _codes(xs, n, out, o0, table, thresholds, base, shift):
    """out[o0 + i] = exact 8-bit sRGB code of xs[i] (float64, not NaN) for i < n.

    Two simple loops per row (decode-and-add, then this) run faster than one
    that does both; no branches: the comparisons' outcomes are unpredictable.
    """
    bits = xs.view(np.int64)
    top = table.size - 1
    for i in range(n):
        b = min(max((bits[i] >> shift) - base, 0), top)
        c = np.int64(table[b])
        out[o0 + i] = c + np.int64(xs[i] >= thresholds[c + 1])


_codes = _jit(_codes)


def encode_flat32(values, out, table, thresholds):
    """8-bit sRGB codes of float32 linear values (1-D; NaN -> 0): the float32
    tables of ``lfw.colorspace.srgb8_code_tables32``."""
    bits = values.view(np.int32)
    top = np.int32(table.size - 1)
    for i in range(values.size):
        b = min(max(bits[i] >> np.int32(16), np.int32(0)), top)
        c = np.int32(table[b])
        x = values[i]
        c += np.int32(x >= thresholds[c + np.int32(1)])
        out[i] = c if x == x else 0


encode_flat32 = _jit(encode_flat32)


def encode_flat(values, out, table, thresholds, base, shift):
    """8-bit sRGB codes of linear values (1-D float32/float64; NaN -> 0)."""
    xs = np.empty(CHUNK, np.float64)
    for s in range(0, values.size, CHUNK):
        n = min(CHUNK, values.size - s)
        for i in range(n):
            v = np.float64(values[s + i])
            xs[i] = v if v == v else 0.0
        _codes(xs, n, out, s, table, thresholds, base, shift)


encode_flat = _jit(encode_flat)


def composite_flat(target, flare, out, decode, table, thresholds, base, shift):
    """out = code(decode[target] + flare) (1-D uint8, float32 -> uint8; NaN -> 0)."""
    xs = np.empty(CHUNK, np.float64)
    for s in range(0, target.size, CHUNK):
        n = min(CHUNK, target.size - s)
        for i in range(n):
            v = decode[target[s + i]] + np.float64(flare[s + i])
            xs[i] = v if v == v else 0.0
        _codes(xs, n, out, s, table, thresholds, base, shift)


composite_flat = _jit(composite_flat)


def canvas_rows(wide, rows, box, patch_data, patch_index, mode, target,
                decode, table, thresholds, base, shift, table32, thresholds32, out_f, out_u8):
    """One pass per output row: blend two rows of ``wide`` (the coarse level
    already upsampled across), add the patches, then mode 0: write the float32
    layer into ``out_f`` (every value); mode 1: composite onto
    ``target`` into ``out_u8``; mode 2: encode (``out_u8`` starts zeroed).

    Images are 2-D (rows, columns * 3). ``rows``: (index0, index1, weight0,
    weight1) of each output row in ``wide`` (see kernels.upsample_weights).
    ``box``: full-resolution (y0, y1, x0, x1) where ``wide`` can be non-zero.
    ``patch_index``: (row0, col0, h, w, offset into patch_data) per
    full-resolution patch, added in order.
    """
    H = out_f.shape[0] if mode == 0 else out_u8.shape[0]
    W3 = out_f.shape[1] if mode == 0 else out_u8.shape[1]
    f = np.zeros(W3, np.float32)
    xs = np.zeros(W3, np.float64)
    ri0, ri1, rw0, rw1 = rows
    y0, y1, x0, x1 = box[0], box[1], box[2], box[3]
    for y in range(H):
        row = out_f[y] if mode == 0 else f  # the layer is written in place
        lo, hi = W3, 0
        inside = y0 <= y < y1 and x0 < x1
        if mode == 0:  # out_f comes uninitialised: zero what the blend does not write
            for k in range(x0 * 3 if inside else W3):
                row[k] = 0.0
            for k in range(x1 * 3 if inside else W3, W3):
                row[k] = 0.0
        if inside:
            b0, b1 = rw0[y], rw1[y]
            w0, w1 = wide[ri0[y]], wide[ri1[y]]
            for k in range(x0 * 3, x1 * 3):
                row[k] = b0 * w0[k] + b1 * w1[k]
            lo, hi = x0 * 3, x1 * 3
        for p in range(patch_index.shape[0]):
            pr, pc, ph, pw, off = (patch_index[p, 0], patch_index[p, 1], patch_index[p, 2],
                                   patch_index[p, 3], patch_index[p, 4])
            if pr <= y < pr + ph:
                start = off + (y - pr) * pw * 3
                for k in range(pw * 3):
                    row[pc * 3 + k] += patch_data[start + k]
                lo, hi = min(lo, pc * 3), max(hi, (pc + pw) * 3)
        if mode == 0:
            continue
        if lo >= hi:
            if mode == 1:
                out_u8[y] = target[y]
            continue
        line = out_u8[y]
        if mode == 1:
            trow = target[y]
            for k in range(lo):
                line[k] = trow[k]
            for k in range(lo, hi):
                x = decode[trow[k]] + np.float64(f[k])
                xs[k - lo] = x if x == x else 0.0
            for k in range(hi, W3):
                line[k] = trow[k]
            _codes(xs, hi - lo, line, lo, table, thresholds, base, shift)
        else:
            encode_flat32(f[lo:hi], line[lo:hi], table32, thresholds32)
        for k in range(lo, hi):
            f[k] = 0.0


canvas_rows = _jit(canvas_rows)


def encode16_flat(values, out, table, thresholds, base, shift):
    """16-bit sRGB codes of float32 linear values (1-D; NaN -> 0): the tables
    of ``lfw.colorspace.srgb16_code_tables``."""
    bits = values.view(np.int32)
    top = np.int32(table.size - 1)
    for i in range(values.size):
        b = min(max((bits[i] >> shift) - base, np.int32(0)), top)
        c = np.int32(table[b])
        x = values[i]
        c += np.int32(x >= thresholds[c + np.int32(1)])
        out[i] = c if x == x else 0


encode16_flat = _jit(encode16_flat)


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


flare16_mask = _jit(flare16_mask)
