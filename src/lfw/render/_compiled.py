"""Numba kernels behind :mod:`lfw.render.kernels` (imported only through it).

Single-threaded (``parallel=False``: safe to fork), cached on disk. Every
kernel has a NumPy twin in ``kernels`` doing the same float32 arithmetic in
the same order; the encode is the exact look-up of
:func:`lfw.colorspace.srgb8_bucket_tables`.

Speed notes (1080p, measured): the tables are module constants (frozen into
the machine code: the compiler then knows no output aliases them and
vectorises the look-ups), and loops run on unsigned indices (a signed index
makes Numba wrap negative ones around, which stops vectorisation): both
together make the composite 2-3x faster. The look-up tables baked into a
cached kernel are checked against the live ones at import
(:func:`_check_baked_tables`), since Numba's cache does not see a change in
``lfw.colorspace``.
"""
from __future__ import annotations

import os
import tempfile

import numba
import numpy as np

from lfw.colorspace import CODE_BUCKETS, srgb8_bucket_tables, srgb8_reference_decode

#: float64 linear value of each 8-bit code; exact-encode tables (float64 and float32)
DECODE = srgb8_reference_decode()
T64, C64, T32, C32 = srgb8_bucket_tables()
C64, C32 = C64.astype(np.int64), C32.astype(np.int64)  # 64-bit entries gather faster (~20 %)
_BUCKETS64 = float(CODE_BUCKETS)
_BUCKETS32 = np.float32(CODE_BUCKETS)

_KERNELS: list = []  # (name, python function) in definition order, for a rebuild


def _njit(fn, cache: bool = True, inline: str = "never"):
    return numba.njit(cache=cache, nogil=True, inline=inline)(fn)


def _jit(fn, inline: str = "never"):
    """``njit(cache=True)``; when no cache folder is writable, a private temporary one.
    ``inline="always"``: compiled into each caller (per-value helpers)."""
    _KERNELS.append((fn.__name__, fn, inline))
    try:
        return _njit(fn, inline=inline)
    except RuntimeError:  # numba: "no locator available" (read-only install, no writable home)
        numba.config.CACHE_DIR = os.path.join(tempfile.gettempdir(), f"lfw-numba-{os.getuid()}")
        return _njit(fn, inline=inline)


def _code64(x):
    """Exact 8-bit sRGB code of a float64 linear value (clipped; NaN -> 0)."""
    x = x if x >= 0.0 else 0.0
    x = x if x <= 1.0 else 1.0
    c = C64[np.uint64(x * _BUCKETS64)]
    return c + np.int64(x >= T64[np.uint64(c) + np.uint64(1)])


_code64 = _jit(_code64, inline="always")


def _code32(x):
    """Exact 8-bit sRGB code of a float32 linear value (clipped; NaN -> 0)."""
    x = x if x >= np.float32(0.0) else np.float32(0.0)
    x = x if x <= np.float32(1.0) else np.float32(1.0)
    c = C32[np.uint64(x * _BUCKETS32)]
    return c + np.int64(x >= T32[np.uint64(c) + np.uint64(1)])


_code32 = _jit(_code32, inline="always")


def baked_tables():
    """The tables as compiled into the kernels (copies)."""
    return DECODE.copy(), T64.copy(), C64.copy(), T32.copy(), C32.copy()


baked_tables = _jit(baked_tables)


def encode_flat32(values, out):
    """8-bit sRGB codes of float32 linear values (1-D; NaN -> 0)."""
    for i in range(np.uint64(values.size)):
        out[i] = _code32(values[i])


encode_flat32 = _jit(encode_flat32)


def encode_flat(values, out):
    """8-bit sRGB codes of float64 linear values (1-D; NaN -> 0)."""
    for i in range(np.uint64(values.size)):
        out[i] = _code64(values[i])


encode_flat = _jit(encode_flat)


