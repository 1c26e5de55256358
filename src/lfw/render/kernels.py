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
:func:`lfw.colorspace.srgb8_code_tables` (NumPy) or
:func:`lfw.colorspace.srgb8_bucket_tables` (compiled). The compiled kernels
(``lfw.render._compiled``, single-threaded, cached on disk) and the NumPy
twins below do the same float32 arithmetic in the same order, so both give
identical bytes (tested). NumPy is used when Numba cannot be imported, the
environment variable ``LFW_NO_NUMBA`` is set (to anything but ``0``), or
inside :func:`numpy_only` (small ``lfw gen`` runs: loading Numba costs more
than it saves there).
"""
from __future__ import annotations

import math
import os
import sys
import threading
from contextlib import contextmanager

import cv2
import numpy as np

from lfw import bufferpool

from lfw.colorspace import (
    CODE16_SHIFT, REC709_LUMINANCE, srgb8_codes, srgb8_reference_decode, srgb16_code_tables, srgb16_codes,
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
    adler32_blocks(np.zeros(4, np.uint8), np.array([[0, 4]], np.int64))
    deflate_image_runs(np.zeros((2, 2), np.uint8))
    from lfw.pngstore import layout
    for target in (np.zeros(f.shape, np.uint8), None):
        for png in (None, layout(2, 2, 3, np.uint16)):
            canvas_pair_pass(f.copy(), 2, (0, 2, 0, 2), [(0, 0, f)], 2, 2, target, png)
    plane = np.zeros((2, 2), np.float32)
    for pixels in (f, np.zeros((2, 4, 3), np.float32)[:, 1:3]):  # a patch, a window of a level
        k.elliptic_radius(plane[0].copy(), plane[0].copy(), *np.ones(7, np.float32), plane)
        k.lamp_add(pixels, plane, plane, *np.ones(3, np.float32), True, f[0, 0], f[0, 0], True)
    ray_layers(f[..., 0], f[..., 0], [(np.float32(0), np.ones(3, np.float32), np.float32(1))],
               np.ones(4, np.float32), np.ones(4, np.float32), 1.0, 1.0, f[..., 0].copy())
    for index in (np.zeros((2, 2), np.int32), np.zeros((2, 2), np.int64)):
        table_product_sum(index, index, [f[0, 0]], [f[0, 0]])
    big = np.zeros((2, 4, 3), np.float32)
    for pixels in (big, big[:, 1:3]):  # a patch, a window of a level
        h, w = pixels.shape[:2]
        for value in (np.zeros((h, w), np.float32), big[:h, :w, 0], big[:1, :w, 0], big[:h, :1, 0]):
            k.add_rgb(pixels, np.broadcast_to(value, pixels.shape[:2]), np.ones(3, np.float32))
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
            k.encode_flat32(values, flat_out)
        else:
            k.encode_flat(np.asarray(values, np.float64), flat_out)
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


def adler32_blocks(buf: np.ndarray, blocks: np.ndarray) -> int:
    """zlib's Adler-32 of ``buf[b0:b1]`` (uint8) for each (b0, b1) row of
    ``blocks`` in turn: the compiled sum (vectorised: ~5 GB/s), or ``zlib.adler32``."""
    k = compiled()
    if k is not None:
        return int(k.adler32_blocks(buf, np.ascontiguousarray(blocks, np.int64)))
    import zlib
    adler = 1
    for b0, b1 in np.asarray(blocks).tolist():
        adler = zlib.adler32(buf[b0:b1], adler)
    return adler


def deflate_image_runs(image: np.ndarray) -> bytes | None:
    """The zlib stream of a uint8 (H, W) image as runs (:mod:`lfw.pngruns`),
    compiled or NumPy (the same bytes); None past ``pngruns.MAX_RUNS`` runs."""
    from lfw import pngruns
    image = np.ascontiguousarray(image, np.uint8)
    k = compiled()
    if k is None:
        runs = pngruns.runs_numpy(image)
        return None if runs is None else pngruns.deflate_runs(*runs)
    h, w = image.shape
    size = pngruns.MAX_RUNS * 8 + (h * (w + 1)) // 100 + 64  # bytes a stream of that many runs can take
    out = np.empty(size, np.uint8)
    n = k.deflate_image_runs(image, out, pngruns.LITERALS, pngruns.MATCHES, *pngruns.END_OF_BLOCK, pngruns.MAX_RUNS)
    return None if n < 0 else out[:n].tobytes()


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
                         out.reshape(-1))
        return out
    t, f, o = target.reshape(-1), np.asarray(flare, np.float32).reshape(-1), out.reshape(-1)
    lut = decode_table()
    for s in range(0, t.size, BAND_VALUES):
        x = cv2.LUT(t[s:s + BAND_VALUES], lut).reshape(-1)
        x += f[s:s + BAND_VALUES]
        o[s:s + BAND_VALUES] = srgb8_codes(x)
    return out


#: Values from which :func:`add_rgb` uses the compiled kernel (below, NumPy's call overhead is less).
ADD_RGB_MIN_VALUES = 4096


def add_rgb(pixels: np.ndarray, value, rgb) -> None:
    """``pixels[..., c] += value * float32(rgb[c])`` for each channel c whose
    rgb is not 0, in place: ``pixels`` float32 (h, w, 3), ``value``
    broadcastable to (h, w). A float32 ``value`` goes to the compiled kernel
    (3-5x faster than NumPy's three strided passes; the same float32 product
    and sum, so the same bytes); other dtypes keep NumPy's type promotion."""
    value = np.broadcast_to(value, pixels.shape[:2])
    gains = np.asarray(rgb, np.float32)[:3]
    k = compiled()
    if (k is not None and value.dtype == np.float32 and pixels.dtype == np.float32
            and value.size >= ADD_RGB_MIN_VALUES):
        k.add_rgb(pixels, value, gains)
        return
    for ch in range(3):
        if gains[ch] != 0:
            pixels[..., ch] += value * gains[ch]


