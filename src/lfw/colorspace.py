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
    """Linear-light float32 image -> 8-bit sRGB (clipped, rounded).

    Works in row bands with one reused scratch buffer, so the arithmetic
    stays in cache and no memory is allocated per band.
    """
    linear = np.asarray(linear, dtype=np.float32)
    if out is None:
        out = np.empty(linear.shape, dtype=np.uint8)
    rows = linear.shape[0]
    row_size = max(1, linear[0].size) if rows else 1
    band = max(1, min(rows, 32768 // row_size)) if rows else 1
    scratch = np.empty((band,) + linear.shape[1:], np.float32)
    for y0 in range(0, rows, band):
        chunk = linear[y0:y0 + band]
        out[y0:y0 + band] = _encode_chunk(chunk, scratch[:chunk.shape[0]])
    return out


_DARK_CODE = 10  # 8-bit codes up to here come from the linear segment (x < 0.0031308)
_CURVE_FLOOR = np.float32(0.00083)  # below this the curve 1.055 x^(1/2.4) - 0.055 is negative


def _encode_chunk(chunk: np.ndarray, v: np.ndarray) -> np.ndarray:
    """sRGB encode of one band (``v``: scratch of the same shape).

    The curve for every value (rounded and saturated by OpenCV), then the
    linear segment for the codes <= 10 where linear light is below 0.0031308.
    Negative input counts as 0.
    """
    np.clip(chunk, _CURVE_FLOOR, np.float32(1.0), out=v)
    np.power(v, np.float32(1 / 2.4), out=v)
    out = cv2.convertScaleAbs(v, alpha=1.055 * 255.0, beta=-0.055 * 255.0)
    dark = out <= _DARK_CODE
    count = int(np.count_nonzero(dark))
    if count == 0:
        return out
    if count * 4 > out.size:  # mostly dark (a flare on black): one pass over everything
        np.clip(chunk, np.float32(0.0), np.float32(1.0), out=v)
        return np.where(dark, cv2.convertScaleAbs(v, alpha=12.92 * 255.0), out)
    out[dark] = cv2.convertScaleAbs(np.clip(chunk[dark], 0.0, 1.0), alpha=12.92 * 255.0).ravel()
    return out


def encode_srgb16(linear: np.ndarray) -> np.ndarray:
    """Linear-light float32 image -> 16-bit sRGB (clipped, rounded)."""
    return np.round(linear_to_srgb(linear) * 65535.0).astype(np.uint16)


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
