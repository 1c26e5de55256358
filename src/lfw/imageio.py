"""Image files: read as 8-bit RGB (after the checks of :mod:`lfw.imagelimits`),
write atomically (:mod:`lfw.atomicio`: temporary name, then rename; umask honoured)."""
from __future__ import annotations

import os
from pathlib import Path

import cv2
import numpy as np

from lfw.atomicio import atomic_write_bytes  # noqa: F401 - the shared writer, re-exported
from lfw.imagelimits import ImageReadError, ImageTooLarge, check_image_bytes, read_image_bytes  # noqa: F401

IMAGE_SUFFIXES = (".png", ".jpg", ".jpeg", ".bmp")


def decode_image(data: bytes, what: str, flags: int = cv2.IMREAD_COLOR) -> np.ndarray:
    """Encoded bytes -> OpenCV array (BGR order), after the header's pixel count
    is checked; ImageReadError (naming ``what``) if it cannot be decoded."""
    check_image_bytes(data, what)
    try:
        img = cv2.imdecode(np.frombuffer(data, np.uint8), flags)
    except cv2.error as exc:
        raise ImageReadError(f"{what}: cannot decode the image ({str(exc).strip().splitlines()[-1]})") from None
    except MemoryError:
        raise ImageReadError(f"{what}: not enough memory to decode the image") from None
    if img is None or img.size == 0:
        raise ImageReadError(f"{what}: not a readable image (broken or truncated)")
    return img


def read_image(path: str | os.PathLike, flags: int = cv2.IMREAD_COLOR, what: str | None = None) -> np.ndarray:
    """Image file -> OpenCV array (BGR order): regular file, pixel limit, decode.
    Errors start with ``what`` (default: the path)."""
    what = str(path) if what is None else what
    return decode_image(read_image_bytes(path, what), what, flags)


#: OpenCV >= 4.10 decodes straight to RGB (the same bytes as BGR then a swap, ~0.6 ms
#: less at 1080p); older versions swap after decoding.
_IMREAD_RGB = getattr(cv2, "IMREAD_COLOR_RGB", None)


def read_rgb8(path: str | os.PathLike) -> np.ndarray:
    """Image file -> uint8 RGB array (H, W, 3); 16-bit and alpha are reduced."""
    if _IMREAD_RGB is not None:
        return read_image(path, _IMREAD_RGB)
    return cv2.cvtColor(read_image(path, cv2.IMREAD_COLOR), cv2.COLOR_BGR2RGB)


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


def write_image(path: str | os.PathLike, rgb: np.ndarray, quality: int = 95) -> None:
    """Encode and write an RGB image atomically; the format follows the suffix."""
    p = Path(path)
    atomic_write_bytes(p, encode_image(rgb, p.suffix, quality))
