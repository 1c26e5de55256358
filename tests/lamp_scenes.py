"""Made-up scenes for --origin auto: daylight glints (teeth, a zipper, a cup handle),
sunlit foliage, a lamp inside heavy glare beside a lit pole, a white LED before leaves.

Each returns (8-bit sRGB RGB image, lamp (x, y) px or None). Everything is drawn in
linear light, blurred a little as a lens would, then encoded.
"""
from __future__ import annotations

import cv2
import numpy as np

from lfw.colorspace import encode_srgb8

W, H = 320, 240
SKIN = (0.50, 0.30, 0.22)
WHITE = (1.0, 1.0, 1.0)


def _encode(lin, blur=0.7, seed=0, grain=0.01):
    rng = np.random.default_rng(seed)
    lin = cv2.GaussianBlur(lin.astype(np.float32), (0, 0), blur) if blur else lin
    lin = lin * (1 + grain * rng.standard_normal(lin.shape).astype(np.float32))
    return encode_srgb8(np.clip(lin, 0, None))


def _dot(lin, x, y, r, value):
    """A clipped specular highlight: a disc of radius ``r`` px (at least one pixel)."""
    yy, xx = np.mgrid[0:lin.shape[0], 0:lin.shape[1]]
    m = np.hypot(xx + 0.5 - x, yy + 0.5 - y) <= max(r, 0.5)
    lin[m] = value
    return m


def lamp_glow(lin, x, y, r, color=WHITE, gain=0.8, core=4.0):
    """A lamp: a clipped core of radius ``r`` px and a glow that falls as a power of the distance."""
    yy, xx = np.mgrid[0:lin.shape[0], 0:lin.shape[1]]
    d = np.hypot(xx + 0.5 - x, yy + 0.5 - y)
    lin += (gain * (1 + (np.maximum(d - r, 0) / (1.0 + 0.8 * r)) ** 2) ** -1.2)[..., None] * np.asarray(color, np.float32)
    lin[d <= r] = core
    return d


def portrait(seed=0):
    """Daylight portrait: a face on a light wall, a smile with glints on the teeth and a sheen on the nose."""
    rng = np.random.default_rng(seed)
    lin = np.broadcast_to(np.array([0.42, 0.40, 0.36], np.float32), (H, W, 3)).copy()
    face = np.zeros((H, W), np.uint8)
    cv2.ellipse(face, (160, 120), (70, 95), 0, 0, 360, 1, -1)
    lin[face > 0] = SKIN
    cv2.ellipse(lin, (160, 160), (30, 12), 0, 0, 360, (0.10, 0.02, 0.02), -1)        # mouth
    cv2.rectangle(lin, (135, 152), (185, 162), (0.70, 0.68, 0.60), -1)                 # teeth
    for k in range(6):                                                                 # glints on the teeth
        _dot(lin, 138 + 8.5 * k + rng.uniform(0, 3), 155 + rng.uniform(0, 3), rng.uniform(0.5, 2.5), 2.0)
    _dot(lin, 160, 125, 2.2, 1.4)                                                      # nose sheen
    _dot(lin, 128, 95, 1.5, 1.3)                                                       # eye catch-lights
    _dot(lin, 192, 95, 1.5, 1.3)
    return _encode(lin, seed=seed), None


def zipper(seed=0):
    """A dark jacket in daylight with a metal zipper: a row of tiny clipped glints."""
    rng = np.random.default_rng(seed)
    lin = np.full((H, W, 3), 0.03, np.float32) * (1 + 0.3 * rng.random((H, W, 1), dtype=np.float32))
    lin[:40] = (0.55, 0.62, 0.75)                                                      # sky over the shoulder
    for y in range(50, H - 4, 5):
        cv2.rectangle(lin, (157, y), (163, y + 2), (0.22, 0.22, 0.24), -1)             # zipper teeth
        _dot(lin, 159.5 + rng.uniform(-1.5, 1.5), y + 1.0, rng.uniform(0.5, 1.6), 3.0)
    cv2.rectangle(lin, (153, 120), (167, 138), (0.35, 0.35, 0.37), -1)                 # the slider
    cv2.line(lin, (155, 122), (165, 122), (2.5, 2.5, 2.5), 1)                          # its glinting edge
    return _encode(lin, seed=seed), None


