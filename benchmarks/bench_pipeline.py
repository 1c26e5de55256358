"""Throughput of the `lfw gen` pipeline (library call, default preset) vs bare JPEG I/O.

Makes N 1024x1024 JPEG sources in a temp folder, then prints img/s for
  * lfw gen with 1 and with 2 worker processes (paper layout, JPEG q95),
  * a bare cv2.imread + cv2.imencode + write of the same files (one process),
the 1 -> 2 worker scaling (target >= 1.7x), the pipeline / bare ratio
(target >= 50 %), and where the time of one sample goes.

    python benchmarks/bench_pipeline.py [--count 24] [--size 1024]
"""
from __future__ import annotations

import argparse
import shutil
import tempfile
import time
from pathlib import Path

import cv2
import numpy as np


def photo_like(size: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    y = np.linspace(0, 1, size, dtype=np.float32)[:, None, None]
    sky = np.array([210, 140, 90], np.float32) * (1 - y) + np.array([170, 190, 200], np.float32) * y
    img = np.broadcast_to(sky, (size, size, 3)).copy()
    img[int(size * 0.65):] = np.array([60, 90, 70], np.float32)
    noise = cv2.GaussianBlur(rng.normal(0, 25, (size, size, 3)).astype(np.float32), (0, 0), 3)
    return np.clip(img + noise, 0, 255).astype(np.uint8)


def bare_io(files: list[Path], out: Path) -> float:
    t0 = time.perf_counter()
    for f in files:
        img = cv2.imread(str(f))
        ok, buf = cv2.imencode(".jpg", img, [cv2.IMWRITE_JPEG_QUALITY, 95])
        (out / f.name).write_bytes(buf.tobytes())
    return len(files) / (time.perf_counter() - t0)


def pipeline(src: Path, out: Path, workers: int) -> float:
    from lfw.dataset import generate
    shutil.rmtree(out, ignore_errors=True)
    report = generate(src, out, seed=1, workers=workers)
    return report.written / report.elapsed


def stages(files: list[Path], repeats: int = 6) -> dict[str, float]:
    """Median ms per stage of one sample, in this process, one OpenCV thread."""
    from lfw.color.encode import decode_srgb8, encode_srgb8
    from lfw.io.images import encode_image, read_rgb8
    from lfw.options import FlareOptions
    from lfw.pipeline import plan_light_sources
    from lfw.render import render_flares
    from lfw.spec import load_spec, sample_seed, sample_spec
    cv2.setNumThreads(1)
    template = load_spec("default")
    opts = FlareOptions()
    times: dict[str, list[float]] = {k: [] for k in ("read", "sample spec", "render", "composite",
                                                     "  of which decode sRGB", "  of which encode sRGB",
                                                     "encode JPEG")}
    for i in range(repeats):
        f = files[i % len(files)]
        t = time.perf_counter()
        clean = read_rgb8(f)
        t1 = time.perf_counter()
        seed = sample_seed(1, f.name)
        lights = [(ls, o) for ls, o, _ in plan_light_sources(seed, opts, clean.shape[1], clean.shape[0], clean)]
        specs = [sample_spec(template, ls) for ls, _ in lights]
        t2 = time.perf_counter()
        flare = render_flares([(s, o) for s, (_, o) in zip(specs, lights)], clean.shape[1], clean.shape[0])
        t3 = time.perf_counter()
        lin = decode_srgb8(clean)
        t4 = time.perf_counter()
        lin += flare
        t5 = time.perf_counter()
        image = encode_srgb8(lin)
        t6 = time.perf_counter()
        encode_image(image, ".jpg", 95)
        t7 = time.perf_counter()
        for k, v in (("read", t1 - t), ("sample spec", t2 - t1), ("render", t3 - t2),
                     ("composite", t6 - t3), ("  of which decode sRGB", t4 - t3),
                     ("  of which encode sRGB", t6 - t5), ("encode JPEG", t7 - t6)):
            times[k].append(v * 1000)
    return {k: float(np.median(v)) for k, v in times.items()}


def _burn(n: int) -> float:
    a = np.random.default_rng(n).random((1024, 1024, 3), dtype=np.float32)
    for _ in range(12):
        a = np.power(a, 1.01)
    return float(a[0, 0, 0])


def machine_scaling(tasks: int = 8) -> float:
    """1 -> 2 process speed-up of plain NumPy image arithmetic: this machine's own ceiling."""
    import multiprocessing as mp
    from concurrent.futures import ProcessPoolExecutor
    rates = []
    for workers in (1, 2):
        with ProcessPoolExecutor(workers, mp_context=mp.get_context("spawn")) as ex:
            list(ex.map(_burn, range(workers)))
            t0 = time.perf_counter()
            list(ex.map(_burn, range(tasks)))
            rates.append(tasks / (time.perf_counter() - t0))
    return rates[1] / rates[0]


def write_sources(folder: Path, count: int, make_image) -> list[Path]:
    """``count`` JPEG q95 sources ``img000.jpg``... made by ``make_image(i)`` (BGR uint8), sorted."""
    folder.mkdir()
    for i in range(count):
        cv2.imwrite(str(folder / f"img{i:03d}.jpg"), make_image(i), [cv2.IMWRITE_JPEG_QUALITY, 95])
    return sorted(folder.iterdir())


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--count", type=int, default=48)
    ap.add_argument("--size", type=int, default=1024)
    args = ap.parse_args()
    with tempfile.TemporaryDirectory(prefix="lfw-bench-") as tmp:
        root = Path(tmp)
        src, bare = root / "src", root / "bare"
        files = write_sources(src, args.count, lambda i: photo_like(args.size, i))
        bare.mkdir()
        cv2.setNumThreads(1)
        profile = stages(files)  # also warms lfw's texture caches for both runs below
        bare_io(files[:2], bare)  # warm the page cache
        bare_rate = bare_io(files, bare)
        warm = root / "warm"
        warm.mkdir()
        for p in files[:2]:
            (warm / p.name).write_bytes(p.read_bytes())
        pipeline(warm, root / "warm_out", 2)  # starts the worker fork server once, as any long run does
        one = pipeline(src, root / "w1", 1)
        two = pipeline(src, root / "w2", 2)
        same = all((root / "w1" / p.name).read_bytes() == p.read_bytes() for p in (root / "w2").glob("*.jpg"))
        print(f"{args.count} sources, {args.size}x{args.size} JPEG q95, default preset")
        print(f"bare decode+encode+write (1 process): {bare_rate:7.1f} img/s")
        print(f"lfw gen, 1 worker                   : {one:7.1f} img/s")
        print(f"lfw gen, 2 workers                  : {two:7.1f} img/s   (outputs identical: {same})")
        print(f"scaling 1 -> 2 workers              : {two / one:7.2f}x   (target >= 1.7x)")
        print(f"pipeline (1 worker) / bare          : {100 * one / bare_rate:7.1f} %   (target >= 50 %)")
        print(f"machine ceiling: NumPy-only 1 -> 2 processes: {machine_scaling():.2f}x")
        print("time per sample, median ms (1 thread):")
        for k, v in profile.items():
            print(f"  {k:<24} {v:7.1f}")


if __name__ == "__main__":
    main()
