"""Temporary folders that are removed on exit, on SIGTERM/SIGHUP and on Ctrl+C.

``make_temp_dir`` registers the folder; it is removed by
:func:`remove_temp_dir`, at interpreter exit (``atexit``: normal exit,
``sys.exit``, an uncaught ``KeyboardInterrupt``) or when the process gets
SIGTERM or SIGHUP (the handler removes the folders, then exits with status
128 + signal). A kill -9 cannot be caught: the folder name starts with the
given prefix so it can be recognised in the system's temp folder.
"""
from __future__ import annotations

import atexit
import shutil
import signal
import tempfile
import threading
from pathlib import Path

_FOLDERS: set[Path] = set()
_LOCK = threading.Lock()
_INSTALLED = False


def make_temp_dir(prefix: str) -> Path:
    """A new private temporary folder, removed on exit and on SIGTERM/SIGHUP."""
    path = Path(tempfile.mkdtemp(prefix=prefix))
    with _LOCK:
        _FOLDERS.add(path)
    _install()
    return path


def remove_temp_dir(path: str | Path) -> None:
    """Remove a folder made by :func:`make_temp_dir` (no error if already gone)."""
    path = Path(path)
    with _LOCK:
        _FOLDERS.discard(path)
    shutil.rmtree(path, ignore_errors=True)


def remove_all() -> None:
    """Remove every registered folder (run at exit and by the signal handler)."""
    with _LOCK:
        folders = list(_FOLDERS)
        _FOLDERS.clear()
    for path in folders:
        shutil.rmtree(path, ignore_errors=True)


def _on_signal(signum, frame) -> None:
    remove_all()
    raise SystemExit(128 + signum)


def _install() -> None:
    """Register the atexit hook once, and the signal handlers where the signal
    still has its default action (never replacing someone else's handler)."""
    global _INSTALLED
    with _LOCK:
        if _INSTALLED:
            return
        _INSTALLED = True
    atexit.register(remove_all)
    if threading.current_thread() is not threading.main_thread():
        return  # signal handlers can only be set from the main thread
    for name in ("SIGTERM", "SIGHUP"):
        sig = getattr(signal, name, None)
        if sig is not None and signal.getsignal(sig) == signal.SIG_DFL:
            signal.signal(sig, _on_signal)
