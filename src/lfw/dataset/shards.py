"""``--layout webdataset``: training pairs in tar shards of a fixed sample count.

Shard ``k`` is ``shard-<k:06d>.tar`` and holds samples ``k * shard_size`` to
``(k + 1) * shard_size - 1`` of the run, in order; each sample is one key (its
file stem) with the members ``<key>.input.png`` (the flared image; ``.jpg`` with
``--format jpg``), ``<key>.gt.png|.jpg``, ``<key>.flare.png`` (16-bit sRGB),
``<key>.mask.png``, with ``--hdr`` ``<key>.flare.exr``, with ``--components``
``<key>.light.png``, ``<key>.scatter.png``, ``<key>.reflect.png``, and
``<key>.json`` (the sample's log record): the files of ``--layout pairs``, in
the WebDataset convention. Members carry no time, owner or mode of their own,
so a shard's bytes depend only on its samples.

A shard is one task: a worker renders its samples and writes the tar
atomically (a temporary name, renamed when whole), so a killed run leaves only
whole shards, and running it again writes exactly the missing ones, byte for
byte as the first run would have. ``metadata.jsonl`` is rebuilt from the
shards' records at the end of every run.
"""
from __future__ import annotations

import dataclasses
import hashlib
import io
import json
import tarfile
import time
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from dataclasses import dataclass, field
from pathlib import Path

from lfw.dataset.metadata import LOG_NAME, write_log
from lfw.dataset.outputs import sample_files, sample_payloads

#: shard ``k``'s file name
SHARD_NAME = "shard-{:06d}.tar"
#: the run's settings, checked on resume (a changed run would mix shards)
MANIFEST = "shards.json"
#: pairs role -> member name before the suffix (the HDR flare is ``flare.exr``)
MEMBER_ROLES = {"flare_hdr": "flare"}


class OtherRun(ValueError):
    """The output folder holds shards of a run with other settings."""


@dataclass
class Shard:
    """Shard ``index``: its file name and samples."""

    index: int
    name: str
    samples: list


@dataclass
class ShardResult:
    """What a shard task sends back: its records (in sample order), the sources it
    skipped (unreadable), or the error that stopped it."""

    shard: Shard
    records: list = field(default_factory=list)
    skipped: list = field(default_factory=list)
    error: str | None = None


def plan_shards(samples: list, shard_size: int) -> list[Shard]:
    """The run's samples cut into shards of ``shard_size`` (the last may be smaller)."""
    return [Shard(k, SHARD_NAME.format(k), samples[start:start + shard_size])
            for k, start in enumerate(range(0, len(samples), shard_size))]


def member_names(files: dict[str, str]) -> dict[str, str]:
    """Pairs role -> tar member (``<key>.<role><suffix>``) of one sample's files."""
    key = Path(files["input"]).stem
    return {role: f"{key}.{MEMBER_ROLES.get(role, role)}{Path(rel).suffix}" for role, rel in files.items()}


def _add(tar: tarfile.TarFile, name: str, data: bytes) -> None:
    info = tarfile.TarInfo(name)
    info.size, info.mtime, info.mode, info.uid, info.gid = len(data), 0, 0o644, 0, 0
    info.uname = info.gname = ""
    tar.addfile(info, io.BytesIO(data))


def write_shard(template, shard: Shard, options, size=None) -> ShardResult:
    """Render ``shard``'s samples and write its tar atomically; never raises for bad
    input or a full disk (``error`` says what stopped it; nothing of it is left)."""
    from lfw.dataset.record import SampleRecord
    from lfw.dataset.sample import render_planned
    from lfw.io.atomic import Streamed, atomic_write_bytes
    from lfw.io.images import ImageReadError
    from lfw.io.limits import pixel_limit

    result = ShardResult(shard)

    def write(f) -> None:
        with tarfile.open(fileobj=f, mode="w", format=tarfile.PAX_FORMAT) as tar:
            for sample in shard.samples:
                try:
                    with pixel_limit(options.max_pixels):
                        rendered = render_planned(template, sample, options, size)
                except ImageReadError as exc:
                    result.skipped.append(str(exc))
                    continue
                files = sample_files(sample, options, rendered.gt_file[0] if rendered.gt_file else ".png")
                members = member_names(files)
                named = {r: f"{shard.name}/{m}" for r, m in members.items()}
                record = SampleRecord.of(sample, named, rendered, dataclasses.replace(options, run=None)).to_json()
                record["shard"], record["key"] = shard.name, Path(members["input"]).name.split(".")[0]
                for (_, payload), role in zip(sample_payloads(Path("."), files, rendered, options),
                                                 [r for r in files if r != "input"] + ["input"]):
                    data = payload() if callable(payload) else payload
                    assert not isinstance(data, Streamed)  # a sample's files are bytes or their encoders
                    _add(tar, members[role], bytes(data))
                _add(tar, f"{record['key']}.json", json.dumps(record, sort_keys=True).encode("utf-8"))
                result.records.append(record)

    try:
        atomic_write_bytes(Path(options.output) / shard.name, Streamed(write))
    except OSError as exc:
        where = getattr(exc, "filename", None) or Path(options.output) / shard.name
        result.records, result.error = [], f"cannot write {where}: {exc.strerror or exc}"
    return result


