"""Time of the sensor model (lfw.sensor) on a 1920x1080 sample: the noise fields and
the exposure of gt/ and input/, against the plain 8-bit composite.

    python benchmarks/bench_sensor.py [--repeat 5]
"""
from __future__ import annotations

import argparse
import time

import numpy as np

from lfw.color.composite import composite
from lfw.sensor import Sensor, expose_images, noise_fields


def _median_ms(fn, repeat: int) -> float:
    fn()
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return float(np.median(times)) * 1000


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()
    h, w = 1080, 1920
    rng = np.random.default_rng(0)
    bg = rng.integers(0, 200, (h, w, 3), dtype=np.uint8)
    yy, xx = np.mgrid[0:h, 0:w]
    flare = np.repeat((0.3 / (1 + (np.hypot(xx - 900, yy - 500) / 30.0) ** 2))[..., None], 3, 2).astype(np.float32)
    sensor = Sensor()
    print(f"{w}x{h}:")
    print(f"  plain composite (8-bit, no noise)   {_median_ms(lambda: composite(bg, flare), args.repeat):7.1f} ms")
    print(f"  noise fields (two, float32)         {_median_ms(lambda: noise_fields(1, h, w), args.repeat):7.1f} ms")
    print(f"  expose_images (fields, gt, input)   {_median_ms(lambda: expose_images(sensor, 1, bg, flare), args.repeat):7.1f} ms")
    off = Sensor(scene_noise=False)
    print(f"  expose_images, scene noise off      {_median_ms(lambda: expose_images(off, 1, bg, flare), args.repeat):7.1f} ms")


if __name__ == "__main__":
    main()
