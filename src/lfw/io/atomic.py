"""Atomic file writes that honour the umask, one file or a whole set.

A file is written to a hidden temporary name in its own folder
(``.<name>.<random>.tmp``, which ``lfw gen`` resume removes if a write was
killed) and renamed over the target. The temporary file is created with
``os.open(..., 0o666)``, so the process umask applies as for any new file
(0644 under umask 022); when the target already exists its mode is kept.

:func:`write_file_set` writes the files of one sample as a set: all to
temporary names first, then all renamed; if any write or rename fails, the
temporaries and the members already renamed are removed, so the set is
complete or absent. The error names the file that failed.

A target that is a symbolic link is written through: the file it points to
is replaced (its temporary made in that file's folder) and the link stays.
"""
from __future__ import annotations

import errno
import os
import secrets
import stat
from collections.abc import Callable, Iterable
from pathlib import Path


class Streamed:
    """A payload written in pieces (a file too large to hold in memory):
    ``write(f)`` writes it into the open temporary file ``f``."""

    def __init__(self, write: Callable[[object], None]):
        self.write = write


#: What to write: the bytes themselves, a function returning them (called once),
#: or a :class:`Streamed` writer.
Payload = bytes | bytearray | memoryview | Callable[[], bytes | bytearray | memoryview] | Streamed


class FileWriteError(OSError):
    """Writing ``filename`` failed; ``errno``/``strerror`` are the system's."""

    def __init__(self, path: Path, exc: OSError):
        super().__init__(exc.errno, exc.strerror or str(exc), str(path))
        self.path = Path(path)

    def __str__(self) -> str:
        return f"cannot write {self.path}: {self.strerror}"


def _existing_mode(path: Path) -> int | None:
    try:
        st = os.stat(path)
    except OSError:
        return None
    return stat.S_IMODE(st.st_mode) & 0o777 if stat.S_ISREG(st.st_mode) else None  # no setuid/setgid


def _temp_name(path: Path) -> Path:
    return path.parent / f".{path.name}.{secrets.token_hex(4)}.tmp"


def fill(f, data: Payload, path: Path) -> None:
    """Write the payload into ``f``, the open temporary file for ``path`` (the
    one place where lfw's output bytes hit the disk)."""
    if isinstance(data, Streamed):
        data.write(f)
    else:
        f.write(data() if callable(data) else data)


def write_temp(path: Path, data: Payload) -> Path:
    """Write ``data`` to a new temporary file next to ``path``; returns its name.

    The temporary has the mode ``path`` will have: the existing file's mode,
    or 0666 minus the umask. Raises :class:`FileWriteError` naming ``path``.
    """
    path = Path(path)
    keep = _existing_mode(path)
    for _ in range(100):
        tmp = _temp_name(path)
        try:
            fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_CLOEXEC", 0), 0o666)
            break
        except FileExistsError:
            continue
        except OSError as exc:
            raise FileWriteError(path, exc) from None
    else:  # pragma: no cover - 100 collisions of 32 random bits
        raise FileWriteError(path, OSError(errno.EEXIST, "no free temporary name"))
    try:
        with os.fdopen(fd, "wb") as f:
            if keep is not None:
                os.fchmod(f.fileno(), keep)
            fill(f, data, path)
    except OSError as exc:
        _unlink(tmp)
        raise FileWriteError(path, exc) from None
    except BaseException:
        _unlink(tmp)
        raise
    return tmp


def atomic_write_bytes(path: str | os.PathLike, data: Payload) -> None:
    """Write ``data`` to ``path`` atomically (temporary file + rename)."""
    write_file_set([(path, data)])


def write_file_set(items: Iterable[tuple[str | os.PathLike, Payload]]) -> None:
    """Write several files atomically as one set: all of them, or none.

    ``items``: (path, bytes or a function returning bytes). On failure every
    temporary and every member already renamed into place is removed, and
    :class:`FileWriteError` names the file whose write failed.
    """
    items = [(_through_links(Path(p)), d) for p, d in items]
    temps: list[tuple[Path, Path]] = []
    placed: list[Path] = []
    try:
        for path, data in items:
            temps.append((write_temp(path, data), path))
        for tmp, path in temps:
            try:
                os.replace(tmp, path)
            except OSError as exc:
                raise FileWriteError(path, exc) from None
            placed.append(path)
    except BaseException:
        for tmp, _ in temps:
            _unlink(tmp)
        if len(items) > 1:
            for path in placed:
                _unlink(path)
        raise


def _through_links(path: Path) -> Path:
    """``path``, or where it points when it is a symbolic link (followed to the end, dangling too)."""
    return Path(os.path.realpath(path)) if path.is_symlink() else path


def _unlink(path: Path) -> None:
    try:
        os.unlink(path)
    except OSError:
        pass
