"""Guards applied before an image file is decoded: regular file, size, pixel count.

A compressed image can be tiny on disk and huge in memory (a 1 MB PNG can
hold 30000 x 30000 pixels: 2.7 GB decoded). Every image lfw reads (sources,
textures, reference images, composite/compare inputs, editor uploads) first
has its width and height read from the header, without decoding, and is
refused above :func:`max_pixels` (default 100 megapixels).

The limit, highest priority first: :func:`set_max_pixels` (the CLI's
``--max-pixels``), the ``LFW_MAX_PIXELS`` environment variable, 100 000 000.
"""
from __future__ import annotations

import io
import os
import stat
import struct
import warnings
from contextlib import contextmanager
from pathlib import Path

DEFAULT_MAX_PIXELS = 100_000_000
ENV_VAR = "LFW_MAX_PIXELS"
_HEADER_BYTES = 1 << 16
_limit: int | None = None


class ImageReadError(OSError):
    """An image file is missing, not a regular file, broken or too large."""


class ImageTooLarge(ImageReadError):
    """The image header announces more pixels than :func:`max_pixels`."""


class OutputTooLarge(ValueError):
    """An image to be rendered (``-rx`` x ``-ry``, a contact sheet) is over :func:`max_pixels`."""


def set_max_pixels(limit: int | None) -> None:
    """Set the pixel limit for this process (None: back to the env var / default)."""
    global _limit
    if limit is not None and (isinstance(limit, bool) or int(limit) <= 0):
        raise ValueError(f"the pixel limit must be a positive integer, got {limit!r}")
    _limit = None if limit is None else int(limit)


@contextmanager
def pixel_limit(limit: int | None):
    """Within the block, the limit is ``limit`` (None: leave it as it is)."""
    global _limit
    before = _limit
    if limit is not None:
        set_max_pixels(limit)
    try:
        yield
    finally:
        _limit = before


def max_pixels() -> int:
    """The pixel limit in force (see the module docstring)."""
    if _limit is not None:
        return _limit
    text = os.environ.get(ENV_VAR, "").strip().replace("_", "")
    if text:
        try:
            value = int(text)
        except ValueError:
            value = 0
        if value <= 0:
            raise ValueError(f"{ENV_VAR} must be a positive integer, got {os.environ[ENV_VAR]!r}")
        return value
    return DEFAULT_MAX_PIXELS


def max_file_bytes(limit: int | None = None) -> int:
    """Largest image file accepted: 8 bytes per allowed pixel (16-bit RGBA, raw) plus 1 MiB."""
    return 8 * (max_pixels() if limit is None else limit) + (1 << 20)


def _megapixels(n: int) -> str:
    if n < 1_000_000:
        return f"{n} pixels"
    text = f"{n / 1e6:.1f}".rstrip("0").rstrip(".")
    return f"{text} megapixels"


def _too_many(width: int, height: int, what: str) -> str | None:
    limit = max_pixels()
    if int(width) * int(height) <= limit:
        return None
    return (f"{what} is {width}x{height} ({_megapixels(int(width) * int(height))}), over the limit of "
            f"{_megapixels(limit)}; raise it with --max-pixels N or {ENV_VAR}=N")


def check_pixels(width: int, height: int, what: str) -> None:
    """ImageTooLarge unless a file's ``width`` x ``height`` is within the limit (``what`` names it)."""
    message = _too_many(width, height, what)
    if message:
        raise ImageTooLarge(message)


def check_output_size(width: int, height: int, what: str = "the output image") -> None:
    """OutputTooLarge unless an image to be made, ``width`` x ``height``, is within the limit."""
    message = _too_many(width, height, what)
    if message:
        raise OutputTooLarge(message)


