"""The log record of a sample (one schema, assembled in one place) and the run fingerprint.

:class:`SampleRecord` is one line of ``metadata.jsonl`` (:mod:`lfw.dataset.metadata`);
its ``run`` is the fingerprint of the run's :class:`RunSettings`: every setting
that changes a sample's pixels or files. Resume keeps a logged sample only
when its fingerprint is the run's (:mod:`lfw.dataset.resume`).
"""
from __future__ import annotations

import hashlib
import json
import os
from dataclasses import dataclass, field, fields

from lfw.pipeline import FlareSample


def _since(default):
    """A setting added after the first runs: it counts only when it is not ``default``,
    so that earlier runs keep their fingerprint."""
    return field(default=default, metadata={"since": default})


@dataclass(frozen=True)
class RunSettings:
    """Every setting that changes a sample's pixels or files (the names are the fingerprint's keys)."""

    spec: dict
    seed: int
    size: list
    mode: str
    fmt: str
    quality: int
    outside: float
    origin_mode: str
    origin: list | None
    lights: list
    pairs: bool = False
    color_mode: str = _since("spec")
    gt_format: str | None = _since(None)
    png_level: int | None = _since(None)
    layout: str | None = _since(None)
    hdr: bool = _since(False)
    components: bool = _since(False)
    gt_light: bool = _since(False)
    visible: bool = _since(False)
    transfer: str = _since("srgb")

    @classmethod
    def of(cls, template, options, size) -> RunSettings:
        """The settings of a run of ``template`` with ``options`` (``size``: on black, else None)."""
        from lfw.spec import template_to_json

        flare, layout = options.flare, options.output_layout
        png = options.png_level if layout.writes_png(options) and options.png_level != layout.png_level else None
        return cls(spec=template_to_json(template), seed=int(options.seed), size=list(size or ()),
                   mode=flare.mode, fmt=options.fmt, quality=int(options.quality),
                   outside=float(flare.outside_image),
                   origin_mode="centre" if flare.origin_mode == "center" else flare.origin_mode,  # as first logged
                   origin=list(flare.origin) if flare.origin is not None else None, lights=list(flare.lights),
                   color_mode=flare.color_mode, png_level=png, hdr=options.hdr, components=options.components,
                   gt_light=options.gt_light, visible=flare.visible, **layout.fingerprint(options))

    def fingerprint(self) -> str:
        """Short hash of the settings (those added later only where they are not their default)."""
        settings = {f.name: getattr(self, f.name) for f in fields(self)
                    if "since" not in f.metadata or getattr(self, f.name) != f.metadata["since"]}
        text = json.dumps(settings, sort_keys=True, default=str)
        return hashlib.sha256(text.encode("utf-8")).hexdigest()[:16]


@dataclass(frozen=True)
class SampleRecord:
    """One sample's line of ``metadata.jsonl``; :meth:`to_json` gives its keys in this order.

    ``files``: role -> path (``input``, the flared image, is ``file_name``; the
    others ``<role>_file_name``); ``index``; ``source`` (absolute path, None on
    black); ``drawn``: the sample's parameters (:meth:`lfw.pipeline.FlareSample.params`,
    then ``composite``, then its ``lamps`` and ``layered``); the run's
    ``root_seed``, ``format``, ``quality`` and ``lfw_version``; the layout's own
    fields (:meth:`~lfw.dataset.layouts.Layout.log_fields`); ``png_level``
    (where a file is a PNG), ``layout`` (but the paper's), ``gt_light`` (when
    set) and ``run``, the run's fingerprint.
    """

    files: dict
    index: int
    source: str | None
    drawn: FlareSample
    composite: str | None
    root_seed: int
    format: str
    quality: int
    lfw_version: str
    layout_fields: dict = field(default_factory=dict)
    png_level: int | None = None
    layout: str | None = None
    gt_light: bool = False
    run: str | None = None

    @classmethod
    def of(cls, sample, files: dict, rendered, options) -> SampleRecord:
        """The record of planned ``sample`` written as ``files`` (the one place records are made)."""
        from lfw.version import __version__

        layout = options.output_layout
        return cls(files=files, index=sample.index,
                   source=os.path.abspath(sample.source) if sample.source is not None else None,
                   drawn=rendered.sample, composite=options.flare.mode if rendered.clean is not None else None,
                   root_seed=int(options.seed), format=options.fmt, quality=int(options.quality),
                   lfw_version=__version__, layout_fields=layout.log_fields(options),
                   png_level=options.png_level if layout.writes_png(options) else None,
                   layout=None if layout.unnamed else layout.name, gt_light=options.gt_light,
                   run=options.run)

    def to_json(self) -> dict:
        """The JSON object of the log line (keys in schema order; unset optional fields left out)."""
        rec: dict = {"file_name": self.files["input"]}
        rec.update({f"{role}_file_name": rel for role, rel in self.files.items() if role != "input"})
        rec.update({"index": self.index, "source": self.source, **self.drawn.params(),
                    "composite": self.composite, **self.drawn.extras(),
                    "root_seed": self.root_seed, "format": self.format, "quality": self.quality,
                    "lfw_version": self.lfw_version, **self.layout_fields})
        optional = {"png_level": self.png_level, "layout": self.layout, "gt_light": self.gt_light or None,
                    "run": self.run}
        rec.update({k: v for k, v in optional.items() if v is not None})
        return rec
