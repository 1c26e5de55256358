"""Memory of a render: full-resolution light kept per element type, and the peak RSS of the worst spec.

Run: python benchmarks/bench_memory.py [--trials 20] [--copies 16] [--src PATH] [TYPES...]

Part 1, per element type (from the registry): random extreme cases (as
``bench_worst_elements.py``) at 1920x1080; prints the most full-resolution
patch memory one element leaves in the canvas when nothing is trimmed or
folded (what every element kept until the final pass before the canvas had
a budget) and what it leaves with the budget.
Part 2: ``--copies`` copies of the case that left the most, plus the 256-element
SCATTER_STREAK spec of issue 16, each rendered in a fresh child process
(``--src``: the ``src`` folder of the lfw to measure, e.g. another checkout's,
to compare before and after); prints its peak RSS (the child's own ``ru_maxrss``).
"""
from __future__ import annotations

import argparse
import json
import os
import random
import subprocess
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_worst_elements import LIGHTS, extreme_element  # noqa: E402

W, H = 1920, 1080
SCATTER = {"type": "SCATTER_STREAK", "streak_count": 8, "streak_angle_spread": 3.2, "scale_x": 50,
           "scale_y": 0.0001, "streak_haze": 10, "streak_widening": 20, "spectral_spread": 2,
           "light_falloff": 0, "streak_knee": 1}
CHILD = """
import json, resource, sys, time
from lfw import sample_spec, render_flare
from lfw.spec import parse_spec
spec, light = json.loads(sys.argv[1]), json.loads(sys.argv[2])
t = time.perf_counter()
render_flare(sample_spec(parse_spec(spec), 0), 1920, 1080, tuple(light))
print(time.perf_counter() - t, resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)
"""


def kept_mb(spec: dict, light, budget: bool) -> float:
    from lfw import sample_spec
    from lfw.render import canvas as canvas_module
    from lfw.render.renderer import render_canvas
    from lfw.spec import parse_spec
    saved = canvas_module.PATCH_BUDGET_BYTES
    canvas_module.PATCH_BUDGET_BYTES = saved if budget else 1 << 62
    try:
        canvas = render_canvas([(sample_spec(parse_spec(spec), 0), light)], W, H)
    finally:
        canvas_module.PATCH_BUDGET_BYTES = saved
    return canvas.patch_bytes() / 2 ** 20


def child_peak(spec: dict, light, src: str) -> str:
    run = subprocess.run([sys.executable, "-c", CHILD, json.dumps(spec), json.dumps(list(light))],
                         capture_output=True, text=True, env={**os.environ, "PYTHONPATH": src}, timeout=3600)
    if run.returncode != 0:
        return f"failed (exit {run.returncode}: {run.stderr.strip().splitlines()[-1:]})"
    seconds, peak_kb = run.stdout.strip().splitlines()[-1].split()
    return f"peak RSS {int(peak_kb) / 1024:.0f} MB, {float(seconds):.1f} s"


def main() -> None:
    from lfw.spec import ELEMENT_TYPES
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--trials", type=int, default=20)
    ap.add_argument("--copies", type=int, default=16)
    ap.add_argument("--src", default=str(Path(__file__).resolve().parents[1] / "src"))
    ap.add_argument("--skip-types", action="store_true", help="only part 2")
    ap.add_argument("types", nargs="*", default=list(ELEMENT_TYPES))
    args = ap.parse_args()
    rng = random.Random(2)
    worst = (0.0, {"type": "SCATTER_STREAK"}, 1.0, LIGHTS[0])
    if not args.skip_types:
        print(f"part 1: full-resolution patch memory left in the canvas at 1920x1080 (MB): one element "
              f"(the most found), {args.copies} copies of it without the budget -> with it")
        for etype in args.types:
            most = (0.0, None, 1.0, None)
            for _ in range(args.trials):
                el, scale, light = extreme_element(etype, rng), rng.choice([1.0, 2.0, 10.0]), rng.choice(LIGHTS)
                mb = kept_mb({"scale": scale, "detect_borders": 0, "elements": [el]}, light, budget=False)
                if mb > most[0]:
                    most = (mb, el, scale, light)
            mb, el, scale, light = most
            many = {"scale": scale, "detect_borders": 0, "elements": [el] * args.copies}
            after = kept_mb(many, light, True) if el else 0.0
            print(f"  {etype:<15} one {mb:7.1f}   {args.copies} copies {mb * args.copies:8.1f} -> {after:7.1f}",
                  flush=True)
            if mb > worst[0]:
                worst = most
    mb, el, scale, light = worst
    cases = {f"{args.copies} x the worst {el['type']}": ({"scale": scale, "detect_borders": 0,
                                                          "elements": [el] * args.copies}, light),
             "issue 16's 256 x SCATTER_STREAK": ({"scale": 100, "detect_borders": 0, "elements": [
                 dict(SCATTER, streak_seed=k) for k in range(256)]}, (700.0, 400.0))}
    print(f"part 2 (lfw at {args.src}):")
    for name, (spec, where) in cases.items():
        print(f"  {name}: {child_peak(spec, where, args.src)}", flush=True)
        if name.startswith(str(args.copies)):
            print(f"    spec: {json.dumps(el)[:400]} scale {scale} light {where}")


if __name__ == "__main__":
    main()
