"""The canvas's last pixel step, compiled (:mod:`lfw.render._canvas_pass_nb`) or in NumPy.

:func:`canvas_pass`: one pass per output row: bilinear upsample of the
canvas's finest coarse level (across by OpenCV, down here), plus the
full-resolution patches, then either the float32 layer, or the flare
composited onto an image, or encoded on black. The compiled kernel and the
NumPy twin (:func:`canvas_pass_numpy`) do the same float32 arithmetic in the
same order, so both give identical bytes (tested).
"""
from __future__ import annotations

import cv2
import numpy as np

from lfw import jit
from lfw.color.composite import NO_VISIBLE_CHANGE, composite_linear
from lfw.color.encode import BAND_VALUES, encode_srgb8
from lfw.workspace import Workspace, empty


def _load():
    from lfw.render import _canvas_pass_nb
    return _canvas_pass_nb


def compiled():
    """The compiled half, or None (see :func:`lfw.jit.load`)."""
    return jit.load(_load)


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
                mode: str = "layer", target: np.ndarray | None = None, workspace: Workspace | None = None) -> np.ndarray:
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
    wide, rows, box = pass_rows(coarse, r, box, W, H, workspace)
    k = compiled()
    if k is None:
        return canvas_pass_numpy(wide, rows, box, patches, W, H, mode, target)
    data, index = patch_arrays(patches)
    out_f = np.empty((H, W * 3) if mode == "layer" else (1, 3), np.float32)  # every value written
    if mode == "composite":
        target2 = np.ascontiguousarray(target).reshape(H, W * 3)
        out_u8 = np.empty((H, W * 3), np.uint8)
    else:
        target2 = np.zeros((1, 3), np.uint8)
        out_u8 = np.zeros((H, W * 3) if mode == "encode" else (1, 3), np.uint8)
    level = np.float32(0.0 if mode == "layer" else trim_level())
    k.canvas_rows(wide, *rows, np.array(box, np.int64), level, data, index,
                  MODES.index(mode), target2, out_f, out_u8)
    return (out_f if mode == "layer" else out_u8).reshape(H, W, 3)


def pass_rows(coarse, r, box, W, H, workspace: Workspace | None = None):
    """(the coarse level upsampled across, 2-D; the two rows and weights of each
    output row; the box clipped to the frame, all 0 when empty) for a pass."""
    y0, y1, x0, x1 = (int(v) for v in box) if coarse is not None else (0, 0, 0, 0)
    y0, y1, x0, x1 = max(0, y0), min(H, y1), max(0, x0), min(W, x1)
    if y1 <= y0 or x1 <= x0:
        y0 = y1 = x0 = x1 = 0
    if y1 > y0:
        h, w = coarse.shape[:2]
        wide = empty(workspace, "canvas.wide", (h, w * r, 3), np.float32)
        cv2.resize(coarse, (w * r, h), dst=wide, interpolation=cv2.INTER_LINEAR)
        wide = wide.reshape(h, -1)  # (h, >= W * 3)
        rows = upsample_weights(H, coarse.shape[0], r)
    else:
        wide = np.zeros((1, 3), np.float32)
        rows = upsample_weights(H, 1, 1)
    return wide, rows, (y0, y1, x0, x1)


def patch_arrays(patches):
    """(all patch values in one float32 array, (row0, col0, h, w, offset) int64 per patch)."""
    index = np.zeros((len(patches), 5), np.int64)
    offset = 0
    for n, (pr, pc, pixels) in enumerate(patches):
        index[n] = (pr, pc, pixels.shape[0], pixels.shape[1], offset)
        offset += pixels.size
    data = (np.concatenate([np.ascontiguousarray(p, np.float32).reshape(-1) for _, _, p in patches])
            if patches else np.zeros(1, np.float32))
    return data, index


def trim_level() -> float:
    """Where both coarse rows behind an output row stay below this in magnitude
    (from either end of the row), the compiled composite and encode leave the
    columns out: their blend stays below ``composite.NO_VISIBLE_CHANGE``, so no
    8-bit code changes there (tested) and the bytes are those of the NumPy twin."""
    return NO_VISIBLE_CHANGE / 2


def canvas_pass_numpy(wide, rows, box, patches, W, H, mode, target):
    """NumPy twin of ``_canvas_pass_nb.canvas_rows`` (same float32 operations, same order)."""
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
    return encode_srgb8(out)


@jit.register_warmup
def _warm() -> None:
    f = np.zeros((2, 2, 3), np.float32)
    for mode in MODES:
        canvas_pass(f[::1, ::1].copy(), 2, (0, 2, 0, 2), [(0, 0, f)], 2, 2, mode,
                    np.zeros(f.shape, np.uint8) if mode == "composite" else None)
