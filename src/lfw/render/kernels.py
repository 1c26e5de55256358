"""The last pixel steps of a render, compiled (Numba) or in NumPy.

* :func:`canvas_pass` - one pass per output row: bilinear upsample of the
  canvas's finest coarse level (across by OpenCV, down here), plus the
  full-resolution patches, then either the float32 layer, or the flare
  composited onto an image, or encoded on black;
* :func:`encode_srgb8` / :func:`composite_linear` - the same encode and
  composite for a flare already at full resolution;
* :func:`encode_srgb16` / :func:`flare16_mask` - the exact 16-bit encode
  (:func:`lfw.colorspace.srgb16_code_tables`), and the ``--pairs`` flare
  file's pixels (straight into an uncompressed PNG, :mod:`lfw.pngstore`, or
  BGR for OpenCV) with the light-core mask, in one pass.

The encode is exact: it equals :func:`lfw.colorspace.srgb8_reference_codes`
(float64, round half up) of ``decode(target) + flare`` bit for bit, via
:func:`lfw.colorspace.srgb8_code_tables`. The compiled kernels
(``lfw.render._compiled``, single-threaded, cached on disk) and the NumPy
twins below do the same float32 arithmetic in the same order, so both give
identical bytes (tested). NumPy is used when Numba cannot be imported, the
environment variable ``LFW_NO_NUMBA`` is set (to anything but ``0``), or
inside :func:`numpy_only` (small ``lfw gen`` runs: loading Numba costs more
than it saves there).
"""
from __future__ import annotations

import os
import sys
import threading
from contextlib import contextmanager

import cv2
import numpy as np

from lfw.colorspace import (
    CODE16_SHIFT, REC709_LUMINANCE, CODE_SHIFT, srgb8_code_tables, srgb8_code_tables32, srgb8_codes,
    srgb8_reference_decode, srgb16_code_tables, srgb16_codes,
)

BAND_VALUES = 1 << 16  # values per band of the NumPy twins (stays in cache)

_MODULE = None  # the compiled module, or False when Numba is unusable
_NUMPY_ONLY = False  # set by numpy_only(): this process uses the NumPy twins

#: Samples per worker from which a run loads the compiled kernels: loading
#: Numba costs about 0.5 s a process (more on a loaded machine), the kernels
#: save 20-40 ms a 1080p image. Both paths give the same bytes.
COMPILE_MIN_SAMPLES = 8


def compiled():
    """The compiled kernel module, or None (no Numba, ``LFW_NO_NUMBA`` set, or
    inside :func:`numpy_only`)."""
    global _MODULE
    if _NUMPY_ONLY or os.environ.get("LFW_NO_NUMBA", "0") not in ("", "0"):
        return None
    if _MODULE is None:
        try:
            from lfw.render import _compiled
            _MODULE = _compiled
        except Exception:  # noqa: BLE001 - ImportError, or Numba broken on this platform
            _MODULE = False
    return _MODULE or None


@contextmanager
def numpy_only(enabled: bool = True):
    """Within the block, use the NumPy twins (no Numba import) when ``enabled``."""
    global _NUMPY_ONLY
    before = _NUMPY_ONLY
    _NUMPY_ONLY = bool(enabled) or before
    try:
        yield
    finally:
        _NUMPY_ONLY = before


def set_numpy_only(enabled: bool) -> None:
    """Use the NumPy twins in this process from now on (a worker's setting)."""
    global _NUMPY_ONLY
    _NUMPY_ONLY = bool(enabled)


_SCRATCH = threading.local()


def scratch(name: str, shape: tuple, dtype) -> np.ndarray:
    """A reusable work array of this thread (contents undefined): large fresh
    arrays cost page faults (~0.2 ms a MB), a render needs the same sizes again."""
    pool = getattr(_SCRATCH, "arrays", None)
    if pool is None:
        pool = _SCRATCH.arrays = {}
    a = pool.get(name)
    if a is None or a.shape != tuple(shape) or a.dtype != np.dtype(dtype):
        a = pool[name] = np.empty(shape, dtype)
    return a


def _tables():
    thresholds, table, base = srgb8_code_tables()
    return table, thresholds, base, CODE_SHIFT


def decode_table() -> np.ndarray:
    """float64 linear value of each 8-bit sRGB code (the reference decode)."""
    global _DECODE
    if _DECODE is None:
        _DECODE = srgb8_reference_decode()
    return _DECODE


_DECODE = None


def warm() -> bool:
    """Load (or compile, on the first run after install) every kernel now:
    call before forking workers so each does not pay it. True if compiled."""
    k = compiled()
    if k is None:
        return False
    f = np.zeros((2, 2, 3), np.float32)
    encode_srgb8(f, np.empty(f.shape, np.uint8))
    encode_srgb8(f.astype(np.float64), np.empty(f.shape, np.uint8))
    composite_linear(np.zeros(f.shape, np.uint8), f)
    encode_srgb16(f, np.empty(f.shape, np.uint16))
    flare16_mask(f)
    for mode in ("layer", "composite", "encode"):
        canvas_pass(f[::1, ::1].copy(), 2, (0, 2, 0, 2), [(0, 0, f)], 2, 2, mode,
                    np.zeros(f.shape, np.uint8) if mode == "composite" else None)
    return True


