"""Render + composite lf_spark.json at 1920x1080 onto a photo-like image, one core.

Prints the median CPU milliseconds per image for lfw and, as a reference, for
albumentations' RandomSunFlare (method "overlay") on the same image.

    python benchmarks/bench_core.py [--repeats 30]
"""
from __future__ import annotations

import argparse
import statistics
import time

import cv2
import numpy as np

from lfw.color.composite import composite
from lfw.render import render_flare
from lfw.spec import load_spec, sample_spec


def photo_like(width=1920, height=1080, seed=0) -> np.ndarray:
    """A smooth synthetic 'photo': sky gradient, ground, blurred noise texture."""
    rng = np.random.default_rng(seed)
    y = np.linspace(0, 1, height, dtype=np.float32)[:, None, None]
    sky = np.array([90, 140, 210], np.float32) * (1 - y) + np.array([200, 190, 170], np.float32) * y
    img = np.broadcast_to(sky, (height, width, 3)).copy()
    img[int(height * 0.65):] = np.array([70, 90, 60], np.float32)
    noise = cv2.GaussianBlur(rng.normal(0, 25, (height, width, 3)).astype(np.float32), (0, 0), 3)
    return np.clip(img + noise, 0, 255).astype(np.uint8)


def median_ms(fn, repeats: int) -> float:
    """Median CPU milliseconds of this process (one thread: robust on a shared machine)."""
    fn()
    times = []
    for _ in range(repeats):
        t0 = time.process_time()
        fn()
        times.append((time.process_time() - t0) * 1000)
    return statistics.median(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--repeats", type=int, default=30)
    parser.add_argument("--spec", default="lf_spark")
    args = parser.parse_args()
    cv2.setNumThreads(1)
    photo = photo_like()
    spec = sample_spec(load_spec(args.spec), 0)
    origin = (1344.0, 324.0)

    def lfw_once():
        return composite(photo, render_flare(spec, 1920, 1080, origin), "linear")

    render_ms = median_ms(lambda: render_flare(spec, 1920, 1080, origin), args.repeats)
    total_ms = median_ms(lfw_once, args.repeats)
    print(f"lfw {args.spec} render only      1920x1080: {render_ms:6.1f} ms median (float layer)")
    print(f"lfw {args.spec} render+composite 1920x1080: {total_ms:6.1f} ms median (target <= 40)")
    try:
        from lfw import jit
        from lfw.render import render_canvas
    except ImportError:  # a tree from before the fused pass
        pass
    else:
        jit.warm()
        fused_ms = median_ms(lambda: render_canvas([(spec, origin)], 1920, 1080).composite_onto(photo),
                             args.repeats)
        print(f"lfw {args.spec} render+composite 1920x1080: {fused_ms:6.1f} ms median (fused pass, "
              f"compiled kernels: {jit.available()}; what `lfw gen` runs)")
    try:
        import albumentations as A
    except ImportError:
        print("albumentations not installed: reference skipped")
        return
    sun = A.RandomSunFlare(flare_roi=(0, 0, 1, 0.5), method="overlay", p=1.0)
    ref_ms = median_ms(lambda: sun(image=photo), args.repeats)
    print(f"albumentations RandomSunFlare(overlay) 1920x1080: {ref_ms:6.1f} ms median")
    print(f"lfw / albumentations: {total_ms / ref_ms:.2f}x")


if __name__ == "__main__":
    main()
