"""Items per second of lfw.torch.FlareDataset (one process), plain and with the Flare7K++ options.

Makes a few 1024x768 synthetic photos (lfw.demo) in a temp folder, then times N items at
512x512 for: the default item; Augment.flare7k() with keys="flare7k"; that plus
gt_light, flare_light=False, a luminance mask and light_info.

    python benchmarks/bench_flaredataset.py [--count 24] [--size 512] [--spec smartphone_night]
"""
from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--count", type=int, default=24)
    ap.add_argument("--size", type=int, default=512)
    ap.add_argument("--spec", default="smartphone_night")
    args = ap.parse_args()

    from lfw.augment import Augment
    from lfw.demo import street_photo
    from lfw.io.images import write_image
    from lfw.torch import FlareDataset

    with tempfile.TemporaryDirectory() as tmp:
        for i in range(4):
            write_image(Path(tmp) / f"p{i}.png", street_photo(i, 1024, 768))
        cases = {
            "default": {},
            "flare7k augment + keys": {"augment": Augment.flare7k(), "keys": "flare7k"},
            "+ gt_light, flare_light=False, mask, light_info": {
                "augment": Augment.flare7k(mask="luminance"), "keys": "flare7k", "gt_light": True,
                "flare_light": False, "light_info": True},
        }
        for name, kwargs in cases.items():
            ds = FlareDataset(tmp, spec=args.spec, size=args.size, seed=0, samples_per_epoch=args.count, **kwargs)
            ds[0]  # kernels loaded
            start = time.perf_counter()
            for i in range(args.count):
                ds[i]
            rate = args.count / (time.perf_counter() - start)
            print(f"{name:50s} {rate:6.1f} items/s")


if __name__ == "__main__":
    main()
