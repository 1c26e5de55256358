"""The exact sRGB encodes as table look-ups (NumPy), and the tables the compiled kernels use.

8-bit: equals :func:`lfw.color.srgb.srgb8_reference_codes` (float64, round
half up) bit for bit; 16-bit: equals :func:`srgb16_formula`.
"""
from __future__ import annotations

import cv2
import numpy as np

from lfw.color.srgb import srgb8_reference_codes

#: The exact encode looks the code up by the float64's sign, exponent and 7 top
#: mantissa bits (a bucket 1/128 of an octave wide: never wider than the gap
#: between two 8-bit thresholds), then compares once with the next threshold.
CODE_SHIFT = 45
_CODE_BASE = int(np.float64(2.0 ** -13).view(np.int64)) >> CODE_SHIFT  # below it every code is 0
_CODE_TABLES = None


def srgb8_code_tables() -> tuple[np.ndarray, np.ndarray, int]:
    """(thresholds, bucket table, base) of the exact 8-bit encode.

    ``thresholds[k]`` (float64, k = 1..255) is the smallest linear value the
    reference encodes to code k or above; ``thresholds[0] = -inf`` and
    ``thresholds[256] = nan`` (no comparison passes it, +inf included). For
    any x but NaN (float64):
    ``i = clip((bits(x) >> CODE_SHIFT) - base, 0, len(table) - 1)``,
    ``code = table[i] + (x >= thresholds[table[i] + 1])``.
    """
    global _CODE_TABLES
    if _CODE_TABLES is None:
        _CODE_TABLES = _build_code_tables()
    return _CODE_TABLES


def _build_code_tables():
    k = np.arange(1, 256)
    lo = np.zeros(255, np.int64)                      # bit patterns: code(lo) < k
    hi = np.full(255, np.float64(1.0).view(np.int64))  # code(hi) >= k
    while np.any(hi - lo > 1):
        mid = (lo + hi) // 2
        up = srgb8_reference_codes(mid.view(np.float64)) >= k
        hi, lo = np.where(up, mid, hi), np.where(up, lo, mid)
    thresholds = np.concatenate([[-np.inf], hi.view(np.float64), [np.nan]])
    top = int(np.float64(1.0).view(np.int64)) >> CODE_SHIFT
    starts = (np.arange(_CODE_BASE, top + 1, dtype=np.int64) << CODE_SHIFT).view(np.float64)
    table = np.searchsorted(thresholds[1:256], starts, side="right").astype(np.uint8)
    buckets = hi >> CODE_SHIFT
    if np.unique(buckets).size != 255 or buckets.min() <= _CODE_BASE:
        raise AssertionError("sRGB code buckets must hold at most one threshold each")
    return thresholds, table, _CODE_BASE


_CODE_TABLES32 = None


def srgb8_code_tables32() -> tuple[np.ndarray, np.ndarray]:
    """(thresholds, bucket table) of the exact encode of float32 values.

    ``thresholds[k]`` is the smallest float32 at or above the float64
    threshold k (so for a float32 x the two comparisons agree: checked for
    every threshold in the tests), ``thresholds[256] = nan``; the table has
    one entry per float32 top 16 bits from 0 to 1.0 (16,257):
    ``code = table[clip(bits(x) >> 16)] + (x >= thresholds[table[...] + 1])``.
    """
    global _CODE_TABLES32
    if _CODE_TABLES32 is None:
        t64 = srgb8_code_tables()[0]
        t32 = t64.astype(np.float32)
        low = t32.astype(np.float64) < t64
        t32[low] = np.nextafter(t32[low], np.float32(np.inf))
        t32[256] = np.nan
        starts = (np.arange(0, (int(np.float32(1.0).view(np.int32)) >> 16) + 1, dtype=np.int32) << 16)
        table = np.searchsorted(t32[1:256], starts.view(np.float32), side="right").astype(np.uint8)
        _CODE_TABLES32 = t32, table
    return _CODE_TABLES32


