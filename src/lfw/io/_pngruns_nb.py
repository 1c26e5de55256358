"""Numba kernel of the run-deflated grey PNG (compiled half of :mod:`lfw.io.pngruns`)."""
from __future__ import annotations

import numpy as np

from lfw.jit import njit


def _emit_run(v, n, a, b, acc, nbits, pos, out, lit, match):
    """A run of ``n`` bytes ``v`` into the fixed-Huffman bit stream (as
    ``lfw.io.pngruns.deflate_runs``): a literal, length-258 (or shorter) copies at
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


_emit_run = njit(_emit_run, inline="always")


def deflate_image_runs(image, out, lit, match, eob_code, eob_bits, max_runs):
    """The zlib stream of a uint8 (H, W) image's filtered rows (filter byte 0
    each) as runs (:mod:`lfw.io.pngruns`): written into ``out``; returns its length,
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


deflate_image_runs = njit(deflate_image_runs)
