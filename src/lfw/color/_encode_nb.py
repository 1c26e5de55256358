"""Numba kernels of the exact sRGB encode and composite (compiled half of
:mod:`lfw.color.encode` and :mod:`lfw.color.composite`; the per-value
helpers ``code64``, ``code32``, ``code16`` and the table ``DECODE`` are
compiled into the canvas and ``--pairs`` passes too).

Single-threaded (``parallel=False``: safe to fork), cached on disk. Every
kernel has a NumPy twin doing the same float32 arithmetic in the same order;
the encode is the exact look-up of :func:`lfw.color.codes.srgb8_bucket_tables`.

Speed notes (figures in docs/performance.md): the tables are module
constants (frozen into the machine code: the compiler then knows no output
aliases them and vectorises the look-ups), and loops run on unsigned indices
(a signed index makes Numba wrap negative ones around, which stops
vectorisation). The look-up tables baked into a
cached kernel are checked against the live ones at import
(:func:`_check_baked_tables`), since Numba's cache does not see a change in
``lfw.color.codes``.
"""
from __future__ import annotations

import numpy as np

from lfw.color.codes import CODE_BUCKETS, srgb8_bucket_tables
from lfw.color.srgb import srgb8_reference_decode
from lfw.jit import njit, rebuild

#: float64 linear value of each 8-bit code; exact-encode tables (float64 and float32)
DECODE = srgb8_reference_decode()
T64, C64, T32, C32 = srgb8_bucket_tables()
C64, C32 = C64.astype(np.int64), C32.astype(np.int64)  # 64-bit entries gather faster than 8-bit ones
_BUCKETS64 = float(CODE_BUCKETS)
_BUCKETS32 = np.float32(CODE_BUCKETS)


def code64(x):
    """Exact 8-bit sRGB code of a float64 linear value (clipped; NaN -> 0)."""
    x = x if x >= 0.0 else 0.0
    x = x if x <= 1.0 else 1.0
    c = C64[np.uint64(x * _BUCKETS64)]
    return c + np.int64(x >= T64[np.uint64(c) + np.uint64(1)])


code64 = njit(code64, inline="always")


def code32(x):
    """Exact 8-bit sRGB code of a float32 linear value (clipped; NaN -> 0)."""
    x = x if x >= np.float32(0.0) else np.float32(0.0)
    x = x if x <= np.float32(1.0) else np.float32(1.0)
    c = C32[np.uint64(x * _BUCKETS32)]
    return c + np.int64(x >= T32[np.uint64(c) + np.uint64(1)])


code32 = njit(code32, inline="always")


def baked_tables():
    """The tables as compiled into the kernels (copies)."""
    return DECODE.copy(), T64.copy(), C64.copy(), T32.copy(), C32.copy()


baked_tables = njit(baked_tables)


def encode_flat32(values, out):
    """8-bit sRGB codes of float32 linear values (1-D; NaN -> 0)."""
    for i in range(np.uint64(values.size)):
        out[i] = code32(values[i])


encode_flat32 = njit(encode_flat32)


def encode_flat(values, out):
    """8-bit sRGB codes of float64 linear values (1-D; NaN -> 0)."""
    for i in range(np.uint64(values.size)):
        out[i] = code64(values[i])


encode_flat = njit(encode_flat)


def composite_flat(target, flare, out):
    """out = code(decode[target] + flare) (1-D uint8, float32 -> uint8; NaN -> 0)."""
    for i in range(np.uint64(target.size)):
        out[i] = code64(DECODE[target[i]] + np.float64(flare[i]))


composite_flat = njit(composite_flat)


def encode16_flat(values, out, table, thresholds, base, shift):
    """16-bit sRGB codes of float32 linear values (1-D; NaN -> 0): the tables
    of ``lfw.color.codes.srgb16_code_tables``."""
    bits = values.view(np.int32)
    top = np.int32(table.size - 1)
    for i in range(values.size):
        b = min(max((bits[i] >> shift) - base, np.int32(0)), top)
        c = np.int32(table[b])
        x = values[i]
        c += np.int32(x >= thresholds[c + np.int32(1)])
        out[i] = c if x == x else 0


encode16_flat = njit(encode16_flat)


def code16(v, v_bits, table, thresholds, base, shift, top):
    """The exact 16-bit sRGB code (int32) of one float32 linear value ``v``
    (``v_bits``: its bits as int32), by the tables of ``srgb16_code_tables``; NaN -> 0."""
    t = min(max((v_bits >> shift) - base, np.int32(0)), top)
    c = np.int32(table[np.uint64(t)])
    c += np.int32(v >= thresholds[np.uint64(c + np.int32(1))])
    return c if v == v else np.int32(0)


code16 = njit(code16, inline="always")


def _check_baked_tables() -> bool:
    """True when the kernels' compiled-in tables are the live ones; otherwise
    (a disk cache from before a change of ``lfw.color.codes``) every kernel is
    compiled again, uncached (:func:`lfw.jit.rebuild`: those of the modules that
    compile these helpers in, imported after this one, too), and False is returned."""
    live = (DECODE, T64, C64, T32, C32)
    if all(np.array_equal(a, b, equal_nan=True) for a, b in zip(baked_tables(), live)):
        return True
    rebuild()
    return False


TABLES_CURRENT = _check_baked_tables()