#: Buckets of :func:`srgb8_bucket_tables`: ``floor(x * 4096)`` of a value clipped
#: to 0..1. The closest two thresholds are 3.04e-4 apart (codes 1-11, the
#: curve's linear part), wider than a bucket (2.44e-4): one threshold a bucket.
CODE_BUCKETS = 4096
_BUCKET_TABLES = None


def srgb8_bucket_tables() -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(thresholds64, codes64, thresholds32, codes32) of the exact encode by
    linear buckets (what the compiled kernels use: plain arithmetic, no bit
    patterns, so their table look-ups vectorise).

    For x clipped to 0..1 (NaN -> 0), float64 or float32 with its own tables:
    ``c = codes[int(x * CODE_BUCKETS)]``, ``code = c + (x >= thresholds[c + 1])``.
    ``x * 4096`` is exact in either precision, so the bucket is exact; the
    thresholds are those of :func:`srgb8_code_tables` and
    :func:`srgb8_code_tables32` (uint8 codes, CODE_BUCKETS + 1 of them).
    """
    global _BUCKET_TABLES
    if _BUCKET_TABLES is None:
        out = []
        for t in (srgb8_code_tables()[0], srgb8_code_tables32()[0]):
            inner = t[1:256]
            buckets = np.floor(inner.astype(np.float64) * CODE_BUCKETS)
            if np.unique(buckets).size != 255 or inner.max() >= 1.0:
                raise AssertionError("each linear code bucket must hold at most one threshold")
            starts = (np.arange(CODE_BUCKETS + 1) / CODE_BUCKETS).astype(t.dtype)
            out += [t, np.searchsorted(inner, starts, side="right").astype(np.uint8)]
        _BUCKET_TABLES = tuple(out)
    return _BUCKET_TABLES


def srgb8_codes(x: np.ndarray) -> np.ndarray:
    """Exact 8-bit codes (uint8) of linear values (clipped; NaN -> 0), NumPy
    (float32 via :func:`srgb8_code_tables32`, else float64 via :func:`srgb8_code_tables`)."""
    x = np.asarray(x)
    if x.dtype == np.float32:
        thresholds, table = srgb8_code_tables32()
        return _looked_up_codes(x, x.view(np.int32) >> 16, table, thresholds)
    thresholds, table, base = srgb8_code_tables()
    x = np.fmin(np.fmax(np.asarray(x, np.float64), 0.0), 1.0)  # clipped; NaN -> 0
    return _looked_up_codes(x, (x.view(np.int64) >> CODE_SHIFT) - base, table, thresholds)


def _looked_up_codes(x: np.ndarray, index: np.ndarray, table: np.ndarray, thresholds: np.ndarray) -> np.ndarray:
    """The code tables' answer for values ``x``: the first code of ``x``'s bucket
    (``index``, clipped in place to the table) plus one where ``x`` reaches the
    next code's threshold; NaN -> 0."""
    np.clip(index, 0, table.size - 1, out=index)
    code = table[index]
    code += x >= thresholds[code.astype(np.intp) + 1]
    nan = x != x
    if nan.any():
        code[nan] = 0
    return code


def srgb16_formula(linear: np.ndarray) -> np.ndarray:
    """The definition of the 16-bit encode (float32, slow): linear light ->
    ``rint(65535 * linear_to_srgb(clip(linear, 0, 1)))`` as uint16, NaN -> 0.

    Float32 arithmetic with OpenCV's vectorised ``pow``; on every float32 from
    0 to 1 it rises by at most one code per step (checked for all of them), so
    the table look-up of :func:`srgb16_code_tables` reproduces it exactly.
    """
    shape = np.shape(linear)
    n = int(np.prod(shape))
    v = np.clip(np.asarray(linear, np.float32), np.float32(0.0), np.float32(1.0)).reshape(-1, 1)
    if n < 2:  # OpenCV reads a 1x1 array as a scalar
        v = np.concatenate([v, np.zeros((2 - n, 1), np.float32)])
    nan = v != v
    if nan.any():
        v[nan] = 0.0
    s = cv2.pow(v, 1 / 2.4)
    s *= np.float32(1.055 * 65535.0)
    s -= np.float32(0.055 * 65535.0)
    dark = cv2.compare(v, 0.0031308, cv2.CMP_LE)
    cv2.copyTo(v * np.float32(12.92 * 65535.0), dark, s)
    np.rint(s, out=s)
    return s[:n].astype(np.uint16).reshape(shape)


