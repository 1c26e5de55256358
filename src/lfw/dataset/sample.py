"""Rendering one planned ``lfw gen`` sample with the products its layout needs."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lfw.dataset.plan import GenOptions, Sample
from lfw.io.images import read_rgb8_and_bytes
from lfw.pipeline import FlareSample, RenderedSample, draw_sample, render_sample
from lfw.spec import FlareTemplate, sample_seed


@dataclass
class Rendered:
    """One rendered ``lfw gen`` sample: ``out`` what :func:`lfw.pipeline.render_sample`
    made (``image`` None for layouts without a flared image, ``flare`` None when the
    layout does not keep it), ``clean`` the source uint8 RGB (None on black) and
    ``gt_file`` (suffix, bytes): the source file itself where it stands as a file of
    the sample (:meth:`lfw.dataset.layouts.Layout.gt_file`), else None."""

    out: RenderedSample
    clean: np.ndarray | None = None
    gt_file: tuple[str, bytes] | None = None

    @property
    def sample(self) -> FlareSample:
        return self.out.sample


def render_arrays(template: FlareTemplate, clean: np.ndarray | None, width: int, height: int,
                  seed: int, options: GenOptions, source_file: bytes | None = None) -> Rendered:
    """Render one sample from an already-loaded source (or None for black), through
    :mod:`lfw.pipeline`, as the run's layout asks (:meth:`~lfw.dataset.layouts.Layout.request`).

    ``source_file``: the bytes ``clean`` was decoded from (a layout may copy them).
    """
    layout = options.output_layout
    sample = draw_sample(template, seed, width, height, options.flare, clean, layered=layout.layered(options))
    out = render_sample(sample, clean, layout.request(options))
    # a source file stands for a file of the sample only where the target is the source (no sensor noise)
    copy = layout.gt_file(options, source_file) if out.gt is clean else None
    return Rendered(out=out, clean=clean, gt_file=copy)


def render_planned(template: FlareTemplate, sample: Sample, options: GenOptions, size=None) -> Rendered:
    """Render a planned sample (reads its source). ``size`` (w, h) is for samples on
    black; folder samples take the source's own size."""
    seed = sample_seed(options.seed, sample.key)
    clean = data = None
    if sample.source is not None:  # read once: decoded, and copied where the layout can
        clean, data = read_rgb8_and_bytes(sample.source)
        h, w = clean.shape[:2]
    else:
        w, h = size or (options.res_x, options.res_y)
    return render_arrays(template, clean, w, h, seed, options, source_file=data)
