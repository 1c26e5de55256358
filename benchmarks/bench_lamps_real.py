"""Distance from ``--origin auto``'s first lamp to the true lamp on real photos.

The photos are not part of lfw (their licence forbids shipping them): give a folder
of photos with a ``lamps.json`` (file name -> [x, y] pixels of the lamp), e.g.

    python benchmarks/bench_lamps_real.py ../shared/reference/real-flares [--top 5]

Prints, per photo, the first lamp's distance to the true lamp (px), its colour and
radius, and the rank of the nearest lamp among the first ``--top``.
"""
from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

from lfw.imageio import read_rgb8
from lfw.lamps import find_lamps


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("folder", type=Path)
    ap.add_argument("--top", type=int, default=5)
    args = ap.parse_args()
    truth = json.loads((args.folder / "lamps.json").read_text())
    worst = 0.0
    for name, (tx, ty) in sorted(truth.items()):
        lamps = find_lamps(read_rgb8(args.folder / name), args.top)
        if not lamps:
            print(f"{name}: no lamp found")
            worst = math.inf
            continue
        dist = [math.hypot(lp.x - tx, lp.y - ty) for lp in lamps]
        first = lamps[0]
        nearest = min(range(len(dist)), key=dist.__getitem__)
        worst = max(worst, dist[0])
        print(f"{name}: first lamp at ({first.x:.1f}, {first.y:.1f}) r {first.radius:.1f} px, "
              f"{dist[0]:.1f} px from the lamp; colour {first.color}; nearest is #{nearest + 1} "
              f"({dist[nearest]:.1f} px)")
        for i, lp in enumerate(lamps):
            print(f"    #{i + 1} ({lp.x:.1f}, {lp.y:.1f}) r {lp.radius:.1f} score {lp.score:.3f} {lp.color}")
    print(f"worst first-lamp distance: {worst:.1f} px (target: <= 20)")


if __name__ == "__main__":
    main()
