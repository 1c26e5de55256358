"""Numba kernels of the stored PNG's checksum (compiled half of :mod:`lfw.io.pngstore`;
``adler_bytes`` and ``adler_zeros`` are compiled into the ``--pairs`` pass too)."""
from __future__ import annotations

import numpy as np

from lfw.jit import njit


def adler_bytes(buf, start, n, a, b):
    """(a, b) of zlib's Adler-32 carried over ``buf[start:start + n]`` (uint8;
    a, b < 65521): sums over chunks of at most 5,552 bytes (zlib's NMAX: no
    overflow of the 32-bit sums), in a loop the compiler vectorises."""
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


adler_bytes = njit(adler_bytes)


def adler_zeros(n, a, b):
    """(a, b) of Adler-32 carried over ``n`` zero bytes."""
    return a, (b + np.uint64(n) % np.uint64(65521) * a) % np.uint64(65521)


adler_zeros = njit(adler_zeros, inline="always")


def adler32_blocks(buf, blocks):
    """zlib's Adler-32 of ``buf[b0:b1]`` for each (b0, b1) of ``blocks`` in turn
    (a stored PNG's deflate blocks: the rows), as ``zlib.adler32`` gives it."""
    a = np.uint64(1)
    b = np.uint64(0)
    for k in range(blocks.shape[0]):
        a, b = adler_bytes(buf, blocks[k, 0], blocks[k, 1] - blocks[k, 0], a, b)
    return np.int64((b << np.uint64(16)) | a)


adler32_blocks = njit(adler32_blocks)
