"""An accumulation buffer for linear light, at full and at coarse resolution.

Smooth components are rendered on coarse grids (every f-th pixel) and
upsampled once at the end; sharp ones go to the full-resolution buffer, each
only inside its bounding box.
"""
from __future__ import annotations

import math

import cv2
import numpy as np

from lfw.render.frame import Frame

LEVELS = (1, 2, 4, 8)


class Region:
    """A window of one buffer level: ``pixels`` (a view to add into) and the
    full-resolution pixel coordinates of its sample centres (``xs`` columns,
    ``ys`` rows, 1-D)."""

    def __init__(self, pixels: np.ndarray, xs: np.ndarray, ys: np.ndarray, factor: int):
        self.pixels, self.xs, self.ys, self.factor = pixels, xs, ys, factor

    @property
    def empty(self) -> bool:
        return self.pixels.size == 0


class Canvas:
    def __init__(self, frame: Frame):
        self.frame = frame
        self._buffers: dict[int, np.ndarray] = {}
        self._patches: list[tuple[int, int, np.ndarray]] = []  # full-resolution (row, col, pixels)

    def _buffer(self, factor: int) -> np.ndarray:
        buf = self._buffers.get(factor)
        if buf is None:
            h = math.ceil(self.frame.height / factor)
            w = math.ceil(self.frame.width / factor)
            buf = self._buffers[factor] = np.zeros((h, w, 3), np.float32)
        return buf

    def level_for(self, feature_px: float, samples: float = 2.5) -> int:
        """Coarsest level whose spacing still resolves ``feature_px`` with ``samples`` samples."""
        best = 1
        for f in LEVELS:
            if feature_px / f >= samples and self.frame.width / f >= 48 and self.frame.height / f >= 32:
                best = f
        return best

    def region(self, factor: int, x0: float, y0: float, x1: float, y1: float) -> Region:
        """Window covering pixel box [x0, x1) x [y0, y1) (continuous px) at ``factor``.

        Full-resolution windows are separate patches (no full-frame buffer is
        allocated for a few small sharp sprites); they are added in ``result``.
        """
        if not all(math.isfinite(v) for v in (x0, y0, x1, y1)):  # never reached from a valid spec
            x0 = y0 = x1 = y1 = 0.0
        if factor == 1:
            return self._patch(x0, y0, x1, y1)
        buf = self._buffer(factor)
        h, w = buf.shape[:2]
        j0 = max(0, int(math.floor(x0 / factor)))
        j1 = min(w, int(math.ceil(x1 / factor)))
        i0 = max(0, int(math.floor(y0 / factor)))
        i1 = min(h, int(math.ceil(y1 / factor)))
        j1, i1 = max(j0, j1), max(i0, i1)
        xs = (np.arange(j0, j1, dtype=np.float32) + 0.5) * factor
        ys = (np.arange(i0, i1, dtype=np.float32) + 0.5) * factor
        return Region(buf[i0:i1, j0:j1], xs, ys, factor)

    def _patch(self, x0, y0, x1, y1) -> Region:
        W, H = self.frame.width, self.frame.height
        j0, j1 = max(0, int(math.floor(x0))), min(W, int(math.ceil(x1)))
        i0, i1 = max(0, int(math.floor(y0))), min(H, int(math.ceil(y1)))
        j1, i1 = max(j0, j1), max(i0, i1)
        pixels = np.zeros((i1 - i0, j1 - j0, 3), np.float32)
        if pixels.size:
            self._patches.append((i0, j0, pixels))
        xs = np.arange(j0, j1, dtype=np.float32) + 0.5
        ys = np.arange(i0, i1, dtype=np.float32) + 0.5
        return Region(pixels, xs, ys, 1)

    def whole(self, factor: int) -> Region:
        return self.region(factor, 0, 0, self.frame.width, self.frame.height)

    def result(self) -> np.ndarray:
        """Sum of all levels at full resolution, float32 (H, W, 3).

        Coarse levels are upsampled step by step (bilinear, pixel centres
        aligned) and added to the next finer level; full-resolution patches
        are added last, each in its own box.
        """
        H, W = self.frame.height, self.frame.width
        acc, acc_factor = None, None
        for factor in sorted(self._buffers, reverse=True):
            buf = self._buffers[factor]
            if acc is not None:
                acc = self._upsample(acc, acc_factor, factor)
                acc = cv2.add(acc, buf)
            else:
                acc = buf
            acc_factor = factor
        if acc is None:
            out = np.zeros((H, W, 3), np.float32)
        else:
            out = self._upsample(acc, acc_factor, 1)
        for i0, j0, pixels in self._patches:
            h, w = pixels.shape[:2]
            view = out[i0:i0 + h, j0:j0 + w]
            np.add(view, pixels, out=view)
        return out

    def _upsample(self, acc: np.ndarray, src: int, dst: int) -> np.ndarray:
        h = math.ceil(self.frame.height / dst)
        w = math.ceil(self.frame.width / dst)
        r = src // dst
        up = cv2.resize(acc, (acc.shape[1] * r, acc.shape[0] * r), interpolation=cv2.INTER_LINEAR)
        return up if up.shape[:2] == (h, w) else np.ascontiguousarray(up[:h, :w])
