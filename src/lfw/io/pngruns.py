"""Grey 8-bit PNGs made of long runs (the ``--pairs`` light-core mask), fast.

A mask is mostly 0 with a few discs of 255: zlib (even its RLE strategy)
scans every byte (docs/performance.md has the figures). Here the image's
filtered stream (filter byte 0, the row) is cut into runs of one byte value
and written as one fixed-Huffman deflate block: each run is a literal and
then copies of the previous byte (length-258 matches at distance 1): a valid
zlib stream any inflater reads (OpenCV, Pillow, browsers), a few bytes a run.
The Adler-32 is summed run by run. :func:`encode_runs_png` finds the runs
with the compiled kernel (whole zero words at a time) or NumPy, and builds
the same bytes either way; an image of more than :data:`MAX_RUNS` runs
(noise) gets None: use zlib.
"""
from __future__ import annotations

import struct
import zlib

import numpy as np

from lfw import jit
from lfw.io.pngstore import SIGNATURE

#: Above this many runs an image is not run-shaped: callers compress it with zlib.
MAX_RUNS = 20000
_MOD = 65521
#: deflate's length codes: first length of each symbol 257..285 and its extra bits
_LENGTH_BASE = (3, 4, 5, 6, 7, 8, 9, 10, 11, 13, 15, 17, 19, 23, 27, 31, 35, 43, 51, 59, 67, 83, 99, 115,
                131, 163, 195, 227, 258)
_LENGTH_EXTRA = (0,) * 8 + (1,) * 4 + (2,) * 4 + (3,) * 4 + (4,) * 4 + (5,) * 4 + (0,)


def _reverse(code: int, bits: int) -> int:
    return int(f"{code:0{bits}b}"[::-1], 2)


def _fixed_code(symbol: int) -> tuple[int, int]:
    """(code bit-reversed for an LSB-first stream, bits) of a fixed-Huffman literal/length symbol."""
    if symbol < 144:
        code, bits = 0x30 + symbol, 8
    elif symbol < 256:
        code, bits = 0x190 + symbol - 144, 9
    elif symbol < 280:
        code, bits = symbol - 256, 7
    else:
        code, bits = 0xC0 + symbol - 280, 8
    return _reverse(code, bits), bits


def _tables():
    """(literal code, literal bits) per byte value; (code with extra bits and distance 1 appended,
    bits) per match length 3..258, each one number to write."""
    lit = np.array([_fixed_code(v) for v in range(256)], np.int64)
    match = np.zeros((259, 2), np.int64)
    for length in range(3, 259):
        s = max(i for i, b in enumerate(_LENGTH_BASE) if b <= length)
        if length == 258:
            s = 28
        code, bits = _fixed_code(257 + s)
        extra = _LENGTH_EXTRA[s]
        value = code | ((length - _LENGTH_BASE[s]) << bits)  # extra bits, LSB first
        bits += extra
        match[length] = value, bits + 5  # distance code 0 (distance 1): five 0 bits
    return lit, match


LITERALS, MATCHES = _tables()
END_OF_BLOCK = _fixed_code(256)


def runs_numpy(image: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
    """(value, length) of each run of the filtered stream of a uint8 (H, W)
    image (each row: filter byte 0, then the row), or None past MAX_RUNS."""
    h, w = image.shape
    raw = np.zeros((h, w + 1), np.uint8)
    raw[:, 1:] = image
    flat = raw.reshape(-1)
    starts = np.flatnonzero(flat[1:] != flat[:-1]) + 1
    if starts.size + 1 > MAX_RUNS:
        return None
    starts = np.concatenate([[0], starts])
    return flat[starts].astype(np.int64), np.diff(np.append(starts, flat.size)).astype(np.int64)


def deflate_runs(values: np.ndarray, lengths: np.ndarray) -> bytes:
    """The zlib stream (header, one fixed-Huffman block, Adler-32) of the runs."""
    acc, nbits = 3, 3  # BFINAL 1, BTYPE 01 (fixed Huffman)
    out = bytearray(b"\x78\x01")
    a, b = 1, 0
    lit, match = LITERALS.tolist(), MATCHES.tolist()
    for v, n in zip(values.tolist(), lengths.tolist()):
        b = (b + n * a + v * n * (n + 1) // 2) % _MOD
        a = (a + v * n) % _MOD
        code, bits = lit[v]
        acc |= code << nbits
        nbits += bits
        rest = n - 1
        while rest >= 3:
            step = min(rest, 258)
            code, bits = match[step]
            acc |= code << nbits
            nbits += bits
            rest -= step
        for _ in range(rest):
            code, bits = lit[v]
            acc |= code << nbits
            nbits += bits
        if nbits >= 4096:  # flush whole bytes
            whole = nbits // 8
            out += (acc & ((1 << (whole * 8)) - 1)).to_bytes(whole, "little")
            acc >>= whole * 8
            nbits -= whole * 8
    acc |= END_OF_BLOCK[0] << nbits
    nbits += END_OF_BLOCK[1]
    out += acc.to_bytes((nbits + 7) // 8, "little")
    out += struct.pack(">I", (b << 16) | a)
    return bytes(out)


def encode_runs_png(image: np.ndarray) -> bytes | None:
    """uint8 (H, W) grey image -> a PNG whose pixels are deflated run by run,
    or None when it has more than MAX_RUNS runs."""
    image = np.ascontiguousarray(image, np.uint8)
    h, w = image.shape
    stream = deflate_image_runs(image)
    if stream is None:
        return None
    ihdr = struct.pack(">IIBBBBB", w, h, 8, 0, 0, 0, 0)
    return SIGNATURE + _chunk(b"IHDR", ihdr) + _chunk(b"IDAT", stream) + _chunk(b"IEND", b"")


def _load():
    from lfw.io import _pngruns_nb
    return _pngruns_nb


def deflate_image_runs(image: np.ndarray) -> bytes | None:
    """The zlib stream of a uint8 (H, W) image as runs, compiled or NumPy
    (the same bytes); None past :data:`MAX_RUNS` runs."""
    image = np.ascontiguousarray(image, np.uint8)
    k = jit.load(_load)
    if k is None:
        runs = runs_numpy(image)
        return None if runs is None else deflate_runs(*runs)
    h, w = image.shape
    size = MAX_RUNS * 8 + (h * (w + 1)) // 100 + 64  # bytes a stream of that many runs can take
    out = np.empty(size, np.uint8)
    n = k.deflate_image_runs(image, out, LITERALS, MATCHES, *END_OF_BLOCK, MAX_RUNS)
    return None if n < 0 else out[:n].tobytes()


@jit.register_warmup
def _warm() -> None:
    deflate_image_runs(np.zeros((2, 2), np.uint8))


def _chunk(kind: bytes, data: bytes) -> bytes:
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(data, zlib.crc32(kind)))
