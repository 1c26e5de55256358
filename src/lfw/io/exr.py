"""OpenEXR files in NumPy: linear-light float RGB, no OpenEXR library needed.

OpenCV wheels are often built without OpenEXR (or with it switched off by
``OPENCV_IO_ENABLE_OPENEXR``), so lfw writes its HDR flare layers itself:
single-part scan-line files, three 32-bit float channels ``B, G, R``,
uncompressed or ZIP-compressed (16 lines a block; zlib over byte-split,
delta-coded data), as in the OpenEXR file-layout specification. Any OpenEXR
reader opens them (checked against the OpenEXR 3.5 library).

:func:`decode_exr` reads these files and the other common scan-line kinds
(no, ZIPS or ZIP compression; HALF or FLOAT channels).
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
    """Bytes that are not an OpenEXR file this module can read."""


def _attribute(name: str, kind: str, value: bytes) -> bytes:
    return name.encode() + b"\0" + kind.encode() + b"\0" + struct.pack("<i", len(value)) + value


def _header(width: int, height: int, compression: int) -> bytes:
    channels = b"".join(c + b"\0" + struct.pack("<iB3xii", _FLOAT, 0, 1, 1) for c in (b"B", b"G", b"R")) + b"\0"
    window = struct.pack("<iiii", 0, 0, width - 1, height - 1)
    return (struct.pack("<ii", MAGIC, 2)
            + _attribute("channels", "chlist", channels)
            + _attribute("compression", "compression", bytes([compression]))
            + _attribute("dataWindow", "box2i", window)
            + _attribute("displayWindow", "box2i", window)
            + _attribute("lineOrder", "lineOrder", b"\0")
            + _attribute("pixelAspectRatio", "float", struct.pack("<f", 1.0))
            + _attribute("screenWindowCenter", "v2f", struct.pack("<ff", 0.0, 0.0))
            + _attribute("screenWindowWidth", "float", struct.pack("<f", 1.0))
            + b"\0")


def _zip_pack(raw: bytes) -> bytes:
    """OpenEXR's ZIP filter: even bytes then odd bytes, byte deltas + 128, zlib."""
    a = np.frombuffer(raw, np.uint8)
    split = np.concatenate([a[0::2], a[1::2]])
    delta = split.copy()
    np.subtract(split[1:], split[:-1], out=delta[1:])  # uint8 arithmetic wraps mod 256
    delta[1:] += np.uint8(128)
    return zlib.compress(delta.tobytes(), 1)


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


def encode_exr(rgb: np.ndarray, compression: int = NO_COMPRESSION) -> bytes:
    """(H, W, 3) RGB array -> OpenEXR bytes: FLOAT channels, unclipped, any sign.

    No compression by default: a flare's float mantissas hardly compress (ZIP
    saves little for many times the time: docs/performance.md); ``ZIP_COMPRESSION``
    is there.
    """
    rgb = np.asarray(rgb, dtype=np.float32)
    if rgb.ndim != 3 or rgb.shape[2] != 3 or rgb.shape[0] == 0 or rgb.shape[1] == 0:
        raise ValueError(f"encode_exr needs an (H, W, 3) image, got shape {rgb.shape}")
    if compression not in (NO_COMPRESSION, ZIP_COMPRESSION):
        raise ValueError(f"compression must be {NO_COMPRESSION} (none) or {ZIP_COMPRESSION} (ZIP)")
    height, width = rgb.shape[:2]
    header = _header(width, height, compression)
    per = _LINES_PER_BLOCK[compression]
    # per scan line: all of B, then G, then R (channels in name order)
    planar = np.ascontiguousarray(rgb[:, :, ::-1].transpose(0, 2, 1), dtype="<f4")
    blocks = []
    for y0 in range(0, height, per):
        raw = planar[y0:y0 + per].tobytes()
        data = _zip_pack(raw) if compression == ZIP_COMPRESSION else raw
        if len(data) >= len(raw):
            data = raw  # stored as is when compression does not help, as OpenEXR does
        blocks.append(struct.pack("<ii", y0, len(data)) + data)
    offset = len(header) + 8 * len(blocks)
    table = []
    for block in blocks:
        table.append(offset)
        offset += len(block)
    return header + struct.pack(f"<{len(table)}Q", *table) + b"".join(blocks)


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

    Raises :class:`ExrError` (a ValueError) for anything it cannot read, OSError
    for a file that cannot be opened.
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
