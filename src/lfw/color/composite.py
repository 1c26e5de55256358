"""Compositing a flare onto an image, and the paper's other blend modes.

``linear`` (default): sRGB -> linear light, add the flare, clip, -> sRGB,
exactly as in float64 with rounding half up. Flare is additive light, so this
is the physically right mode.
``max``: per-pixel maximum of the sRGB images (the paper's recommendation).
``screen``: 1 - (1 - a)(1 - b) in sRGB. ``add``: saturating sRGB sum.
``alpha``: alpha = flare intensity (max channel of the sRGB flare).
"""
from __future__ import annotations

import cv2
import numpy as np

from lfw import jit
from lfw.color.codes import srgb8_codes
from lfw.color.encode import BAND_VALUES, compiled, decode_srgb8, decode_table, encode_srgb8
from lfw.color.srgb import linear_to_srgb, srgb_to_linear

MODES = ("linear", "max", "screen", "add", "alpha")

#: Linear light below which adding to any 8-bit sRGB code cannot change it: the
#: curve's steepest slope is 12.92, so the shift stays under 0.45 of a code
#: (checked for every code in the tests).
NO_VISIBLE_CHANGE = 0.45 / (12.92 * 255.0)


def composite(target_u8: np.ndarray, flare_linear: np.ndarray, mode: str = "linear") -> np.ndarray:
    """Composite a linear-light flare (float32 HxWx3) onto an 8-bit sRGB RGB image."""
    if mode not in MODES:
        raise ValueError(f"unknown compositing mode {mode!r}; expected one of {', '.join(MODES)}")
    if target_u8.shape[:2] != flare_linear.shape[:2]:
        raise ValueError(f"flare size {flare_linear.shape[1]}x{flare_linear.shape[0]} does not match "
                         f"target size {target_u8.shape[1]}x{target_u8.shape[0]}")
    if mode == "linear":
        return _linear_add(target_u8, flare_linear)
    return composite_srgb(target_u8, encode_srgb8(flare_linear), mode)


def _linear_add(target_u8: np.ndarray, flare: np.ndarray) -> np.ndarray:
    """sRGB -> linear, + flare, clip, -> sRGB: exactly the float64 reference
    (:func:`lfw.color.srgb.srgb8_reference_codes` of ``decode + flare``)."""
    return composite_linear(target_u8, flare)


def composite_linear(target_u8: np.ndarray, flare: np.ndarray) -> np.ndarray:
    """``code(decode(target) + flare)``: the exact linear composite (uint8),
    compiled or NumPy (the same bytes)."""
    target = np.ascontiguousarray(target_u8)
    out = np.empty(target.shape, np.uint8)
    k = compiled()
    if k is not None:
        k.composite_flat(target.reshape(-1), np.ascontiguousarray(flare, np.float32).reshape(-1),
                         out.reshape(-1))
        return out
    t, f, o = target.reshape(-1), np.asarray(flare, np.float32).reshape(-1), out.reshape(-1)
    lut = decode_table()
    for s in range(0, t.size, BAND_VALUES):
        x = cv2.LUT(t[s:s + BAND_VALUES], lut).reshape(-1)
        x += f[s:s + BAND_VALUES]
        o[s:s + BAND_VALUES] = srgb8_codes(x)
    return out


def composite_srgb(target_u8: np.ndarray, flare_u8: np.ndarray, mode: str = "linear") -> np.ndarray:
    """Composite an 8-bit sRGB flare-only image (e.g. a render on black) onto a target."""
    if target_u8.shape != flare_u8.shape:
        raise ValueError(f"flare image {flare_u8.shape[1]}x{flare_u8.shape[0]} and target "
                         f"{target_u8.shape[1]}x{target_u8.shape[0]} differ in size")
    if mode == "linear":
        return _linear_add(target_u8, decode_srgb8(flare_u8))
    out = blend_srgb(target_u8.astype(np.float32) / 255.0, flare_u8.astype(np.float32) / 255.0, mode)
    return np.clip(out * 255.0 + 0.5, 0, 255).astype(np.uint8)


def blend_srgb(a: np.ndarray, b: np.ndarray, mode: str) -> np.ndarray:
    """The sRGB blend modes on float images in 0..1: ``a`` the target, ``b`` the flare."""
    if mode == "max":
        return np.maximum(a, b)
    if mode == "add":
        return np.minimum(a + b, 1.0)
    if mode == "screen":
        return 1.0 - (1.0 - a) * (1.0 - b)
    if mode == "alpha":
        alpha = b.max(axis=2, keepdims=True)
        return b * alpha + a * (1.0 - alpha)
    raise ValueError(f"unknown compositing mode {mode!r}; expected one of {', '.join(MODES)}")


def composite_float(target: np.ndarray, flare_linear: np.ndarray, mode: str = "linear") -> np.ndarray:
    """Composite a linear flare onto a float32 sRGB image in 0..1, in float (no 8-bit step)."""
    a = np.clip(target, 0.0, 1.0)
    if mode == "linear":
        return linear_to_srgb(srgb_to_linear(a) + flare_linear)
    return blend_srgb(a, linear_to_srgb(flare_linear), mode).astype(np.float32)


def composite_image(target: np.ndarray, flare_linear: np.ndarray, mode: str = "linear") -> np.ndarray:
    """:func:`composite` for a uint8 target, :func:`composite_float` for a float32 one (0..1 sRGB)."""
    if target.dtype == np.uint8:
        return composite(target, flare_linear, mode)
    if target.dtype == np.float32:
        return composite_float(target, flare_linear, mode)
    raise TypeError(f"images must be uint8 or float32, got {target.dtype}")


@jit.register_warmup
def _warm() -> None:
    composite_linear(np.zeros((2, 2, 3), np.uint8), np.zeros((2, 2, 3), np.float32))
