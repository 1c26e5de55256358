"""One memory budget for every cached texture array (decoded, mip levels, ghost discs).

``functools.lru_cache`` bounds a cache by its number of entries: 64 decoded
8192 x 8192 textures would be 50 GB. :func:`texture_cache` bounds all the
texture caches together by their bytes instead: least recently used arrays
go first, and an array larger than the whole budget is returned without
being kept. The budget is :data:`DEFAULT_BUDGET_MB` MiB, or
``$LFW_TEXTURE_CACHE_MB``; :func:`set_budget` changes it.
"""
from __future__ import annotations

import functools
import os
import threading
from collections import OrderedDict

import numpy as np

DEFAULT_BUDGET_MB = 512

_lock = threading.RLock()
_entries: OrderedDict = OrderedDict()  # (function name, args) -> (value, bytes)
_state = {"bytes": 0, "budget": None}


def budget_bytes() -> int:
    """The cache budget in bytes."""
    if _state["budget"] is None:
        try:
            mb = float(os.environ.get("LFW_TEXTURE_CACHE_MB", DEFAULT_BUDGET_MB))
        except ValueError:
            mb = DEFAULT_BUDGET_MB
        _state["budget"] = max(0, int(mb * 2 ** 20))
    return _state["budget"]


def set_budget(mb: float | None) -> None:
    """Set the budget (MiB; None: back to the default) and evict down to it."""
    with _lock:
        _state["budget"] = None if mb is None else max(0, int(mb * 2 ** 20))
        _evict(budget_bytes())


def cached_bytes() -> int:
    """Bytes held by the texture caches now."""
    return _state["bytes"]


def clear() -> None:
    with _lock:
        _entries.clear()
        _state["bytes"] = 0


def nbytes(value) -> int:
    """Bytes of the arrays in ``value`` (an array, or a tuple holding some)."""
    if isinstance(value, np.ndarray):
        return int(value.nbytes)
    if isinstance(value, tuple):
        return sum(nbytes(v) for v in value)
    return 0


def _evict(limit: int) -> None:
    while _entries and _state["bytes"] > limit:
        _, (_, size) = _entries.popitem(last=False)
        _state["bytes"] -= size


def texture_cache(fn):
    """Cache ``fn``'s results (arrays, never to be modified) within the shared byte budget."""
    name = f"{fn.__module__}.{fn.__qualname__}"

    @functools.wraps(fn)
    def cached(*args):
        key = (name, args)
        with _lock:
            hit = _entries.get(key)
            if hit is not None:
                _entries.move_to_end(key)
                return hit[0]
        value = fn(*args)
        size = nbytes(value)
        with _lock:
            if key not in _entries and size <= budget_bytes():
                _entries[key] = (value, size)
                _state["bytes"] += size
                _evict(budget_bytes())
        return value

    cached.cache_clear = clear  # type: ignore[attr-defined]
    return cached
