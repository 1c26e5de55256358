"""Benchmark: the slowest valid element of each type (the README's render-cost bound).

For every element type (from the registry, so new types are included), draws
random combinations of its properties' extreme values (lower bound, upper
bound, default, middle; scales from 0.2 to 50 units, global scale 1-10, the
light at the centre, a corner and off-centre) and renders each once, cold,
at 1920x1080 on one core. Prints the slowest case per type: CPU seconds (the
figure that does not depend on other load on the machine) and wall seconds.
The README promises at most 1 s per element.

    python benchmarks/bench_worst_elements.py [--trials 60] [TYPE ...]
"""
from __future__ import annotations

import argparse
import json
import os
import random
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import cv2  # noqa: E402
import numpy as np  # noqa: E402

from lfw.render import render_flare  # noqa: E402
from lfw.spec import ELEMENT_TYPES, element_props, parse_spec, sample_spec  # noqa: E402

W, H = 1920, 1080
FIXED = {"position", "location_x", "location_y", "ghosts_distance", "ghosts_random_distance", "ghosts_random_x",
         "ghosts_random_y", "rotation", "random_rot", "hide", "intensity", "proximity_intensity"}
SIZES = [0.2, 0.5, 1.0, 2.0, 3.0, 5.0, 8.0, 12.0, 50.0]
LIGHTS = [(W / 2 + 10, H / 2 + 7), (300, 200), (W - 5, H - 5)]


def extreme_element(etype: str, rng: random.Random) -> dict:
    el = {"type": etype}
    for name, p in element_props(etype).items():
        if p.kind not in ("float", "int", "enum") or name in FIXED or name.endswith("_seed") or abs(p.hi) > 1e5:
            continue
        mid = (p.lo + p.hi) / 2 if p.kind == "float" else p.hi
        el[name] = rng.choice([p.lo, p.hi, p.hi, p.default, mid])
    el["scale_x"], el["scale_y"] = rng.choice(SIZES), rng.choice(SIZES)
    if etype == "GHOSTS":
        el["ghosts_distance"], el["position"] = rng.choice([0.0, 0.05, 0.2]), rng.choice([0.0, 1.0])
    return el


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--trials", type=int, default=60)
    ap.add_argument("types", nargs="*", default=list(ELEMENT_TYPES))
    args = ap.parse_args()
    cv2.setNumThreads(1)
    rng = random.Random(2)
    for etype in args.types:
        worst = (0.0, 0.0, None)
        for trial in range(args.trials):
            el = extreme_element(etype, rng)
            spec = sample_spec(parse_spec({"scale": rng.choice([1.0, 2.0, 10.0]), "detect_borders": 0,
                                           "elements": [el]}), trial)
            light = rng.choice(LIGHTS)
            cpu, wall = time.process_time(), time.perf_counter()
            image = render_flare(spec, W, H, light)
            cpu, wall = time.process_time() - cpu, time.perf_counter() - wall
            assert np.isfinite(image).all(), el
            if cpu > worst[0]:
                worst = (cpu, wall, el)
        print(f"{etype:12s} slowest {worst[0]:.2f} s CPU ({worst[1]:.2f} s wall)  {json.dumps(worst[2])[:300]}",
              flush=True)


if __name__ == "__main__":
    main()
