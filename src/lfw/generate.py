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
from lfw.origins import centre_origin, random_origin
from lfw.render import render_canvas, render_flares, render_flares_layers, sum_layers
from lfw.render.renderer import light_fade
from lfw.spec import FlareTemplate, sample_seed, sample_spec

ORIGIN_MODES = ("random", "fixed", "auto", "centre")
COLOR_MODES = ("spec", "auto")
LAYOUTS = ("paper", "pairs", "flare7k")


@dataclass
class GenOptions:
    """Settings shared by every sample of a run (picklable; sent to workers).

    ``origin_mode``: ``random`` (the paper), ``fixed`` (light 0 at
    ``origin``, pixels), ``auto`` (the source's own bright lights) or
    ``centre`` (light 0 near the frame centre, the flare7k default). Lights
    not placed by ``fixed``/``auto``/``centre`` are random. ``lights``: (min, max) flares
    per image. ``layout``: ``paper`` (one image per sample), ``pairs``
    (input/gt/flare/mask; ``pairs=True`` is the same) or ``flare7k`` (a
    Flare7K++ flare library). With pairs: ``hdr`` adds flare_hdr/ (OpenEXR),
    ``components`` adds light/, scatter/ and reflect/, ``gt_light`` keeps the
    light source in gt/. ``color_mode``: ``spec`` (the spec's global colour) or
    ``auto`` (a light on a detected lamp takes the lamp's halo colour as its
    global colour).
    ``max_pixels``: the image-size limit in the workers (None: their own
    default, see :mod:`lfw.imagelimits`).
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
    color_mode: str = "spec"
    max_pixels: int | None = None
    layout: str = "paper"
    hdr: bool = False
    components: bool = False
    gt_light: bool = False

    def __post_init__(self):
        if self.layout not in LAYOUTS:
            raise ValueError(f"layout must be one of {', '.join(LAYOUTS)}, got {self.layout!r}")
        if self.pairs and self.layout == "paper":
            self.layout = "pairs"
        self.pairs = self.layout == "pairs"

    @property
    def layered(self) -> bool:
        """True when a sample needs its flare split by component (one layered render)."""
        return self.components or self.gt_light or self.layout == "flare7k"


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
    """One sample's arrays: ``image`` flared (flare-only on black) uint8 RGB
    (None for the flare7k layout, which writes no flared image), ``clean`` the
    source uint8 RGB (None on black), ``flare`` the linear float32 flare layer
    (None when not asked for: ``keep_flare=False``), ``record`` the sample's
    parameters; ``layers`` the flare by component (``source``, ``scattering``,
    ``reflective``; None unless ``options.layered``) and ``gt`` the target:
    ``clean``, or with ``gt_light`` clean + light source."""

    image: np.ndarray | None
    clean: np.ndarray | None
    flare: np.ndarray | None
    record: dict
    layers: dict | None = None
    gt: np.ndarray | None = None


def render_sample_flare(flares, width: int, height: int, layered: bool = False):
    """-> (flare, layers): the flare of (spec, origin) pairs; with ``layered`` also its
    components, the flare then being their sum (``lfw render --from-metadata``
    uses this too, so a logged sample re-renders bit for bit)."""
    if not layered:
        return render_flares(flares, width, height), None
    layers = render_flares_layers(flares, width, height)
    return sum_layers(layers), layers


def list_source_images(folder: Path, regular_only: bool = True) -> list[Path]:
    """Images in ``folder`` (.png/.jpg/.jpeg/.bmp, any letter case), sorted by name.

    ``regular_only=False`` also lists entries with an image suffix that are
    not regular files (a folder ``x.jpg``, a FIFO, a link to a device), so
    that ``lfw gen`` can report them as skipped instead of ignoring them;
    reading one fails with :class:`~lfw.imageio.ImageReadError` (it never blocks).
    """
    entries = (p for p in folder.iterdir() if p.suffix.lower() in IMAGE_SUFFIXES)
    return sorted(p for p in entries if not regular_only or p.is_file())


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
    return [(ls, origin) for ls, origin, _ in plan_light_sources(seed, options, width, height, clean)]


def plan_light_sources(seed: int, options: GenOptions, width: int, height: int,
                       clean: np.ndarray | None = None) -> list[tuple[int, tuple[float, float], object]]:
    """(light seed, origin px, the :class:`~lfw.lamps.Lamp` it sits on or None) per light.

    With ``origin_mode="auto"`` light j goes on the j-th best lamp of ``clean``;
    lights beyond the lamps found (or with no source) get random origins.
    """
    from lfw.lamps import find_lamps

    count = light_count(seed, options.lights)
    placed: list[tuple[tuple[float, float], object]] = []
    mode = "fixed" if options.origin is not None and options.origin_mode == "random" else options.origin_mode
    if mode == "fixed" and options.origin is not None:
        placed = [((float(options.origin[0]), float(options.origin[1])), None)]
    elif mode == "auto" and clean is not None:
        placed = [((lamp.x, lamp.y), lamp) for lamp in find_lamps(clean, max_lamps=count)]
    out = []
    for j in range(count):
        ls = light_seed(seed, j)
        if j < len(placed):
            origin, lamp = placed[j]
        elif j == 0 and mode == "centre":
            origin = centre_origin(np.random.default_rng([ls, 0x0121]), width, height)
            lamp = None
        else:
            origin = random_origin(np.random.default_rng([ls, 0x0121]), width, height, options.outside_image)
            lamp = None
        out.append((ls, origin, lamp))
    return out


def light_spec(template: FlareTemplate, seed: int, lamp, color_mode: str = "spec"):
    """The concrete spec of one light; with ``color_mode="auto"`` and a lamp, its
    global colour is the lamp's halo colour (linear RGB, max channel 1)."""
    spec = sample_spec(template, seed)
    if color_mode == "auto" and lamp is not None:
        spec.globals["color"] = tuple(float(c) for c in lamp.color)
    return spec


