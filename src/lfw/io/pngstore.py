"""Uncompressed PNG files, fast: ``--png-level 0``'s writer.

A PNG whose zlib stream holds *stored* deflate blocks (no compression) and
whose rows all use filter 0 (none) is a valid PNG that every decoder reads;
its pixels then lie in the file as they are in memory, a few bytes between
blocks. This module lays such a file out (:func:`layout`), lets the pixels be
written straight into it (:func:`fill_rows`, or a compiled kernel given
:attr:`StoredPng.row_offsets`), and completes it (:func:`finish`: the zlib
Adler-32 and the chunk CRC, with :mod:`zlib`). At 1920 x 1080 that takes
about half the time of OpenCV's level 0 (which copies the rows through
libpng and zlib) and no conversion from RGB to BGR.

File: signature, ``IHDR``, one ``IDAT`` (``78 01``, stored blocks of whole
rows, Adler-32), ``IEND``. Rows longer than a stored block (65,535 bytes:
wider than 21,844 px for 8-bit RGB, 10,922 px for 16-bit) cannot be laid
out so: :func:`layout` returns None and callers use OpenCV.
"""
from __future__ import annotations

import struct
import zlib
from dataclasses import dataclass

import numpy as np

from lfw import jit
from lfw.workspace import Workspace, empty

SIGNATURE = b"\x89PNG\r\n\x1a\n"
MAX_BLOCK = 65535  # bytes of data in one stored deflate block
_IEND = struct.pack(">I", 0) + b"IEND" + struct.pack(">I", zlib.crc32(b"IEND"))
_COLOR_TYPE = {1: 0, 3: 2}  # channels -> PNG colour type (grey, truecolour)


@dataclass
class StoredPng:
    """A laid-out file: ``buffer`` (uint8, the whole file once filled and
    finished), ``row_offsets`` (int64, where each row's first pixel byte
    is), ``blocks`` ((start, end) of each stored block's data, int64 (n, 2)) and where the
    IDAT chunk's type and data end are (for its CRC)."""

    buffer: np.ndarray
    row_offsets: np.ndarray
    blocks: np.ndarray
    idat_type: int
    idat_end: int
    shape: tuple[int, ...]
    dtype: np.dtype


