"""``lfw gen`` planning: the run's options (checked once) and which images a run makes.

A sample's pixels depend only on (root seed, sample key, spec, source,
options): the key is the source file name for folder runs and the index for
runs on black, so outputs are identical in any order, split or machine. The
sample seed is ``sample_seed(root_seed, key)``; what is drawn from it, and
how, is :mod:`lfw.pipeline` (shared by every caller); what a layout writes
is its module in :mod:`lfw.dataset.layouts`.
"""
from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path

from lfw.dataset.layouts import DEFAULT_LAYOUT, LAYOUTS, Layout, get_layout
from lfw.io.images import IMAGE_SUFFIXES, JPEG_MAX_SIDE, PNG_LEVELS
from lfw.options import FlareOptions, OptionError

__all__ = ["GenOptions", "Sample", "gen_options", "list_source_images", "parse_png_level", "plan_black",
           "plan_folder", "same_folder", "unique_stems"]


@dataclass(frozen=True)
class GenOptions:
    """Settings shared by every sample of a run (picklable; sent to workers).

    ``flare``: how lights are drawn and composited (:class:`lfw.options.FlareOptions`).
    ``layout``: the name of an output layout (:data:`lfw.dataset.layouts.LAYOUTS`);
    ``hdr``, ``components``, ``gt_light`` add files to it where it takes them.
    ``fmt``/``quality``: the flared image's format and JPEG quality.
    ``png_level``: the PNG files' compression, 0 (stored: fastest, largest)
    to 9 (zlib; see :func:`lfw.io.images.png_params`).
    ``max_pixels``: the image-size limit in the workers (None: their own
    default, see :mod:`lfw.io.limits`). ``transfer``: the 8-bit curve of a flare
    library (:mod:`lfw.color.transfer`; ``flare7k``); ``shard_size``: samples per
    tar shard (``webdataset``; None: its default). Build it with :func:`gen_options`.
    """

    output: Path = Path()
    res_x: int = 1920
    res_y: int = 1080
    seed: int = 0
    flare: FlareOptions = field(default_factory=FlareOptions)
    layout: str = DEFAULT_LAYOUT
    fmt: str = "jpg"
    quality: int = 95
    hdr: bool = False
    components: bool = False
    gt_light: bool = False
    png_level: int = 1
    max_pixels: int | None = None
    transfer: str = "srgb"
    shard_size: int | None = None
    run: str | None = None  # the run's fingerprint (set by the runner, logged with every sample)

    @property
    def output_layout(self) -> Layout:
        """The layout module's object (:class:`lfw.dataset.layouts.Layout`)."""
        return LAYOUTS[self.layout]

    @property
    def layered(self) -> bool:
        """True when a sample needs its flare split by component (one layered render)."""
        return self.output_layout.layered(self)


def parse_png_level(value) -> int | None:
    """``png_level``: an integer 0-9 (or its text), None for the layout's default."""
    if value is None:
        return None
    level = value
    if isinstance(value, str):
        level = int(value.strip()) if value.strip().isdigit() else None
    if isinstance(level, bool) or not isinstance(level, int) or level not in PNG_LEVELS:
        raise OptionError("png_level", f"must be an integer from 0 (stored, fastest) to 9 (smallest), got {value!r}")
    return level


def resolve_layout(layout: str | None, pairs: bool) -> Layout:
    """The layout from ``layout`` and the ``pairs`` shorthand (``pairs=True`` is ``layout="pairs"``)."""
    name = layout or ("pairs" if pairs else DEFAULT_LAYOUT)
    if pairs and name != "pairs":
        raise OptionError("pairs", f"is {{layout}} pairs; it cannot be combined with {{layout}} {name}")
    return get_layout(name)


def gen_options(output, *, layout: str | None = None, pairs: bool = False, size=None, fmt: str | None = None,
                quality: int = GenOptions.quality, png_level=None, hdr: bool = False, components: bool = False,
                gt_light: bool = False, origin=None, lights=FlareOptions.lights, color: str = FlareOptions.color_mode,
                mode: str = FlareOptions.mode, outside_image: float = FlareOptions.outside_image, seed: int = 0,
                max_pixels: int | None = None, source=None, visible: bool = False, transfer: str = "srgb",
                shard_size: int | None = None) -> GenOptions:
    """The run's options from user values, with the layout's defaults where a value is None:
    ``size`` (width, height; either may be None), ``origin``, ``fmt``, ``png_level``. ``source``: the folder
    the run flares (None: samples on black). :class:`~lfw.options.OptionError` on the first
    bad value or pair of values that do not go together."""
    chosen = resolve_layout(layout, pairs)
    flare = FlareOptions.parse(lights=lights, origin=chosen.origin if origin is None else origin,
                               outside_image=outside_image, color=color, mode=mode, visible=visible)
    if isinstance(quality, bool) or not isinstance(quality, int) or not 1 <= quality <= 100:
        raise OptionError("quality", f"must be between 1 and 100, got {quality}")
    width, height = (w or d for w, d in zip(size or (None, None), chosen.size))
    level = parse_png_level(png_level)
    options = GenOptions(output=Path(output).absolute(), res_x=int(width),
                         res_y=int(height), seed=int(seed), flare=flare, layout=chosen.name,
                         fmt=fmt or chosen.formats[0], quality=quality, hdr=bool(hdr), components=bool(components),
                         gt_light=bool(gt_light), png_level=chosen.png_level if level is None else level,
                         max_pixels=max_pixels, transfer=transfer, shard_size=shard_size)
    chosen.check(options, source)
    if source is None and options.fmt == "jpg" and max(options.res_x, options.res_y) > JPEG_MAX_SIDE:
        raise OptionError("fmt", f"jpg holds at most {JPEG_MAX_SIDE} px a side and the images are "
                                 f"{options.res_x}x{options.res_y} px: use png")
    return options


@dataclass
class Sample:
    """One output image: its key (for the seed), source (None = black) and file name."""

    index: int
    key: object
    source: Path | None
    out_name: str


def list_source_images(folder: Path, regular_only: bool = True) -> list[Path]:
    """Images in ``folder`` (.png/.jpg/.jpeg/.bmp, any letter case), sorted by name.

    ``regular_only=False`` also lists entries with an image suffix that are
    not regular files (a folder ``x.jpg``, a FIFO, a link to a device), so
    that ``lfw gen`` can report them as skipped instead of ignoring them;
    reading one fails with :class:`~lfw.io.images.ImageReadError` (it never blocks).
    """
    entries = (p for p in folder.iterdir() if p.suffix.lower() in IMAGE_SUFFIXES)
    return sorted(p for p in entries if not regular_only or p.is_file())


def plan_folder(images: list[Path], options: GenOptions) -> list[Sample]:
    """One sample per source, named by the layout (``<stem>_lf.<fmt>``, or ``<stem>.<fmt>`` for
    pairs), with the stems of :func:`unique_stems`: every source its own files."""
    layout = options.output_layout
    return [Sample(i, p.name, p, layout.out_name(stem, options.fmt))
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


def plan_black(count: int, options: GenOptions) -> list[Sample]:
    """``count`` samples on black, keys 0..count-1, files ``lf_0000.<fmt>`` ..."""
    width = max(4, len(str(max(0, count - 1))))
    return [Sample(i, i, None, f"lf_{i:0{width}d}.{options.fmt}") for i in range(count)]


def same_folder(a: Path, b: Path) -> bool:
    try:
        return a.exists() and b.exists() and os.path.samefile(a, b)
    except OSError:
        return False
