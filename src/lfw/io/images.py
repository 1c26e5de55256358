"""Image files: read as 8-bit RGB (after the checks of :mod:`lfw.io.limits`),
write atomically (:mod:`lfw.io.atomic`: temporary name, then rename; umask honoured)."""
from __future__ import annotations

import os
from pathlib import Path

import cv2
import numpy as np

from lfw.io.atomic import atomic_write_bytes  # noqa: F401 - the shared writer, re-exported
from lfw.io.limits import ImageReadError, ImageTooLarge, check_image_bytes, read_image_bytes  # noqa: F401
from lfw.workspace import Workspace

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


#: OpenCV >= 4.10 decodes straight to RGB (the same bytes as BGR then a swap, one
#: pass less); older versions swap after decoding.
_IMREAD_RGB = getattr(cv2, "IMREAD_COLOR_RGB", None)


def read_rgb8(path: str | os.PathLike) -> np.ndarray:
    """Image file -> uint8 RGB array (H, W, 3); 16-bit and alpha are reduced."""
    return read_rgb8_and_bytes(path)[0]


def read_rgb8_and_bytes(path: str | os.PathLike) -> tuple[np.ndarray, bytes]:
    """Image file -> (uint8 RGB array, as :func:`read_rgb8`; the file's bytes it was decoded from)."""
    what = str(path)
    data = read_image_bytes(path, what)
    if _IMREAD_RGB is not None:
        return decode_image(data, what, _IMREAD_RGB), data
    return cv2.cvtColor(decode_image(data, what, cv2.IMREAD_COLOR), cv2.COLOR_BGR2RGB), data


#: PNG compression levels (``lfw gen --png-level``): 0 stored, 1-9 zlib
PNG_LEVELS = range(10)

#: libjpeg's largest side (px): a JPEG cannot hold a wider or taller image
JPEG_MAX_SIDE = 65500


def png_params(dtype, level: int = 1) -> list[int]:
    """OpenCV PNG settings for ``level`` (0-9).

    0: stored deflate blocks and no row filter (a valid PNG every decoder
    reads; the fastest and largest: 3 bytes a pixel for 8-bit RGB, 6 for
    16-bit). 1-9: zlib at that level with one fixed row filter, no adaptive
    filtering: 8-bit with the Sub filter and the RLE strategy, 16-bit with
    the Up filter (the choices measured fastest for their size by
    ``benchmarks/bench_encode.py``; figures in docs/performance.md).
    OpenCV < 4.10 lacks the filter options and gets plain zlib at ``level``.
    """
    level = int(level)
    if level not in PNG_LEVELS:
        raise ValueError(f"PNG level must be 0-9, got {level}")
    params = [cv2.IMWRITE_PNG_COMPRESSION, level]
    if not hasattr(cv2, "IMWRITE_PNG_FILTER"):
        return params
    if level == 0:
        return params + [cv2.IMWRITE_PNG_FILTER, cv2.IMWRITE_PNG_FILTER_NONE]
    if np.dtype(dtype) == np.uint8:
        return params + [cv2.IMWRITE_PNG_STRATEGY, cv2.IMWRITE_PNG_STRATEGY_RLE,
                         cv2.IMWRITE_PNG_FILTER, cv2.IMWRITE_PNG_FILTER_SUB]
    return params + [cv2.IMWRITE_PNG_FILTER, cv2.IMWRITE_PNG_FILTER_UP]


def encode_image(rgb: np.ndarray, suffix: str, quality: int = 95, png_level: int = 1) -> bytes:
    """RGB (uint8 or uint16) -> encoded bytes for ``suffix`` (.jpg/.png/...)."""
    return encode_rgb(rgb, suffix, quality, png_level).tobytes()


def encode_rgb(rgb: np.ndarray, suffix: str, quality: int = 95, png_level: int = 1, *,
               workspace: Workspace | None = None, name: str = "png") -> memoryview:
    """As :func:`encode_image`, as a read-only buffer (no copy of the file).
    PNG level 0 is written by :mod:`lfw.io.pngstore` (RGB as it is: no conversion),
    into ``workspace``'s array ``name`` when given."""
    if suffix.lower() == ".png" and int(png_level) == 0:
        from lfw.io.pngstore import encode_stored_png
        stored = encode_stored_png(rgb, workspace, name)
        if stored is not None:
            return stored
    bgr = cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR) if rgb.ndim == 3 else rgb
    return encode_bgr(bgr, suffix, quality, png_level)