def layout(height: int, width: int, channels: int, dtype, workspace: Workspace | None = None,
           name: str = "png") -> StoredPng | None:
    """The file for an image of this size (uint8 or uint16, 1 or 3 channels),
    with everything but the pixel bytes and checksums written; None when a
    row is too long for a stored block.

    8-bit rows are packed as many to a block as fit; 16-bit ones get a block
    each, so that every row's pixels start at an even offset (after an empty
    first block where the header would leave them odd): a compiled kernel
    can then store whole 16-bit values (:func:`uint16_view`). The file's
    buffer is ``workspace``'s array ``name`` (a fresh one without a workspace).
    """
    dtype = np.dtype(dtype)
    if channels not in _COLOR_TYPE or dtype not in (np.uint8, np.uint16) or height < 1 or width < 1:
        raise ValueError(f"cannot lay out a PNG of {height}x{width}x{channels} {dtype}")
    row = 1 + width * channels * dtype.itemsize  # filter byte + pixels
    if row > MAX_BLOCK:
        return None
    per_block = MAX_BLOCK // row if dtype.itemsize == 1 else 1
    n_blocks = -(-height // per_block)
    head_size = len(SIGNATURE) + 25 + 8 + 2
    pad = dtype.itemsize == 2 and (head_size + 5 + 1) % 2 == 1  # an empty stored block aligns the rows
    data = 2 + 5 * (n_blocks + pad) + row * height + 4  # zlib header, block headers, rows, Adler-32
    ihdr = struct.pack(">IIBBBBB", width, height, 8 * dtype.itemsize, _COLOR_TYPE[channels], 0, 0, 0)
    head = SIGNATURE + chunk(b"IHDR", ihdr) + struct.pack(">I", data) + b"IDAT" + b"\x78\x01"
    if pad:
        head += struct.pack("<BHH", 0, 0, 0xFFFF)
    total = len(head) + n_blocks * 5 + row * height + 4 + 4 + len(_IEND)
    buf = empty(workspace, name, total, np.uint8)
    buf[:len(head)] = np.frombuffer(head, np.uint8)
    rows = np.minimum(per_block, height - np.arange(n_blocks, dtype=np.int64) * per_block)
    sizes = rows * row
    headers = len(head) + np.concatenate([[0], np.cumsum(5 + sizes[:-1])])  # where each block begins
    buf[headers] = 0
    buf[headers[-1]] = 1  # the final block
    for k, byte in enumerate((sizes & 0xFF, sizes >> 8, ~sizes & 0xFF, (~sizes >> 8) & 0xFF)):
        buf[headers + 1 + k] = byte
    r = np.arange(height, dtype=np.int64)
    row_starts = headers[r // per_block] + 5 + (r % per_block) * row
    buf[row_starts] = 0  # filter: none
    idat_end = int(headers[-1] + 5 + sizes[-1] + 4)
    buf[idat_end + 4:] = np.frombuffer(_IEND, np.uint8)
    blocks = np.stack([headers + 5, headers + 5 + sizes], axis=1)
    return StoredPng(buf, row_starts + 1, blocks, len(SIGNATURE) + 25 + 4, idat_end, (height, width, channels), dtype)


def uint16_view(png: StoredPng) -> tuple[np.ndarray, np.ndarray]:
    """(the file as uint16 values, each row's first pixel index in it) of a
    16-bit layout; a value stored there is written in memory order, so store
    the byte-swapped (big-endian) sample on little-endian machines."""
    if png.dtype != np.uint16 or (png.row_offsets % 2).any():
        raise ValueError("not a 16-bit layout with aligned rows")
    buf = png.buffer
    return buf[:buf.size // 2 * 2].view(np.uint16), png.row_offsets // 2


def fill_rows(png: StoredPng, pixels: np.ndarray) -> None:
    """Write ``pixels`` ((H, W) or (H, W, C), the laid-out size and dtype;
    RGB order, as PNG stores them) into the file (16-bit big-endian)."""
    h, w, c = png.shape
    item = png.dtype.itemsize
    row = w * c * item
    pixels = np.asarray(pixels).reshape(h, w * c)
    start = 0
    for b0, b1 in png.blocks.tolist():
        rows = (b1 - b0) // (row + 1)
        dest = png.buffer[b0:b1].reshape(rows, row + 1)[:, 1:]
        src = pixels[start:start + rows]
        if item == 1:
            dest[...] = src
        else:  # big-endian: high byte first
            pair = dest.reshape(rows, w * c, 2)
            pair[..., 0] = src >> 8
            pair[..., 1] = src & 0xFF
        start += rows


def adler32(png: StoredPng) -> int:
    """The zlib Adler-32 of the rows (filter bytes and pixels) as filled in
    (:func:`adler32_blocks`)."""
    return adler32_blocks(png.buffer, png.blocks)


def _load():
    from lfw.io import _png_nb
    return _png_nb


def adler32_blocks(buf: np.ndarray, blocks: np.ndarray) -> int:
    """zlib's Adler-32 of ``buf[b0:b1]`` (uint8) for each (b0, b1) row of
    ``blocks`` in turn: the compiled sum (vectorised, faster than zlib's), or ``zlib.adler32``."""
    k = jit.load(_load)
    if k is not None:
        return int(k.adler32_blocks(buf, np.ascontiguousarray(blocks, np.int64)))
    adler = 1
    for b0, b1 in np.asarray(blocks).tolist():
        adler = zlib.adler32(buf[b0:b1], adler)
    return adler


@jit.register_warmup
def _warm() -> None:
    adler32_blocks(np.zeros(4, np.uint8), np.array([[0, 4]], np.int64))


def finish(png: StoredPng, adler: int | None = None) -> memoryview:
    """Write the Adler-32 of the rows (``adler``, when the code that filled
    them computed it; else :func:`adler32`) and the IDAT chunk's CRC;
    -> the file (read-only)."""
    buf = png.buffer
    adler = adler32(png) if adler is None else int(adler)
    end = png.idat_end
    buf[end - 4:end] = np.frombuffer(struct.pack(">I", adler), np.uint8)
    buf[end:end + 4] = np.frombuffer(struct.pack(">I", zlib.crc32(buf[png.idat_type:end])), np.uint8)
    return memoryview(buf).toreadonly()


def encode_stored_png(pixels: np.ndarray, workspace: Workspace | None = None, name: str = "png") -> memoryview | None:
    """uint8/uint16 grey (H, W) or RGB (H, W, 3) -> an uncompressed PNG file
    (None when a row is too long; see the module docstring), in ``workspace``'s
    array ``name`` (see :func:`layout`)."""
    pixels = np.asarray(pixels)
    h, w = pixels.shape[:2]
    png = layout(h, w, 1 if pixels.ndim == 2 else pixels.shape[2], pixels.dtype, workspace, name)
    if png is None:
        return None
    fill_rows(png, pixels)
    return finish(png)


def chunk(kind: bytes, data: bytes) -> bytes:
    """A PNG chunk: length, type, data, CRC."""
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))
