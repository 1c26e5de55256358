"""An accumulation buffer for linear light, at full and at coarse resolution.

Smooth components are rendered on coarse grids (every f-th pixel) and
upsampled once at the end; sharp ones go to the full-resolution buffer, each
only inside its bounding box. The last step (upsample to full resolution, add
the patches, and optionally composite or encode) is one pass per output row
(:func:`lfw.render.canvas_pass.canvas_pass`), only over the rows and columns the
flare reaches.

Memory is bounded by design: once the full-resolution patches of the
elements already drawn hold more than :data:`PATCH_BUDGET_BYTES`, they are
cut to the box of their non-zero pixels (adding zero changes nothing: same
bytes), and if that is not enough they are added, in order, into one
full-frame accumulation patch. So a canvas holds at most the budget plus one
frame plus the patches of the element being drawn, whatever the number of
elements. (Only a flare whose patches overlap past the budget can differ,
by float rounding, from adding every patch at the end.)
"""
from __future__ import annotations

import math

import numpy as np

from lfw.bufferpool import scratch
from lfw.render.backend import CPU
from lfw.render.frame import Frame
from lfw.render.levels import LEVELS, Region
from lfw.render.protocol import Backend

#: Bytes of full-resolution patches a canvas keeps before trimming, then folding them.
PATCH_BUDGET_BYTES = 64 * 2 ** 20


