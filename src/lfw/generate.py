"""The ``lfw gen`` pipeline, one sample at a time: plan, render, write.

A sample's pixels depend only on (root seed, sample key, spec, source,
options): the key is the source file name for folder runs and the index for
runs on black, so outputs are identical in any order, split or machine.

Seeds: the sample seed is ``sample_seed(root_seed, key)``. Light 0 uses the
sample seed itself; light j > 0 uses ``sample_seed(sample_seed, j)``; each
light's spec is ``sample_spec(template, light_seed)`` and its random origin
comes from ``default_rng([light_seed, 0x0121])``. With ``lights=(A, B)`` the
count is drawn from ``default_rng([sample_seed, 0x11A7])``.
"""
from __future__ import annotations

import os
import zlib
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from lfw.colorspace import encode_srgb8
from lfw.composite import composite
from lfw.imageio import IMAGE_SUFFIXES, ImageReadError, read_rgb8
from lfw.origins import random_origin
from lfw.render import render_canvas
from lfw.spec import FlareTemplate, sample_seed, sample_spec

ORIGIN_MODES = ("random", "fixed", "auto")


@dataclass
class GenOptions:
    """Settings shared by every sample of a run (picklable; sent to workers).

    ``origin_mode``: ``random`` (the paper), ``fixed`` (light 0 at
    ``origin``, pixels) or ``auto`` (the source's own bright lights). Lights
    not placed by ``fixed``/``auto`` are random. ``lights``: (min, max) flares
    per image. ``pairs``: write input/gt/flare/mask instead of one image.
    """

    output: Path | None = None
    res_x: int = 1920
    res_y: int = 1080
    outside_image: float = 20.0
    seed: int = 0
    mode: str = "linear"
    fmt: str = "jpg"
    quality: int = 95
    origin: tuple[float, float] | None = None
    origin_mode: str = "random"
    lights: tuple[int, int] = (1, 1)
    pairs: bool = False


@dataclass
class Sample:
    """One output image: its key (for the seed), source (None = black) and file name."""

    index: int
    key: object
    source: Path | None
    out_name: str


@dataclass
class SampleResult:
    """What a worker sends back: ``ok`` with the log record, or an ``error``.

    ``error`` is ``"unreadable"`` (source skipped) or ``"write"`` (OSError
    writing an output: the run must stop).
    """

    sample: Sample
    ok: bool
    message: str = ""
    record: dict = field(default_factory=dict)
    error: str | None = None


@dataclass
class Rendered:
    """One sample's arrays: ``image`` flared (flare-only on black) uint8 RGB,
    ``clean`` the source uint8 RGB (None on black), ``flare`` the linear
    float32 flare layer (None when not asked for), ``record`` the sample's parameters."""

    image: np.ndarray
    clean: np.ndarray | None
    flare: np.ndarray | None
    record: dict


def list_source_images(folder: Path) -> list[Path]:
    """Images in ``folder`` (.png/.jpg/.jpeg/.bmp, any letter case), sorted by name."""
    return sorted(p for p in folder.iterdir() if p.is_file() and p.suffix.lower() in IMAGE_SUFFIXES)


def plan_folder(images: list[Path], fmt: str, pairs: bool = False) -> list[Sample]:
    """One sample per source; output ``<stem>_lf.<fmt>`` (``<stem>.<fmt>`` with pairs).

    Sources sharing a stem (a.png, a.jpg) keep their suffix in the name.
    """
    stems = [p.stem for p in images]
    clash = {s for s in stems if stems.count(s) > 1}
    out = []
    for i, p in enumerate(images):
        stem = f"{p.stem}_{p.suffix.lstrip('.').lower()}" if p.stem in clash else p.stem
        out.append(Sample(i, p.name, p, f"{stem}.{fmt}" if pairs else f"{stem}_lf.{fmt}"))
    return out


def plan_black(count: int, fmt: str, pairs: bool = False) -> list[Sample]:
    """``count`` samples on black, keys 0..count-1, files ``lf_0000.<fmt>`` ..."""
    width = max(4, len(str(max(0, count - 1))))
    return [Sample(i, i, None, f"lf_{i:0{width}d}.{fmt}") for i in range(count)]


def sample_key_int(key) -> int:
    return zlib.crc32(key.encode("utf-8")) if isinstance(key, str) else int(key)


def light_count(seed: int, lights: tuple[int, int]) -> int:
    """Number of flares in a sample: ``lights`` is (min, max), inclusive."""
    lo, hi = int(lights[0]), int(lights[1])
    if lo >= hi:
        return lo
    return int(np.random.default_rng([seed, 0x11A7]).integers(lo, hi + 1))


def light_seed(seed: int, j: int) -> int:
    """Seed of light ``j`` of a sample (light 0: the sample seed itself)."""
    return int(seed) if j == 0 else sample_seed(seed, j)


