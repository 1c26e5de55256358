"""`lfw gen` throughput as a ratio of the I/O floor, all measured in one run.

Makes N grainy 1920x1080 JPEG sources, then, in each of R rounds (to see the
noise of a shared machine), times one worker on the same files:

  floor     bare cv2.imread + cv2.imencode(JPEG q95) + write (one process)
  lf_spark  lfw gen -lf lf_spark            target >= 50 % of the floor
  default   lfw gen -lf default             target >= 40 % of the floor
  pairs     lfw gen -lf default --pairs     target >= 50 % of `default`

and prints each ratio's min / median / max over the rounds. With
``--startup`` it also times ``lfw gen -s 2`` (whole command, 1920x1080 on
black, warm caches) for this tree and for the trees given with ``--baseline``.

    python benchmarks/bench_gen.py [--count 12] [--rounds 3] [--only lf_spark,default]
                                   [--startup] [--baseline OLD/src] [--markdown]

``--markdown`` also prints the result as the rows of docs/performance.md's
"The targets" table (tree, date and machine in a heading line), to paste there.
"""
from __future__ import annotations

import argparse
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import cv2
import numpy as np

sys.path.insert(0, str(Path(__file__).parent))
from bench_pipeline import write_sources  # noqa: E402


def grainy_photo(width: int, height: int, seed: int) -> np.ndarray:
    """Sky gradient, ground and per-pixel sensor grain (what makes PNGs expensive)."""
    rng = np.random.default_rng(seed)
    y = np.linspace(0, 1, height, dtype=np.float32)[:, None, None]
    sky = np.array([210, 140, 90], np.float32) * (1 - y) + np.array([170, 190, 200], np.float32) * y
    img = np.broadcast_to(sky, (height, width, 3)).copy()
    img[int(height * 0.65):] = np.array([60, 90, 70], np.float32)
    img += cv2.GaussianBlur(rng.normal(0, 25, (height, width, 3)).astype(np.float32), (0, 0), 3)
    img += rng.normal(0, 4, (height, width, 3)).astype(np.float32)
    return np.clip(img, 0, 255).astype(np.uint8)


def floor_rate(files: list[Path], out: Path) -> tuple[float, float]:
    """(images per wall second, per CPU second) of a bare decode + JPEG q95 encode + write."""
    t0, c0 = time.perf_counter(), time.process_time()
    for f in files:
        img = cv2.imread(str(f))
        ok, buf = cv2.imencode(".jpg", img, [cv2.IMWRITE_JPEG_QUALITY, 95])
        (out / f.name).write_bytes(buf.tobytes())
    return len(files) / (time.perf_counter() - t0), len(files) / (time.process_time() - c0)


def gen_rate(src: Path, out: Path, spec: str, pairs: bool = False) -> tuple[float, float]:
    """(images per wall second, per CPU second) of `lfw gen` with one worker (in this process)."""
    from lfw.dataset import generate
    shutil.rmtree(out, ignore_errors=True)
    c0 = time.process_time()
    report = generate(src, out, spec, seed=1, workers=1, pairs=pairs)
    return report.written / report.elapsed, report.written / (time.process_time() - c0)


def startup_seconds(src_dir: str, out: Path, repeats: int) -> list[float]:
    """Wall time of the whole `lfw gen -s 2` command (fresh output each time)."""
    env = {**os.environ, "PYTHONPATH": src_dir}
    times = []
    for i in range(repeats):
        target = out / f"s{i}"
        shutil.rmtree(target, ignore_errors=True)
        t0 = time.perf_counter()
        subprocess.run([sys.executable, "-m", "lfw.cli.main", "gen", "-s", "2", "-o", str(target),
                        "--seed", "1"], env=env, check=True, capture_output=True)
        times.append(time.perf_counter() - t0)
    return times


def summary(values: list[float], digits: int = 1) -> str:
    return (f"min {min(values):6.{digits}f}  median {statistics.median(values):6.{digits}f}  "
            f"max {max(values):6.{digits}f}")


def warm_kernels(load: bool = True) -> bool:
    """True when the tree under test uses compiled kernels; with ``load``, warm them
    (``lfw.jit``, or ``lfw.render.kernels`` in a tree from before it)."""
    try:
        import lfw.dataset.runner  # noqa: F401 - registers every kernel module
        from lfw import jit
        return jit.warm() if load else jit.available()
    except ImportError:
        pass
    try:
        from lfw.render import kernels
    except ImportError:  # a tree from before the compiled kernels
        return False
    return kernels.warm() if load else kernels.compiled() is not None


TARGETS = {"lf_spark / floor": ">= 50 %", "default / floor": ">= 40 %", "pairs / default": ">= 50 %"}


def span(values: list[float], unit: str = " %", digits: int = 1) -> str:
    """``min-max, **median**`` as docs/performance.md writes it."""
    lo, hi, mid = min(values), max(values), statistics.median(values)
    return f"{lo:.{digits}f}-{hi:.{digits}f}{unit}, **{mid:.{digits}f}{unit}**"


