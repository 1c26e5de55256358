"""Reusable work arrays, owned by whoever renders many samples and passed down.

A fresh 1080p array costs a page fault every 4 kB the first time it is
written (3,000 faults for the 12 MB ``--pairs`` flare file); a dataset worker
renders the same sizes again and again. So the worker owns a
:class:`Workspace` and passes it down (render, passes, file writers); each
asks it for arrays by name. An array handed out is valid until the same
name is asked for again: the owner's next sample. Library calls without a
workspace get fresh arrays (:func:`empty` with ``None``), which nothing
else will write.
"""
from __future__ import annotations

import numpy as np


class Workspace:
    """Named work arrays of one owner (one thread: a worker renders one sample at a
    time). Contents are undefined when handed out."""

    def __init__(self) -> None:
        self._arrays: dict[str, np.ndarray] = {}

    def array(self, name: str, shape, dtype) -> np.ndarray:
        """The array called ``name``, of ``shape`` and ``dtype`` (made, or made
        again, when it has another size): the one handed out last time for this name."""
        shape, dtype = tuple(np.atleast_1d(shape).tolist()), np.dtype(dtype)
        a = self._arrays.get(name)
        if a is None or a.shape != shape or a.dtype != dtype:
            a = self._arrays[name] = np.empty(shape, dtype)
        return a

    def names(self) -> list[str]:
        """The names of the arrays held."""
        return sorted(self._arrays)


def empty(workspace: Workspace | None, name: str, shape, dtype) -> np.ndarray:
    """``workspace.array(name, shape, dtype)``, or a fresh ``np.empty`` without a workspace."""
    if workspace is None:
        return np.empty(shape, dtype)
    return workspace.array(name, shape, dtype)
