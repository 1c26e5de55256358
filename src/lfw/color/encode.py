"""The exact sRGB encodes of linear-light images, compiled or NumPy (the same bytes).

:func:`encode_srgb8` equals :func:`lfw.color.srgb.srgb8_reference_codes`
(float64, round half up) of its input bit for bit, via
:func:`lfw.color.codes.srgb8_code_tables` (NumPy) or
:func:`lfw.color.codes.srgb8_bucket_tables` (compiled, :mod:`lfw.color._encode_nb`);
:func:`encode_srgb16` equals :func:`lfw.color.codes.srgb16_formula`.
"""
from __future__ import annotations

import cv2
import numpy as np

from lfw import jit
from lfw.color.codes import CODE16_SHIFT, srgb8_codes, srgb16_code_tables, srgb16_codes
from lfw.color.srgb import srgb8_reference_decode, srgb8_to_linear_lut

BAND_VALUES = 1 << 16  # values per band of the NumPy twins (stays in cache)


def _load():
    from lfw.color import _encode_nb
    return _encode_nb


def compiled():
    """The compiled half (:mod:`lfw.color._encode_nb`), or None (see :func:`lfw.jit.load`)."""
    return jit.load(_load)


def decode_srgb8(image_u8: np.ndarray) -> np.ndarray:
    """8-bit sRGB image -> linear-light float32 image of the same shape."""
    return cv2.LUT(np.ascontiguousarray(image_u8), srgb8_to_linear_lut())


_DECODE = None


def decode_table() -> np.ndarray:
    """float64 linear value of each 8-bit sRGB code (the reference decode)."""
    global _DECODE
    if _DECODE is None:
        _DECODE = srgb8_reference_decode()
    return _DECODE


def encode_srgb8(linear: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
    """Linear-light image -> 8-bit sRGB, exactly :func:`lfw.color.srgb.srgb8_reference_codes` of it.

    Clipped to 0..1 (NaN counts as 0), encoded as if in float64 and rounded
    half up, via the threshold table of :func:`lfw.color.codes.srgb8_code_tables`.
    Uses the compiled kernel when Numba is available. ``out``: uint8 of the same shape.
    """
    linear = np.asarray(linear)
    if linear.dtype not in (np.float32, np.float64):
        linear = linear.astype(np.float32)
    if out is None:
        out = np.empty(linear.shape, dtype=np.uint8)
    flat_out = out.reshape(-1)
    k = compiled()
    if k is not None:
        values = np.ascontiguousarray(linear).reshape(-1)
        if values.dtype == np.float32:
            k.encode_flat32(values, flat_out)
        else:
            k.encode_flat(np.asarray(values, np.float64), flat_out)
        return out
    values = linear.reshape(-1)
    for s in range(0, values.size, BAND_VALUES):
        flat_out[s:s + BAND_VALUES] = srgb8_codes(values[s:s + BAND_VALUES])
    return out


def encode_srgb16(linear: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
    """Linear-light image -> 16-bit sRGB (clipped, rounded; NaN -> 0): exactly
    :func:`lfw.color.codes.srgb16_formula` of it (float32), by table look-up;
    the compiled kernel when Numba is available. ``out``: uint16 of the same shape."""
    linear = np.asarray(linear)
    if linear.dtype != np.float32:
        linear = linear.astype(np.float32)
    if out is None:
        out = np.empty(linear.shape, dtype=np.uint16)
    flat_out = out.reshape(-1)
    k, tables = compiled(), srgb16_code_tables()
    if k is not None and tables is not None:
        k.encode16_flat(np.ascontiguousarray(linear).reshape(-1), flat_out, *code16_args(tables))
        return out
    values = linear.reshape(-1)
    for s in range(0, values.size, BAND_VALUES):
        flat_out[s:s + BAND_VALUES] = srgb16_codes(values[s:s + BAND_VALUES])
    return out


def code16_args(tables) -> tuple:
    """The 16-bit code tables (:func:`lfw.color.codes.srgb16_code_tables`) as a
    compiled kernel takes them: (table, thresholds, base, shift)."""
    thresholds, table, base = tables
    return table, thresholds, np.int32(base), np.int32(CODE16_SHIFT)


@jit.register_warmup
def _warm() -> None:
    f = np.zeros((2, 2, 3), np.float32)
    encode_srgb8(f, np.empty(f.shape, np.uint8))
    encode_srgb8(f.astype(np.float64), np.empty(f.shape, np.uint8))
    encode_srgb16(f, np.empty(f.shape, np.uint16))
