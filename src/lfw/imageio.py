"""Image files: read as 8-bit RGB, write atomically (temp name, then rename)."""
from __future__ import annotations

import os
import tempfile
from pathlib import Path

import cv2
import numpy as np

IMAGE_SUFFIXES = (".png", ".jpg", ".jpeg", ".bmp")


class ImageReadError(OSError):
    """An image file is missing or cannot be decoded."""


def read_rgb8(path: str | os.PathLike) -> np.ndarray:
    """Image file -> uint8 RGB array (H, W, 3); 16-bit and alpha are reduced."""
    p = Path(path)
    try:
        data = np.fromfile(str(p), dtype=np.uint8)
    except OSError as exc:
        raise ImageReadError(f"{p}: cannot read ({exc.strerror or exc})") from None
    img = cv2.imdecode(data, cv2.IMREAD_COLOR) if data.size else None
    if img is None:
        raise ImageReadError(f"{p}: not a readable image")
    return cv2.cvtColor(img, cv2.COLOR_BGR2RGB)


def png_params(dtype) -> list[int]:
    """Fast lossless PNG settings (zlib level 1 and one fixed row filter).

    At 1920x1080 (``benchmarks/bench_encode.py``) these encode 8-bit images
    1.5-3x faster than level 1 with adaptive filters, and no larger (the RLE
    strategy with the Sub filter); 16-bit layers use the Up filter (on
    rendered flare layers 4-7 % smaller and ~20 % faster than Paeth). OpenCV
    < 4.10 lacks the filter options and gets plain level 1.
    """
    params = [cv2.IMWRITE_PNG_COMPRESSION, 1]
    if not hasattr(cv2, "IMWRITE_PNG_FILTER"):
        return params
    if np.dtype(dtype) == np.uint8:
        return params + [cv2.IMWRITE_PNG_STRATEGY, cv2.IMWRITE_PNG_STRATEGY_RLE,
                         cv2.IMWRITE_PNG_FILTER, cv2.IMWRITE_PNG_FILTER_SUB]
    return params + [cv2.IMWRITE_PNG_FILTER, cv2.IMWRITE_PNG_FILTER_UP]


def encode_image(rgb: np.ndarray, suffix: str, quality: int = 95) -> bytes:
    """RGB (uint8 or uint16) -> encoded bytes for ``suffix`` (.jpg/.png/...)."""
    suffix = suffix.lower()
    bgr = cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR) if rgb.ndim == 3 else rgb
    params = []
    if suffix in (".jpg", ".jpeg"):
        params = [cv2.IMWRITE_JPEG_QUALITY, int(quality)]
    elif suffix == ".png":
        params = png_params(rgb.dtype)
    ok, buf = cv2.imencode(suffix, bgr, params)
    if not ok:
        raise OSError(f"could not encode image as {suffix}")
    return buf.tobytes()


def atomic_write_bytes(path: Path, data: bytes) -> None:
    """Write ``data`` to ``path`` via a temporary file in the same folder and a rename."""
    path = Path(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=str(path.parent))
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise


def write_image(path: str | os.PathLike, rgb: np.ndarray, quality: int = 95) -> None:
    """Encode and write an RGB image atomically; the format follows the suffix."""
    p = Path(path)
    atomic_write_bytes(p, encode_image(rgb, p.suffix, quality))