def composite_flat(target, flare, out):
    """out = code(decode[target] + flare) (1-D uint8, float32 -> uint8; NaN -> 0)."""
    for i in range(np.uint64(target.size)):
        out[i] = _code64(DECODE[target[i]] + np.float64(flare[i]))


composite_flat = _jit(composite_flat)


def add_rgb(pixels, value, rgb):
    """pixels[y, x, c] += value[y, x] * rgb[c] for the channels whose rgb is not 0
    (float32 throughout; ``value`` may be a broadcast view)."""
    h, w = value.shape
    g0, g1, g2 = rgb[0], rgb[1], rgb[2]
    u0, u1, u2 = g0 != 0, g1 != 0, g2 != 0
    for y in range(np.uint64(h)):
        prow, vrow = pixels[y], value[y]
        if u0 and u1 and u2:  # the common case, without a test per value
            for x in range(np.uint64(w)):
                v = vrow[x]
                prow[x, 0] += v * g0
                prow[x, 1] += v * g1
                prow[x, 2] += v * g2
        else:
            for x in range(np.uint64(w)):
                v = vrow[x]
                if u0:
                    prow[x, 0] += v * g0
                if u1:
                    prow[x, 1] += v * g1
                if u2:
                    prow[x, 2] += v * g2


add_rgb = _jit(add_rgb)


def table_product_sum(index_a, index_b, tables_a, tables_b, out):
    """out[i] = sum over t (in order, from 0) of tables_a[t, index_a[i]] * tables_b[t, index_b[i]]
    (1-D indices in range, float32 tables)."""
    n = tables_a.shape[0]
    for i in range(np.uint64(out.size)):
        ia, ib = np.uint64(index_a[i]), np.uint64(index_b[i])
        acc = np.float32(0.0)
        for t in range(n):
            acc += tables_a[t, ia] * tables_b[t, ib]
        out[i] = acc


table_product_sum = _jit(table_product_sum)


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


elliptic_radius = _jit(elliptic_radius)


def lamp_add(pixels, r, rn, reach, inner_end, inner_span, outer, white, colour, coloured):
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
            if coloured:
                hw = halo * w
                for ch in range(3):
                    if colour[ch] != 0:
                        prow[j, ch] += hw * colour[ch]


lamp_add = _jit(lamp_add)


def ray_layers(theta, d, offsets, inv_reach, gains, radial_table, across_table, inv_step, last, total):
    """SHIMMER's rays added into ``total`` (float32, the order of ``shimmer.render``'s
    NumPy loop): per layer L, the ray nearest to theta (k = (theta - offsets[L]) *
    inv_step, rounded half to even), ``gains[L] * radial(1 - d * inv_reach[L, ray]) *
    across(1 - 2 |k - ray|)``, both profiles looked up in their tables."""
    n = inv_reach.shape[1]
    one, zero, half = np.float32(1.0), np.float32(0.0), np.float32(0.5)
    for i in range(np.uint64(theta.shape[0])):
        trow, drow, orow = theta[i], d[i], total[i]
        for j in range(np.uint64(theta.shape[1])):
            acc = orow[j]
            for layer in range(offsets.size):
                k = (trow[j] - offsets[layer]) * inv_step
                nearest = np.rint(k)
                a = abs(k - nearest)
                ray = np.int32(nearest) % np.int32(n)
                v = min(max(one - drow[j] * inv_reach[layer, ray], zero), one)
                radial = radial_table[np.uint64(np.int32(v * last + half))]
                across = across_table[np.uint64(np.int32((one - np.float32(2.0) * a) * last + half))]
                acc += gains[layer] * radial * across
            orow[j] = acc


ray_layers = _jit(ray_layers)


def _blend(w0, w1, b0, b1, dst, a, b):
    """dst[a:b] = b0 * w0[a:b] + b1 * w1[a:b] (float32)."""
    for k in range(np.uint64(a), np.uint64(b)):
        dst[k] = b0 * w0[k] + b1 * w1[k]


