"""Large work arrays reused once nothing refers to them any more.

A fresh 1080p array costs a page fault every 4 kB the first time it is
written (3,000 faults for a 12 MB ``--pairs`` flare file). :func:`empty` hands out an array from this thread's pool when
one of the same size is free, i.e. when no array, view or buffer made from
it is alive (CPython's reference count says so), else a new one, which it
keeps for later. So a caller that holds on to a result (a library user
keeping two samples) never sees it overwritten.
"""
from __future__ import annotations

import sys
import threading

import numpy as np

#: Arrays smaller than this come from np.empty (the allocator reuses them well).
MIN_BYTES = 1 << 20
#: Arrays kept per thread (a --pairs sample needs four of 2-13 MB at once).
KEEP = 8

_LOCAL = threading.local()


def _free_counts() -> tuple[int, int]:
    """What ``sys.getrefcount`` reads for a block nothing else refers to, in the
    two ways :func:`empty` asks (as its loop variable, and by index): measured
    here, since what the interpreter counts (loop variables, arguments) differs
    between Python versions."""
    pool = [np.empty(1, np.uint8)]
    for block in pool:
        looped = sys.getrefcount(block)
        break
    del block
    return looped, sys.getrefcount(pool[0])


_FREE_REFS, _FREE_REFS_INDEXED = _free_counts()


def empty(shape, dtype) -> np.ndarray:
    """Like ``np.empty(shape, dtype)`` (contents undefined), reusing a free pooled array."""
    dtype = np.dtype(dtype)
    shape = (int(shape),) if np.ndim(shape) == 0 else tuple(int(s) for s in shape)
    nbytes = int(np.prod(shape, dtype=np.int64)) * dtype.itemsize
    if nbytes < MIN_BYTES:
        return np.empty(shape, dtype)
    pool = getattr(_LOCAL, "pool", None)
    if pool is None:
        pool = _LOCAL.pool = []
    for block in pool:
        if block.nbytes == nbytes and sys.getrefcount(block) == _FREE_REFS:
            return block.view(dtype).reshape(shape)
    block = np.empty(nbytes, np.uint8)
    pool.append(block)
    if len(pool) > KEEP:
        drop = len(pool) - 1  # all in use: this one is not kept
        for i in range(len(pool) - 1):
            if sys.getrefcount(pool[i]) == _FREE_REFS_INDEXED:
                drop = i
                break
        del pool[drop]
    return block.view(dtype).reshape(shape)


_SCRATCH = threading.local()


def scratch(name: str, shape: tuple, dtype) -> np.ndarray:
    """A reusable work array of this thread (contents undefined): large fresh
    arrays cost page faults, a render needs the same sizes again."""
    pool = getattr(_SCRATCH, "arrays", None)
    if pool is None:
        pool = _SCRATCH.arrays = {}
    a = pool.get(name)
    if a is None or a.shape != tuple(shape) or a.dtype != np.dtype(dtype):
        a = pool[name] = np.empty(shape, dtype)
    return a
