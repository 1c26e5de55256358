"""Resume: a run killed with SIGKILL and started again writes only what is missing."""
import json
import os
import signal
import subprocess
import sys
import time

import cv2
import numpy as np
import pytest

from lfw.cli.main import main

N = 30


def make_sources(folder, n=N, size=(96, 128)):
    folder.mkdir(parents=True, exist_ok=True)
    rng = np.random.default_rng(3)
    for i in range(n):
        cv2.imwrite(str(folder / f"k{i:02d}.png"), rng.integers(0, 200, size + (3,), dtype=np.uint8))
    return folder


def complete_records(log):
    if not log.exists():
        return []
    text = log.read_text()
    lines = text.split("\n")[:-1]  # a partial last line has no newline
    return [json.loads(x) for x in lines]


def record_files(out, rec):
    return [out / rec[k] for k in ("file_name", "gt_file_name", "flare_file_name", "mask_file_name")]


def image_files(out):
    return [p for p in out.rglob("*") if p.is_file() and p.suffix in (".png", ".jpg")]


@pytest.mark.slow
def test_kill_9_then_resume(tmp_path):
    src = make_sources(tmp_path / "src")
    out = tmp_path / "out"
    cmd = [sys.executable, "-m", "lfw.cli.main", "gen", "-s", str(src), "-o", str(out), "--pairs",
           "--seed", "9", "--lights", "2", "--workers", "2"]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    log = out / "metadata.jsonl"
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and proc.poll() is None:
        if log.exists() and log.read_bytes().count(b"\n") >= 3:
            break
        time.sleep(0.005)
    os.killpg(proc.pid, signal.SIGKILL)  # the parent and its worker processes, mid-run
    proc.wait()
    before = complete_records(log)
    assert 3 <= len(before) < N, "the run must be killed mid-way"
    # every logged sample is whole; no final-named image is truncated
    for rec in before:
        assert all(p.is_file() for p in record_files(out, rec))
    for p in image_files(out):
        assert cv2.imread(str(p), cv2.IMREAD_UNCHANGED) is not None, p
    stats = {str(p): (p.stat().st_ino, p.stat().st_mtime_ns) for rec in before for p in record_files(out, rec)}

    rerun = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    assert rerun.returncode == 0, rerun.stderr
    assert f"{len(before)} already present" in rerun.stderr
    after = complete_records(log)
    assert log.read_text().count("\n") == N
    assert sorted(r["file_name"] for r in after) == [f"input/k{i:02d}.png" for i in range(N)]
    assert not list(out.rglob("*.tmp"))
    for rec in after:
        assert all(p.is_file() for p in record_files(out, rec))
    for path, stat in stats.items():  # what was there and logged is not written again
        p = out / path
        assert (os.stat(path).st_ino, os.stat(path).st_mtime_ns) == stat, p
    # and the resumed folder equals an uninterrupted run
    fresh = tmp_path / "fresh"
    assert main(["gen", "-s", str(src), "-o", str(fresh), "--pairs", "--seed", "9", "--lights", "2",
                 "--workers", "1"]) == 0
    for p in image_files(fresh):
        assert p.read_bytes() == (out / p.relative_to(fresh)).read_bytes(), p
    assert (fresh / "metadata.jsonl").read_bytes() == log.read_bytes()


def test_resume_repairs_log_and_missing_files(tmp_path, capsys):
    src = make_sources(tmp_path / "src", n=5, size=(32, 48))
    out = tmp_path / "out"
    args = ["gen", "-s", str(src), "-o", str(out), "--pairs", "--seed", "1", "--workers", "1", "--format", "png"]
    assert main(args) == 0
    log = out / "metadata.jsonl"
    lines = log.read_text().splitlines()
    (out / "mask" / "k01.png").unlink()              # a sample with a file missing
    del lines[2]                                     # k02: files but no log line
    log.write_text("\n".join(lines) + "\n" + lines[0][:40])  # + a partial last line
    (out / "input" / ".k04.png.abc.tmp").write_bytes(b"half")  # a killed write
    keep = {n: (out / "input" / f"{n}.png").stat().st_mtime_ns for n in ("k00", "k03", "k04")}
    capsys.readouterr()
    assert main(args) == 0
    assert "wrote 2 images" in capsys.readouterr().err
    recs = complete_records(log)
    assert [r["file_name"] for r in recs] == [f"input/k{i:02d}.png" for i in range(5)]
    assert not list(out.rglob("*.tmp")) and (out / "mask" / "k01.png").is_file()
    for n, mtime in keep.items():
        assert (out / "input" / f"{n}.png").stat().st_mtime_ns == mtime


def test_other_settings_rerender_and_seed_is_reused(tmp_path, capsys):
    src = make_sources(tmp_path / "src", n=2, size=(32, 48))
    out = tmp_path / "out"
    assert main(["gen", "-s", str(src), "-o", str(out), "--workers", "1"]) == 0
    first = complete_records(out / "metadata.jsonl")
    capsys.readouterr()
    assert main(["gen", "-s", str(src), "-o", str(out), "--workers", "1"]) == 0  # no --seed: resumes
    err = capsys.readouterr().err
    assert "wrote 0 images" in err and f"logged seed {first[0]['root_seed']}" in err
    assert main(["gen", "-s", str(src), "-o", str(out), "--workers", "1", "--seed", "77"]) == 0
    assert "wrote 2 images" in capsys.readouterr().err
    assert all(r["root_seed"] == 77 for r in complete_records(out / "metadata.jsonl"))


def test_full_disk_stops_cleanly_and_keeps_what_was_written(tmp_path, capsys, monkeypatch):
    import errno

    import lfw.io.atomic as atomicio
    src = make_sources(tmp_path / "src", n=6, size=(32, 48))
    out = tmp_path / "out"
    real = atomicio.fill
    calls = {"n": 0}

    def failing(f, data, path):
        if path.suffix == ".jpg":
            calls["n"] += 1
            if calls["n"] > 3:
                raise OSError(errno.ENOSPC, "No space left on device")
        real(f, data, path)

    monkeypatch.setattr(atomicio, "fill", failing)
    args = ["gen", "-s", str(src), "-o", str(out), "--seed", "3", "--workers", "1"]
    assert main(args) == 2
    err = capsys.readouterr().err
    assert "No space left on device" in err and "stopped after writing 3 images" in err
    assert "Traceback" not in err
    assert len(complete_records(out / "metadata.jsonl")) == 3
    monkeypatch.setattr(atomicio, "fill", real)
    assert main(args) == 0
    assert "wrote 3 images" in capsys.readouterr().err
