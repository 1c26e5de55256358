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
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from lfw.imageio import IMAGE_SUFFIXES, read_rgb8
from lfw.pipeline import SampleOptions, draw_sample, render_sample as render_drawn
from lfw.spec import FlareTemplate, sample_seed

__all__ = ["LAYOUTS", "GenOptions", "Rendered", "Sample", "list_source_images",
           "plan_black", "plan_folder", "render_arrays", "render_sample", "same_folder"]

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


def render_arrays(template: FlareTemplate, clean: np.ndarray | None, width: int, height: int,
                  seed: int, options: GenOptions, keep_flare: bool = True) -> Rendered:
    """Render one sample from an already-loaded source (or None for black), through
    :mod:`lfw.pipeline`, with the products the run's layout needs.

    Without ``keep_flare``, for the paper layout with a linear composite (or
    on black), the image comes straight from the canvas in one pass and
    ``flare`` is None: the same bytes, without the float layer.
    """
    sample = draw_sample(template, seed, width, height, options.sampling(), clean, layered=options.layered)
    out = render_drawn(sample, clean, options.mode, image=options.layout != "flare7k",
                       gt_light=options.gt_light, keep_flare=keep_flare)
    record = sample.record()
    tail = {k: record.pop(k) for k in ("lamps", "layered") if k in record}
    record["composite"] = options.mode if clean is not None else None
    record.update(tail)
    return Rendered(image=out.image, clean=clean, flare=out.flare, record=record, layers=out.layers,
                    gt=out.gt if options.gt_light else clean)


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


def same_folder(a: Path, b: Path) -> bool:
    try:
        return a.exists() and b.exists() and os.path.samefile(a, b)
    except OSError:
        return False
