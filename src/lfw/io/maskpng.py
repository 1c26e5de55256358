"""The ``--pairs`` light-core mask as a standard PNG, written by zlib.

A mask holds only 0 and 255, so it is stored as a 2-bit greyscale PNG:
pixels 0 and 3, which every PNG decoder scales to 8 bits as 0 and 255
(OpenCV and Pillow give a uint8 image equal to the mask; tested). Not 1-bit:
Pillow reads a 1-bit PNG as a boolean image (True, not 255), so a training
loader would see other values than OpenCV gives. Rows are packed with
``np.packbits`` and spread to two bits a pixel by a table, filter 0, then
``zlib.compress`` at :data:`LEVEL`. A mask with other values is written as
an 8-bit greyscale PNG (same decoders, same pixels).
"""
from __future__ import annotations

import struct
import zlib

import numpy as np

from lfw.io.pngstore import SIGNATURE, chunk

#: zlib level of the mask's stream (1: fastest; a mask is mostly 0 and compresses well at any level).
LEVEL = 1


def _spread_table() -> np.ndarray:
    """Byte of 8 one-bit pixels -> the same 8 pixels at two bits each (big-endian uint16)."""
    table = np.zeros(256, np.uint32)
    for bit in range(8):
        table |= ((np.arange(256) >> bit) & 1).astype(np.uint32) * (3 << (2 * bit))
    return table.astype(">u2")


_SPREAD = _spread_table()


def encode_mask_png(mask: np.ndarray, level: int = LEVEL) -> bytes:
    """uint8 (H, W) mask -> PNG file: 2-bit grey when it holds only 0 and 255,
    else 8-bit grey; either decodes to ``mask`` exactly."""
    mask = np.ascontiguousarray(mask, np.uint8)
    if mask.ndim != 2 or mask.size == 0:
        raise ValueError(f"a mask is a non-empty (H, W) image, got shape {mask.shape}")
    h, w = mask.shape
    on = mask == 255
    if np.count_nonzero(on) + np.count_nonzero(mask == 0) == mask.size:
        depth = 2
        packed = _SPREAD[np.packbits(on, axis=1)].view(np.uint8).reshape(h, -1)[:, :-(-w // 4)]
    else:
        depth, packed = 8, mask
    rows = np.empty((h, packed.shape[1] + 1), np.uint8)
    rows[:, 0] = 0  # filter: none
    rows[:, 1:] = packed
    ihdr = struct.pack(">IIBBBBB", w, h, depth, 0, 0, 0, 0)
    return SIGNATURE + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(rows, level)) + chunk(b"IEND", b"")