def plan_lights(seed: int, options: GenOptions, width: int, height: int,
                clean: np.ndarray | None = None) -> list[tuple[int, tuple[float, float]]]:
    """(light seed, origin px) for each light of a sample, light 0 first."""
    from lfw.lights import find_lights

    count = light_count(seed, options.lights)
    placed: list[tuple[float, float]] = []
    mode = "fixed" if options.origin is not None and options.origin_mode == "random" else options.origin_mode
    if mode == "fixed" and options.origin is not None:
        placed = [(float(options.origin[0]), float(options.origin[1]))]
    elif mode == "auto" and clean is not None:
        placed = find_lights(clean, max_lights=count)
    out = []
    for j in range(count):
        ls = light_seed(seed, j)
        if j < len(placed):
            origin = placed[j]
        else:
            origin = random_origin(np.random.default_rng([ls, 0x0121]), width, height, options.outside_image)
        out.append((ls, origin))
    return out


def render_arrays(template: FlareTemplate, clean: np.ndarray | None, width: int, height: int,
                  seed: int, options: GenOptions, keep_flare: bool = True) -> Rendered:
    """Render one sample from an already-loaded source (or None for black).

    Without ``keep_flare`` a linear composite (or a flare on black) comes
    straight from the canvas in one pass, and ``flare`` is None: the same bytes.
    """
    lights = plan_lights(seed, options, width, height, clean)
    specs = [sample_spec(template, ls) for ls, _ in lights]
    canvas = render_canvas([(spec, origin) for spec, (_, origin) in zip(specs, lights)], width, height)
    if keep_flare or (clean is not None and options.mode != "linear"):
        flare = canvas.result()
        image = encode_srgb8(flare) if clean is None else composite(clean, flare, options.mode)
    else:
        flare = None
        image = canvas.encode_srgb8() if clean is None else canvas.composite_onto(clean)
    record = {"seed": int(seed), "width": int(width), "height": int(height), "lights": len(lights),
              "light_seeds": [int(ls) for ls, _ in lights],
              "origins": [[float(o[0]), float(o[1])] for _, o in lights],
              "specs": [s.to_json() for s in specs],
              "composite": options.mode if clean is not None else None}
    return Rendered(image=image, clean=clean, flare=flare, record=record)


def render_sample(template: FlareTemplate, sample: Sample, options: GenOptions, size=None) -> Rendered:
    """Render one sample (reads its source). ``size`` (w, h) is for samples on
    black; folder samples take the source's own size."""
    seed = sample_seed(options.seed, sample.key)
    clean = read_rgb8(sample.source) if sample.source is not None else None
    if clean is not None:
        h, w = clean.shape[:2]
    else:
        w, h = size or (options.res_x, options.res_y)
    return render_arrays(template, clean, w, h, seed, options, keep_flare=options.pairs)


def process_sample(template: FlareTemplate, sample: Sample, options: GenOptions, size=None) -> SampleResult:
    """Render and write one sample's files; never raises for bad input or a full disk.

    Unreadable sources give ``error="unreadable"``; an OSError while writing
    gives ``error="write"`` (files already in place are whole: writes are atomic).
    """
    from lfw import __version__
    from lfw.dataset.outputs import sample_files, write_sample

    try:
        rendered = render_sample(template, sample, options, size)
    except ImageReadError as exc:
        return SampleResult(sample, False, str(exc), error="unreadable")
    files = sample_files(sample, options.pairs)
    try:
        write_sample(Path(options.output), files, rendered, options)
    except OSError as exc:
        where = Path(options.output) / files["input"]
        return SampleResult(sample, False, f"cannot write {where}: {exc.strerror or exc}", error="write")
    record = {"file_name": files["input"]}
    for role in ("gt", "flare", "mask"):
        if role in files:
            record[f"{role}_file_name"] = files[role]
    record.update({"index": sample.index,
                   "source": os.path.abspath(sample.source) if sample.source is not None else None})
    record.update(rendered.record)
    record.update({"root_seed": int(options.seed), "format": options.fmt, "quality": int(options.quality),
                   "lfw_version": __version__})
    if options.pairs:
        record["flare_encoding"] = "srgb16"
    return SampleResult(sample, True, record=record)


def load_template_arg(spec):
    """None (default preset), a path or preset name, a dict (spec JSON) or a FlareTemplate."""
    from lfw.presets import DEFAULT_PRESET
    from lfw.spec import FlareTemplate, load_spec, parse_spec
    if spec is None:
        return load_spec(DEFAULT_PRESET)
    if isinstance(spec, FlareTemplate):
        return spec
    if isinstance(spec, dict):
        return parse_spec(spec)
    return load_spec(spec)


def same_folder(a: Path, b: Path) -> bool:
    try:
        return a.exists() and b.exists() and os.path.samefile(a, b)
    except OSError:
        return False