def render_arrays(template: FlareTemplate, clean: np.ndarray | None, width: int, height: int,
                  seed: int, options: GenOptions, keep_flare: bool = True) -> Rendered:
    """Render one sample from an already-loaded source (or None for black).

    Without ``keep_flare``, for the paper layout with a linear composite (or
    on black), the image comes straight from the canvas in one pass and
    ``flare`` is None: the same bytes, without the float layer.
    """
    lights = plan_light_sources(seed, options, width, height, clean)
    specs = [light_spec(template, ls, lamp, options.color_mode) for ls, _, lamp in lights]
    flares = [(spec, origin) for spec, (_, origin, _) in zip(specs, lights)]
    fused = (not keep_flare and not options.layered and options.layout == "paper"
             and (clean is None or options.mode == "linear"))
    if fused:
        canvas = render_canvas(flares, width, height)
        flare, layers = None, None
        image = canvas.encode_srgb8() if clean is None else canvas.composite_onto(clean)
    else:
        flare, layers = render_sample_flare(flares, width, height, options.layered)
        if options.layout == "flare7k":
            image = None
        else:
            image = encode_srgb8(flare) if clean is None else composite(clean, flare, options.mode)
    gt = clean
    if options.gt_light:
        base = clean if clean is not None else np.zeros((height, width, 3), np.uint8)
        gt = composite(base, layers["source"], options.mode)
    record = {"seed": int(seed), "width": int(width), "height": int(height), "lights": len(lights),
              "light_seeds": [int(ls) for ls, _, _ in lights],
              "origins": [[float(o[0]), float(o[1])] for _, o, _ in lights],
              "fades": [round(light_fade(spec, width, height, origin), 4)
                        for spec, (_, origin, _) in zip(specs, lights)],
              "specs": [s.to_json() for s in specs],
              "composite": options.mode if clean is not None else None}
    if options.origin_mode == "auto":  # the lamp under each light (None: no lamp, random origin)
        record["lamps"] = [lamp.to_json() if lamp is not None else None for _, _, lamp in lights]
    if layers is not None:
        record["layered"] = True
    return Rendered(image=image, clean=clean, flare=flare, record=record, layers=layers, gt=gt)


def render_sample(template: FlareTemplate, sample: Sample, options: GenOptions, size=None) -> Rendered:
    """Render one sample (reads its source). ``size`` (w, h) is for samples on
    black; folder samples take the source's own size."""
    seed = sample_seed(options.seed, sample.key)
    clean = read_rgb8(sample.source) if sample.source is not None else None
    if clean is not None:
        h, w = clean.shape[:2]
    else:
        w, h = size or (options.res_x, options.res_y)
    return render_arrays(template, clean, w, h, seed, options, keep_flare=options.layout != "paper")


def process_sample(template: FlareTemplate, sample: Sample, options: GenOptions, size=None) -> SampleResult:
    """Render and write one sample's files; never raises for bad input or a full disk.

    Unreadable sources give ``error="unreadable"``; an OSError while writing
    gives ``error="write"`` (files already in place are whole: writes are atomic).
    """
    from lfw import __version__
    from lfw.dataset.outputs import sample_files, write_sample

    from lfw.imagelimits import pixel_limit

    try:
        with pixel_limit(options.max_pixels):
            rendered = render_sample(template, sample, options, size)
    except ImageReadError as exc:
        return SampleResult(sample, False, str(exc), error="unreadable")
    files = sample_files(sample, options)
    try:
        write_sample(Path(options.output), files, rendered, options)
    except OSError as exc:  # FileWriteError names the file that failed
        where = getattr(exc, "filename", None) or Path(options.output) / files["input"]
        return SampleResult(sample, False, f"cannot write {where}: {exc.strerror or exc}", error="write")
    record = {"file_name": files["input"]}
    for role, rel in files.items():
        if role != "input":
            record[f"{role}_file_name"] = rel
    record.update({"index": sample.index,
                   "source": os.path.abspath(sample.source) if sample.source is not None else None})
    record.update(rendered.record)
    record.update({"root_seed": int(options.seed), "format": options.fmt, "quality": int(options.quality),
                   "lfw_version": __version__})
    if options.pairs:
        record["flare_encoding"] = "srgb16"
    if options.layout != "paper":
        record["layout"] = options.layout
    if options.gt_light:
        record["gt_light"] = True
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
