"""Numba kernel of SHIMMER's ray layers (compiled half of
:func:`lfw.render.elements.shimmer.ray_layers`)."""
from __future__ import annotations

import numpy as np

from lfw.jit import njit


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


ray_layers = njit(ray_layers)