def encode_srgb8(linear: np.ndarray, out: np.ndarray) -> None:
    """out[...] = exact 8-bit sRGB codes of ``linear`` (float32 or float64)."""
    flat_out = out.reshape(-1)
    k = compiled()
    if k is not None:
        values = np.ascontiguousarray(linear).reshape(-1)
        if values.dtype == np.float32:
            thresholds32, table32 = srgb8_code_tables32()
            k.encode_flat32(values, flat_out, table32, thresholds32)
        else:
            k.encode_flat(values, flat_out, *_tables())
        return
    values = np.asarray(linear).reshape(-1)
    for s in range(0, values.size, BAND_VALUES):
        flat_out[s:s + BAND_VALUES] = srgb8_codes(values[s:s + BAND_VALUES])


def encode_srgb16(linear: np.ndarray, out: np.ndarray) -> None:
    """out[...] = exact 16-bit sRGB codes of float32 ``linear``
    (:func:`lfw.colorspace.srgb16_formula`, by table look-up)."""
    flat_out = out.reshape(-1)
    k, tables = compiled(), srgb16_code_tables()
    if k is not None and tables is not None:
        k.encode16_flat(np.ascontiguousarray(linear).reshape(-1), flat_out, *_tables16(tables))
        return
    values = np.asarray(linear).reshape(-1)
    for s in range(0, values.size, BAND_VALUES):
        flat_out[s:s + BAND_VALUES] = srgb16_codes(values[s:s + BAND_VALUES])


def flare16_mask(flare: np.ndarray, png=None, limit: float = 1.0) -> tuple[np.ndarray | int, np.ndarray]:
    """The flare file's pixels and the light-core mask of the float32 RGB layer
    ``flare``, in one pass (what ``--pairs`` writes to ``flare/`` and ``mask/``).

    -> (16-bit sRGB codes in BGR order, uint16 (H, W, 3), as OpenCV writes
    them; or, when ``png`` (a 16-bit :class:`lfw.pngstore.StoredPng` of the
    layer's size) is given, the codes are written into its rows and this is
    the Adler-32 of those rows, for :func:`lfw.pngstore.finish`;
    mask, uint8 (H, W): 255 where the luminance is >= ``limit``). The codes
    equal ``encode_srgb16(flare)`` and the mask :func:`lfw.lights.light_mask`
    exactly.
    """
    flare = np.ascontiguousarray(flare, np.float32)
    h, w = flare.shape[:2]
    mask = np.empty((h, w), np.uint8)
    codes = None if png is not None else np.empty((h, w, 3), np.uint16)
    k, tables = compiled(), srgb16_code_tables()
    if k is not None and tables is not None and sys.byteorder == "little":
        if png is not None:
            from lfw.pngstore import uint16_view
            out, offsets = uint16_view(png)
        else:
            out, offsets = codes.reshape(-1), np.arange(h, dtype=np.int64) * (w * 3)
        adler = k.flare16_mask(flare.reshape(-1), w, out, offsets, png is not None, mask.reshape(-1),
                               *_tables16(tables), np.array(REC709_LUMINANCE, np.float32), np.float32(limit))
        return (int(adler) if png is not None else codes), mask
    from lfw.lights import light_mask
    from lfw.pngstore import adler32, fill_rows
    rgb = np.empty((h, w, 3), np.uint16)
    encode_srgb16(flare, rgb)
    mask[...] = light_mask(flare, limit)
    if png is not None:
        fill_rows(png, rgb)
        return adler32(png), mask
    codes[...] = rgb[..., ::-1]
    return codes, mask


def _tables16(tables):
    thresholds, table, base = tables
    return table, thresholds, np.int32(base), np.int32(CODE16_SHIFT)


def composite_linear(target_u8: np.ndarray, flare: np.ndarray) -> np.ndarray:
    """``code(decode(target) + flare)``: the exact linear composite (uint8)."""
    target = np.ascontiguousarray(target_u8)
    out = np.empty(target.shape, np.uint8)
    k = compiled()
    if k is not None:
        k.composite_flat(target.reshape(-1), np.ascontiguousarray(flare, np.float32).reshape(-1),
                         out.reshape(-1), decode_table(), *_tables())
        return out
    t, f, o = target.reshape(-1), np.asarray(flare, np.float32).reshape(-1), out.reshape(-1)
    lut = decode_table()
    for s in range(0, t.size, BAND_VALUES):
        x = cv2.LUT(t[s:s + BAND_VALUES], lut).reshape(-1)
        x += f[s:s + BAND_VALUES]
        o[s:s + BAND_VALUES] = srgb8_codes(x)
    return out


