"""Reading spec and lens files safely: regular files only, with a size limit.

A FIFO would block a reader forever and ``/dev/zero`` never ends, so a file
is opened without blocking, checked with ``fstat`` to be a regular file, and
read up to :data:`MAX_SPEC_BYTES`.
"""
from __future__ import annotations

import os
import stat

from lfw.errors import SpecError

MAX_SPEC_BYTES = 16 * 1024 * 1024  # spec and lens JSON files (the largest preset is a few KB)


def read_text_file(path: str | os.PathLike, *, what: str = "spec", max_bytes: int = MAX_SPEC_BYTES,
                   error=SpecError) -> str:
    """UTF-8 text of a regular file of at most ``max_bytes``; ``error([message], path)`` otherwise."""
    name = os.fspath(path)
    try:
        fd = os.open(name, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_CLOEXEC", 0))
    except (OSError, ValueError) as exc:
        raise error([f"cannot open the {what} file: {_reason(exc)}"], name) from None
    try:
        info = os.fstat(fd)
        if stat.S_ISDIR(info.st_mode):
            raise error([f"is a folder, expected a {what} JSON file"], name)
        if not stat.S_ISREG(info.st_mode):
            raise error([f"is not a regular file (a device, FIFO or socket); expected a {what} JSON file"], name)
        if info.st_size > max_bytes:
            raise error([f"is {info.st_size} bytes; a {what} file may have at most {max_bytes} bytes"], name)
        with os.fdopen(fd, "rb", closefd=True) as fh:
            fd = -1
            data = fh.read(max_bytes + 1)
    except OSError as exc:
        raise error([f"cannot read the {what} file: {_reason(exc)}"], name) from None
    finally:
        if fd >= 0:
            os.close(fd)
    if len(data) > max_bytes:
        raise error([f"has more than {max_bytes} bytes; a {what} file may have at most {max_bytes} bytes"], name)
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise error([f"is not UTF-8 text (byte {exc.start}): expected a {what} JSON file"], name) from None


def _reason(exc: Exception) -> str:
    return exc.strerror if isinstance(exc, OSError) and exc.strerror else str(exc)
