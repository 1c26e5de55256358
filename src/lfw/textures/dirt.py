"""Procedural lens-dirt textures (dust specks, smudges, bokeh orbs, fibres, scratches).

Deterministic per variant. Out-of-focus dust on a front element shows as soft
discs (bokeh orbs) of many sizes, most of them faint, a few with a brighter
rim; grease leaves broad streaky smudges; fibres and scratches are thin
lines. Every shape is drawn in its own small patch, so a texture costs what
its shapes cover, not the texture's size times their number.
"""
from __future__ import annotations

import math
import re

import cv2
import numpy as np

from lfw.streams import DIRT_KEY_BASE, stream

_DIRT = re.compile(r"^lens_dirt_(\d+)\.(png|jpg)$", re.IGNORECASE)
DIRT_VARIANTS = 4

# variant -> (orbs, max orb radius px, specks, smudges, fibres, scratches)
_RECIPES = {
    1: (70, 46, 500, 3, 4, 0),     # bokeh orbs and dust
    2: (30, 30, 1600, 10, 6, 0),   # dense dust with smudges
    3: (170, 22, 250, 0, 2, 0),    # many small orbs
    4: (14, 36, 350, 8, 3, 14),    # smudges and scratches
}


def is_dirt_name(name: str) -> bool:
    m = _DIRT.match(name)
    return bool(m) and 1 <= int(m.group(1)) <= DIRT_VARIANTS


def dirt_texture(name: str, width: int = 1024, height: int = 576) -> np.ndarray:
    """Full-frame grey dirt texture 0..1 (float32, ``height`` x ``width``).

    1: bokeh orbs and dust, 2: dense dust with smudges, 3: many small orbs,
    4: smudges and scratches.
    """
    n = int(_DIRT.match(name).group(1))
    rng = stream("dirt.texture", DIRT_KEY_BASE + n)
    orbs, max_r, specks, smudges, fibres, scratches = _RECIPES[n]
    k = width / 1024.0
    img = np.zeros((height, width), np.float32)
    if smudges:
        img += _smudges(rng, width, height, smudges)
    for _ in range(orbs):
        # power law: many small orbs, few large ones
        r = (6 + (max_r - 6) * rng.uniform() ** 2.2) * k
        _orb(img, rng, rng.uniform(0, width), rng.uniform(0, height), r)
    xs = rng.integers(0, width, specks)
    ys = rng.integers(0, height, specks)
    img[ys, xs] += (rng.uniform(0.1, 1.0, specks) ** 2).astype(np.float32)
    line = np.zeros_like(img)
    for _ in range(fibres):
        _fibre(line, rng, width, height)
    for _ in range(scratches):
        p0 = np.array([rng.uniform(0, width), rng.uniform(0, height)])
        p1 = p0 + rng.uniform(-1, 1, 2) * np.array([300, 200]) * k
        cv2.line(line, tuple(int(v) for v in p0), tuple(int(v) for v in p1), float(rng.uniform(0.08, 0.3)), 1,
                 cv2.LINE_AA)
    img += cv2.GaussianBlur(line, (0, 0), 0.6)
    img = cv2.GaussianBlur(img, (0, 0), 0.7)
    return np.clip(img, 0.0, 1.0)


def _orb(img: np.ndarray, rng, cx: float, cy: float, r: float) -> None:
    """Add one soft disc (bokeh of a dust grain), sometimes with a bright rim, in a local patch."""
    blur = r * rng.uniform(0.03, 0.18) + 0.6
    pad = int(math.ceil(r + 3 * blur + 2))
    x0, y0 = int(cx) - pad, int(cy) - pad
    size = 2 * pad + 1
    yy, xx = np.mgrid[0:size, 0:size].astype(np.float32)
    d = np.sqrt((xx + x0 - cx) ** 2 + (yy + y0 - cy) ** 2) - np.float32(r)
    fill = np.clip(0.5 - d, 0.0, 1.0)
    level = float(rng.uniform(0.05, 0.35) if rng.uniform() < 0.85 else rng.uniform(0.4, 0.7))
    orb = fill * np.float32(level)
    if rng.uniform() < 0.4:  # bright rim and a faint darker centre, as real dust bokeh
        rim = np.clip(1.0 - np.abs(d + 1.2) / 1.5, 0.0, 1.0)
        orb = orb * (0.75 + 0.25 * np.clip(1 + d / r, 0, 1) ** 3) + rim * np.float32(level * rng.uniform(0.4, 1.0))
    orb = cv2.GaussianBlur(orb, (0, 0), blur)
    _add_patch(img, orb, x0, y0)


def _fibre(img: np.ndarray, rng, width: int, height: int) -> None:
    """A thin curved hair/fibre: a short random walk of line segments."""
    p = np.array([rng.uniform(0, width), rng.uniform(0, height)])
    angle = rng.uniform(0, 2 * math.pi)
    value = float(rng.uniform(0.2, 0.5))
    for _ in range(int(rng.integers(8, 20))):
        angle += rng.normal(0, 0.35)
        q = p + 6 * np.array([math.cos(angle), math.sin(angle)]) * width / 1024
        cv2.line(img, (int(p[0]), int(p[1])), (int(q[0]), int(q[1])), value, 1, cv2.LINE_AA)
        p = q


def _smudges(rng, width: int, height: int, count: int) -> np.ndarray:
    """Broad, streaky grease smudges: blurred ellipses modulated by stretched noise."""
    small = (max(4, width // 8), max(4, height // 8))
    out = np.zeros((small[1], small[0]), np.float32)
    for _ in range(count):
        e = np.zeros((small[1], small[0]), np.float32)
        c = (int(rng.uniform(0, small[0])), int(rng.uniform(0, small[1])))
        axes = (int(rng.uniform(6, 26)), int(rng.uniform(3, 11)))
        cv2.ellipse(e, c, axes, float(rng.uniform(0, 180)), 0, 360, float(rng.uniform(0.06, 0.2)), -1)
        out += cv2.GaussianBlur(e, (0, 0), 3)
    out = cv2.resize(out, (width, height), interpolation=cv2.INTER_LINEAR)
    noise = rng.uniform(0.2, 1.0, (height // 14 + 1, width // 40 + 1)).astype(np.float32)
    noise = cv2.resize(noise, (width, height), interpolation=cv2.INTER_CUBIC)
    return out * np.clip(noise, 0.0, 1.0)


def _add_patch(img: np.ndarray, patch: np.ndarray, x0: int, y0: int) -> None:
    h, w = img.shape
    ph, pw = patch.shape
    ax0, ay0 = max(0, x0), max(0, y0)
    ax1, ay1 = min(w, x0 + pw), min(h, y0 + ph)
    if ax1 <= ax0 or ay1 <= ay0:
        return
    img[ay0:ay1, ax0:ax1] += patch[ay0 - y0:ay1 - y0, ax0 - x0:ax1 - x0]
