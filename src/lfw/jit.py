"""Compiled (Numba) or NumPy: the one switch, the compiler wrapper, the warm-up registry.

Every kernel module has a NumPy half and a compiled half (a ``_*_nb`` module
beside it that imports Numba); both do the same float32 arithmetic in the same
order, so both give identical bytes (tested). A kernel module asks
:func:`load` for its compiled half, which is None when Numba cannot be
imported, the environment variable ``LFW_NO_NUMBA`` is set (to anything but
``0``), or inside :func:`numpy_only` (small ``lfw gen`` runs: loading Numba
costs more than it saves there). Compiled halves wrap their functions with
:func:`njit` (single-threaded, cached on disk; a private temporary cache when
no cache folder is writable). This module imports nothing of lfw.
"""
from __future__ import annotations

import os
import sys
import tempfile
from collections.abc import Callable
from contextlib import contextmanager

import numpy as np

#: Samples per worker from which a run loads the compiled kernels: loading
#: Numba costs a fraction of a second a process, the kernels save tens of ms a
#: 1080p image. Both paths give the same bytes.
COMPILE_MIN_SAMPLES = 8

_NUMPY_ONLY = False  # set by numpy_only(): this process uses the NumPy twins
_LOADED: dict = {}  # loader -> its compiled module, or False when it failed
_KERNELS: list = []  # (module name, function name, python function, inline) in definition order
_WARMUPS: list = []  # functions that run each kernel once (register_warmup)
_UNCACHED = False  # set by rebuild(): kernels defined from now on are compiled afresh, not from the disk cache
_ANNOUNCED = False  # the first-run compile message has been printed in this process

#: printed (once per process, on stderr) when compiled kernels are loaded with an empty cache
COMPILE_MESSAGE = ("lfw: compiling the image kernels for this machine (once; later runs load them "
                   "from the cache)")


def off() -> bool:
    """True when the NumPy twins are to be used (``LFW_NO_NUMBA``, or inside :func:`numpy_only`)."""
    return _NUMPY_ONLY or os.environ.get("LFW_NO_NUMBA", "0") not in ("", "0")


def load(loader: Callable):
    """``loader()`` (a function that imports a compiled half and returns it), or
    None: when :func:`off`, or when it fails (no Numba, or Numba broken on this platform)."""
    if off():
        return None
    module = _LOADED.get(loader)
    if module is None:
        if loader is not _numba and _numba_importable():
            _announce_compile()  # before the import: a compiled half may compile kernels as it loads
        try:
            module = loader()
        except Exception:  # noqa: BLE001 - ImportError, or Numba broken on this platform
            module = False
        _LOADED[loader] = module
    return module or None


def _announce_compile() -> None:
    """Print :data:`COMPILE_MESSAGE` once when Numba's disk cache holds no kernel of lfw yet."""
    global _ANNOUNCED
    if _ANNOUNCED or _UNCACHED:
        return
    _ANNOUNCED = True
    if not _cached():
        print(COMPILE_MESSAGE, file=sys.stderr, flush=True)


def _cached() -> bool:
    """True when Numba's disk cache holds an index of some lfw kernel."""
    import glob

    import numba
    root = numba.config.CACHE_DIR
    if root:
        pattern = os.path.join(glob.escape(root), "**", "*.nbi")
    else:
        pattern = os.path.join(glob.escape(os.path.dirname(os.path.abspath(__file__))), "**", "__pycache__", "*.nbi")
    return next(glob.iglob(pattern, recursive=True), None) is not None


def _numba_importable() -> bool:
    return load(_numba) is not None


def available() -> bool:
    """True when the compiled kernels are in use in this process (Numba importable and not :func:`off`)."""
    return load(_numba) is not None


def _numba():
    import numba
    return numba


@contextmanager
def numpy_only(enabled: bool = True):
    """Within the block, use the NumPy twins (no Numba import) when ``enabled``."""
    global _NUMPY_ONLY
    before = _NUMPY_ONLY
    _NUMPY_ONLY = bool(enabled) or before
    try:
        yield
    finally:
        _NUMPY_ONLY = before


def set_numpy_only(enabled: bool) -> None:
    """Use the NumPy twins in this process from now on (a worker's setting)."""
    global _NUMPY_ONLY
    _NUMPY_ONLY = bool(enabled)


def _compile(fn, cache: bool, inline: str):
    import numba
    return numba.njit(cache=cache, nogil=True, inline=inline)(fn)


def njit(fn, inline: str = "never"):
    """``numba.njit(cache=True, nogil=True)`` of ``fn``, registered for :func:`rebuild`;
    when no cache folder is writable, a private temporary one. ``inline="always"``:
    compiled into each caller (per-value helpers)."""
    import numba
    _KERNELS.append((fn.__module__, fn.__name__, fn, inline))
    cache = not _UNCACHED
    try:
        return _compile(fn, cache, inline)
    except RuntimeError:  # numba: "no locator available" (read-only install, no writable home)
        numba.config.CACHE_DIR = os.path.join(tempfile.gettempdir(), f"lfw-numba-{os.getuid()}")
        return _compile(fn, cache, inline)


def rebuild() -> None:
    """Every kernel defined so far compiled afresh (not from, nor into, the disk cache),
    and every one defined later too: for a cache made before a change of the
    tables the kernels have compiled in (Numba's cache sees only each function's own file)."""
    global _UNCACHED
    _UNCACHED = True
    for module, name, fn, inline in _KERNELS:
        setattr(sys.modules[module], name, _compile(fn, False, inline))


def register_warmup(fn: Callable[[], None]) -> Callable[[], None]:
    """Register ``fn`` (no arguments: runs each of its module's kernels once on tiny
    inputs) with :func:`warm`; returns ``fn`` (usable as a decorator)."""
    _WARMUPS.append(fn)
    return fn


def warm() -> bool:
    """Load (or compile, on the first run after install) every registered kernel now:
    call before forking workers so each does not pay it. True if compiled."""
    if not available():
        return False
    for fn in list(_WARMUPS):
        fn()
    return True


def plane(x, shape, dtype=None) -> np.ndarray:
    """``x`` as a writable C-contiguous array of ``shape`` (broadcast and copied only
    when needed): one array type a kernel argument, so one compiled signature."""
    x = np.asarray(x, dtype)
    if x.shape == tuple(shape) and x.flags.writeable:
        return np.ascontiguousarray(x)
    return np.array(np.broadcast_to(x, shape), order="C")
