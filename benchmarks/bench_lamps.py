"""Time of ``find_lamps`` (the search behind ``--origin auto``) on made-up night photos.

A dark frame with a street lamp (clipped core + glow), a lit wall with a clipped hot
spot, 200 sunlit-leaf blobs and 100 glints, at 1280x720, 1920x1080 and 4000x3000;
prints the median of several runs and whether the lamp was found.

    python benchmarks/bench_lamps.py [--repeat 5]
"""
from __future__ import annotations

import argparse
import time

import cv2
import numpy as np

from lfw.color.encode import encode_srgb8
from lfw.lamps import find_lamps


def night_photo(width: int, height: int, seed: int = 0) -> tuple[np.ndarray, tuple[float, float]]:
    rng = np.random.default_rng(seed)
    s = width / 1920.0
    lin = np.full((height, width, 3), 0.004, np.float32)
    x0, x1, y0, y1 = int(1100 * s), int(1800 * s), int(150 * s), int(900 * s)
    yy, xx = np.mgrid[y0:y1, x0:x1]
    lin[y0:y1, x0:x1] = (0.8 * np.exp(-((xx - (x0 + x1) / 2) / (x1 - x0)) ** 2 * 2))[..., None]
    lin[int(200 * s):int(260 * s), int(1400 * s):int(1500 * s)] = 1.5  # clipped hot spot on the wall
    leaves = np.zeros((height, width), np.float32)
    for i in range(200):
        c = (int(rng.integers(0, width // 2)), int(rng.integers(height // 2, height)))
        cv2.ellipse(leaves, c, (int(14 * s) + 1, int(7 * s) + 1), float(rng.uniform(0, 180)), 0, 360,
                    2.0 if i < 20 else float(rng.uniform(0.2, 0.7)), -1)
    lin[leaves > 0] = leaves[leaves > 0][:, None] * np.array([0.8, 1.0, 0.6], np.float32)
    for _ in range(100):
        lin[rng.integers(0, height), rng.integers(0, width)] = 3.0
    lamp = (500.5 * s, 300.5 * s)
    r = 6 * s
    py0, py1 = int(lamp[1] - 200 * s), int(lamp[1] + 200 * s)
    px0, px1 = int(lamp[0] - 200 * s), int(lamp[0] + 200 * s)
    yy, xx = np.mgrid[py0:py1, px0:px1]
    d = np.hypot(xx + 0.5 - lamp[0], yy + 0.5 - lamp[1])
    lin[py0:py1, px0:px1] += (0.8 * (1 + (np.maximum(d - r, 0) / (1 + 0.8 * r)) ** 2) ** -1.2)[..., None] * \
        np.array([1.0, 0.5, 0.1], np.float32)
    lin[py0:py1, px0:px1][d <= r] = 4.0
    return encode_srgb8(lin), lamp


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()
    for w, h in ((1280, 720), (1920, 1080), (4000, 3000)):
        img, (lx, ly) = night_photo(w, h)
        find_lamps(img, 3)
        times = []
        for _ in range(args.repeat):
            t0 = time.perf_counter()
            lamps = find_lamps(img, 3)
            times.append(time.perf_counter() - t0)
        ok = bool(lamps) and np.hypot(lamps[0].x - lx, lamps[0].y - ly) < 2
        print(f"{w}x{h}: {np.median(times) * 1000:7.1f} ms  lamp found: {ok}  colour {lamps[0].color if lamps else None}")


if __name__ == "__main__":
    main()
