"""Where the light goes: random over the enlarged frame, or given."""
from __future__ import annotations

import numpy as np


def random_origin(rng: np.random.Generator, width: int, height: int, outside_percent: float) -> tuple[float, float]:
    """Uniform light position (continuous px) over the frame enlarged by ``outside_percent``.

    As in the paper: the frame grows by ``outside_percent`` of its size,
    centred, so the light may lie up to half that margin beyond each border.
    """
    mx = width * outside_percent / 200.0
    my = height * outside_percent / 200.0
    x, y = float(rng.uniform(-mx, width + mx)), float(rng.uniform(-my, height + my))
    # beyond MAX_ORIGIN_PX a light casts nothing into any frame; the renderer refuses such positions
    return min(max(x, -MAX_ORIGIN_PX), MAX_ORIGIN_PX), min(max(y, -MAX_ORIGIN_PX), MAX_ORIGIN_PX)


#: ``centre`` origins lie within this fraction of the frame size of its centre
CENTER_JITTER = 0.1


def center_origin(rng: np.random.Generator, width: int, height: int,
                  jitter: float = CENTER_JITTER) -> tuple[float, float]:
    """Light position (continuous px) uniform within ``jitter`` x the frame size of its centre.

    Flare7K++-style flare libraries keep the light near the centre (the loader
    crops around it); a light exactly at the optical centre would stack every
    ghost on it, so it moves a little.
    """
    return (float(width / 2.0 + rng.uniform(-jitter, jitter) * width),
            float(height / 2.0 + rng.uniform(-jitter, jitter) * height))


MAX_ORIGIN_PX = 1e6  # a light farther out than this casts nothing into any frame lfw can render


def parse_origin(text: str) -> tuple[float, float]:
    """``"X,Y"`` (pixels, column then row, each within +-1e6) -> (x, y); ValueError with a clear message."""
    parts = text.replace(" ", "").split(",")
    try:
        if len(parts) != 2:
            raise ValueError
        x, y = float(parts[0]), float(parts[1])
        if not (abs(x) <= MAX_ORIGIN_PX and abs(y) <= MAX_ORIGIN_PX):  # also refuses NaN and inf
            raise ValueError
    except ValueError:
        shown = text if len(text) <= 60 else text[:57] + "..."
        raise ValueError(f"origin must be X,Y in pixels (column,row), each within +-1e6, e.g. 640,200; "
                         f"got {shown!r}") from None
    return x, y