def encode_bgr(bgr: np.ndarray, suffix: str, quality: int = 95, png_level: int = 1) -> memoryview:
    """OpenCV-order (BGR, or one channel) uint8/uint16 image -> the encoded
    file for ``suffix``, as a read-only buffer (no copy of a 12 MB file)."""
    suffix = suffix.lower()
    params = []
    if suffix in (".jpg", ".jpeg"):
        if max(bgr.shape[:2]) > JPEG_MAX_SIDE:
            raise OSError(f"a JPEG holds at most {JPEG_MAX_SIDE} px a side, the image is "
                          f"{bgr.shape[1]}x{bgr.shape[0]}: write it as PNG")
        params = [cv2.IMWRITE_JPEG_QUALITY, int(quality)]
    elif suffix == ".png":
        params = png_params(bgr.dtype, png_level)
    ok, buf = cv2.imencode(suffix, bgr, params)
    if not ok:
        raise OSError(f"could not encode image as {suffix}")
    return memoryview(buf.reshape(-1)).toreadonly()


def write_image(path: str | os.PathLike, rgb: np.ndarray, quality: int = 95) -> None:
    """Encode and write an RGB image atomically; the format follows the suffix."""
    p = Path(path)
    atomic_write_bytes(p, encode_image(rgb, p.suffix, quality))


_PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
_EXIF_ORIENTATION = 0x0112


def exact_copy_suffix(data: bytes) -> str | None:
    """``".jpg"`` or ``".png"`` when the image file ``data`` can stand for its
    own decoded pixels: every decoder reads it as the 8-bit RGB array that
    :func:`read_rgb8` gives (so a byte copy of it is an exact ``gt/`` file),
    else None.

    That is an 8-bit RGB PNG (colour type 2: no palette, grey, alpha or
    ``tRNS``; not animated) whose every chunk is checked (CRCs, only plain
    chunks: :func:`_plain_rgb8_png`), or a JPEG with three 8-bit colour
    components (its header read); both with no EXIF orientation but 1
    (OpenCV turns the pixels by it, Pillow does not).
    """
    try:
        if data[:8] == _PNG_SIGNATURE:
            return ".png" if _plain_rgb8_png(data) else None
        if data[:3] == b"\xff\xd8\xff":
            return ".jpg" if _plain_rgb8_jpeg(data) else None
    except Exception:  # noqa: BLE001 - a header we cannot read: encode the pixels instead
        return None
    return None


#: PNG chunks a byte copy may hold: each is read the same way (or ignored) by every decoder.
#: Not: compressed text (zTXt, iTXt), ICC profiles (iCCP: both inflate, past Pillow's limit),
#: palettes and transparency, animation, or any chunk not named here.
_PLAIN_PNG_CHUNKS = frozenset({b"IHDR", b"IDAT", b"IEND", b"gAMA", b"cHRM", b"sRGB", b"pHYs", b"tIME",
                               b"tEXt", b"eXIf"})
#: Bytes of tEXt a byte copy may hold in all (far under Pillow's text-memory limit).
_PLAIN_PNG_TEXT = 1 << 20


def _plain_rgb8_png(data: bytes) -> bool:
    """True for an 8-bit RGB PNG whose every chunk is whole, has its CRC, is one
    of :data:`_PLAIN_PNG_CHUNKS` and whose IDATs are consecutive, with no EXIF
    rotation (wherever the eXIf is) and nothing after IEND."""
    import struct
    import zlib

    pos, text, seen_idat, after_idat = 8, 0, False, False
    first = True
    while pos + 12 <= len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        end = pos + 12 + length
        if end > len(data):
            return False
        body = data[pos + 8:end - 4]
        if zlib.crc32(kind + body) != struct.unpack(">I", data[end - 4:end])[0]:
            return False
        if first and (kind != b"IHDR" or length != 13 or body[8:10] != b"\x08\x02" or body[10:12] != b"\0\0"):
            return False  # bit depth 8, colour type 2, deflate, standard filters
        first = False
        if kind not in _PLAIN_PNG_CHUNKS:
            return False
        if kind == b"IDAT":
            if after_idat:
                return False  # IDATs split by another chunk
            seen_idat = True
        elif seen_idat:
            after_idat = True
        if kind == b"tEXt":
            text += length
            if text > _PLAIN_PNG_TEXT:
                return False
        if kind == b"eXIf" and _orientation(body) != 1:
            return False
        if kind == b"IEND":
            return seen_idat and end == len(data)
        pos = end
    return False


def _plain_rgb8_jpeg(data: bytes) -> bool:
    import io
    import warnings

    from PIL import JpegImagePlugin
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        im = JpegImagePlugin.JpegImageFile(io.BytesIO(data))  # the plugin: no decompression-bomb check
        return im.mode == "RGB" and getattr(im, "bits", 8) == 8 and im.getexif().get(_EXIF_ORIENTATION, 1) == 1


def _orientation(exif: bytes) -> int:
    from PIL import Image
    tags = Image.Exif()
    tags.load(exif)
    return tags.get(_EXIF_ORIENTATION, 1)
