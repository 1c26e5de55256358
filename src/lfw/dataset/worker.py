"""One ``lfw gen`` sample in a worker: render it (through :mod:`lfw.pipeline`) and write its files."""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from lfw.dataset.outputs import sample_files, write_sample
from lfw.dataset.plan import GenOptions, Sample
from lfw.dataset.record import SampleRecord
from lfw.dataset.sample import render_planned
from lfw.io.images import ImageReadError
from lfw.spec import FlareTemplate


@dataclass
class SampleResult:
    """What a worker sends back: ``ok`` with the log record (:meth:`SampleRecord.to_json`), or an ``error``.

    ``error`` is ``"unreadable"`` (source skipped) or ``"write"`` (OSError
    writing an output: the run must stop).
    """

    sample: Sample
    ok: bool
    message: str = ""
    record: dict = field(default_factory=dict)
    error: str | None = None


def process_sample(template: FlareTemplate, sample: Sample, options: GenOptions, size=None) -> SampleResult:
    """Render and write one sample's files; never raises for bad input or a full disk.

    Unreadable sources give ``error="unreadable"``; an OSError while writing
    gives ``error="write"`` (files already in place are whole: writes are atomic).
    """
    from lfw.io.limits import pixel_limit

    try:
        with pixel_limit(options.max_pixels):
            rendered = render_planned(template, sample, options, size)
    except ImageReadError as exc:
        return SampleResult(sample, False, str(exc), error="unreadable")
    files = sample_files(sample, options, rendered.gt_file[0] if rendered.gt_file else ".png")
    try:
        write_sample(Path(options.output), files, rendered, options)
    except OSError as exc:  # FileWriteError names the file that failed
        where = getattr(exc, "filename", None) or Path(options.output) / files["input"]
        return SampleResult(sample, False, f"cannot write {where}: {exc.strerror or exc}", error="write")
    return SampleResult(sample, True, record=SampleRecord.of(sample, files, rendered, options).to_json())