def shard_records(path: Path) -> list[dict]:
    """The sample records (``<key>.json`` members) of a shard, in order."""
    with tarfile.open(path) as tar:
        return [json.loads(_member_bytes(tar, m)) for m in tar if m.name.endswith(".json")]


def _member_bytes(tar: tarfile.TarFile, member: tarfile.TarInfo) -> bytes:
    """A regular member's bytes (b"" for a member that holds none, such as a folder)."""
    f = tar.extractfile(member)
    return f.read() if f is not None else b""


def _dask_shard(template, shard: Shard, options, size) -> ShardResult:
    import cv2
    cv2.setNumThreads(1)
    return write_shard(template, shard, options, size)


def _run_shards(template, shards, options, size, workers, scheduler):
    """Yield a :class:`ShardResult` per shard, as they complete."""
    import os

    from lfw import jit
    from lfw.dataset.runner import _init_worker, _mp_context, _one_cv2_thread, _small_run, connect
    if scheduler:
        from distributed import as_completed
        client = connect(scheduler)
        try:
            remote = client.scatter(template, broadcast=True, hash=False)
            futures = [client.submit(_dask_shard, remote, s, options, size, pure=False) for s in shards]
            for fut in as_completed(futures, loop=client.loop):
                yield fut.result()
        finally:
            client.close()
        return
    count = sum(len(s.samples) for s in shards)
    with _one_cv2_thread():
        if workers <= 1 or len(shards) <= 1:
            with jit.numpy_only(_small_run(count, 1)):
                for shard in shards:
                    yield write_shard(template, shard, options, size)
            return
        workers = min(workers, len(shards))
        ctx = _mp_context()
        forked, small = ctx.get_start_method() == "fork", _small_run(count, workers)
        if forked and not small:
            jit.warm()  # load (or compile) the kernels once, here, for every forked worker
        with ProcessPoolExecutor(max_workers=workers, mp_context=ctx, initializer=_init_worker,
                                 initargs=(template, options, size, not forked, small,
                                           None if ctx.get_start_method() == "forkserver" else os.getpid())) as pool:
            pending = {pool.submit(write_shard, template, s, options, size) for s in shards}
            while pending:
                done, pending = wait(pending, return_when=FIRST_COMPLETED)
                for fut in done:
                    yield fut.result()


def check_manifest(output: Path, settings: dict) -> None:
    """Write the run's manifest, or check that of the run being resumed; :class:`OtherRun`
    when the folder holds shards of other settings."""
    from lfw.io.atomic import atomic_write_bytes
    path = output / MANIFEST
    text = json.dumps(settings, sort_keys=True, indent=1) + "\n"
    if path.is_file():
        try:
            before = json.loads(path.read_text())
        except (OSError, ValueError):
            before = None
        if before != settings:
            raise OtherRun(f"{output} holds shards of another run ({MANIFEST} differs: other spec, seed, "
                             "size, sources or shard size); choose another --output or remove it")
        return
    atomic_write_bytes(path, text.encode("utf-8"))


def run_shard_generation(template, samples: list, options, size, workers, scheduler, fingerprint: str,
                         report, progress=None):
    """Write every missing shard of the run into ``options.output``; fills ``report``.

    Returns the stop message (a write error), or None."""
    from lfw.dataset.resume import clean_temp_files
    from lfw.dataset.runner import default_workers

    output = Path(options.output)
    output.mkdir(parents=True, exist_ok=True)
    clean_temp_files(output)
    from lfw.dataset.layouts.webdataset import SHARD_SIZE
    shard_size = options.shard_size or SHARD_SIZE
    shards = plan_shards(samples, shard_size)
    names = hashlib.sha256("\n".join(s.out_name for s in samples).encode("utf-8")).hexdigest()[:16]
    check_manifest(output, {"fingerprint": fingerprint, "shard_size": shard_size,
                            "samples": len(samples), "names": names})
    todo = [s for s in shards if not (output / s.name).is_file()]
    report.kept = sum(len(s.samples) for s in shards if s not in todo)
    bar = progress(len(samples), report.kept) if progress else None
    workers = default_workers() if workers is None else max(1, int(workers))
    start, stop = time.perf_counter(), None
    try:
        results = _run_shards(template, todo, options, size, workers, scheduler)
        for result in results:
            if result.error:
                stop = result.error
                break
            report.written += len(result.records)
            report.skipped.extend(result.skipped)
            report.faded += sum(1 for r in result.records if r.get("fades") and not any(r["fades"]))
            if bar is not None:
                bar.update(len(result.shard.samples))
        results.close()
    finally:
        if bar is not None:
            bar.close()
        report.elapsed = time.perf_counter() - start
    records = [r for s in shards if (output / s.name).is_file() for r in shard_records(output / s.name)]
    for r in records:
        r["run"] = fingerprint
    write_log(output / LOG_NAME, records)
    return stop