def read_image_bytes(path: str | os.PathLike, what: str | None = None) -> bytes:
    """The bytes of an image file, refused before reading unless it is a regular
    file no larger than :func:`max_file_bytes`. Never blocks on a FIFO.
    Errors start with ``what`` (default: the path)."""
    p = Path(path)
    what = str(p) if what is None else what
    problem = regular_file_problem(p)  # before opening: a device is never even opened
    if problem:
        raise ImageReadError(f"{what}: {problem}")
    try:
        fd = os.open(p, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_CLOEXEC", 0))
    except OSError as exc:
        raise ImageReadError(f"{what}: cannot read ({exc.strerror or exc})") from None
    try:
        st = os.fstat(fd)
        if not stat.S_ISREG(st.st_mode):
            raise ImageReadError(f"{what}: not a regular file ({_kind(st.st_mode)})")
        limit = max_file_bytes()
        if st.st_size > limit:
            raise ImageReadError(f"{what}: file of {st.st_size} bytes is larger than any image within the "
                                 f"pixel limit ({limit} bytes); raise it with --max-pixels N or {ENV_VAR}=N")
        with os.fdopen(fd, "rb", closefd=False) as f:
            data = f.read(st.st_size + 1)  # the size fstat gave, +1 to reach end of file
    except OSError as exc:
        if isinstance(exc, ImageReadError):
            raise
        raise ImageReadError(f"{what}: cannot read ({exc.strerror or exc})") from None
    finally:
        os.close(fd)
    if len(data) > limit:
        raise ImageReadError(f"{what}: larger than any image within the pixel limit")
    if not data:
        raise ImageReadError(f"{what}: empty file, not an image")
    return data


def _kind(mode: int) -> str:
    for test, name in ((stat.S_ISDIR, "a folder"), (stat.S_ISFIFO, "a FIFO"), (stat.S_ISCHR, "a character device"),
                       (stat.S_ISBLK, "a block device"), (stat.S_ISSOCK, "a socket")):
        if test(mode):
            return name
    return "a special file"


def regular_file_problem(path: str | os.PathLike) -> str | None:
    """Why ``path`` is not a readable regular file (symlinks followed), or None."""
    try:
        st = os.stat(path)
    except OSError as exc:
        return f"cannot read ({exc.strerror or exc})"
    if not stat.S_ISREG(st.st_mode):
        return f"not a regular file ({_kind(st.st_mode)})"
    return None


def image_size(data: bytes) -> tuple[int, int] | None:
    """(width, height) from an encoded image's header, without decoding; None if unknown."""
    head = bytes(data[:_HEADER_BYTES])
    if head[:8] == b"\x89PNG\r\n\x1a\n":
        if len(head) >= 24 and head[12:16] == b"IHDR":
            return struct.unpack(">II", head[16:24])
        return None
    if head[:2] == b"BM" and len(head) >= 26:
        (hsize,) = struct.unpack("<I", head[14:18])
        if hsize == 12:
            w, h = struct.unpack("<HH", head[18:22])
        else:
            w, h = struct.unpack("<ii", head[18:26])
        return abs(w), abs(h)
    if head[:2] == b"\xff\xd8":
        return _jpeg_size(data) or _pil_size(data)
    return _pil_size(data)


_SOF = {0xC0, 0xC1, 0xC2, 0xC3, 0xC5, 0xC6, 0xC7, 0xC9, 0xCA, 0xCB, 0xCD, 0xCE, 0xCF}


def _jpeg_size(data: bytes) -> tuple[int, int] | None:
    """Width and height of the first SOF segment of a JPEG."""
    i, n = 2, len(data)
    while i + 4 <= n:
        if data[i] != 0xFF:
            return None
        marker = data[i + 1]
        if marker == 0xFF:  # fill byte
            i += 1
            continue
        if marker in (0x01, 0xD8) or 0xD0 <= marker <= 0xD7:
            i += 2
            continue
        if marker in (0xD9, 0xDA):  # end of image or start of scan before any frame header
            return None
        (length,) = struct.unpack(">H", data[i + 2:i + 4])
        if length < 2:
            return None
        if marker in _SOF:
            if i + 9 > n:
                return None
            h, w = struct.unpack(">HH", data[i + 5:i + 9])
            return w, h
        i += 2 + length
    return None


def _pil_size(data: bytes) -> tuple[int, int] | None:
    """Other formats (TIFF, WebP, ...): Pillow's format plugins read the header only.

    The plugin classes are used directly (as ``Image.open`` does) so that
    Pillow's own decompression-bomb check does not replace ours.
    """
    try:
        from PIL import Image
    except ImportError:  # pragma: no cover - pillow is a dependency
        return None
    Image.init()
    prefix = bytes(data[:16])
    for fmt in list(Image.ID):
        factory, accept = Image.OPEN.get(fmt, (None, None))
        if factory is None:
            continue
        try:
            ok = accept(prefix) if accept else True
            if not ok or isinstance(ok, str):
                continue
            with warnings.catch_warnings():  # "corrupt EXIF" and the like: the decoder decides
                warnings.simplefilter("ignore")
                im = factory(io.BytesIO(data), "")
        except Exception:  # noqa: BLE001 - a plugin failing means "not this format"
            continue
        w, h = im.size
        if w > 0 and h > 0:
            return int(w), int(h)
    return None


def check_image_bytes(data: bytes, what: str) -> tuple[int, int]:
    """(width, height) of encoded ``data``; ImageReadError if the header is
    unreadable, ImageTooLarge over the pixel limit."""
    try:
        size = image_size(data)
    except (struct.error, ValueError, IndexError):
        size = None
    if size is None or min(size) <= 0:
        raise ImageReadError(f"{what}: not a readable image (unknown format or broken header; "
                             "PNG, JPEG, BMP, TIFF or WebP expected)")
    check_pixels(size[0], size[1], what)
    return size