_blend = _jit(_blend)


def _composite_blend(w0, w1, b0, b1, trow, line, a, b):
    """line[a:b] = code(decode(trow) + (b0 * w0 + b1 * w1)) over [a, b)."""
    for k in range(np.uint64(a), np.uint64(b)):
        line[k] = _code64(DECODE[trow[k]] + np.float64(b0 * w0[k] + b1 * w1[k]))


_composite_blend = _jit(_composite_blend)


def _encode_blend(w0, w1, b0, b1, line, a, b):
    """line[a:b] = code(b0 * w0 + b1 * w1) over [a, b)."""
    for k in range(np.uint64(a), np.uint64(b)):
        line[k] = _code32(b0 * w0[k] + b1 * w1[k])


_encode_blend = _jit(_encode_blend)


def _composite_row(f, trow, line, a, b):
    """line[a:b] = code(decode(trow) + f) over [a, b); f[a:b] back to 0."""
    for k in range(np.uint64(a), np.uint64(b)):
        line[k] = _code64(DECODE[trow[k]] + np.float64(f[k]))
        f[k] = 0.0


_composite_row = _jit(_composite_row)


def _encode_row(f, line, a, b):
    """line[a:b] = code(f) over [a, b); f[a:b] back to 0."""
    for k in range(np.uint64(a), np.uint64(b)):
        line[k] = _code32(f[k])
        f[k] = 0.0


_encode_row = _jit(_encode_row)


def _row_spans(wide, a, b, level, first, last):
    """Per row i of ``wide``: [first[i], last[i]) within [a, b) outside which every
    value is below ``level`` in magnitude (an empty row: first = b, last = a)."""
    for i in range(wide.shape[0]):
        row = wide[i]
        lo = np.uint64(a)
        hi = np.uint64(b)
        while lo < hi and abs(row[lo]) < level:
            lo += np.uint64(1)
        while hi > lo and abs(row[hi - np.uint64(1)]) < level:
            hi -= np.uint64(1)
        if lo >= hi:
            first[i], last[i] = b, a
        else:
            first[i], last[i] = lo, hi


_row_spans = _jit(_row_spans)


def _row_patched(patch_index, y):
    """True when a full-resolution patch covers output row ``y``."""
    for p in range(patch_index.shape[0]):
        if patch_index[p, 0] <= y < patch_index[p, 0] + patch_index[p, 2]:
            return True
    return False


_row_patched = _jit(_row_patched, inline="always")


def _add_patch_rows(patch_index, patch_data, y, row, lo, hi):
    """Add every patch's row ``y`` into ``row`` (flat RGB, in patch order);
    returns the span (lo, hi) widened to the columns the patches cover."""
    for p in range(patch_index.shape[0]):
        pr, pc, ph, pw, off = (patch_index[p, 0], patch_index[p, 1], patch_index[p, 2],
                               patch_index[p, 3], patch_index[p, 4])
        if pr <= y < pr + ph:
            start = off + (y - pr) * pw * 3
            for k in range(pw * 3):
                row[pc * 3 + k] += patch_data[start + k]
            lo, hi = min(lo, pc * 3), max(hi, (pc + pw) * 3)
    return lo, hi


_add_patch_rows = _jit(_add_patch_rows, inline="always")


