"""Numba kernels of the canvas's last pass (compiled half of :mod:`lfw.render.canvas_pass`;
``blend``, ``row_spans``, ``row_patched`` and ``add_patch_rows`` serve the ``--pairs`` pass too)."""
from __future__ import annotations

import numpy as np

from lfw.color._encode_nb import DECODE, code32, code64
from lfw.jit import njit


def blend(w0, w1, b0, b1, dst, a, b):
    """dst[a:b] = b0 * w0[a:b] + b1 * w1[a:b] (float32)."""
    for k in range(np.uint64(a), np.uint64(b)):
        dst[k] = b0 * w0[k] + b1 * w1[k]


blend = njit(blend)


def _composite_blend(w0, w1, b0, b1, trow, line, a, b):
    """line[a:b] = code(decode(trow) + (b0 * w0 + b1 * w1)) over [a, b)."""
    for k in range(np.uint64(a), np.uint64(b)):
        line[k] = code64(DECODE[trow[k]] + np.float64(b0 * w0[k] + b1 * w1[k]))


_composite_blend = njit(_composite_blend)


def _encode_blend(w0, w1, b0, b1, line, a, b):
    """line[a:b] = code(b0 * w0 + b1 * w1) over [a, b)."""
    for k in range(np.uint64(a), np.uint64(b)):
        line[k] = code32(b0 * w0[k] + b1 * w1[k])


_encode_blend = njit(_encode_blend)


def _composite_row(f, trow, line, a, b):
    """line[a:b] = code(decode(trow) + f) over [a, b); f[a:b] back to 0."""
    for k in range(np.uint64(a), np.uint64(b)):
        line[k] = code64(DECODE[trow[k]] + np.float64(f[k]))
        f[k] = 0.0


_composite_row = njit(_composite_row)


def _encode_row(f, line, a, b):
    """line[a:b] = code(f) over [a, b); f[a:b] back to 0."""
    for k in range(np.uint64(a), np.uint64(b)):
        line[k] = code32(f[k])
        f[k] = 0.0


_encode_row = njit(_encode_row)


def row_spans(wide, a, b, level, first, last):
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


row_spans = njit(row_spans)


def row_patched(patch_index, y):
    """True when a full-resolution patch covers output row ``y``."""
    for p in range(patch_index.shape[0]):
        if patch_index[p, 0] <= y < patch_index[p, 0] + patch_index[p, 2]:
            return True
    return False


row_patched = njit(row_patched, inline="always")


def add_patch_rows(patch_index, patch_data, y, row, lo, hi):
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


add_patch_rows = njit(add_patch_rows, inline="always")


def canvas_rows(wide, ri0, ri1, rw0, rw1, box, level, patch_data, patch_index, mode, target, out_f, out_u8):
    """One pass per output row: blend two rows of ``wide`` (the coarse level
    already upsampled across), add the patches, then mode 0: write the float32
    layer into ``out_f`` (every value); mode 1: composite onto ``target`` into
    ``out_u8``; mode 2: encode (``out_u8`` starts zeroed).

    Images are 2-D (rows, columns * 3). (ri0, ri1, rw0, rw1): the two rows of
    ``wide`` and their weights for each output row (``canvas_pass.upsample_weights``).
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
        row_spans(wide, x0 * 3, x1 * 3, level, first, last)
    for y in range(H):
        lo, hi = W3, 0
        b0, b1 = rw0[y], rw1[y]
        w0, w1 = wide[ri0[y]], wide[ri1[y]]
        patched = row_patched(patch_index, y)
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
                blend(w0, w1, b0, b1, row, lo, hi)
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
                blend(w0, w1, b0, b1, row, lo, hi)
        lo, hi = add_patch_rows(patch_index, patch_data, y, row, lo, hi)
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


canvas_rows = njit(canvas_rows)
