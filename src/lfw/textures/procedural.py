"""Procedural textures (pure functions, deterministic). Values 0..1, float32.

Shapes are signed distances evaluated on a pixel grid and anti-aliased once.
"""
from __future__ import annotations

import re

import numpy as np

POLYGON_SIDES = {
    "circle": 0, "triangle": 3, "square": 4, "pentagon": 5, "hexagon": 6,
    "heptagon": 7, "octagon": 8, "nonagon": 9, "decagon": 10,
}

# Edge softness per smt level: width of the edge ramp as a fraction of the radius.
SOFTNESS = {0: 0.0, 1: 0.18, 2: 0.5, 3: 0.8}


_POLY = re.compile(r"^poly_([a-z]+)_smt(\d)\.png$", re.IGNORECASE)


def poly_parts(name: str):
    """(sides, smoothness) of a built-in polygon texture name (``Poly_hexagon_smt1.png``), or None."""
    m = _POLY.match(name)
    if m and m.group(1).lower() in POLYGON_SIDES and int(m.group(2)) in SOFTNESS:
        return POLYGON_SIDES[m.group(1).lower()], int(m.group(2))
    return None


def unit_grid(size: int) -> tuple[np.ndarray, np.ndarray]:
    """Pixel-centre coordinates in -1..1 (x right, y up), shape (size, size)."""
    c = (np.arange(size, dtype=np.float32) + 0.5) / size * 2.0 - 1.0
    return c[None, :].repeat(size, 0), -c[:, None].repeat(size, 1)


def polygon_distance(x: np.ndarray, y: np.ndarray, sides: int, rotation: float = 0.0) -> np.ndarray:
    """Signed distance-like field of a regular polygon of circumradius 1.

    ``sides == 0`` gives a circle. Negative inside, in units of the apothem.
    A vertex points up (+y) at ``rotation`` 0 (radians).
    """
    if sides == 0:
        return np.sqrt(x * x + y * y) - 1.0
    apothem = np.cos(np.pi / sides)
    d = np.full(x.shape, -np.inf, dtype=np.float32)
    for k in range(sides):
        a = np.pi / 2 + rotation + (k + 0.5) * 2 * np.pi / sides
        d = np.maximum(d, x * np.cos(a) + y * np.sin(a))
    return (d - apothem) / apothem


def polygon_disc(sides: int, smoothness: int, size: int = 256) -> np.ndarray:
    """A filled disc or regular polygon with a soft edge and a faint bright rim."""
    x, y = unit_grid(size)
    margin = 0.96
    d = polygon_distance(x / margin, y / margin, sides)
    soft = SOFTNESS.get(smoothness, 0.5)
    pixel = 2.0 / size / margin
    if soft == 0:
        cover = np.clip(0.5 - d / pixel, 0.0, 1.0)
    else:
        t = np.clip(-d / soft, 0.0, 1.0)
        cover = t * t * (3 - 2 * t)
    depth = np.clip(1.0 + d, 0.0, 1.0)  # 0 at centre, 1 at the edge
    rim = 0.7 + 0.3 * depth ** 6 if soft < 0.4 else 0.85 + 0.15 * depth ** 2
    return (cover * rim).astype(np.float32)


def glow_disc(size: int = 256) -> np.ndarray:
    """Soft round glow: bright centre fading smoothly to zero at the edge."""
    x, y = unit_grid(size)
    r = np.sqrt(x * x + y * y)
    edge = np.clip(1.0 - r, 0.0, 1.0)
    return ((np.exp(-(r / 0.32) ** 2) * 0.8 + 0.2 * edge ** 3) * (edge > 0)).astype(np.float32)


def ghost_extent(smoothness: int, softness: float) -> float:
    """Half-size of a :func:`ghost_disc` texture, in shape radii (the soft edge reaches past 1)."""
    base = SOFTNESS.get(smoothness, 0.5)
    return 1.0 + max(0.0, softness - base) / 2 if softness > 0 else 1.0


def ghost_disc(sides: int, smoothness: int, softness: float, rim: float, size: int = 256) -> np.ndarray:
    """A disc or regular polygon like :func:`polygon_disc`, with an optical edge.

    ``softness``: width of the edge (a smoothstep), fraction of the radius,
    centred on the texture's own half-level outline so the ghost keeps its
    size and (nearly) its energy; 0 keeps the texture's own edge. ``rim``:
    extra brightness of a band just inside the edge (0 none, 1 doubles it).
    The texture spans :func:`ghost_extent` radii from its centre.
    """
    base = SOFTNESS.get(smoothness, 0.5)
    extent = ghost_extent(smoothness, softness)
    x, y = unit_grid(size)
    margin = 0.96
    d = polygon_distance(x * extent / margin, y * extent / margin, sides)
    pixel = 2.0 * extent / size / margin
    width = max(base, softness)
    if width < pixel:
        cover = np.clip(0.5 - d / pixel, 0.0, 1.0)
    else:
        t = np.clip(0.5 - (d + base / 2) / width, 0.0, 1.0)
        cover = t * t * (3 - 2 * t)
    depth = np.clip(1.0 + d, 0.0, 1.0)  # 0 at centre, 1 at the edge
    body = 0.7 + 0.3 * depth ** 6 if base < 0.4 else 0.85 + 0.15 * depth ** 2
    return (cover * body * (1.0 + rim * _rim_band(d + base / 2, max(width, pixel)))).astype(np.float32)


def _rim_band(d: np.ndarray, width: float) -> np.ndarray:
    """0..1 band peaking just inside the outline (d = 0), as wide as the edge plus 10 % of the radius."""
    w = 0.1 + 0.5 * width
    return np.exp(-(((d + w) / w) ** 2))
