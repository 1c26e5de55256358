"""The canvas's resolution levels and its windows (NumPy only: what an element's code
may name without loading the canvas)."""
from __future__ import annotations

import numpy as np

#: Canvas levels: every f-th pixel (1: full resolution).
LEVELS = (1, 2, 4, 8)


class Region:
    """A window of one buffer level: ``pixels`` (a view to add into), the
    full-resolution pixel coordinates of its sample centres (``xs`` columns,
    ``ys`` rows, 1-D), its level ``factor`` and the canvas's ``backend``."""

    def __init__(self, pixels: np.ndarray, xs: np.ndarray, ys: np.ndarray, factor: int, backend=None):
        self.pixels, self.xs, self.ys, self.factor, self.backend = pixels, xs, ys, factor, backend

    @property
    def empty(self) -> bool:
        return self.pixels.size == 0
