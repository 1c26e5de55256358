"""Training datasets at scale: paired outputs, parameter log, resume, parallel and Dask runs.

    from lfw.dataset import generate
    report = generate("photos/", "out/", seed=7, pairs=True, workers=4)

The same settings give the same files whatever ``workers`` or ``scheduler``.
"""
from __future__ import annotations

from pathlib import Path

from lfw.dataset.pipeline import GenReport, RunStopped, run_generation
from lfw.dataset.plan import GenOptions
from lfw.options import FlareOptions

__all__ = ["GenReport", "RunStopped", "generate", "run_generation"]


def generate(source, output, spec=None, *, seed: int = 0, size=None, pairs: bool = False,
             workers: int | None = None, scheduler: str | None = None, mode: str = FlareOptions.mode,
             fmt: str | None = None, quality: int = GenOptions.quality,
             outside_image: float = FlareOptions.outside_image, origin=None, lights=FlareOptions.lights,
             color: str = FlareOptions.color_mode, progress=None, layout: str | None = None, hdr: bool = False,
             components: bool = False, gt_light: bool = False, png_level: int | None = None,
             visible: bool = False, transfer: str = "srgb", shard_size: int | None = None) -> GenReport:
    """Library form of ``lfw gen``.

    ``source``: a folder of images or an int N (N images on black of
    ``size`` = (width, height) px; default the layout's: 1920 x 1080, 1440 x
    1440 for flare7k). ``spec``: a path, preset name or FlareTemplate
    (default preset). ``origin``: ``"random"``, ``"auto"``, ``"center"``
    (``"centre"``) or (x, y) pixels (default the layout's: random, center
    for flare7k). ``lights``: K or (min, max) flares per image. ``color``:
    ``"spec"`` or ``"auto"`` (with ``origin="auto"``: each flare on a lamp
    takes the lamp's halo colour); these as :class:`lfw.options.FlareOptions`.
    ``layout``: a name of :data:`lfw.dataset.layouts.LAYOUTS` (``"paper"``,
    ``"pairs"`` = ``pairs=True``, ``"flare7k"``, ``"webdataset"``); ``hdr``, ``components``,
    ``gt_light`` add to pairs as the CLI flags do. ``fmt``: ``"jpg"`` or
    ``"png"`` (default the layout's: png for pairs and flare7k, else jpg).
    ``png_level``: 0 (stored) to 9, as ``--png-level`` (default the layout's:
    0 for pairs, 1 otherwise). ``visible``, ``transfer`` (flare7k) and
    ``shard_size`` (webdataset) as ``--visible``, ``--transfer``, ``--shard-size``.
    Bad values raise :class:`lfw.options.OptionError` (a ValueError).
    """
    from lfw.dataset.plan import gen_options, list_source_images, plan_black, plan_folder
    from lfw.presets import DEFAULT_PRESET
    from lfw.spec import FlareTemplate, load_spec

    folder = None if isinstance(source, int) else Path(source)
    options = gen_options(output, layout=layout, pairs=pairs, size=size, fmt=fmt, quality=quality,
                          png_level=png_level, hdr=hdr, components=components, gt_light=gt_light, origin=origin,
                          lights=lights, color=color, mode=mode, outside_image=outside_image, seed=seed,
                          source=folder, visible=visible, transfer=transfer, shard_size=shard_size)
    template = spec if isinstance(spec, FlareTemplate) else load_spec(spec or DEFAULT_PRESET)
    if folder is None:
        samples, run_size = plan_black(source, options), (options.res_x, options.res_y)
    else:
        images = [p.absolute() for p in list_source_images(folder, regular_only=False)]
        samples, run_size = plan_folder(images, options), None
    return run_generation(template, samples, options, run_size, workers, scheduler, progress)