def canvas_rows(wide, ri0, ri1, rw0, rw1, box, level, patch_data, patch_index, mode, target, out_f, out_u8):
    """One pass per output row: blend two rows of ``wide`` (the coarse level
    already upsampled across), add the patches, then mode 0: write the float32
    layer into ``out_f`` (every value); mode 1: composite onto ``target`` into
    ``out_u8``; mode 2: encode (``out_u8`` starts zeroed).

    Images are 2-D (rows, columns * 3). (ri0, ri1, rw0, rw1): the two rows of
    ``wide`` and their weights for each output row (kernels.upsample_weights).
    ``box``: full-resolution (y0, y1, x0, x1) where ``wide`` can be non-zero;
    within it, in rows without a patch, the columns where both rows of
    ``wide`` stay below ``level`` in magnitude (from either end) are left
    out, as 0 (pass a level below which adding to an 8-bit code's own value
    changes no code, or 0 to keep every column). ``patch_index``: (row0, col0,
    h, w, offset into patch_data) per full-resolution patch, added in order.
    Rows without a patch go straight from the blend to the code.
    """
    H = out_f.shape[0] if mode == 0 else out_u8.shape[0]
    W3 = out_f.shape[1] if mode == 0 else out_u8.shape[1]
    f = np.zeros(W3, np.float32)
    y0, y1, x0, x1 = box[0], box[1], box[2], box[3]
    n = wide.shape[0]
    first = np.empty(n, np.int64)
    last = np.empty(n, np.int64)
    if y1 > y0 and x1 > x0:
        _row_spans(wide, x0 * 3, x1 * 3, level, first, last)
    for y in range(H):
        lo, hi = W3, 0
        b0, b1 = rw0[y], rw1[y]
        w0, w1 = wide[ri0[y]], wide[ri1[y]]
        patched = _row_patched(patch_index, y)
        if y0 <= y < y1 and x0 < x1:
            if patched:  # the level holds next to a code's own value, not next to a patch's
                lo, hi = x0 * 3, x1 * 3
            else:
                lo = min(first[ri0[y]], first[ri1[y]])
                hi = max(last[ri0[y]], last[ri1[y]])
        if mode == 0:
            row = out_f[y]  # uninitialised: every value is written
            for k in range(W3):
                row[k] = 0.0
            if lo < hi:
                _blend(w0, w1, b0, b1, row, lo, hi)
        elif not patched:
            line = out_u8[y]
            if mode == 1:
                trow = target[y]
                if lo >= hi:
                    line[:] = trow
                    continue
                line[:lo] = trow[:lo]
                _composite_blend(w0, w1, b0, b1, trow, line, lo, hi)
                line[hi:] = trow[hi:]
            elif lo < hi:
                _encode_blend(w0, w1, b0, b1, line, lo, hi)
            continue
        else:
            row = f
            if lo < hi:
                _blend(w0, w1, b0, b1, row, lo, hi)
        lo, hi = _add_patch_rows(patch_index, patch_data, y, row, lo, hi)
        if mode == 0:
            continue
        line = out_u8[y]
        if mode == 1:
            trow = target[y]
            line[:lo] = trow[:lo]
            _composite_row(f, trow, line, lo, hi)
            line[hi:] = trow[hi:]
        else:
            _encode_row(f, line, lo, hi)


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


def _adler_bytes(buf, start, n, a, b):
    """(a, b) of zlib's Adler-32 carried over ``buf[start:start + n]`` (uint8;
    a, b < 65521): sums over chunks of at most 5,552 bytes (zlib's NMAX: no
    overflow of the 32-bit sums), in a loop the compiler vectorises (~6 GB/s)."""
    i = np.int64(start)
    end = np.int64(start + n)
    while i < end:
        m = min(np.int64(5552), end - i)
        s1 = np.uint32(0)  # <= 5552 * 255
        s2 = np.uint32(0)  # <= 255 * 5552 * 5553 / 2 < 2^32
        chunk = buf[i:i + m]
        for j in range(m):
            x = np.uint32(chunk[j])
            s1 += x
            s2 += np.uint32(m - j) * x
        b = (b + np.uint64(m) * a + np.uint64(s2)) % np.uint64(65521)
        a = (a + np.uint64(s1)) % np.uint64(65521)
        i += m
    return a, b


_adler_bytes = _jit(_adler_bytes)


def _adler_zeros(n, a, b):
    """(a, b) of Adler-32 carried over ``n`` zero bytes."""
    return a, (b + np.uint64(n) % np.uint64(65521) * a) % np.uint64(65521)


