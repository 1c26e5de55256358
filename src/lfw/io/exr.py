"""OpenEXR files in NumPy: linear-light float RGB, no OpenEXR library needed.

OpenCV wheels are often built without OpenEXR (or with it switched off by
``OPENCV_IO_ENABLE_OPENEXR``), so lfw writes its HDR flare layers itself:
single-part scan-line files, three 32-bit float channels ``B, G, R``,
uncompressed or ZIP-compressed (16 lines a block; zlib over byte-split,
delta-coded data), as in the OpenEXR file-layout specification. Any OpenEXR
reader opens them (the tests read them with their own reader and, where it is
installed, with the OpenEXR library).
"""
from __future__ import annotations

import struct
import zlib

import numpy as np

MAGIC = 20000630
NO_COMPRESSION, ZIP_COMPRESSION = 0, 3
LINES_PER_BLOCK = {NO_COMPRESSION: 1, ZIP_COMPRESSION: 16}
FLOAT = 2  # the channels' pixel type


def _attribute(name: str, kind: str, value: bytes) -> bytes:
    return name.encode() + b"\0" + kind.encode() + b"\0" + struct.pack("<i", len(value)) + value


def _header(width: int, height: int, compression: int) -> bytes:
    channels = b"".join(c + b"\0" + struct.pack("<iB3xii", FLOAT, 0, 1, 1) for c in (b"B", b"G", b"R")) + b"\0"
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
    per = LINES_PER_BLOCK[compression]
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
