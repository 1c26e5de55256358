"""Colour conversions: sRGB <-> linear light, HSV -> RGB.

All float images are linear-light float32 unless a name says ``srgb``.
"""
from __future__ import annotations

import colorsys

import cv2
import numpy as np

_SRGB8_TO_LINEAR = None


def srgb_to_linear(values: np.ndarray) -> np.ndarray:
    """sRGB-encoded values in 0..1 -> linear light (IEC 61966-2-1), float32."""
    v = np.asarray(values, dtype=np.float32)
    return np.where(v <= 0.04045, v / 12.92, ((v + 0.055) / 1.055) ** 2.4).astype(np.float32)


def linear_to_srgb(values: np.ndarray) -> np.ndarray:
    """Linear light (clipped to 0..1) -> sRGB-encoded 0..1, float32."""
    v = np.clip(np.asarray(values, dtype=np.float32), 0.0, 1.0)
    return np.where(v <= 0.0031308, v * 12.92, 1.055 * np.power(v, 1 / 2.4) - 0.055).astype(np.float32)


def srgb8_to_linear_lut() -> np.ndarray:
    """256-entry float32 table: 8-bit sRGB code -> linear light."""
    global _SRGB8_TO_LINEAR
    if _SRGB8_TO_LINEAR is None:
        _SRGB8_TO_LINEAR = srgb_to_linear(np.arange(256, dtype=np.float32) / 255.0)
    return _SRGB8_TO_LINEAR


def decode_srgb8(image_u8: np.ndarray) -> np.ndarray:
    """8-bit sRGB image -> linear-light float32 image of the same shape."""
    return cv2.LUT(np.ascontiguousarray(image_u8), srgb8_to_linear_lut())


def encode_srgb8(linear: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
    """Linear-light image -> 8-bit sRGB, exactly :func:`srgb8_reference_codes` of it.

    Clipped to 0..1 (NaN counts as 0), encoded as if in float64 and rounded
    half up, via the threshold table of :func:`srgb8_code_tables`. Uses the
    compiled kernel when Numba is available.
    """
    from lfw.render import kernels

    linear = np.asarray(linear)
    if linear.dtype not in (np.float32, np.float64):
        linear = linear.astype(np.float32)
    if out is None:
        out = np.empty(linear.shape, dtype=np.uint8)
    kernels.encode_srgb8(linear, out)
    return out


def srgb8_reference_codes(linear: np.ndarray) -> np.ndarray:
    """The definition of the 8-bit encode (slow, float64): clip to 0..1, sRGB
    curve (IEC 61966-2-1), ``floor(255 s + 0.5)``. int64 codes."""
    x = np.clip(np.asarray(linear, np.float64), 0.0, 1.0)
    s = np.where(x <= 0.0031308, 12.92 * x, 1.055 * np.power(x, 1 / 2.4) - 0.055)
    return np.floor(s * 255.0 + 0.5).astype(np.int64)


def srgb8_reference_decode() -> np.ndarray:
    """256-entry float64 table: 8-bit sRGB code -> linear light (the definition)."""
    v = np.arange(256, dtype=np.float64) / 255.0
    return np.where(v <= 0.04045, v / 12.92, ((v + 0.055) / 1.055) ** 2.4)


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
    the bit patterns, ~30 ms once), ``thresholds[0] = -inf`` and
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


def encode_srgb16(linear: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
    """Linear-light image -> 16-bit sRGB (clipped, rounded; NaN -> 0): exactly
    :func:`srgb16_formula` of it (float32), by table look-up; the compiled
    kernel when Numba is available (about 10 ms at 1920 x 1080 x 3, the formula 60)."""
    from lfw.render import kernels

    linear = np.asarray(linear)
    if linear.dtype != np.float32:
        linear = linear.astype(np.float32)
    if out is None:
        out = np.empty(linear.shape, dtype=np.uint16)
    kernels.encode_srgb16(linear, out)
    return out


def hsv_to_linear_rgb(hue_deg: float, saturation: float, value: float) -> tuple[float, float, float]:
    """HSV (hue in degrees 0..360, saturation and value 0..1) -> linear RGB.

    HSV is read as a display (sRGB-encoded) colour, as colour pickers show it,
    and converted to linear light.
    """
    r, g, b = colorsys.hsv_to_rgb((hue_deg % 360.0) / 360.0, saturation, value)
    lin = srgb_to_linear(np.array([r, g, b], dtype=np.float32))
    return float(lin[0]), float(lin[1]), float(lin[2])


#: Rec. 709 / sRGB luminance weights of linear R, G, B
REC709_LUMINANCE = (0.2126, 0.7152, 0.0722)


def luminance(rgb: np.ndarray) -> np.ndarray:
    """Rec. 709 luminance of linear RGB (last axis); the one place these weights live."""
    wr, wg, wb = REC709_LUMINANCE
    return rgb[..., 0] * wr + rgb[..., 1] * wg + rgb[..., 2] * wb
