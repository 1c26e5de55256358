"""What ``--pairs`` writes of a flare, compiled (:mod:`lfw._pairs_pass_nb`) or in NumPy.

The one module that knows the canvas, the colour codes and the PNG rows
together (it sits above the renderer):

* :func:`pair_files_onto` - the composite (or the flare encoded on black),
  the 16-bit flare file's pixels and the light-core mask of a canvas, in one
  pass without the float layer;
* :func:`flare16_mask` - the same flare file and mask of a float layer.

The 16-bit codes are those of :func:`lfw.color.encode.encode_srgb16`, written
straight into an uncompressed PNG (:mod:`lfw.io.pngstore`) or as BGR for
OpenCV; the mask is :func:`lfw.lights.light_mask`. The compiled kernels and
the NumPy route give identical bytes (tested).
"""
from __future__ import annotations

import sys

import numpy as np

from lfw import jit
from lfw.color.codes import srgb16_code_tables
from lfw.color.composite import composite_linear
from lfw.color.encode import code16_args, encode_srgb8, encode_srgb16
from lfw.color.srgb import REC709_LUMINANCE
from lfw.io.pngstore import adler32, fill_rows, layout, uint16_view
from lfw.lights import light_mask
from lfw.render.canvas import Canvas
from lfw.render.canvas_pass import canvas_pass_numpy, pass_rows, patch_arrays, trim_level
from lfw.workspace import Workspace, empty


def _load():
    from lfw import _pairs_pass_nb
    return _pairs_pass_nb


def compiled():
    """The compiled half, or None (see :func:`lfw.jit.load`)."""
    return jit.load(_load)


def pair_files_onto(canvas: Canvas, target_u8: np.ndarray | None, png=None, limit: float = 1.0) -> tuple:
    """What ``--pairs`` writes of ``canvas``, in one pass without the float layer:
    (the composite onto ``target_u8``, or the flare encoded on black when
    it is None; the 16-bit flare codes, or their Adler-32 once written
    into ``png``; the light-core mask), bit for bit
    :func:`flare16_mask` of ``canvas.result()`` and the composite of it."""
    frame = canvas.frame
    if target_u8 is not None and target_u8.shape != (frame.height, frame.width, 3):
        raise ValueError(f"target {target_u8.shape[1]}x{target_u8.shape[0]} does not match "
                         f"the {frame.width}x{frame.height} canvas")
    coarse, factor, box, patches = canvas.pass_inputs()
    return canvas_pair_pass(coarse, factor, box, patches, frame.width, frame.height, target_u8, png, limit,
                            canvas.workspace)


def flare16_mask(flare: np.ndarray, png=None, limit: float = 1.0) -> tuple[np.ndarray | int, np.ndarray]:
    """The flare file's pixels and the light-core mask of the float32 RGB layer
    ``flare``, in one pass (what ``--pairs`` writes to ``flare/`` and ``mask/``).

    -> (16-bit sRGB codes in BGR order, uint16 (H, W, 3), as OpenCV writes
    them; or, when ``png`` (a 16-bit :class:`lfw.io.pngstore.StoredPng` of the
    layer's size) is given, the codes are written into its rows and this is
    the Adler-32 of those rows, for :func:`lfw.io.pngstore.finish`;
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
            out, offsets = uint16_view(png)
        else:
            out, offsets = codes.reshape(-1), np.arange(h, dtype=np.int64) * (w * 3)
        adler = k.flare16_mask(flare.reshape(-1), w, out, offsets, png is not None, mask.reshape(-1),
                               *code16_args(tables), np.array(REC709_LUMINANCE, np.float32), np.float32(limit))
        return (int(adler) if png is not None else codes), mask
    rgb = np.empty((h, w, 3), np.uint16)
    encode_srgb16(flare, rgb)
    mask[...] = light_mask(flare, limit)
    if png is not None:
        fill_rows(png, rgb)
        return adler32(png), mask
    codes[...] = rgb[..., ::-1]
    return codes, mask


def canvas_pair_pass(coarse: np.ndarray | None, r: int, box, patches, width: int, height: int,
                     target: np.ndarray | None = None, png=None, limit: float = 1.0,
                     workspace: Workspace | None = None):
    """What ``--pairs`` needs of a canvas, in one pass and without the float
    layer: -> (image, codes_or_adler, mask), equal byte for byte to
    ``composite_linear(target, layer)`` (``encode_srgb8`` of it on black, when
    ``target`` is None) and ``flare16_mask(layer, png, limit)`` of the layer
    ``canvas_pass(..., "layer")`` gives. Arguments as :func:`lfw.render.canvas_pass.canvas_pass`;
    ``png``: as :func:`flare16_mask`.
    """
    H, W = int(height), int(width)
    wide, rows, box = pass_rows(coarse, r, box, W, H, workspace)
    k, tables = compiled(), srgb16_code_tables()
    if k is None or tables is None or sys.byteorder != "little":
        layer = canvas_pass_numpy(wide, rows, box, patches, W, H, "layer", None)
        image = composite_linear(target, layer) if target is not None else encode_srgb8(layer)
        return (image,) + flare16_mask(layer, png, limit)
    data, index = patch_arrays(patches)
    onto = target is not None
    target2 = np.ascontiguousarray(target).reshape(H, W * 3) if onto else np.zeros((1, 3), np.uint8)
    image = empty(workspace, "pairs.image", (H, W * 3), np.uint8)  # every value written
    mask = empty(workspace, "pairs.mask", (H, W), np.uint8)
    if png is not None:
        out, offsets = uint16_view(png)
        png_bytes = png.buffer
        codes = None
    else:
        codes = empty(workspace, "pairs.codes", (H, W, 3), np.uint16)
        out, offsets = codes.reshape(-1), np.arange(H, dtype=np.int64) * (W * 3)
        png_bytes = np.zeros(1, np.uint8)
    level = np.float32(min(pair_trim_level(), trim_level()))
    adler = k.canvas_pair_rows(wide, *rows, np.array(box, np.int64), level, np.float32(trim_level()), data, index,
                               target2, onto, image,
                               out, offsets, png is not None, png_bytes, mask.reshape(-1), *code16_args(tables),
                               np.array(REC709_LUMINANCE, np.float32), np.float32(limit))
    return image.reshape(H, W, 3), (int(adler) if png is not None else codes), mask


def pair_trim_level() -> float:
    """Half the smallest float32 with a 16-bit code above 0: where both coarse
    rows stay below it, the flare's codes are 0, its mask 0 and its composite
    the target (:func:`canvas_pair_pass` leaves those columns out)."""
    tables = srgb16_code_tables()
    return float(tables[0][1]) / 2 if tables is not None else 0.0


@jit.register_warmup
def _warm() -> None:
    f = np.zeros((2, 2, 3), np.float32)
    flare16_mask(f)
    for target in (np.zeros(f.shape, np.uint8), None):
        for png in (None, layout(2, 2, 3, np.uint16)):
            canvas_pair_pass(f.copy(), 2, (0, 2, 0, 2), [(0, 0, f)], 2, 2, target, png)
