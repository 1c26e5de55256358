"""Where the light is: the lamps of an image, and the light-core mask of a flare.

Positions are continuous pixels (column, row), pixel (r, c) having its
centre at (c + 0.5, r + 0.5), as everywhere in lfw.
"""
from __future__ import annotations

import numpy as np

from lfw.color.srgb import luminance
from lfw.lamps import find_lamps


def find_lights(image_u8: np.ndarray, max_lights: int = 1) -> list[tuple[float, float]]:
    """Centres (continuous px) of the image's own lamps, best first; at most ``max_lights``.

    ``image_u8``: 8-bit sRGB RGB (H, W, 3). Compact, clipped, haloed sources
    rank above large lit areas, and glints are not lights: see :mod:`lfw.lamps`
    (whose :func:`~lfw.lamps.find_lamps` also gives each lamp's radius and colour).
    """
    return [(lamp.x, lamp.y) for lamp in find_lamps(image_u8, max_lights)]


def light_mask(flare_linear: np.ndarray, threshold: float = 1.0) -> np.ndarray:
    """Light-core mask of a linear flare layer: uint8 (H, W), 255 where it saturates.

    A pixel is in the mask when the flare alone has linear luminance >=
    ``threshold`` (1.0: the flare by itself clips the pixel to white).
    """
    return np.where(luminance(flare_linear) >= threshold, 255, 0).astype(np.uint8)


def core_radii(source_linear: np.ndarray, origins) -> list[float]:
    """Radius (px) of each light's saturated core in a light-source layer.

    ``source_linear``: the linear light-source layer (H, W, 3); ``origins``:
    the lights' centres (continuous px). A light's radius is that of the disc
    with the area of the saturated region (linear luminance >= 1) under its
    centre; 0 for a light off the frame or with no saturated core.
    """
    import cv2
    core = (luminance(source_linear) >= 1.0).astype(np.uint8)
    _, labels, stats, _ = cv2.connectedComponentsWithStats(core, connectivity=8)
    h, w = core.shape
    radii = []
    for x, y in origins:
        c, r = int(np.floor(x)), int(np.floor(y))
        label = labels[r, c] if 0 <= r < h and 0 <= c < w else 0
        radii.append(float(np.sqrt(stats[label, cv2.CC_STAT_AREA] / np.pi)) if label else 0.0)
    return radii