def _plane(x, shape, dtype=None) -> np.ndarray:
    """``x`` as a writable C-contiguous array of ``shape`` (broadcast and copied only
    when needed): one array type a kernel argument, so one compiled signature."""
    x = np.asarray(x, dtype)
    if x.shape == tuple(shape) and x.flags.writeable:
        return np.ascontiguousarray(x)
    return np.array(np.broadcast_to(x, shape), order="C")


def table_product_sum(index_a: np.ndarray, index_b: np.ndarray, tables_a, tables_b) -> np.ndarray:
    """``sum_t tables_a[t][index_a] * tables_b[t][index_b]``, float32, summed in order
    from 0 (a sum of separable terms, each two 1-D table look-ups per value):
    ``index_a``/``index_b`` integer arrays of one shape, each index within its
    tables. Compiled: one pass over the values (NumPy: two gathers, a product
    and a sum per term, each a pass); the same float32 operations, so the same
    bytes."""
    shape = np.broadcast_shapes(np.shape(index_a), np.shape(index_b))
    k = compiled()
    if k is not None and tables_a:
        ta = np.ascontiguousarray(np.stack([np.asarray(t, np.float32) for t in tables_a]))
        tb = np.ascontiguousarray(np.stack([np.asarray(t, np.float32) for t in tables_b]))
        out = np.empty(shape, np.float32)
        k.table_product_sum(_plane(index_a, shape).reshape(-1), _plane(index_b, shape).reshape(-1), ta, tb,
                            out.reshape(-1))
        return out
    total = np.zeros(shape, np.float32)
    for a, b in zip(tables_a, tables_b):
        total += np.asarray(a, np.float32)[index_a] * np.asarray(b, np.float32)[index_b]
    return total


def lamp_draw(region, center_px, unit: float, sx: float, sy: float, rotation: float, falloff: float,
              reach: float, inner: tuple[float, float], white, colour, outer: bool) -> bool:
    """LIGHT_SOURCE's disc and bloom added into ``region`` by the compiled kernels
    (``light_source._draw`` is the NumPy twin: the same float32 operations in the
    same order, and the same NumPy ``r ** n``, so the same bytes); False, with
    nothing drawn, when the kernels are not in use."""
    k = compiled()
    if k is None or region.pixels.dtype != np.float32:
        return False
    f32 = np.float32
    r = np.empty(region.pixels.shape[:2], np.float32)
    k.elliptic_radius(np.ascontiguousarray(region.xs, np.float32), np.ascontiguousarray(region.ys, np.float32),
                      f32(center_px[0]), f32(center_px[1]), f32(unit), f32(math.cos(rotation)),
                      f32(math.sin(rotation)), f32(sx), f32(sy), r)
    with np.errstate(over="ignore"):  # r^n -> inf far out (steep falloffs): the profile is 0 there
        rn = r ** f32(max(falloff, 0.5))
    coloured = colour is not None
    k.lamp_add(region.pixels, r, rn, f32(reach), f32(inner[1]), f32(inner[1] - inner[0]), bool(outer),
               np.asarray(white, np.float32), np.asarray(colour if coloured else (0, 0, 0), np.float32), coloured)
    return True