def cup(seed=0):
    """A white cup on a wooden table by a window: glints on the handle and the rim."""
    lin = np.broadcast_to(np.array([0.25, 0.15, 0.08], np.float32), (H, W, 3)).copy()
    lin[:90] = (0.60, 0.62, 0.65)                                                      # window wall
    cv2.rectangle(lin, (120, 80), (200, 190), (0.72, 0.72, 0.70), -1)                  # the cup
    cv2.ellipse(lin, (210, 135), (22, 30), 0, -90, 90, (0.68, 0.68, 0.66), 7)          # handle
    cv2.ellipse(lin, (210, 135), (24, 32), 0, -60, 40, (2.0, 2.0, 2.0), 1)             # glint along the handle
    _dot(lin, 140, 82, 2.4, 2.0)                                                       # glint on the rim
    _dot(lin, 226, 118, 1.2, 2.0)
    return _encode(lin, seed=seed), None


def foliage(seed=0):
    """Sunlit leaves: green blades, some with clipped specular highlights, over darker shade."""
    rng = np.random.default_rng(seed)
    lin = np.full((H, W, 3), 0.02, np.float32) * np.array([0.6, 1.0, 0.5], np.float32)
    for _ in range(260):
        c = (int(rng.integers(0, W)), int(rng.integers(0, H)))
        axes = (int(rng.integers(5, 14)), int(rng.integers(2, 6)))
        v = float(rng.uniform(0.08, 0.5))
        cv2.ellipse(lin, c, axes, float(rng.uniform(0, 180)), 0, 360, (0.45 * v, v, 0.25 * v), -1)
        if rng.random() < 0.3:
            _dot(lin, c[0] + rng.uniform(-2, 2), c[1] + rng.uniform(-1, 1), rng.uniform(0.5, 2.5),
                 float(rng.uniform(1.2, 3.0)))
    return _encode(lin, seed=seed), None


def heavy_glare_with_pole(seed=0, gain=40.0, veil=0.8, pole_x=170):
    """A lamp inside heavy glare (a clipped disc some 60 px across in a bright veil) on top of
    its pole, which runs down beside it, clipped where the lamp lights it and touching the glare."""
    rng = np.random.default_rng(seed)
    lin = np.full((H, W, 3), 0.004, np.float32) * (1 + 0.3 * rng.random((H, W, 1), dtype=np.float32))
    lamp = (150.5, 70.5)
    rows = np.arange(78, H)
    lit = 1.6 * np.exp(-(rows - 78) / 70.0)                                            # lit by the lamp above
    lin[78:, pole_x - 3:pole_x + 4] = lit[:, None, None] * np.array([1.0, 1.0, 0.95], np.float32)
    d = lamp_glow(lin, *lamp, r=4.0, gain=gain, core=8.0)
    lin += (veil * (1 + d / 40.0) ** -2)[..., None]                                    # a wide veil
    return _encode(lin, seed=seed), lamp


def led_before_leaves(seed=0):
    """A cold-white LED lamp in front of a tree it lights: green leaves all around its glow."""
    rng = np.random.default_rng(seed)
    lin = np.full((H, W, 3), 0.003, np.float32)
    lamp = (160.5, 110.5)
    yy, xx = np.mgrid[0:H, 0:W]
    d = np.hypot(xx + 0.5 - lamp[0], yy + 0.5 - lamp[1])
    light = 0.6 / (1 + (d / 25.0) ** 2)                                                # the lamp lights the leaves
    leaves = np.zeros((H, W), np.float32)
    for _ in range(500):
        c = (int(rng.integers(0, W)), int(rng.integers(0, H)))
        cv2.ellipse(leaves, c, (int(rng.integers(4, 10)), int(rng.integers(2, 5))), float(rng.uniform(0, 180)),
                    0, 360, float(rng.uniform(0.3, 1.0)), -1)
    lin += (leaves * light)[..., None] * np.array([0.25, 1.0, 0.2], np.float32)
    lamp_glow(lin, *lamp, r=3.5, color=WHITE, gain=0.5)
    return _encode(lin, seed=seed), lamp


GLINT_SCENES = {"teeth": portrait, "zipper": zipper, "cup handle": cup, "foliage": foliage}
