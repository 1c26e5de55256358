"""Resuming a run: clean stale temp files, trust only logged samples whose files exist.

On start: ``.*.tmp`` files left by a killed write are removed; the log drops
a partial last line, lines whose files are missing, and lines of the same
sample made with other settings (another ``run`` fingerprint). A sample with
files but no log line counts as missing and is rendered again.
"""
from __future__ import annotations

import os
from pathlib import Path

from lfw.dataset.metadata import LOG_NAME, read_log, write_log
from lfw.dataset.outputs import ALL_FOLDERS, files_present, sample_files
from lfw.dataset.record import RunSettings


def run_fingerprint(template, options, size) -> str:
    """Short hash of every setting that changes a sample's pixels or files (:class:`RunSettings`)."""
    return RunSettings.of(template, options, size).fingerprint()


def clean_temp_files(output: Path) -> int:
    """Remove ``.*.tmp`` files (killed atomic writes) from the output folder and its subfolders."""
    removed = 0
    if not output.is_dir():
        return 0
    with os.scandir(output) as it:  # d_type: no stat per file, even with 100 000 images
        subfolders = [Path(e.path) for e in it if e.is_dir(follow_symlinks=False)]
    folders = dict.fromkeys([output] + subfolders + [output / n for n in ALL_FOLDERS])
    for folder in folders:
        if not folder.is_dir():
            continue
        for p in folder.glob(".*.tmp"):
            try:
                p.unlink()
                removed += 1
            except OSError:
                pass
    return removed


def previous_root_seed(output: Path) -> int | None:
    """Root seed of the run logged in ``output`` (to resume without --seed), or None."""
    records, _ = read_log(Path(output) / LOG_NAME)
    for rec in records:
        if isinstance(rec.get("root_seed"), int):
            return rec["root_seed"]
    return None


def prepare_resume(output: Path, samples: list, options, fingerprint: str) -> tuple[list, list[dict]]:
    """-> (samples still to render, records kept). Rewrites the log if it changed."""
    output = Path(output)
    clean_temp_files(output)
    log_path = output / LOG_NAME
    records, clean = read_log(log_path)
    planned = {sample_files(s, options)["input"]: s for s in samples}
    kept: dict[str, dict] = {}
    for rec in records:
        name = rec["file_name"]
        if not files_present(output, rec):
            continue
        if name in planned and rec.get("run") != fingerprint:
            continue
        kept[name] = rec  # a later line for the same file wins
    done = {name for name in kept if name in planned}
    todo = [s for s in samples if sample_files(s, options)["input"] not in done]
    kept_records = sorted(kept.values(), key=lambda r: r["file_name"])
    if not clean or len(kept_records) != len(records) or not log_path.exists():
        write_log(log_path, kept_records)
    return todo, kept_records