def upsample_weights(n_out: int, n_in: int, r: int):
    """Bilinear upsample by ``r`` with pixel centres aligned and edges
    repeated (as cv2.INTER_LINEAR): (index0, index1, weight0, weight1) per
    output index; int64 indices, float32 weights."""
    s = (np.arange(n_out, dtype=np.float64) + 0.5) / r - 0.5
    i0 = np.floor(s).astype(np.int64)
    w1 = s - i0
    low, high = i0 < 0, i0 >= n_in - 1
    i0[low], w1[low] = 0, 0.0
    i0[high], w1[high] = n_in - 1, 0.0
    i1 = np.minimum(i0 + 1, n_in - 1)
    return i0, i1, (1.0 - w1).astype(np.float32), w1.astype(np.float32)


MODES = ("layer", "composite", "encode")


def canvas_pass(coarse: np.ndarray | None, r: int, box, patches, width: int, height: int,
                mode: str = "layer", target: np.ndarray | None = None) -> np.ndarray:
    """Full-resolution flare from a coarse level and patches, in one pass.

    ``coarse``: (h, w, 3) float32 at ``r`` times coarser (None: none),
    upsampled bilinearly (pixel centres aligned, edges repeated): across by
    OpenCV (``cv2.resize``, as fast as it gets), then down between two rows
    here; ``box``: full-resolution (y0, y1, x0, x1) outside which ``coarse``
    upsamples to 0; ``patches``: (row0, col0, pixels) added in order.
    ``mode``: ``layer`` -> float32 (H, W, 3); ``composite`` -> uint8
    linear composite onto ``target``; ``encode`` -> uint8 flare on black.
    """
    if mode not in MODES:
        raise ValueError(f"unknown canvas pass {mode!r}")
    H, W = int(height), int(width)
    y0, y1, x0, x1 = (int(v) for v in box) if coarse is not None else (0, 0, 0, 0)
    y0, y1, x0, x1 = max(0, y0), min(H, y1), max(0, x0), min(W, x1)
    if y1 <= y0 or x1 <= x0:
        y0 = y1 = x0 = x1 = 0
    if y1 > y0:
        h, w = coarse.shape[:2]
        wide = scratch("wide", (h, w * r, 3), np.float32)
        cv2.resize(coarse, (w * r, h), dst=wide, interpolation=cv2.INTER_LINEAR)
        wide = wide.reshape(h, -1)  # (h, >= W * 3)
        rows = upsample_weights(H, coarse.shape[0], r)
    else:
        wide = np.zeros((1, 3), np.float32)
        rows = upsample_weights(H, 1, 1)
    k = compiled()
    if k is None:
        return _canvas_pass_numpy(wide, rows, (y0, y1, x0, x1), patches, W, H, mode, target)
    index = np.zeros((len(patches), 5), np.int64)
    offset = 0
    for n, (pr, pc, pixels) in enumerate(patches):
        index[n] = (pr, pc, pixels.shape[0], pixels.shape[1], offset)
        offset += pixels.size
    data = (np.concatenate([np.ascontiguousarray(p, np.float32).reshape(-1) for _, _, p in patches])
            if patches else np.zeros(1, np.float32))
    out_f = np.empty((H, W * 3) if mode == "layer" else (1, 3), np.float32)  # every value written
    if mode == "composite":
        target2 = np.ascontiguousarray(target).reshape(H, W * 3)
        out_u8 = np.empty((H, W * 3), np.uint8)
    else:
        target2 = np.zeros((1, 3), np.uint8)
        out_u8 = np.zeros((H, W * 3) if mode == "encode" else (1, 3), np.uint8)
    k.canvas_rows(wide, rows, np.array((y0, y1, x0, x1), np.int64), data, index,
                  MODES.index(mode), target2, decode_table(), *_tables(), *srgb8_code_tables32()[::-1],
                  out_f, out_u8)
    return (out_f if mode == "layer" else out_u8).reshape(H, W, 3)


def _canvas_pass_numpy(wide, rows, box, patches, W, H, mode, target):
    """NumPy twin of ``_compiled.canvas_rows`` (same float32 operations, same order)."""
    out = np.zeros((H, W, 3), np.float32)
    y0, y1, x0, x1 = box
    if y1 > y0:
        ri0, ri1, rw0, rw1 = rows
        src = wide[:, x0 * 3:x1 * 3]
        band = max(1, BAND_VALUES // max(1, (x1 - x0) * 3))
        for s in range(y0, y1, band):
            e = min(y1, s + band)
            out[s:e, x0:x1] = (rw0[s:e, None] * src[ri0[s:e]] + rw1[s:e, None] * src[ri1[s:e]]
                               ).reshape(e - s, x1 - x0, 3)
    for pr, pc, pixels in patches:
        view = out[pr:pr + pixels.shape[0], pc:pc + pixels.shape[1]]
        np.add(view, pixels, out=view)
    if mode == "layer":
        return out
    if mode == "composite":
        return composite_linear(target, out)
    codes = np.empty(out.shape, np.uint8)
    encode_srgb8(out, codes)
    return codes