_adler_zeros = _jit(_adler_zeros, inline="always")


def adler32_blocks(buf, blocks):
    """zlib's Adler-32 of ``buf[b0:b1]`` for each (b0, b1) of ``blocks`` in turn
    (a stored PNG's deflate blocks: the rows), as ``zlib.adler32`` gives it."""
    a = np.uint64(1)
    b = np.uint64(0)
    for k in range(blocks.shape[0]):
        a, b = _adler_bytes(buf, blocks[k, 0], blocks[k, 1] - blocks[k, 0], a, b)
    return np.int64((b << np.uint64(16)) | a)


adler32_blocks = _jit(adler32_blocks)


def _code16(v, v_bits, table, thresholds, base, shift, top):
    """The exact 16-bit sRGB code (int32) of one float32 linear value ``v``
    (``v_bits``: its bits as int32), by the tables of ``srgb16_code_tables``; NaN -> 0."""
    t = min(max((v_bits >> shift) - base, np.int32(0)), top)
    c = np.int32(table[np.uint64(t)])
    c += np.int32(v >= thresholds[np.uint64(c + np.int32(1))])
    return c if v == v else np.int32(0)


_code16 = _jit(_code16, inline="always")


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
            line[k] = _code64(DECODE[trow[k]] + np.float64(f[k]))
    else:
        for k in range(np.uint64(c0), np.uint64(c1)):
            line[k] = _code32(f[k])
    top = np.int32(table.size - 1)
    bits = f.view(np.int32)
    o = np.uint64(o)
    a, b = np.uint64(3 * p0), np.uint64(3 * p1)
    if png:
        for k in range(a, b):
            c = _code16(f[k], bits[k], table, thresholds, base, shift, top)
            out16[o + k] = np.uint16(((c & 0xFF) << 8) | (c >> 8))
    else:
        for k in range(a, b):
            c = _code16(f[k], bits[k], table, thresholds, base, shift, top)
            j = k // np.uint64(3) * np.uint64(3)
            out16[o + j + (j + np.uint64(2) - k)] = np.uint16(c)
    m = np.uint64(m)
    for x in range(np.uint64(p0), np.uint64(p1)):
        i = np.uint64(3) * x
        lum = f[i] * wr + f[i + np.uint64(1)] * wg
        lum = lum + f[i + np.uint64(2)] * wb
        mask[m + x] = 255 if lum >= limit else 0


_pair_pixels = _jit(_pair_pixels)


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
    ``quiet`` (``kernels.trim_level()``, as ``canvas_rows``): the target's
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
        _row_spans(wide, x0 * 3, x1 * 3, level, first, last)
        _row_spans(wide, x0 * 3, x1 * 3, quiet, first8, last8)
    wr, wg, wb = weights[0], weights[1], weights[2]
    a = np.uint64(1)
    b = np.uint64(0)
    for y in range(H):
        lo, hi = W3, 0
        lo8, hi8 = W3, 0
        b0, b1 = rw0[y], rw1[y]
        w0, w1 = wide[ri0[y]], wide[ri1[y]]
        patched = _row_patched(patch_index, y)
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
            _blend(w0, w1, b0, b1, f, lo, hi)
        plo, phi = _add_patch_rows(patch_index, patch_data, y, f, W3, 0)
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
            a, b = _adler_zeros(1 + 6 * p0, a, b)
            if p0 < p1:
                a, b = _adler_bytes(png_bytes, 2 * (o + p0 * 3), 6 * (p1 - p0), a, b)
            a, b = _adler_zeros(6 * (W - p1), a, b)
    return np.int64((b << np.uint64(16)) | a) if png else np.int64(1)


canvas_pair_rows = _jit(canvas_pair_rows)


