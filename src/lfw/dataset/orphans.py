"""Pool workers that exit when their parent dies, however it dies (kill -9 included).

Two guards, set up by :func:`guard_worker` in each worker's initializer:

* on Linux, ``prctl(PR_SET_PDEATHSIG, SIGKILL)``: the kernel kills the
  worker the moment its parent process exits (a forked worker's parent is
  the ``lfw`` process; a fork-server worker's is the fork server, which
  exits when the ``lfw`` process does);
* everywhere, a daemon thread that polls ``os.getppid()`` every
  :data:`POLL_SECONDS` and ends the process when the parent it started
  with is gone (re-parented to init or a subreaper).

A worker whose parent died before the guards were set exits at once.
"""
from __future__ import annotations

import os
import signal
import sys
import threading

#: Seconds between the watchdog's checks of the parent.
POLL_SECONDS = 0.5

_PR_SET_PDEATHSIG = 1


def set_parent_death_signal(sig: int = signal.SIGKILL) -> bool:
    """Ask Linux to send ``sig`` to this process when its parent exits; False elsewhere."""
    if not sys.platform.startswith("linux"):
        return False
    try:
        import ctypes
        libc = ctypes.CDLL(None, use_errno=True)
        return libc.prctl(_PR_SET_PDEATHSIG, int(sig), 0, 0, 0) == 0
    except (OSError, AttributeError):
        return False


def _watch(parent: int, interval: float) -> None:
    import time
    while True:
        if os.getppid() != parent:
            os._exit(1)
        time.sleep(interval)


def start_watchdog(parent: int, interval: float = POLL_SECONDS) -> threading.Thread:
    """A daemon thread that ends this process once ``os.getppid()`` is no longer ``parent``."""
    thread = threading.Thread(target=_watch, args=(parent, interval), name="lfw-parent-watchdog",
                              daemon=True)
    thread.start()
    return thread


def guard_worker(expected_parent: int | None = None) -> None:
    """Make this worker exit when its parent dies (both guards above).

    ``expected_parent``: the pid the worker's parent must have (the pool's
    owner, for forked and spawned workers; None for a fork server's): a
    different parent means it already died.
    """
    parent = os.getppid()
    set_parent_death_signal()
    if expected_parent is not None and parent != expected_parent:
        os._exit(1)
    if os.getppid() != parent:  # died between the two reads
        os._exit(1)
    start_watchdog(parent)
