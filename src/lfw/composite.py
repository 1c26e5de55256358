"""Compositing a flare onto an image, and the paper's other blend modes.

``linear`` (default): sRGB -> linear light, add the flare, clip, -> sRGB.
Flare is additive light, so this is the physically right mode.
``max``: per-pixel maximum of the sRGB images (the paper's recommendation).
``screen``: 1 - (1 - a)(1 - b) in sRGB. ``add``: saturating sRGB sum.
``alpha``: alpha = flare intensity (max channel of the sRGB flare).
"""
from __future__ import annotations

import numpy as np

import cv2

from lfw.colorspace import _encode_chunk, decode_srgb8, encode_srgb8, srgb8_to_linear_lut

MODES = ("linear", "max", "screen", "add", "alpha")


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


# Linear light below which adding to any 8-bit sRGB code cannot change it: the sRGB
# curve's steepest slope is 12.92, so the shift stays under 0.45 of a code.
NO_VISIBLE_CHANGE = 0.45 / (12.92 * 255.0)
BAND_VALUES = 98304  # values per row band (about 400 kB of float32: stays in L2)
_BLOCK = 64  # columns per block when looking for flare-free parts of a band


def _linear_add(target_u8: np.ndarray, flare: np.ndarray) -> np.ndarray:
    """sRGB -> linear, + flare, clip, -> sRGB, in row bands that stay in cache.

    Within each band only the columns where the flare can change a code are
    computed; elsewhere the output is the target itself (exactly what the
    full computation would give).
    """
    out = np.empty(target_u8.shape, np.uint8)
    rows, width = target_u8.shape[:2]
    band = max(1, BAND_VALUES // max(1, target_u8[0].size))
    blocks = width // _BLOCK
    lut = srgb8_to_linear_lut()
    scratch = np.empty((band,) + target_u8.shape[1:], np.float32)
    work = np.empty_like(scratch)
    for y0 in range(0, rows, band):
        y1 = min(rows, y0 + band)
        f = flare[y0:y1]
        c0, c1 = _active_columns(f, blocks)
        if c0 >= c1:
            out[y0:y1] = target_u8[y0:y1]
            continue
        if c0 > 0:
            out[y0:y1, :c0] = target_u8[y0:y1, :c0]
        if c1 < width:
            out[y0:y1, c1:] = target_u8[y0:y1, c1:]
        lin = work[:y1 - y0, :c1 - c0]
        lin[...] = lut[target_u8[y0:y1, c0:c1]] if c1 - c0 < width else cv2.LUT(target_u8[y0:y1], lut)
        lin += f[:, c0:c1]
        out[y0:y1, c0:c1] = _encode_chunk(lin, scratch[:y1 - y0, :c1 - c0])
    return out


def _active_columns(f: np.ndarray, blocks: int) -> tuple[int, int]:
    """Column span [c0, c1) of a band where the flare reaches NO_VISIBLE_CHANGE."""
    width = f.shape[1]
    if blocks == 0:
        return (0, width) if f.max() >= NO_VISIBLE_CHANGE else (0, 0)
    peaks = f[:, :blocks * _BLOCK].reshape(f.shape[0], blocks, -1).max(axis=(0, 2))
    active = np.flatnonzero(peaks >= NO_VISIBLE_CHANGE)
    tail = blocks * _BLOCK < width and f[:, blocks * _BLOCK:].max() >= NO_VISIBLE_CHANGE
    if active.size == 0:
        return (blocks * _BLOCK, width) if tail else (0, 0)
    c1 = width if tail else (int(active[-1]) + 1) * _BLOCK
    return int(active[0]) * _BLOCK, c1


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
    from lfw.colorspace import linear_to_srgb, srgb_to_linear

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
