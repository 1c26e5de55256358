"""Pixel operations the elements share, compiled (:mod:`lfw.render._pixel_kernels_nb`)
or in NumPy: the same float32 operations in the same order, so the same bytes."""
from __future__ import annotations

import numpy as np

from lfw import jit


def _load():
    from lfw.render import _pixel_kernels_nb
    return _pixel_kernels_nb


def compiled():
    """The compiled half, or None (see :func:`lfw.jit.load`)."""
    return jit.load(_load)


#: Values from which :func:`add_rgb` uses the compiled kernel (below, NumPy's call overhead is less).
ADD_RGB_MIN_VALUES = 4096


def add_rgb(pixels: np.ndarray, value, rgb) -> None:
    """``pixels[..., c] += value * float32(rgb[c])`` for each channel c whose
    rgb is not 0, in place: ``pixels`` float32 (h, w, 3), ``value``
    broadcastable to (h, w). A float32 ``value`` goes to the compiled kernel
    (one pass instead of NumPy's three strided ones; the same float32 product
    and sum, so the same bytes); other dtypes keep NumPy's type promotion."""
    value = np.broadcast_to(value, pixels.shape[:2])
    gains = np.asarray(rgb, np.float32)[:3]
    k = compiled()
    if (k is not None and value.dtype == np.float32 and pixels.dtype == np.float32
            and value.size >= ADD_RGB_MIN_VALUES):
        k.add_rgb(pixels, value, gains)
        return
    for ch in range(3):
        if gains[ch] != 0:
            pixels[..., ch] += value * gains[ch]


def table_product_sum(index_a: np.ndarray, index_b: np.ndarray, tables_a, tables_b) -> np.ndarray:
    """``sum_t tables_a[t][index_a] * tables_b[t][index_b]``, float32, summed in order
    from 0 (a sum of separable terms, each two 1-D table look-ups per value):
    ``index_a``/``index_b`` integer arrays of one shape, each index within its
    tables. Compiled: one pass over the values (NumPy: two gathers, a product
    and a sum per term, each a pass); the same float32 operations, so the same
    bytes."""
    shape = np.broadcast_shapes(np.shape(index_a), np.shape(index_b))
    k = compiled()
    if k is not None and tables_a:
        ta = np.ascontiguousarray(np.stack([np.asarray(t, np.float32) for t in tables_a]))
        tb = np.ascontiguousarray(np.stack([np.asarray(t, np.float32) for t in tables_b]))
        out = np.empty(shape, np.float32)
        k.table_product_sum(jit.plane(index_a, shape).reshape(-1), jit.plane(index_b, shape).reshape(-1), ta, tb,
                            out.reshape(-1))
        return out
    total = np.zeros(shape, np.float32)
    for a, b in zip(tables_a, tables_b):
        total += np.asarray(a, np.float32)[index_a] * np.asarray(b, np.float32)[index_b]
    return total


@jit.register_warmup
def _warm() -> None:
    f = np.zeros((2, 2, 3), np.float32)
    for index in (np.zeros((2, 2), np.int32), np.zeros((2, 2), np.int64)):
        table_product_sum(index, index, [f[0, 0]], [f[0, 0]])
    big = np.zeros((2, 4, 3), np.float32)
    k = compiled()
    for pixels in (big, big[:, 1:3]):  # a patch, a window of a level
        h, w = pixels.shape[:2]
        for value in (np.zeros((h, w), np.float32), big[:h, :w, 0], big[:1, :w, 0], big[:h, :1, 0]):
            k.add_rgb(pixels, np.broadcast_to(value, pixels.shape[:2]), np.ones(3, np.float32))
