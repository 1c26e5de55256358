"""Benchmark: median render time per element type, and the heaviest preset composited.

One core (cv2.setNumThreads(1); set OMP/BLAS threads to 1 before running for
stable figures), 1920x1080, light at (2, 1) units. Prints one line per
element type and one line per preset (render + linear composite onto a
photo-like image); the target for the heaviest preset is <= 60 ms median.

    python benchmarks/bench_elements.py [--repeat 7]
"""
from __future__ import annotations

import argparse
import os
import statistics
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import cv2  # noqa: E402
import numpy as np  # noqa: E402

from lfw.color.composite import composite  # noqa: E402
from lfw.presets import preset_names  # noqa: E402
from lfw.render import render_flare  # noqa: E402
from lfw.render.elements import ELEMENT_RENDERERS  # noqa: E402
from lfw.render.frame import Frame  # noqa: E402
from lfw.spec import load_spec, parse_spec, sample_spec  # noqa: E402

W, H = 1920, 1080
TARGET_MS = 60.0

# settings that make each element a typical, visible size (defaults elsewhere)
TYPICAL = {
    "GHOSTS": {"scale_x": 0.3, "scale_y": 0.3},
    "IRIS": {"scale_x": 0.4, "scale_y": 0.4, "iris_outline_opacity": 0.5, "iris_outline_thikness": 0.3,
             "iris_rings_opacity": 0.3},
    "CAUSTIC": {"scale_x": 0.5, "scale_y": 0.5, "use_spectrum": 1.0},
    "IMAGE": {"scale_x": 1.0, "scale_y": 1.0, "feather": 5.0},
}


def photo_like(w: int, h: int) -> np.ndarray:
    """A smooth sky-to-ground gradient with texture, uint8 RGB."""
    rng = np.random.default_rng(0)
    y = np.linspace(0, 1, h, dtype=np.float32)[:, None, None]
    sky = np.array([90, 140, 210], np.float32) * (1 - y) + np.array([60, 70, 50], np.float32) * y
    noise = cv2.resize(rng.uniform(-25, 25, (h // 16, w // 16, 3)).astype(np.float32), (w, h))
    return np.clip(sky + noise + rng.normal(0, 4, (h, w, 3)), 0, 255).astype(np.uint8)


def timings_ms(fn, repeat: int) -> tuple[float, float]:
    """(median, min) wall time of ``fn`` in ms, after one warm-up call (textures, caches)."""
    fn()
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append((time.perf_counter() - t0) * 1000)
    return statistics.median(times), min(times)


def median_ms(fn, repeat: int) -> float:
    return timings_ms(fn, repeat)[0]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--repeat", type=int, default=7)
    args = parser.parse_args()
    cv2.setNumThreads(1)
    light = Frame(W, H).to_px(2.0, 1.0)
    print(f"{W}x{H}, one core, median of {args.repeat}")
    for etype in ELEMENT_RENDERERS:
        spec = sample_spec(parse_spec({"elements": [{"type": etype, **TYPICAL.get(etype, {})}]}), 0)
        print(f"  element {etype:<10} {median_ms(lambda spec=spec: render_flare(spec, W, H, light), args.repeat):7.1f} ms")
    photo = photo_like(W, H)
    results = []
    for name in preset_names():
        spec = sample_spec(load_spec(name), 0)
        render_ms = median_ms(lambda spec=spec: render_flare(spec, W, H, light), args.repeat)
        ms, best = timings_ms(lambda spec=spec: composite(photo, render_flare(spec, W, H, light), "linear"),
                              args.repeat)
        results.append((ms, name))
        print(f"  preset  {name:<20} render {render_ms:6.1f} ms   render + composite {ms:6.1f} ms (min {best:.1f})")
    ms, name = max(results)
    verdict = "OK" if ms <= TARGET_MS else "OVER TARGET"
    print(f"heaviest preset: {name} {ms:.1f} ms (target <= {TARGET_MS:.0f} ms) {verdict}")
    bare = median_ms(lambda: composite(photo, np.zeros((H, W, 3), np.float32), "linear"), args.repeat)
    print(f"  (composite alone {bare:.1f} ms)")


if __name__ == "__main__":
    main()
