"""What the lossless pair files cost: encode time and size at 1920x1080, one OpenCV thread.

A photo-like 1080p image with a flare composited on it (the ``input/`` file;
smooth, and with sensor-like grain), encoded as JPEG q95, as lfw's PNG at
``--png-level`` 0 (stored, written by ``lfw.io.pngstore``; and OpenCV's level 0
without row filters, for comparison) and 1 (RLE, Sub filter), and as PNG with
adaptive filters at zlib levels; the 16-bit ``flare/`` PNG (level 0: the
codes written straight into the stored file, with the mask, in one pass;
level 1: Up filter), ``mask/``; the 16-bit encode itself (the float32
formula and the exact table look-up); the float32 ``flare_hdr/`` OpenEXR
(uncompressed and ZIP). Prints the median milliseconds and the size of each.

    python benchmarks/bench_encode.py [--repeats 7]
"""
from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

import cv2
import numpy as np

sys.path.insert(0, str(Path(__file__).parent))
from bench_pipeline import photo_like  # noqa: E402


def median_ms(fn, repeats: int) -> tuple[float, int]:
    times, size = [], 0
    for _ in range(repeats):
        t0 = time.perf_counter()
        size = len(fn())
        times.append((time.perf_counter() - t0) * 1000)
    return statistics.median(times), size


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeats", type=int, default=7)
    args = ap.parse_args()
    from lfw.color.composite import composite
    from lfw.color.encode import encode_srgb8, encode_srgb16
    from lfw.io.exr import ZIP_COMPRESSION, encode_exr
    from lfw.render import render_flare
    from lfw.spec import load_spec, sample_spec

    cv2.setNumThreads(1)
    w, h = 1920, 1080
    photo = cv2.resize(photo_like(1080, 3), (w, h), interpolation=cv2.INTER_LINEAR)
    flare = render_flare(sample_spec(load_spec("default"), 1), w, h, (1400.0, 300.0))
    flared = cv2.cvtColor(composite(photo, flare), cv2.COLOR_RGB2BGR)
    grain = np.random.default_rng(0).normal(0, 6, photo.shape)  # sensor-like noise, as real photos have
    grainy = cv2.cvtColor(composite(np.clip(photo + grain, 0, 255).astype(np.uint8), flare), cv2.COLOR_RGB2BGR)
    flare16 = cv2.cvtColor(encode_srgb16(flare), cv2.COLOR_RGB2BGR)

    def enc(img, ext, params):
        return lambda: cv2.imencode(ext, img, params)[1]

    from lfw.color.codes import srgb16_formula
    from lfw.io.images import encode_rgb, png_params
    from lfw.io.pngstore import finish, layout
    from lfw.jit import warm
    from lfw.lights import light_mask
    from lfw.pairs_pass import flare16_mask

    warm()
    black = cv2.cvtColor(encode_srgb8(flare), cv2.COLOR_RGB2BGR)
    flared_rgb = cv2.cvtColor(flared, cv2.COLOR_BGR2RGB)

    def flare_level0():
        png = layout(h, w, 3, np.uint16)
        adler, _ = flare16_mask(flare, png)
        return finish(png, adler)

    rows = [("input JPEG q95", enc(flared, ".jpg", [cv2.IMWRITE_JPEG_QUALITY, 95])),
            ("input PNG, lfw level 0 (stored)", lambda: encode_rgb(flared_rgb, ".png", png_level=0)),
            ("input PNG, cv2 level 0 no filter", enc(flared, ".png", png_params(np.uint8, 0))),
            ("input PNG, lfw level 1 (RLE Sub)", enc(flared, ".png", png_params(np.uint8)))]
    rows += [(f"input PNG level {lvl} adaptive", enc(flared, ".png", [cv2.IMWRITE_PNG_COMPRESSION, lvl]))
             for lvl in (1, 3, 6)]
    rows += [("grainy input JPEG q95", enc(grainy, ".jpg", [cv2.IMWRITE_JPEG_QUALITY, 95])),
             ("grainy input PNG, lfw", enc(grainy, ".png", png_params(np.uint8))),
             ("grainy input PNG level 1 adaptive", enc(grainy, ".png", [cv2.IMWRITE_PNG_COMPRESSION, 1])),
             ("on black PNG, lfw", enc(black, ".png", png_params(np.uint8))),
             ("on black PNG level 1 adaptive", enc(black, ".png", [cv2.IMWRITE_PNG_COMPRESSION, 1])),
             ("flare/ + mask pass, lfw level 0", flare_level0),
             ("flare/ 16-bit PNG, cv2 level 0", enc(flare16, ".png", png_params(np.uint16, 0))),
             ("flare/ 16-bit PNG, lfw level 1 (Up)", enc(flare16, ".png", png_params(np.uint16))),
             ("encode_srgb16, float32 formula", lambda: srgb16_formula(flare).reshape(-1).view(np.uint8)),
             ("encode_srgb16, exact table", lambda: encode_srgb16(flare).reshape(-1).view(np.uint8)),
             ("mask/ PNG level 1 (from light_mask)", lambda: cv2.imencode(".png", light_mask(flare),
                                                                      png_params(np.uint8))[1]),
             ("flare/ 16-bit PNG level 1 adaptive", enc(flare16, ".png", [cv2.IMWRITE_PNG_COMPRESSION, 1])),
             ("flare_hdr/ EXR float32, none", lambda: encode_exr(flare)),
             ("flare_hdr/ EXR float32, ZIP", lambda: encode_exr(flare, ZIP_COMPRESSION))]
    print(f"{'file':36s} {'ms':>8s} {'MB':>8s}")
    for name, fn in rows:
        ms, size = median_ms(fn, args.repeats)
        print(f"{name:36s} {ms:8.1f} {size / 1e6:8.2f}")


if __name__ == "__main__":
    main()
