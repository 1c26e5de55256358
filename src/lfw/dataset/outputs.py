"""Writing a sample's files and checking they exist; which files they are is its layout's
(:mod:`lfw.dataset.layouts`: one module per ``--layout``, with its folders and encoders).

A sample's files are one set: (path, payload) pairs from :func:`sample_payloads`,
written by :func:`write_sample`, all or none.
"""
from __future__ import annotations

from pathlib import Path

from lfw.io.atomic import Payload, write_file_set
from lfw.dataset.layouts import ALL_FOLDERS

__all__ = ["ALL_FOLDERS", "files_present", "make_folders", "record_files", "sample_files", "sample_payloads",
           "write_sample"]


def sample_files(sample, options, gt_suffix: str = ".png") -> dict[str, str]:
    """Role -> path relative to the output folder (always has ``input``, the flared image).

    ``gt_suffix``: ``.jpg`` where gt/ is a copy of a JPEG source
    (:attr:`lfw.dataset.sample.Rendered.gt_file`), else ``.png``.
    """
    return options.output_layout.files(sample.out_name, options, gt_suffix)


def make_folders(output: Path, files: dict[str, str]) -> None:
    """Create the output folder and the folders of ``files``; OSError if impossible."""
    output.mkdir(parents=True, exist_ok=True)
    for rel in files.values():
        (output / rel).parent.mkdir(parents=True, exist_ok=True)


def sample_payloads(output: Path, files: dict[str, str], rendered, options) -> list[tuple[Path, Payload]]:
    """(path, payload) for every file of a sample (every role of ``files``), ``input`` last.

    A payload is the file's bytes (gt/ copied from the source) or a function
    returning them: each layer is encoded once, when its file is written.
    """
    payloads = options.output_layout.payloads(rendered, options, files)
    roles = [r for r in files if r != "input"] + ["input"]
    return [(output / files[role], payloads[role]) for role in roles]


def write_sample(output: Path, files: dict[str, str], rendered, options) -> None:
    """Write a sample's files as one atomic set: all present, or none.

    Raises :class:`~lfw.io.atomic.FileWriteError` (an OSError) naming the
    file whose write failed; nothing of the sample is left behind.
    """
    write_file_set(sample_payloads(Path(output), files, rendered, options))


def record_files(record: dict) -> list:
    """Every file a log record names: ``file_name`` and each ``*_file_name``."""
    return [record.get("file_name")] + [v for k, v in record.items()
                                        if k.endswith("_file_name") and k != "file_name"]


def files_present(output: Path, record: dict) -> bool:
    """True when every file a log record names exists (the whole set with pairs)."""
    return all(isinstance(n, str) and (output / n).is_file() for n in record_files(record))
