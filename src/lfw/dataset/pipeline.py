"""A whole ``lfw gen`` run: resume, execute, log, report."""
from __future__ import annotations

import dataclasses
import threading
import time
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass, field
from pathlib import Path

from lfw.dataset.lock import OutputLock
from lfw.dataset.metadata import LOG_NAME, MetadataLog, read_log, write_log
from lfw.dataset.outputs import make_folders, sample_files
from lfw.dataset.resume import prepare_resume, run_fingerprint
from lfw.dataset.runner import run_samples


class RunStopped(OSError):
    """Writing an output failed (disk full, unwritable): the run stopped; ``report`` says what was kept."""

    def __init__(self, message: str, report: GenReport):
        super().__init__(message)
        self.report = report


@dataclass
class GenReport:
    """What a run did: images ``written`` now, ``kept`` from before, ``skipped`` sources,
    ``faded``: images written whose every light the border fade put out (no flare);
    ``stale_lock``: the lock record of a killed run whose folder this run took over."""

    output: Path
    seed: int
    total: int
    written: int = 0
    kept: int = 0
    skipped: list[str] = field(default_factory=list)
    elapsed: float = 0.0
    faded: int = 0
    stale_lock: dict | None = None

    @property
    def rate(self) -> float:
        """Images written per second of this run."""
        return self.written / self.elapsed if self.elapsed > 0 else 0.0


def run_generation(template, samples: list, options, size=None, workers: int | None = None,
                   scheduler: str | None = None, progress=None) -> GenReport:
    """Render every sample not already present in ``options.output``.

    ``progress(total, initial)`` may return a bar with ``update(n)`` and
    ``close()`` (e.g. ``tqdm``). Unreadable sources (broken, not regular
    files, over the pixel limit) are skipped and listed in ``report.skipped``;
    a ``size`` over the pixel limit raises OutputTooLarge before anything
    is written; another live run writing into ``options.output`` raises
    :class:`~lfw.dataset.lock.OutputLocked` (nothing touched); an OSError writing files or the log raises
    :class:`RunStopped` after closing the log (everything logged is whole).
    """
    from lfw.io.limits import check_output_size, max_pixels
    from lfw.pipeline import resolve_template

    template = resolve_template(template)  # paths looked up once, here, not in every worker sample

    if options.max_pixels is None:  # workers (other processes, other machines) use this process's limit
        options = dataclasses.replace(options, max_pixels=max_pixels())
    if size is not None:
        check_output_size(size[0], size[1], f"the image size {size[0]}x{size[1]}")
    output = Path(options.output)
    output.mkdir(parents=True, exist_ok=True)
    with OutputLock(output) as lock:  # OutputLocked while another run writes here
        report = _run_locked(template, samples, options, size, workers, scheduler, progress, output)
        report.stale_lock = lock.stale
    return report


def _run_locked(template, samples, options, size, workers, scheduler, progress, output) -> GenReport:
    if options.output_layout.sharded:
        return _run_sharded(template, samples, options, size, workers, scheduler, progress)
    if samples:
        make_folders(output, sample_files(samples[0], options))
    fingerprint = run_fingerprint(template, options, size)
    options = dataclasses.replace(options, run=fingerprint)  # logged by the workers with every sample
    todo, _ = prepare_resume(output, samples, options, fingerprint)
    report = GenReport(output=output, seed=options.seed, total=len(samples),
                       kept=len(samples) - len(todo))
    bar = progress(len(samples), report.kept) if progress else None
    start = time.perf_counter()
    try:
        with MetadataLog(output / LOG_NAME) as log:
            halt = threading.Event()  # set at the first failure: samples already rendering still get logged
            results = run_samples(template, todo, options, size, workers, scheduler, halt)
            try:
                stop = _log_results(results, log, report, bar, halt)
            except BrokenProcessPool:
                stop = ("a worker process died (out of memory? in a script, call lfw from under "
                        "`if __name__ == \"__main__\":`)")
            finally:
                results.close()
    finally:
        if bar is not None:
            bar.close()
        report.elapsed = time.perf_counter() - start
    if stop:
        raise RunStopped(stop, report)
    _sort_log(output / LOG_NAME)
    return report


def _log_results(results, log: MetadataLog, report: GenReport, bar, halt: threading.Event) -> str | None:
    """Log each written sample and count it in ``report``; -> why the run must stop, or None.

    At the first failure ``halt`` is set (no new sample starts) and the samples already
    rendering are still logged, so every finished sample on disk has its log line."""
    stop, log_broken = None, False
    for result in results:
        if result.ok:
            if log_broken:
                continue
            try:
                log.append(result.record)
            except OSError as exc:
                stop = stop or f"cannot write {log.path}: {exc.strerror or exc}"
                log_broken = True
                halt.set()
                continue
            report.written += 1
            report.faded += faded(result.record)
        elif result.error == "unreadable":
            report.skipped.append(result.message)
        else:
            stop = stop or result.message
            halt.set()
            continue
        if bar is not None:
            bar.update(1)
    return stop


def faded(record: dict) -> bool:
    """True when every light of a logged sample was put out by the border fade (no flare)."""
    fades = record.get("fades") or []
    return bool(fades) and not any(fades)


def _run_sharded(template, samples, options, size, workers, scheduler, progress) -> GenReport:
    """:func:`run_generation` for a layout of tar shards (:mod:`lfw.dataset.shards`)."""
    from lfw.dataset.shards import run_shard_generation
    fingerprint = run_fingerprint(template, options, size)
    options = dataclasses.replace(options, run=fingerprint)
    report = GenReport(output=Path(options.output), seed=options.seed, total=len(samples))
    stop = run_shard_generation(template, samples, options, size, workers, scheduler, fingerprint, report,
                                progress)
    if stop:
        raise RunStopped(stop, report)
    return report


def _sort_log(path: Path) -> None:
    """Rewrite the finished log in file-name order (same bytes for any worker count)."""
    records, _ = read_log(path)
    by_name = {r["file_name"]: r for r in records}
    ordered = [by_name[k] for k in sorted(by_name)]
    if ordered != records:
        try:
            write_log(path, ordered)
        except OSError:
            pass  # the unsorted log is still complete and valid
