"""``lfw gen`` samples: the run's options, which images a run makes, and rendering one.

A sample's pixels depend only on (root seed, sample key, spec, source,
options): the key is the source file name for folder runs and the index for
runs on black, so outputs are identical in any order, split or machine. The
sample seed is ``sample_seed(root_seed, key)``; what is drawn from it, and
how, is :mod:`lfw.pipeline` (shared by every caller). Writing the files is
the dataset runner's (:mod:`lfw.dataset.worker`).
"""
from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from lfw.io.images import IMAGE_SUFFIXES, PNG_LEVELS, exact_copy_suffix, read_rgb8_and_bytes
from lfw.pipeline import RenderedSample, SampleOptions, draw_sample, render_sample as render_drawn
from lfw.spec import FlareTemplate, sample_seed

__all__ = ["LAYOUTS", "GenOptions", "Rendered", "Sample", "default_png_level", "list_source_images",
           "plan_black", "plan_folder", "render_arrays", "render_sample", "same_folder", "unique_stems"]

LAYOUTS = ("paper", "pairs", "flare7k")


@dataclass
class GenOptions:
    """Settings shared by every sample of a run (picklable; sent to workers).

    ``origin_mode``, ``origin``, ``lights``, ``outside_image`` and
    ``color_mode`` are how lights are drawn (:class:`lfw.pipeline.SampleOptions`;
    ``centre`` is the flare7k default). ``layout``: ``paper`` (one image per
    sample), ``pairs`` (input/gt/flare/mask; ``pairs=True`` is the same) or
    ``flare7k`` (a Flare7K++ flare library). With pairs: ``hdr`` adds
    flare_hdr/ (OpenEXR), ``components`` adds light/, scatter/ and reflect/,
    ``gt_light`` keeps the light source in gt/.
    ``png_level``: the PNG files' compression, 0 (stored: fastest, largest)
    to 9 (zlib; see :func:`lfw.io.images.png_params`); None: 0 for pairs (the
    files that make them slow: input, gt, flare, components), 1 otherwise;
    ``mask/`` is always compressed (tiny, cheap).
    ``max_pixels``: the image-size limit in the workers (None: their own
    default, see :mod:`lfw.io.limits`).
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
    png_level: int | None = None

    def __post_init__(self):
        if self.layout not in LAYOUTS:
            raise ValueError(f"layout must be one of {', '.join(LAYOUTS)}, got {self.layout!r}")
        if self.pairs and self.layout == "paper":
            self.layout = "pairs"
        self.pairs = self.layout == "pairs"
        if self.png_level is None:
            self.png_level = default_png_level(self.layout)
        if isinstance(self.png_level, bool) or self.png_level not in PNG_LEVELS:
            raise ValueError(f"png_level must be an integer 0-9, got {self.png_level!r}")
        self.png_level = int(self.png_level)

    def sampling(self) -> SampleOptions:
        """The options :func:`lfw.pipeline.draw_sample` needs."""
        return SampleOptions(origin_mode=self.origin_mode, origin=self.origin, lights=tuple(self.lights),
                             outside_image=self.outside_image, color_mode=self.color_mode)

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


def default_png_level(layout: str) -> int:
    """The PNG level of a layout when none is given: 0 (stored) for pairs, 1 otherwise."""
    return 0 if layout == "pairs" else 1


@dataclass
class Rendered(RenderedSample):
    """A :class:`lfw.pipeline.RenderedSample` (``image``, ``flare``, ``layers``,
    ``gt``: its fields, as there) with what ``lfw gen`` writes besides:
    ``clean`` the source uint8 RGB (None on black), ``record`` the sample's
    log parameters, and ``gt_file`` (suffix, bytes): the source file itself
    when it can stand as gt/ (:func:`lfw.io.images.exact_copy_suffix`; pairs
    without ``gt_light``), else None. ``image`` is None for the flare7k layout
    (no flared image), ``flare`` None when not asked for (``keep_flare=False``)."""

    sample: object = None
    flare: np.ndarray | None = None
    clean: np.ndarray | None = None
    record: dict = field(default_factory=dict)
    gt_file: tuple[str, bytes] | None = None


def list_source_images(folder: Path, regular_only: bool = True) -> list[Path]:
    """Images in ``folder`` (.png/.jpg/.jpeg/.bmp, any letter case), sorted by name.

    ``regular_only=False`` also lists entries with an image suffix that are
    not regular files (a folder ``x.jpg``, a FIFO, a link to a device), so
    that ``lfw gen`` can report them as skipped instead of ignoring them;
    reading one fails with :class:`~lfw.io.images.ImageReadError` (it never blocks).
    """
    entries = (p for p in folder.iterdir() if p.suffix.lower() in IMAGE_SUFFIXES)
    return sorted(p for p in entries if not regular_only or p.is_file())


def plan_folder(images: list[Path], fmt: str, pairs: bool = False) -> list[Sample]:
    """One sample per source; output ``<stem>_lf.<fmt>`` (``<stem>.<fmt>`` with pairs),
    with the stems of :func:`unique_stems`: every source its own files."""
    return [Sample(i, p.name, p, f"{stem}.{fmt}" if pairs else f"{stem}_lf.{fmt}")
            for i, (p, stem) in enumerate(zip(images, unique_stems(images)))]


def unique_stems(images: list[Path]) -> list[str]:
    """An output stem per source, different for every source (compared ignoring
    letter case, for case-insensitive filesystems), the same for the same names.

    A source keeps its stem where no other source shares it; sources sharing
    a stem (a.png, a.jpg) add their suffix (``a_png``, ``a_jpg``); a name
    still taken (by a source called ``a_jpg.png``, or by b.JPG next to b.jpg)
    gets ``_2``, ``_3``... in name order. Hidden sources (``.x.jpg``) lose
    the leading dots, so their outputs are not hidden (``x_lf.jpg``).
    """
    bases = [p.stem.lstrip(".") or "image" for p in images]
    counts: dict[str, int] = {}
    for b in bases:
        counts[b.casefold()] = counts.get(b.casefold(), 0) + 1
    stems: list[str | None] = [b if counts[b.casefold()] == 1 else None for b in bases]
    taken = {s.casefold() for s in stems if s is not None}
    for i, p in enumerate(images):
        if stems[i] is not None:
            continue
        want = f"{bases[i]}_{p.suffix.lstrip('.').lower()}"
        stem, n = want, 1
        while stem.casefold() in taken:
            n += 1
            stem = f"{want}_{n}"
        taken.add(stem.casefold())
        stems[i] = stem
    return [s for s in stems if s is not None]


def plan_black(count: int, fmt: str, pairs: bool = False) -> list[Sample]:
    """``count`` samples on black, keys 0..count-1, files ``lf_0000.<fmt>`` ..."""
    width = max(4, len(str(max(0, count - 1))))
    return [Sample(i, i, None, f"lf_{i:0{width}d}.{fmt}") for i in range(count)]


def render_arrays(template: FlareTemplate, clean: np.ndarray | None, width: int, height: int,
                  seed: int, options: GenOptions, keep_flare: bool = True, source_file: bytes | None = None,
                  workspace=None) -> Rendered:
    """Render one sample from an already-loaded source (or None for black), through
    :mod:`lfw.pipeline`, with the products the run's layout needs.

    Without ``keep_flare``, with a linear composite (or on black), the image
    comes straight from the canvas in one pass and ``flare`` is None: the
    same bytes, without the float layer; with pairs that pass also makes the
    flare/ codes and mask/ (``flare16``).
    ``source_file``: the bytes ``clean`` was decoded from (pairs copy them to
    gt/ where they can stand for it). ``workspace``: see :func:`lfw.pipeline.render_sample`.
    """
    sample = draw_sample(template, seed, width, height, options.sampling(), clean, layered=options.layered)
    out = render_drawn(sample, clean, options.mode, image=options.layout != "flare7k",
                       gt_light=options.gt_light, keep_flare=keep_flare,
                       flare16=("stored" if options.png_level == 0 else "array") if options.pairs else None,
                       workspace=workspace)
    record = sample.record()
    tail = {k: record.pop(k) for k in ("lamps", "layered") if k in record}
    record["composite"] = options.mode if clean is not None else None
    record.update(tail)
    gt_file = None
    if options.pairs and not options.gt_light and source_file is not None and out.gt is clean:
        suffix = exact_copy_suffix(source_file)
        gt_file = (suffix, source_file) if suffix else None
    return Rendered(sample=sample, image=out.image, flare=out.flare, layers=out.layers, gt=out.gt,
                    clean=clean, record=record, gt_file=gt_file, flare16=out.flare16)


def render_sample(template: FlareTemplate, sample: Sample, options: GenOptions, size=None,
                  workspace=None) -> Rendered:
    """Render one sample (reads its source). ``size`` (w, h) is for samples on
    black; folder samples take the source's own size. ``workspace``: see
    :func:`lfw.pipeline.render_sample`."""
    seed = sample_seed(options.seed, sample.key)
    clean = data = None
    if sample.source is not None:  # read once: decoded, and copied to gt/ where it can be
        clean, data = read_rgb8_and_bytes(sample.source)
        h, w = clean.shape[:2]
    else:
        w, h = size or (options.res_x, options.res_y)
    return render_arrays(template, clean, w, h, seed, options, keep_flare=options.layout == "flare7k" or options.hdr,
                         source_file=data, workspace=workspace)


def same_folder(a: Path, b: Path) -> bool:
    try:
        return a.exists() and b.exists() and os.path.samefile(a, b)
    except OSError:
        return False