#: The 16-bit encode looks the code up by a float32's top 24 bits (sign,
#: exponent, 15 mantissa bits: a bucket 1/32768 of an octave wide, never
#: wider than the gap between two 16-bit thresholds; 680,317 entries from
#: threshold 1 to 1.0, 1.3 MB), then compares once.
CODE16_SHIFT = 8
_CODE16_TABLES = None


def srgb16_code_tables() -> tuple[np.ndarray, np.ndarray, int] | None:
    """(thresholds, bucket table, base) of the exact 16-bit encode (float32),
    or None where the formula jumps a code between two floats (OpenCV's
    ``pow`` is not the same everywhere): callers then use the formula.

    ``thresholds[k]`` (float32, k = 1..65535) is the smallest float32 that
    :func:`srgb16_formula` encodes to code k or above (found by bisection on
    the bit patterns, once a process), ``thresholds[0] = -inf`` and
    ``thresholds[65536] = nan``; ``table`` (uint16) holds the code at the start
    of each bucket from ``base`` (the bucket of threshold 1) to 1.0:
    ``i = clip((bits(x) >> CODE16_SHIFT) - base, 0, len(table) - 1)``,
    ``code = table[i] + (x >= thresholds[table[i] + 1])``, NaN -> 0.
    """
    global _CODE16_TABLES
    if _CODE16_TABLES is None:
        _CODE16_TABLES = _build_code16_tables() or False
    return _CODE16_TABLES or None


def _build_code16_tables():
    k = np.arange(1, 65536)
    one = int(np.float32(1.0).view(np.int32))
    lo = np.zeros(k.size, np.int64)        # bit patterns: code(lo) < k
    hi = np.full(k.size, one, np.int64)    # code(hi) >= k
    while np.any(hi - lo > 1):
        mid = (lo + hi) // 2
        up = srgb16_formula(mid.astype(np.int32).view(np.float32)) >= k
        hi, lo = np.where(up, mid, hi), np.where(up, lo, mid)
    thresholds = np.empty(65537, np.float32)
    thresholds[0], thresholds[65536] = -np.inf, np.nan
    thresholds[1:65536] = hi.astype(np.int32).view(np.float32)
    buckets = hi >> CODE16_SHIFT
    if np.any(np.diff(buckets) <= 0):  # two thresholds in a bucket, or a code skipped
        return None
    base = int(buckets[0])
    starts = (np.arange(base, (one >> CODE16_SHIFT) + 1, dtype=np.int64) << CODE16_SHIFT).astype(np.int32)
    table = np.searchsorted(thresholds[1:65536], starts.view(np.float32), side="right").astype(np.uint16)
    return thresholds, table, base


def srgb16_codes(x: np.ndarray) -> np.ndarray:
    """Exact 16-bit codes (uint16) of float32 linear values, NumPy (the table
    look-up of :func:`srgb16_code_tables`; equals :func:`srgb16_formula`)."""
    x = np.asarray(x, np.float32)
    tables = srgb16_code_tables()
    if tables is None:
        return srgb16_formula(x)
    thresholds, table, base = tables
    return _looked_up_codes(x, (x.view(np.int32) >> CODE16_SHIFT) - np.int32(base), table, thresholds)