class Canvas:
    """The buffers of one render, and the backend (:class:`lfw.render.protocol.Backend`)
    every pixel operation on them goes through."""

    def __init__(self, frame: Frame, backend: Backend = CPU):
        self.frame = frame
        self.backend = backend
        self._buffers: dict[int, np.ndarray] = {}
        self._patches: list[tuple[int, int, np.ndarray]] = []  # full-resolution (row, col, pixels)
        self._boxes: dict[int, list[int]] = {}  # level -> [i0, i1, j0, j1] touched (level pixels)
        self._drawn = 0  # patches [0, _drawn) belong to elements whose drawing has ended
        self._patch_bytes = 0
        self._folded: np.ndarray | None = None  # the full-frame accumulation patch, once made
        self.budget_bytes = PATCH_BUDGET_BYTES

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
        h, w = math.ceil(self.frame.height / factor), math.ceil(self.frame.width / factor)
        j0 = max(0, int(math.floor(x0 / factor)))
        j1 = min(w, int(math.ceil(x1 / factor)))
        i0 = max(0, int(math.floor(y0 / factor)))
        i1 = min(h, int(math.ceil(y1 / factor)))
        j1, i1 = max(j0, j1), max(i0, i1)
        xs = (np.arange(j0, j1, dtype=np.float32) + 0.5) * factor
        ys = (np.arange(i0, i1, dtype=np.float32) + 0.5) * factor
        if j1 == j0 or i1 == i0:  # off the frame: no level is made, so the others' pixels stay as they are
            return Region(np.zeros((i1 - i0, j1 - j0, 3), np.float32), xs, ys, factor, self.backend)
        box = self._boxes.setdefault(factor, [i0, i1, j0, j1])
        box[:] = min(box[0], i0), max(box[1], i1), min(box[2], j0), max(box[3], j1)
        return Region(self._buffer(factor)[i0:i1, j0:j1], xs, ys, factor, self.backend)

    def _patch(self, x0, y0, x1, y1) -> Region:
        W, H = self.frame.width, self.frame.height
        j0, j1 = max(0, int(math.floor(x0))), min(W, int(math.ceil(x1)))
        i0, i1 = max(0, int(math.floor(y0))), min(H, int(math.ceil(y1)))
        j1, i1 = max(j0, j1), max(i0, i1)
        pixels = np.zeros((i1 - i0, j1 - j0, 3), np.float32)
        if pixels.size:
            self._patches.append((i0, j0, pixels))
            self._patch_bytes += pixels.nbytes
        xs = np.arange(j0, j1, dtype=np.float32) + 0.5
        ys = np.arange(i0, i1, dtype=np.float32) + 0.5
        return Region(pixels, xs, ys, 1, self.backend)

    def element_done(self) -> None:
        """The element drawing into this canvas has finished: its patches may now be
        trimmed or folded (see the module's note on memory)."""
        self._drawn = len(self._patches)
        if self._patch_bytes > self.budget_bytes:
            self._trim()
        if self._patch_bytes > self.budget_bytes:
            self._fold()

    def patch_bytes(self) -> int:
        """Bytes the full-resolution patches hold now."""
        return self._patch_bytes

    def _trim(self) -> None:
        """Cut each finished patch to the box of its non-zero pixels (dropping all-zero ones)."""
        kept = []
        for n, (i0, j0, pixels) in enumerate(self._patches):
            if n >= self._drawn or pixels is self._folded:
                kept.append((i0, j0, pixels))
                continue
            lit = pixels.any(axis=2)
            rows, cols = np.flatnonzero(lit.any(axis=1)), np.flatnonzero(lit.any(axis=0))
            if rows.size == 0:
                continue
            r0, r1, c0, c1 = rows[0], rows[-1] + 1, cols[0], cols[-1] + 1
            if (r1 - r0, c1 - c0) != pixels.shape[:2]:
                pixels = pixels[r0:r1, c0:c1].copy()
            kept.append((i0 + int(r0), j0 + int(c0), pixels))
        self._patches = kept
        self._drawn = len(kept)
        self._patch_bytes = sum(p.nbytes for _, _, p in kept)

    def _fold(self) -> None:
        """Add the finished patches, in order, into the full-frame accumulation patch
        (which stays first: the final pass adds it before the later patches)."""
        if self._folded is None:
            self._folded = np.zeros((self.frame.height, self.frame.width, 3), np.float32)
        acc = self._folded
        for i0, j0, pixels in self._patches[:self._drawn]:
            if pixels is not acc:
                h, w = pixels.shape[:2]
                np.add(acc[i0:i0 + h, j0:j0 + w], pixels, out=acc[i0:i0 + h, j0:j0 + w])
        self._patches = [(0, 0, acc)] + self._patches[self._drawn:]
        self._drawn = 1
        self._patch_bytes = sum(p.nbytes for _, _, p in self._patches)

    def whole(self, factor: int) -> Region:
        return self.region(factor, 0, 0, self.frame.width, self.frame.height)

    def result(self) -> np.ndarray:
        """Sum of all levels at full resolution, float32 (H, W, 3), linear light.

        Coarse levels are upsampled step by step (bilinear, pixel centres
        aligned, edges repeated) and added to the next finer level; the
        full-resolution patches are added last, each in its own box.
        """
        return self._final_pass("layer")

    def finite(self) -> bool:
        """True when every level and patch holds only finite values."""
        return (all(np.isfinite(b).all() for b in self._buffers.values())
                and all(np.isfinite(p).all() for _, _, p in self._patches))

    def composite_onto(self, target_u8: np.ndarray) -> np.ndarray:
        """The flare added in linear light to an 8-bit sRGB image (uint8, same
        shape): bit for bit ``composite(target_u8, self.result(), "linear")``
        without the float layer in memory."""
        if target_u8.shape != (self.frame.height, self.frame.width, 3):
            raise ValueError(f"target {target_u8.shape[1]}x{target_u8.shape[0]} does not match "
                             f"the {self.frame.width}x{self.frame.height} canvas")
        return self._final_pass("composite", target_u8)

    def encode_srgb8(self) -> np.ndarray:
        """The flare on black as 8-bit sRGB: ``encode_srgb8(self.result())``."""
        return self._final_pass("encode")

    def pass_inputs(self) -> tuple:
        """What a final pass reads: (the coarse levels summed into the finest one
        present, or None; its factor; the full-resolution box outside which it
        upsamples to 0; the full-resolution patches). Work arrays: call once per pass."""
        coarse, factor = self._coarse_sum()
        return coarse, factor, self._coarse_box(), self._patches

    def _final_pass(self, mode: str, target: np.ndarray | None = None) -> np.ndarray:
        coarse, factor, box, patches = self.pass_inputs()
        return self.backend.canvas_pass(coarse, factor, box, patches, self.frame.width, self.frame.height, mode,
                                        target)

    def _coarse_sum(self) -> tuple[np.ndarray | None, int]:
        """All coarse levels added into the finest one present, and its factor
        (in reused work arrays: call once per pass)."""
        acc, acc_factor = None, 1
        for factor in sorted(self._buffers, reverse=True):
            buf = self._buffers[factor]
            if acc is not None:
                up = self._upsample(acc, acc_factor, factor)
                acc = self.backend.add(up, buf, dst=scratch(f"sum{factor}", buf.shape, np.float32))
            else:
                acc = buf
            acc_factor = factor
        return acc, acc_factor

    def _coarse_box(self) -> tuple[int, int, int, int]:
        """Full-resolution (y0, y1, x0, x1) outside which the coarse levels
        upsample to exactly 0: the touched windows, grown by 2 coarse pixels
        (each bilinear step spreads by less than one source pixel)."""
        y0 = x0 = 1 << 30
        y1 = x1 = -1
        for factor, (i0, i1, j0, j1) in self._boxes.items():
            y0, y1 = min(y0, (i0 - 2) * factor), max(y1, (i1 + 2) * factor)
            x0, x1 = min(x0, (j0 - 2) * factor), max(x1, (j1 + 2) * factor)
        if y1 < 0:
            return 0, 0, 0, 0
        return (max(0, y0), min(self.frame.height, y1), max(0, x0), min(self.frame.width, x1))

    def _upsample(self, acc: np.ndarray, src: int, dst: int) -> np.ndarray:
        h = math.ceil(self.frame.height / dst)
        w = math.ceil(self.frame.width / dst)
        r = src // dst
        up = scratch(f"up{dst}", (acc.shape[0] * r, acc.shape[1] * r, 3), np.float32)
        self.backend.resize(acc, acc.shape[1] * r, acc.shape[0] * r, dst=up)
        return up if up.shape[:2] == (h, w) else up[:h, :w]