def ray_layers(theta: np.ndarray, d: np.ndarray, layers, radial_table: np.ndarray, across_table: np.ndarray,
               inv_step, last, total: np.ndarray) -> bool:
    """SHIMMER's ray layers added into ``total`` by the compiled kernel (the NumPy
    loop in ``shimmer.render`` is its twin: the same float32 operations, the same
    bytes); ``layers``: (offset, 1 / reach per ray, gain) each. False, with nothing
    added, when the kernels are not in use."""
    k = compiled()
    if k is None or not layers:
        return False
    shape = total.shape
    k.ray_layers(_plane(theta, shape, np.float32), _plane(d, shape, np.float32),
                 np.array([o for o, _, _ in layers], np.float32), np.stack([r for _, r, _ in layers]).astype(np.float32),
                 np.array([g for _, _, g in layers], np.float32), np.ascontiguousarray(radial_table, np.float32),
                 np.ascontiguousarray(across_table, np.float32), np.float32(inv_step), np.float32(last), total)
    return True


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
    wide, rows, box = _pass_rows(coarse, r, box, W, H)
    k = compiled()
    if k is None:
        return _canvas_pass_numpy(wide, rows, box, patches, W, H, mode, target)
    data, index = _patch_arrays(patches)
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


def _pass_rows(coarse, r, box, W, H):
    """(the coarse level upsampled across, 2-D; the two rows and weights of each
    output row; the box clipped to the frame, all 0 when empty) for a pass."""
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
    return wide, rows, (y0, y1, x0, x1)


def _patch_arrays(patches):
    """(all patch values in one float32 array, (row0, col0, h, w, offset) int64 per patch)."""
    index = np.zeros((len(patches), 5), np.int64)
    offset = 0
    for n, (pr, pc, pixels) in enumerate(patches):
        index[n] = (pr, pc, pixels.shape[0], pixels.shape[1], offset)
        offset += pixels.size
    data = (np.concatenate([np.ascontiguousarray(p, np.float32).reshape(-1) for _, _, p in patches])
            if patches else np.zeros(1, np.float32))
    return data, index


def canvas_pair_pass(coarse: np.ndarray | None, r: int, box, patches, width: int, height: int,
                     target: np.ndarray | None = None, png=None, limit: float = 1.0):
    """What ``--pairs`` needs of a canvas, in one pass and without the float
    layer: -> (image, codes_or_adler, mask), equal byte for byte to
    ``composite_linear(target, layer)`` (``encode_srgb8`` of it on black, when
    ``target`` is None) and ``flare16_mask(layer, png, limit)`` of the layer
    ``canvas_pass(..., "layer")`` gives. Arguments as :func:`canvas_pass`;
    ``png``: as :func:`flare16_mask`.
    """
    H, W = int(height), int(width)
    wide, rows, box = _pass_rows(coarse, r, box, W, H)
    k, tables = compiled(), srgb16_code_tables()
    if k is None or tables is None or sys.byteorder != "little":
        layer = _canvas_pass_numpy(wide, rows, box, patches, W, H, "layer", None)
        image = composite_linear(target, layer) if target is not None else _encoded(layer)
        return (image,) + flare16_mask(layer, png, limit)
    data, index = _patch_arrays(patches)
    onto = target is not None
    target2 = np.ascontiguousarray(target).reshape(H, W * 3) if onto else np.zeros((1, 3), np.uint8)
    image = bufferpool.empty((H, W * 3), np.uint8)  # every value written
    mask = bufferpool.empty((H, W), np.uint8)
    if png is not None:
        from lfw.pngstore import uint16_view
        out, offsets = uint16_view(png)
        png_bytes = png.buffer
        codes = None
    else:
        codes = bufferpool.empty((H, W, 3), np.uint16)
        out, offsets = codes.reshape(-1), np.arange(H, dtype=np.int64) * (W * 3)
        png_bytes = np.zeros(1, np.uint8)
    level = np.float32(min(pair_trim_level(), trim_level()))
    adler = k.canvas_pair_rows(wide, *rows, np.array(box, np.int64), level, np.float32(trim_level()), data, index,
                               target2, onto, image,
                               out, offsets, png is not None, png_bytes, mask.reshape(-1), *_tables16(tables),
                               np.array(REC709_LUMINANCE, np.float32), np.float32(limit))
    return image.reshape(H, W, 3), (int(adler) if png is not None else codes), mask


def pair_trim_level() -> float:
    """Half the smallest float32 with a 16-bit code above 0: where both coarse
    rows stay below it, the flare's codes are 0, its mask 0 and its composite
    the target (:func:`canvas_pair_pass` leaves those columns out)."""
    tables = srgb16_code_tables()
    return float(tables[0][1]) / 2 if tables is not None else 0.0


def _encoded(layer: np.ndarray) -> np.ndarray:
    codes = np.empty(layer.shape, np.uint8)
    encode_srgb8(layer, codes)
    return codes


def trim_level() -> float:
    """Where both coarse rows behind an output row stay below this in magnitude
    (from either end of the row), the compiled composite and encode leave the
    columns out: their blend stays below ``composite.NO_VISIBLE_CHANGE``, so no
    8-bit code changes there (tested) and the bytes are those of the NumPy twin."""
    from lfw.composite import NO_VISIBLE_CHANGE
    return NO_VISIBLE_CHANGE / 2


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
