"""Numba kernels of the pixel operations elements share (compiled half of
:mod:`lfw.render.pixel_kernels`)."""
from __future__ import annotations

import numpy as np

from lfw.jit import njit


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


add_rgb = njit(add_rgb)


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


table_product_sum = njit(table_product_sum)