def _emit_run(v, n, a, b, acc, nbits, pos, out, lit, match):
    """A run of ``n`` bytes ``v`` into the fixed-Huffman bit stream (as
    ``lfw.pngruns.deflate_runs``): a literal, length-258 (or shorter) copies at
    distance 1, the last 1-2 bytes as literals; whole bytes flushed to ``out``;
    the Adler-32 sums (a, b) advanced over the run."""
    b = (b + n % 65521 * a + v * n * (n + 1) // 2) % 65521
    a = (a + v * n) % 65521
    code, bits = lit[v, 0], lit[v, 1]
    acc |= np.uint64(code) << np.uint64(nbits)
    nbits += bits
    rest = n - 1
    while rest >= 3:
        step = min(rest, 258)
        acc |= np.uint64(match[step, 0]) << np.uint64(nbits)
        nbits += match[step, 1]
        rest -= step
        while nbits >= 8:
            out[pos] = np.uint8(acc & np.uint64(0xFF))
            acc >>= np.uint64(8)
            nbits -= 8
            pos += 1
    for _ in range(rest):
        acc |= np.uint64(code) << np.uint64(nbits)
        nbits += bits
    while nbits >= 8:
        out[pos] = np.uint8(acc & np.uint64(0xFF))
        acc >>= np.uint64(8)
        nbits -= 8
        pos += 1
    return a, b, acc, nbits, pos


_emit_run = _jit(_emit_run, inline="always")


def deflate_image_runs(image, out, lit, match, eob_code, eob_bits, max_runs):
    """The zlib stream of a uint8 (H, W) image's filtered rows (filter byte 0
    each) as runs (``lfw.pngruns``): written into ``out``; returns its length,
    or -1 when the stream has more than ``max_runs`` runs."""
    h, w = image.shape
    out[0], out[1] = 0x78, 0x01
    pos = 2
    acc = np.uint64(3)  # BFINAL 1, BTYPE 01
    nbits = 3
    a = np.int64(1)
    b = np.int64(0)
    runs = 0
    v = np.int64(0)
    n = np.int64(0)
    for y in range(h):
        row = image[y]
        x = -1  # the filter byte, 0
        while x < w:
            c = np.int64(0) if x < 0 else np.int64(row[x])
            if c == v:
                if x >= 0:  # the rest of the run in this row at once
                    k = x + 1
                    while k < w and row[k] == c:
                        k += 1
                    n += k - x
                    x = k
                else:
                    n += 1
                    x += 1
                continue
            if n > 0:
                runs += 1
                if runs > max_runs:
                    return -1
                a, b, acc, nbits, pos = _emit_run(v, n, a, b, acc, nbits, pos, out, lit, match)
            v = c
            n = 0
    runs += 1
    if runs > max_runs:
        return -1
    a, b, acc, nbits, pos = _emit_run(v, n, a, b, acc, nbits, pos, out, lit, match)
    acc |= np.uint64(eob_code) << np.uint64(nbits)
    nbits += eob_bits
    while nbits > 0:
        out[pos] = np.uint8(acc & np.uint64(0xFF))
        acc >>= np.uint64(8)
        nbits -= 8
        pos += 1
    adler = (b << 16) | a
    for i in range(4):
        out[pos + i] = np.uint8((adler >> (24 - 8 * i)) & 0xFF)
    return pos + 4


deflate_image_runs = _jit(deflate_image_runs)


def _check_baked_tables() -> bool:
    """True when the kernels' compiled-in tables are the live ones; otherwise
    (a disk cache from before a change of ``lfw.colorspace``) every kernel is
    compiled again, uncached, and False is returned."""
    live = (DECODE, T64, C64, T32, C32)
    if all(np.array_equal(a, b, equal_nan=True) for a, b in zip(baked_tables(), live)):
        return True
    _rebuild()
    return False


def _rebuild() -> None:
    """Every kernel compiled afresh from the live tables (not from, nor into, the disk cache)."""
    g = globals()
    for name, fn, inline in _KERNELS:
        g[name] = _njit(fn, cache=False, inline=inline)


TABLES_CURRENT = _check_baked_tables()
