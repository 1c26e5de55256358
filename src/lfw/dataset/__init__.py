"""Training datasets at scale: paired outputs, parameter log, resume, parallel and Dask runs.

    from lfw.dataset import generate
    report = generate("photos/", "out/", seed=7, pairs=True, workers=4)

The same settings give the same files whatever ``workers`` or ``scheduler``.
"""
from __future__ import annotations

from pathlib import Path

from lfw.dataset.pipeline import GenReport, RunStopped, run_generation

__all__ = ["GenReport", "RunStopped", "generate", "run_generation"]


def generate(source, output, spec=None, *, seed: int = 0, size=None, pairs: bool = False,
             workers: int | None = None, scheduler: str | None = None, mode: str = "linear",
             fmt: str | None = None, quality: int = 95, outside_image: float = 20.0, origin=None,
             lights=1, color="spec", progress=None, layout: str | None = None, hdr: bool = False,
             components: bool = False, gt_light: bool = False, png_level: int | None = None) -> GenReport:
    """Library form of ``lfw gen``.

    ``source``: a folder of images or an int N (N images on black of
    ``size`` = (width, height) px; default 1920 x 1080, 1440 x 1440 for
    flare7k). ``spec``: a path, preset name or FlareTemplate (default preset).
    ``origin``: ``"random"`` (default), ``"auto"``, ``"centre"`` (the flare7k
    default) or (x, y) pixels. ``lights``: K or (min, max) flares per image.
    ``color``: ``"spec"`` or ``"auto"`` (with ``origin="auto"``: each flare on
    a lamp takes the lamp's halo colour). ``layout``: ``"paper"``, ``"pairs"``
    (= ``pairs=True``) or ``"flare7k"``; ``hdr``, ``components``, ``gt_light``
    add to pairs as the CLI flags do. ``fmt``: ``"jpg"`` or ``"png"`` (default
    png for pairs and flare7k, else jpg). ``png_level``: 0 (stored) to 9, as
    ``--png-level`` (default 0 for pairs, 1 otherwise).
    """
    from lfw.generate import GenOptions, list_source_images, plan_black, plan_folder
    from lfw.pipeline import COLOR_MODES
    from lfw.presets import DEFAULT_PRESET
    from lfw.spec import FlareTemplate, load_spec

    if color not in COLOR_MODES:
        raise ValueError(f"color must be one of {', '.join(COLOR_MODES)}, got {color!r}")
    template = spec if isinstance(spec, FlareTemplate) else load_spec(spec or DEFAULT_PRESET)
    lights = (int(lights), int(lights)) if isinstance(lights, int) else (int(lights[0]), int(lights[1]))
    layout = layout or ("pairs" if pairs else "paper")
    size = size or ((1440, 1440) if layout == "flare7k" else (1920, 1080))
    origin = origin or ("centre" if layout == "flare7k" else "random")
    fmt = "png" if layout == "flare7k" else fmt or ("png" if layout == "pairs" else "jpg")
    fixed = None if isinstance(origin, str) else (float(origin[0]), float(origin[1]))
    options = GenOptions(output=Path(output).absolute(), res_x=size[0], res_y=size[1],
                         outside_image=outside_image, seed=seed, mode=mode, fmt=fmt, quality=quality,
                         origin=fixed, origin_mode="fixed" if fixed else origin, lights=lights,
                         layout=layout, hdr=hdr, components=components, gt_light=gt_light, color_mode=color,
                         png_level=png_level)
    pairs = options.pairs
    if isinstance(source, int):
        samples, run_size = plan_black(source, fmt, pairs), tuple(size)
    else:
        images = [p.absolute() for p in list_source_images(Path(source), regular_only=False)]
        samples, run_size = plan_folder(images, fmt, pairs), None
    return run_generation(template, samples, options, run_size, workers, scheduler, progress)
