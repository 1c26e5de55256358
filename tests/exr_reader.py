"""An OpenEXR reader for the tests: the oracle of :mod:`lfw.io.exr` (which only writes).

Reads single-part scan-line files: no, ZIPS or ZIP compression; HALF, FLOAT
or UINT channels. Where the ``OpenEXR`` package is installed the tests also
read lfw's files with it (:func:`read_with_openexr`).
"""
from __future__ import annotations

import os
import struct
import zlib

import numpy as np

MAGIC = 20000630
NO_COMPRESSION, ZIPS_COMPRESSION, ZIP_COMPRESSION = 0, 2, 3
_LINES_PER_BLOCK = {NO_COMPRESSION: 1, ZIPS_COMPRESSION: 1, ZIP_COMPRESSION: 16}
_UINT, _HALF, _FLOAT = 0, 1, 2
_DTYPES = {_UINT: np.dtype("<u4"), _HALF: np.dtype("<f2"), _FLOAT: np.dtype("<f4")}


class ExrError(ValueError):
    """Bytes that are not an OpenEXR file this reader can read."""


def _zip_unpack(data: bytes, size: int) -> bytes:
    delta = np.frombuffer(zlib.decompress(data), np.uint8)
    if delta.size != size:
        raise ExrError(f"a ZIP block holds {delta.size} bytes, expected {size}")
    split = np.empty_like(delta)
    split[0] = delta[0]
    # undo the deltas: running sum of (d - 128) mod 256
    split[1:] = ((np.cumsum(delta[1:].astype(np.int64) - 128) + int(delta[0])) & 0xFF).astype(np.uint8)
    half = (size + 1) // 2
    out = np.empty_like(split)
    out[0::2], out[1::2] = split[:half], split[half:]
    return out.tobytes()


def _read_header(data: bytes) -> tuple[dict, int]:
    if len(data) < 8 or struct.unpack_from("<i", data, 0)[0] != MAGIC:
        raise ExrError("not an OpenEXR file (bad magic number)")
    version = struct.unpack_from("<i", data, 4)[0]
    if version & 0xFF != 2 or version & 0x1E00:
        raise ExrError(f"only single-part scan-line OpenEXR files are supported (version field {version:#x})")
    pos, attrs = 8, {}
    while True:
        end = data.index(b"\0", pos)
        name = data[pos:end].decode("latin-1")
        pos = end + 1
        if not name:
            return attrs, pos
        end = data.index(b"\0", pos)
        size = struct.unpack_from("<i", data, end + 1)[0]
        attrs[name] = data[end + 5:end + 5 + size]
        pos = end + 5 + size


def _channels(chlist: bytes) -> list[tuple[str, int]]:
    out, pos = [], 0
    while chlist[pos:pos + 1] not in (b"\0", b""):
        end = chlist.index(b"\0", pos)
        name = chlist[pos:end].decode("latin-1")
        kind, _, xs, ys = struct.unpack_from("<iB3xii", chlist, end + 1)
        if (xs, ys) != (1, 1):
            raise ExrError(f"channel {name} is subsampled; not supported")
        out.append((name, kind))
        pos = end + 17
    return out


def decode_exr(data) -> np.ndarray:
    """OpenEXR bytes, or a file's path -> float32 (H, W, 3) RGB (channels R, G, B;
    missing ones are 0).

    Raises :class:`ExrError` (a ValueError) for anything it cannot read.
    """
    if isinstance(data, (str, os.PathLike)):
        with open(data, "rb") as f:
            data = f.read()
    try:
        return _decode(bytes(data))
    except ExrError:
        raise
    except (KeyError, IndexError, ValueError, OverflowError, MemoryError, struct.error, zlib.error) as exc:
        raise ExrError(f"malformed or truncated OpenEXR data ({type(exc).__name__}: {exc})") from None


#: refuse headers claiming more pixels than this (a corrupt size field would allocate without end)
MAX_PIXELS = 1 << 28


def _decode(data: bytes) -> np.ndarray:
    try:
        attrs, pos = _read_header(data)
        channels = _channels(attrs["channels"])
        compression = attrs["compression"][0]
        x0, y0, x1, y1 = struct.unpack("<iiii", attrs["dataWindow"])
    except (KeyError, IndexError, ValueError, struct.error) as exc:
        if isinstance(exc, ExrError):
            raise
        raise ExrError(f"malformed OpenEXR header ({exc})") from None
    if compression not in _LINES_PER_BLOCK:
        raise ExrError(f"OpenEXR compression {compression} is not supported (only none, ZIPS, ZIP)")
    width, height = x1 - x0 + 1, y1 - y0 + 1
    if width <= 0 or height <= 0 or width * height * max(1, len(channels)) > MAX_PIXELS:
        raise ExrError(f"OpenEXR data window {width}x{height} is empty or too large")
    if any(kind not in _DTYPES for _, kind in channels):
        raise ExrError("unknown OpenEXR channel pixel type")
    per = _LINES_PER_BLOCK[compression]
    count = -(-height // per)
    offsets = struct.unpack_from(f"<{count}Q", data, pos)
    line_bytes = sum(width * _DTYPES[k].itemsize for _, k in channels)
    planes = {name: np.zeros((height, width), np.float32) for name, _ in channels}
    for offset in offsets:
        first, size = struct.unpack_from("<ii", data, offset)
        row = first - y0
        if not 0 <= row < height or row % per:
            raise ExrError(f"OpenEXR block at line {first} lies outside the data window")
        lines = min(per, height - row)
        chunk = data[offset + 8:offset + 8 + size]
        expected = lines * line_bytes
        if size < 0 or len(chunk) != size:
            raise ExrError("truncated OpenEXR block")
        raw = chunk if size == expected else _zip_unpack(chunk, expected)
        at = 0
        for i in range(lines):
            for name, kind in channels:
                n = width * _DTYPES[kind].itemsize
                planes[name][row + i] = np.frombuffer(raw, _DTYPES[kind], width, at)
                at += n
    zero = np.zeros((height, width), np.float32)
    return np.dstack([planes.get(c, zero) for c in ("R", "G", "B")]).astype(np.float32)


def read_with_openexr(path) -> np.ndarray | None:
    """float32 (H, W, 3) RGB of an EXR file read by the OpenEXR library, or None when it is not installed."""
    try:
        import OpenEXR
    except ImportError:
        return None
    if hasattr(OpenEXR, "File"):  # OpenEXR >= 3.3
        with OpenEXR.File(str(path)) as f:
            channels = f.channels()
            if "RGB" in channels:  # the library merges R, G, B into one (H, W, 3) channel
                return np.asarray(channels["RGB"].pixels, np.float32)
            return np.dstack([np.asarray(channels[c].pixels, np.float32) for c in ("R", "G", "B")])
    import Imath
    f = OpenEXR.InputFile(str(path))
    window = f.header()["dataWindow"]
    w, h = window.max.x - window.min.x + 1, window.max.y - window.min.y + 1
    kind = Imath.PixelType(Imath.PixelType.FLOAT)
    return np.dstack([np.frombuffer(f.channel(c, kind), np.float32).reshape(h, w) for c in ("R", "G", "B")])
