"""sRGB <-> linear light by formula, HSV -> RGB, luminance (NumPy only).

All float images are linear-light float32 unless a name says ``srgb``.
"""
from __future__ import annotations

import colorsys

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
