"""``metadata.jsonl``: one JSON line per written sample, written by the parent only.

Each line has ``file_name`` (the flared image, relative to the folder, as
Hugging Face ``imagefolder`` expects), ``source``, ``seed``, ``origins``
([x, y] pixels, column then row, one per light), ``specs`` (the full
concrete spec of each light), ``composite``, ``lfw_version`` and the run
settings; with ``--origin auto`` also ``lamps`` (per light the detected lamp
under it, ``x``/``y``/``radius``/``score``/``color``, or null for a random
origin). Lines are appended after the sample's files are in place, each
flushed (one write), so a killed run leaves at most one partial last line;
the log is fsynced when the run ends. A line lost to a power cut (not yet on
disk) only means its sample is rendered again on resume; an fsync a line
would cost 0.4 ms of CPU and up to milliseconds of wall time a sample, and
would not make the images it names durable (they are renamed into place,
not fsynced).
"""
from __future__ import annotations

import json
import os
from pathlib import Path

from lfw.io.images import atomic_write_bytes

LOG_NAME = "metadata.jsonl"


def dumps_record(record: dict) -> str:
    """One log line (no newline): compact, key order kept, floats exact."""
    return json.dumps(record, separators=(",", ":"), allow_nan=False)


def read_log(path: Path) -> tuple[list[dict], bool]:
    """Records of a log -> (records, clean). Missing file -> ([], True).

    A last line without its newline (a killed write) and lines that are not
    JSON objects are dropped; ``clean`` is False when anything was dropped.
    """
    try:
        data = Path(path).read_bytes()
    except FileNotFoundError:
        return [], True
    lines = data.split(b"\n")
    clean = data.endswith(b"\n") or not data
    lines = lines[:-1]  # the part after the last newline is empty or partial
    records = []
    for line in lines:
        if not line.strip():
            clean = False
            continue
        try:
            rec = json.loads(line)
        except ValueError:
            clean = False
            continue
        if isinstance(rec, dict) and isinstance(rec.get("file_name"), str):
            records.append(rec)
        else:
            clean = False
    return records, clean


def write_log(path: Path, records: list[dict]) -> None:
    """Replace the whole log atomically (temp file + rename)."""
    text = "".join(dumps_record(r) + "\n" for r in records)
    atomic_write_bytes(Path(path), text.encode("utf-8"))


def find_record(path: Path, index: int) -> dict:
    """The record of sample ``index`` (its ``index`` field); KeyError if none."""
    records, _ = read_log(path)
    found = [r for r in records if r.get("index") == index]
    if not found:
        have = sorted(r["index"] for r in records if isinstance(r.get("index"), int))
        span = f"{have[0]}..{have[-1]}" if have else "none"
        raise KeyError(f"{path} has no sample with index {index} (indices present: {span})")
    return found[-1]


class MetadataLog:
    """Append-only log: ``append(record)`` writes one line and flushes it; ``close()`` fsyncs."""

    def __init__(self, path: Path):
        self.path = Path(path)
        self._f = open(self.path, "a", encoding="utf-8")  # noqa: SIM115 - held open until close()

    def append(self, record: dict) -> None:
        self._f.write(dumps_record(record) + "\n")
        self._f.flush()

    def close(self) -> None:
        if not self._f.closed:
            try:
                self._f.flush()
                os.fsync(self._f.fileno())
            except OSError:
                pass  # a full or failing disk: what was flushed stays; resume re-checks the files
            finally:
                self._f.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
