"""One run per output folder: ``OUTPUT/.lfw-gen.lock``.

The lock file holds the owner's PID, host and start time (one JSON line)
and is held with an exclusive ``flock`` for the whole run: the kernel drops
that lock when its owner exits, however it exits, so a file left by a run
that was killed is stale by construction and the next run takes it over
(it reports the dead run's PID). A run that finds the lock held by a live
process stops with :class:`OutputLocked`, which names that run, before it
touches anything. Where ``fcntl`` is missing (Windows) the file is created
with ``O_EXCL`` and a lock whose PID is not running on this host is stale.
"""
from __future__ import annotations

import json
import os
import socket
import time
from pathlib import Path

LOCK_NAME = ".lfw-gen.lock"

try:
    import fcntl
except ImportError:  # pragma: no cover - Windows
    fcntl = None  # type: ignore[assignment]


class OutputLocked(RuntimeError):
    """Another live run holds the output folder's lock; ``owner`` is what its lock file says."""

    def __init__(self, output: Path, owner: dict):
        self.output = Path(output)
        self.owner = owner
        pid = owner.get("pid", "?")
        where = f" on {owner['host']}" if owner.get("host") else ""
        since = f", started {owner['started']}" if owner.get("started") else ""
        super().__init__(f"{self.output} is in use by another lfw gen run (PID {pid}{where}{since}); "
                         "wait for it to finish or stop it, or choose another --output")


def _describe() -> dict:
    return {"pid": os.getpid(), "host": socket.gethostname(),
            "started": time.strftime("%Y-%m-%d %H:%M:%S %z")}


def _read_owner(fd_or_path) -> dict:
    try:
        if isinstance(fd_or_path, int):
            os.lseek(fd_or_path, 0, os.SEEK_SET)
            text = os.read(fd_or_path, 4096)
        else:
            text = Path(fd_or_path).read_bytes()[:4096]
        owner = json.loads(text.decode("utf-8", "replace") or "{}")
        return owner if isinstance(owner, dict) else {}
    except (OSError, ValueError):
        return {}


def _pid_running(pid) -> bool:
    if not isinstance(pid, int) or pid <= 0:
        return False
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except OSError:
        return True  # exists, owned by someone else
    return True


class OutputLock:
    """Hold ``output``'s lock: ``with OutputLock(folder) as lock:``; ``lock.stale`` is the
    owner record of a dead run taken over, or None."""

    def __init__(self, output: Path):
        self.path = Path(output) / LOCK_NAME
        self.stale: dict | None = None
        self._fd: int | None = None

    def acquire(self) -> OutputLock:
        acquire = self._acquire_flock if fcntl is not None else self._acquire_excl
        acquire()
        return self

    def _acquire_flock(self) -> None:
        for _ in range(20):  # retried when the file was replaced between open and flock
            fd = os.open(self.path, os.O_RDWR | os.O_CREAT | getattr(os, "O_CLOEXEC", 0), 0o644)
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except OSError:
                owner = _read_owner(fd)
                os.close(fd)
                raise OutputLocked(self.path.parent, owner) from None
            try:
                same = os.path.samestat(os.fstat(fd), os.stat(self.path))
            except FileNotFoundError:
                same = False
            if not same:  # its owner removed it as we opened it: lock the new one
                os.close(fd)
                continue
            previous = _read_owner(fd)
            self.stale = previous or None
            self._fd = fd
            self._write_owner(fd)
            return
        raise OutputLocked(self.path.parent, {})  # pragma: no cover - 20 races in a row

    def _acquire_excl(self) -> None:  # pragma: no cover - exercised where fcntl is missing
        for _ in range(2):
            try:
                fd = os.open(self.path, os.O_RDWR | os.O_CREAT | os.O_EXCL, 0o644)
            except FileExistsError:
                owner = _read_owner(self.path)
                same_host = owner.get("host") == socket.gethostname()
                if same_host and not _pid_running(owner.get("pid")):
                    self.stale = owner
                    try:
                        os.unlink(self.path)
                    except FileNotFoundError:
                        pass
                    continue
                raise OutputLocked(self.path.parent, owner) from None
            self._fd = fd
            self._write_owner(fd)
            return
        raise OutputLocked(self.path.parent, _read_owner(self.path))

    @staticmethod
    def _write_owner(fd: int) -> None:
        data = (json.dumps(_describe()) + "\n").encode("utf-8")
        os.ftruncate(fd, 0)
        os.lseek(fd, 0, os.SEEK_SET)
        os.write(fd, data)

    def release(self) -> None:
        """Remove the lock file (while still holding it), then let it go."""
        if self._fd is None:
            return
        try:
            os.unlink(self.path)
        except OSError:
            pass
        os.close(self._fd)
        self._fd = None

    def __enter__(self) -> OutputLock:
        return self.acquire()

    def __exit__(self, *exc) -> None:
        self.release()