def markdown(ratios: dict[str, dict[str, list[float]]], rounds: int, count: int,
             startup: list[float] | None) -> str:
    """The run as docs/performance.md's table: one row per ratio, CPU and wall time."""
    try:
        tree = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True,
                              cwd=Path(__file__).parent, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        tree = "unknown tree"
    head = (f"`python benchmarks/bench_gen.py --count {count} --rounds {rounds}`, tree `{tree}`, "
            f"{time.strftime('%Y-%m-%d')}, {os.cpu_count()} cores, load average "
            f"{os.getloadavg()[0]:.1f}; {count} grainy 1920 x 1080 JPEG q95 sources, one worker:")
    rows = [head, "", "| `lfw gen`, one worker, 1920 x 1080 | by CPU time (min-max, median) | by wall time | target |",
            "|---|---|---|---|"]
    for k in ratios["cpu"]:
        rows.append(f"| `{k}` | {span(ratios['cpu'][k])} | {span(ratios['wall'][k])} | {TARGETS.get(k, '')} |")
    if startup:
        rows.append(f"| `lfw gen -s 2` start-up, whole command | {span(startup, ' s', 2)} | | |")
    return "\n".join(rows)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--count", type=int, default=12, help="source images (default 12)")
    ap.add_argument("--rounds", type=int, default=3, help="repeats of the whole comparison (default 3)")
    ap.add_argument("--only", default="lf_spark,default,pairs", metavar="RUNS",
                    help="comma-separated subset of lf_spark,default,pairs to time (default: all; "
                         "the floor always runs)")
    ap.add_argument("--startup", action="store_true", help="also time `lfw gen -s 2` start-up")
    ap.add_argument("--baseline", action="append", default=[], metavar="SRC",
                    help="another tree's src/ folder to time start-up for (repeatable)")
    ap.add_argument("--markdown", action="store_true",
                    help="also print the result as docs/performance.md's table rows")
    args = ap.parse_args()
    cv2.setNumThreads(1)
    import lfw
    compiled = warm_kernels(load=False)
    print(f"lfw from {Path(lfw.__file__).parent}; compiled kernels: {compiled}")
    with tempfile.TemporaryDirectory(prefix="lfw-bench-gen-") as tmp:
        root = Path(tmp)
        src, bare = root / "src", root / "bare"
        files = write_sources(src, args.count, lambda i: grainy_photo(1920, 1080, i))
        bare.mkdir()
        warm = root / "warm"
        warm.mkdir()
        shutil.copy(files[0], warm / files[0].name)
        for spec in ("lf_spark", "default"):  # texture caches, page cache
            gen_rate(warm, root / "warm_out", spec, pairs=True)
        warm_kernels()  # a long run warms the compiled kernels before its workers start: do it here too
        floor_rate(files, bare)
        runs = {"lf_spark": ("lf_spark", False), "default": ("default", False), "pairs": ("default", True)}
        only = [name.strip() for name in args.only.split(",") if name.strip()]
        unknown = sorted(set(only) - set(runs))
        if unknown:
            ap.error(f"--only: unknown run(s) {', '.join(unknown)}; choose from {', '.join(runs)}")
        if "pairs" in only and "default" not in only:
            only.append("default")  # pairs is a ratio to it
        names = [n for n, needs in (("lf_spark / floor", "lf_spark"), ("default / floor", "default"),
                                    ("pairs / default", "pairs"), ("pairs / floor", "pairs")) if needs in only]
        ratios = {clock: {k: [] for k in names} for clock in ("wall", "cpu")}
        rates: dict[str, list[float]] = {"floor": [], **{k: [] for k in runs if k in only}}
        for r in range(args.rounds):
            got = {"floor": floor_rate(files, bare)}
            for name in (k for k in runs if k in only):
                spec, pairs = runs[name]
                got[name] = gen_rate(src, root / name, spec, pairs=pairs)
            for k, v in got.items():
                rates[k].append(v[0])
            for i, clock in enumerate(("wall", "cpu")):
                for k in names:
                    num, den = (part.strip() for part in k.split("/"))
                    ratios[clock][k].append(100 * got[num][i] / got[den][i])
            print(f"round {r + 1}: " + "  ".join(f"{k} {v[0]:5.1f}" for k, v in got.items()) + "  img/s (wall clock)")
        print(f"{args.count} sources 1920x1080 JPEG q95, one worker, {args.rounds} rounds")
        for k, v in rates.items():
            print(f"  {k:<18} img/s  {summary(v)}")
        for clock in ("wall", "cpu"):
            print(f"ratios by {clock} time (cpu: this process's CPU seconds, less sensitive to a loaded machine):")
            for k, v in ratios[clock].items():
                print(f"  {k:<18} %      {summary(v)}")
        startup = None
        if args.startup or args.baseline:
            trees = [str(Path(lfw.__file__).parent.parent)] + args.baseline
            for tree in trees:  # warm each tree's caches (numba kernels, .pyc) once
                startup_seconds(tree, root, 1)
            results = {tree: [] for tree in trees}
            for _ in range(3):
                for tree in trees:
                    results[tree] += startup_seconds(tree, root, 2)
            print("`lfw gen -s 2` (1920x1080 on black, default workers), whole command, s:")
            for tree, v in results.items():
                print(f"  {tree}: {summary(v, 2)}")
            startup = results[trees[0]]
        if args.markdown:
            print()
            print(markdown(ratios, args.rounds, args.count, startup))


if __name__ == "__main__":
    main()
