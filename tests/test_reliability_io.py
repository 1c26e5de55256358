"""Hostile files: image bombs, special files, file modes, atomic sample sets, temp folders (issue 9)."""
from __future__ import annotations

import errno
import json
import os
import signal
import stat
import struct
import subprocess
import sys
import zlib
from pathlib import Path

import cv2
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from lfw.cli.main import main
from lfw.io.images import ImageReadError, ImageTooLarge, read_rgb8
from lfw.io.limits import DEFAULT_MAX_PIXELS, check_image_bytes, image_size, max_pixels, pixel_limit
from tests.conftest import write_json, write_photo

SRC = str(Path(__file__).resolve().parents[1] / "src")


# --- crafted files: headers that claim huge images, a few hundred bytes each ---------------

def png_claiming(width: int, height: int) -> bytes:
    """A PNG whose IHDR says ``width`` x ``height`` (the pixel data is a few bytes)."""
    def chunk(kind: bytes, data: bytes) -> bytes:
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))
    ihdr = struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(b"\0" * 64))
            + chunk(b"IEND", b""))


def jpeg_claiming(width: int, height: int) -> bytes:
    """A JPEG whose SOF0 frame header says ``width`` x ``height``."""
    sof = b"\xff\xc0" + struct.pack(">HBHHB", 17, 8, height, width, 3) + b"\x01\x22\x00\x02\x11\x01\x03\x11\x01"
    return b"\xff\xd8" + b"\xff\xe0" + struct.pack(">H", 16) + b"JFIF\0\1\1\0\0\1\0\1\0\0" + sof + b"\xff\xd9"


def bmp_claiming(width: int, height: int) -> bytes:
    info = struct.pack("<IiiHHIIiiII", 40, width, height, 1, 24, 0, 0, 2835, 2835, 0, 0)
    return b"BM" + struct.pack("<IHHI", 54 + 16, 0, 0, 54) + info + b"\0" * 16


BOMBS = {"png": png_claiming, "jpg": jpeg_claiming, "bmp": bmp_claiming}


@pytest.mark.parametrize("fmt", sorted(BOMBS))
def test_a_huge_header_is_refused_before_decoding(tmp_path, fmt):
    path = tmp_path / f"bomb.{fmt}"
    path.write_bytes(BOMBS[fmt](50000, 50000))
    assert path.stat().st_size < 1000
    with pytest.raises(ImageTooLarge) as exc:
        read_rgb8(path)
    message = str(exc.value)
    assert str(path) in message and "50000x50000" in message and "--max-pixels" in message


def test_broken_and_special_files_give_a_message_naming_the_file(tmp_path):
    empty = tmp_path / "empty.png"
    empty.write_bytes(b"")
    truncated = tmp_path / "cut.png"
    truncated.write_bytes(cv2.imencode(".png", np.full((64, 64, 3), 90, np.uint8))[1].tobytes()[:80])
    folder = tmp_path / "folder.jpg"
    folder.mkdir()
    fifo = tmp_path / "pipe.png"
    os.mkfifo(fifo)
    for path, why in [(empty, "empty"), (truncated, "truncated"), (folder, "not a regular file (a folder)"),
                      (fifo, "not a regular file (a FIFO)"), (Path("/dev/zero"), "character device"),
                      (Path("/proc/self/mem"), "cannot read"), (tmp_path / "missing.png", "cannot read")]:
        with pytest.raises(ImageReadError) as exc:
            read_rgb8(path)
        assert str(path) in str(exc.value) and why in str(exc.value), str(exc.value)


def test_the_limit_can_be_raised_or_lowered(tmp_path, monkeypatch):
    photo = write_photo(tmp_path / "p.png", 64, 48)
    assert max_pixels() == DEFAULT_MAX_PIXELS == 100_000_000
    with pixel_limit(1000):
        with pytest.raises(ImageTooLarge, match="64x48"):
            read_rgb8(photo)
    assert read_rgb8(photo).shape == (48, 64, 3)
    monkeypatch.setenv("LFW_MAX_PIXELS", "1000")
    with pytest.raises(ImageTooLarge):
        read_rgb8(photo)
    with pixel_limit(64 * 48):  # the library setting wins over the environment
        assert read_rgb8(photo).shape == (48, 64, 3)
    monkeypatch.setenv("LFW_MAX_PIXELS", "lots")
    with pytest.raises(ValueError, match="LFW_MAX_PIXELS"):
        max_pixels()


@pytest.mark.parametrize("ext", [".png", ".jpg", ".bmp", ".tiff", ".webp"])
@settings(max_examples=15, deadline=None, derandomize=True)
@given(w=st.integers(1, 300), h=st.integers(1, 300), grey=st.booleans())
def test_header_size_matches_the_decoded_size(ext, w, h, grey):
    img = np.zeros((h, w) if grey else (h, w, 3), np.uint8)
    data = cv2.imencode(ext, img)[1].tobytes()
    assert image_size(data) == (w, h)


@settings(max_examples=300, deadline=None, derandomize=True)
@given(data=st.one_of(st.binary(max_size=200),
                      st.builds(lambda w, h, cut: png_claiming(w, h)[:cut], st.integers(0, 2**32 - 1),
                                st.integers(0, 2**32 - 1), st.integers(0, 120)),
                      st.builds(lambda w, h, cut: jpeg_claiming(w, h)[:cut], st.integers(0, 65535),
                                st.integers(0, 65535), st.integers(0, 60)),
                      st.builds(lambda p, tail: p + tail, st.sampled_from([b"\x89PNG\r\n\x1a\n", b"\xff\xd8",
                                                                            b"BM", b"II*\0", b"RIFF"]),
                                st.binary(max_size=80))))
def test_any_bytes_give_a_size_or_an_image_read_error(data):
    try:
        w, h = check_image_bytes(data, "fuzz")
    except ImageReadError as exc:
        assert str(exc).startswith("fuzz")
    else:
        assert 0 < w * h <= max_pixels()


# --- the CLI -------------------------------------------------------------------------------

def _one_line_error(err: str, *needles: str) -> None:
    assert "Traceback" not in err and err.count("\n") == 1, err
    for n in needles:
        assert n in err, err


def test_cli_refuses_bombs_as_reference_composite_and_compare_inputs(tmp_path, capsys):
    bomb = tmp_path / "bomb.png"
    bomb.write_bytes(png_claiming(50000, 50000))
    photo = write_photo(tmp_path / "p.png", 64, 48)
    out = tmp_path / "o.png"
    for args in (["render", "-lf", "lf_spark", "-ri", str(bomb), "-o", str(out)],
                 ["composite", str(bomb), str(photo), "-o", str(out)],
                 ["compare", str(photo), str(bomb)],
                 ["preview", "-lf", "lf_spark", "-n", "1", "-ri", str(bomb), "-o", str(out)],
                 ["gen", "-s", "2", "-ri", str(bomb), "-o", str(tmp_path / "g")]):
        assert main(args) == 2
        _one_line_error(capsys.readouterr().err, str(bomb), "50000x50000")
    assert not out.exists() and not (tmp_path / "g").exists()
    # raised for one command: the 64x48 photo is then over a limit of 1000 pixels
    assert main(["compare", str(photo), str(photo), "--max-pixels", "1000"]) == 2
    _one_line_error(capsys.readouterr().err, "64x48", "1000")
    assert main(["compare", str(photo), str(photo)]) == 0


@pytest.mark.parametrize("size", [(50000, 50000), (100000, 100000)])
def test_gen_size_over_the_limit_is_one_line_and_writes_nothing(tmp_path, capsys, size):
    out = tmp_path / "out"
    assert main(["gen", "-s", "1", "-o", str(out), "-rx", str(size[0]), "-ry", str(size[1])]) == 2
    _one_line_error(capsys.readouterr().err, f"{size[0]}x{size[1]}", "--max-pixels")
    assert not out.exists()
    assert main(["render", "-lf", "lf_spark", "-o", str(tmp_path / "r.png"),
                 "-rx", str(size[0]), "-ry", str(size[1])]) == 2
    _one_line_error(capsys.readouterr().err, f"{size[0]}x{size[1]}")
    assert not (tmp_path / "r.png").exists()


def test_gen_max_pixels_option_raises_the_limit_in_the_workers(tmp_path, capsys):
    src = tmp_path / "src"
    src.mkdir()
    write_photo(src / "a.png", 64, 48)
    write_photo(src / "b.png", 40, 30)
    out = tmp_path / "out"
    assert main(["gen", "-s", str(src), "-o", str(out), "--max-pixels", "2000", "--workers", "2", "--seed", "1"]) == 1
    err = capsys.readouterr().err
    assert "a.png is 64x48" in err and "skipped 1 unreadable: a.png" in err
    assert (out / "b_lf.jpg").is_file() and not (out / "a_lf.jpg").exists()


def _spec_with_texture(tmp_path, texture: Path) -> Path:
    return write_json(tmp_path / "spec.json", {"elements": [{"type": "GLOW"},
                                                            {"type": "GHOSTS", "image": str(texture)}]})


@pytest.mark.parametrize("kind", ["bomb", "empty", "proc", "truncated"])
def test_a_bad_texture_is_one_line_naming_element_property_and_file(tmp_path, capsys, kind):
    tex = tmp_path / f"{kind}.png"
    if kind == "bomb":
        tex.write_bytes(png_claiming(50000, 50000))
    elif kind == "empty":
        tex.write_bytes(b"")
    elif kind == "proc":
        tex = Path("/proc/self/mem")
    else:
        tex.write_bytes(cv2.imencode(".png", np.full((64, 64, 3), 90, np.uint8))[1].tobytes()[:60])
    spec = _spec_with_texture(tmp_path, tex)
    out = tmp_path / "o.png"
    code = main(["render", "-lf", str(spec), "-o", str(out), "-rx", "64", "-ry", "48"])
    err = capsys.readouterr().err
    assert code == 2 and not out.exists()
    _one_line_error(err, str(tex))
    if kind != "truncated":  # caught from the header when the spec is loaded: element and property named
        assert "elements[1] (GHOSTS).image" in err
        assert main(["validate", "-lf", str(spec)]) == 2
        _one_line_error(capsys.readouterr().err, "elements[1] (GHOSTS).image", str(tex))


def test_a_truncated_texture_fails_as_texture_error_naming_the_file(tmp_path):
    from lfw.textures import TextureError, load_texture
    tex = tmp_path / "cut.png"
    tex.write_bytes(cv2.imencode(".png", np.full((64, 64, 3), 90, np.uint8))[1].tobytes()[:60])
    with pytest.raises(TextureError, match="cut.png"):
        load_texture(str(tex))


def test_special_files_among_sources_are_skipped_with_a_warning(tmp_path):
    src = tmp_path / "src"
    src.mkdir()
    write_photo(src / "a.jpg", 64, 48)
    (src / "folder.jpg").mkdir()
    os.mkfifo(src / "pipe.png")
    os.symlink("/dev/zero", src / "zero.jpg")
    os.symlink(src / "gone.png", src / "dangling.png")
    out = tmp_path / "out"
    # a subprocess with a timeout: a FIFO that blocked would hang the test otherwise
    proc = subprocess.run([sys.executable, "-m", "lfw.cli.main", "gen", "-s", str(src), "-o", str(out),
                           "--seed", "1", "--workers", "1"], capture_output=True, text=True, timeout=120,
                          env={**os.environ, "PYTHONPATH": SRC})
    assert proc.returncode == 1, proc.stderr
    assert "Traceback" not in proc.stderr
    for name, why in [("folder.jpg", "a folder"), ("pipe.png", "a FIFO"), ("zero.jpg", "character device"),
                      ("dangling.png", "cannot read")]:
        line = next(row for row in proc.stderr.splitlines() if f"skipping {src / name}" in row)
        assert why in line, line
    assert "skipped 4 unreadable" in proc.stderr
    assert sorted(p.name for p in out.iterdir()) == ["a_lf.jpg", "metadata.jsonl"]


# --- file modes ----------------------------------------------------------------------------

@pytest.fixture
def umask():
    """Set the process umask for a test, restored afterwards."""
    before = os.umask(0o022)
    os.umask(before)

    def set_(mask):
        os.umask(mask)
    yield set_
    os.umask(before)


def _mode(path: Path) -> int:
    return stat.S_IMODE(path.stat().st_mode)


@pytest.mark.parametrize("mask, expected", [(0o022, 0o644), (0o077, 0o600), (0o002, 0o664)])
def test_every_output_honours_the_umask(tmp_path, umask, mask, expected):
    umask(mask)
    src = tmp_path / "src"
    src.mkdir()
    write_photo(src / "a.jpg", 64, 48)
    out = tmp_path / "pairs"
    assert main(["gen", "-s", str(src), "-o", str(out), "--pairs", "--seed", "2", "--workers", "1"]) == 0
    files = [p for p in out.rglob("*") if p.is_file()]
    assert len(files) == 5  # input, gt, flare, mask, metadata.jsonl
    assert main(["render", "-lf", "lf_spark", "-o", str(tmp_path / "r.png"), "-rx", "64", "-ry", "48"]) == 0
    assert main(["convert", "-lf", "lf_spark", "-o", str(tmp_path / "c.json")]) == 0
    files += [tmp_path / "r.png", tmp_path / "c.json"]
    assert {p.name: oct(_mode(p)) for p in files} == {p.name: oct(expected) for p in files}


def test_writing_over_an_existing_file_keeps_its_mode(tmp_path, umask):
    from lfw.io.atomic import atomic_write_bytes
    umask(0o077)
    target = tmp_path / "spec.json"
    target.write_text("{}")
    os.chmod(target, 0o640)
    atomic_write_bytes(target, b'{"elements": []}\n')
    assert _mode(target) == 0o640 and target.read_bytes() == b'{"elements": []}\n'
    assert main(["convert", "-lf", "lf_spark", "-o", str(target)]) == 0
    assert _mode(target) == 0o640 and json.loads(target.read_text())["elements"]


# --- a sample's files: complete as a set or absent -----------------------------------------

def _pair_files(out: Path) -> list[str]:
    return sorted(str(p.relative_to(out)) for p in out.rglob("*") if p.is_file() and p.name != "metadata.jsonl")


@pytest.mark.parametrize("extra, fail_at, files", [([], 2, 4), (["--hdr", "--components"], 6, 8)])
def test_disk_full_mid_sample_leaves_no_partial_sample(tmp_path, capsys, monkeypatch, extra, fail_at, files):
    import lfw.io.atomic as atomicio
    from lfw.dataset.outputs import record_files
    src = tmp_path / "src"
    src.mkdir()
    write_photo(src / "a.jpg", 64, 48)
    out = tmp_path / "out"
    real = atomicio.fill
    written = []

    def disk_full(f, data, path):
        if path.suffix != ".jsonl":
            written.append(path)
            if len(written) == fail_at:
                raise OSError(errno.ENOSPC, "No space left on device")
        real(f, data, path)

    monkeypatch.setattr(atomicio, "fill", disk_full)
    args = ["gen", "-s", str(src), "-o", str(out), "--pairs", "--seed", "4", "--workers", "1"] + extra
    assert main(args) == 2
    err = capsys.readouterr().err
    failed = written[fail_at - 1]
    assert f"cannot write {failed}: No space left on device" in err
    assert _pair_files(out) == []
    assert not list(out.rglob(".*.tmp"))
    monkeypatch.setattr(atomicio, "fill", real)
    assert main(args) == 0
    record = json.loads((out / "metadata.jsonl").read_text())
    assert _pair_files(out) == sorted(record_files(record)) and len(record_files(record)) == files


def test_a_failed_rename_removes_the_members_already_in_place(tmp_path, monkeypatch):
    import lfw.io.atomic as atomicio
    from lfw.io.atomic import FileWriteError, write_file_set
    real = os.replace
    calls = []

    def replace(src, dst):
        calls.append(dst)
        if len(calls) == 3:
            raise OSError(errno.EIO, "Input/output error")
        real(src, dst)

    monkeypatch.setattr(atomicio.os, "replace", replace)
    items = [(tmp_path / f"{n}.bin", n.encode()) for n in ("a", "b", "c", "d")]
    with pytest.raises(FileWriteError) as exc:
        write_file_set(items)
    assert str(exc.value) == f"cannot write {tmp_path / 'c.bin'}: Input/output error"
    assert list(tmp_path.iterdir()) == []


def test_resume_renders_again_a_sample_with_a_member_missing(tmp_path, capsys):
    src = tmp_path / "src"
    src.mkdir()
    write_photo(src / "a.jpg", 64, 48)
    write_photo(src / "b.jpg", 64, 48, seed=5)
    out = tmp_path / "out"
    args = ["gen", "-s", str(src), "-o", str(out), "--pairs", "--seed", "4", "--workers", "1"]
    assert main(args) == 0
    before = (out / "gt" / "b.jpg").read_bytes()  # the JPEG source's copy
    assert before == (src / "b.jpg").read_bytes()
    (out / "mask" / "b.png").unlink()
    capsys.readouterr()
    assert main(args) == 0
    assert "wrote 1 image" in capsys.readouterr().err
    assert (out / "mask" / "b.png").is_file() and (out / "gt" / "b.jpg").read_bytes() == before
    assert len((out / "metadata.jsonl").read_text().splitlines()) == 2
    (out / "gt" / "a.jpg").unlink()  # a copied gt missing: that sample again, nothing else
    capsys.readouterr()
    assert main(args) == 0
    assert "wrote 1 image" in capsys.readouterr().err
    assert (out / "gt" / "a.jpg").read_bytes() == (src / "a.jpg").read_bytes()
    assert not (out / "gt" / "a.png").exists() and len((out / "metadata.jsonl").read_text().splitlines()) == 2


# --- temporary folders ---------------------------------------------------------------------

@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT])
def test_temp_folders_are_removed_on_sigterm_and_sigint(sig):
    code = ("import sys, time; from lfw.tempdirs import make_temp_dir; "
            "p = make_temp_dir('lfw-test-'); (p / 'f').write_text('x'); print(p, flush=True); time.sleep(60)")
    with subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
                          text=True, env={**os.environ, "PYTHONPATH": SRC}) as proc:
        try:
            folder = Path(proc.stdout.readline().strip())
            assert folder.is_dir()
            proc.send_signal(sig)
            proc.wait(30)
        finally:
            if proc.poll() is None:
                proc.kill()
    assert not folder.exists()
    assert proc.returncode != 0


def test_temp_folders_are_removed_at_normal_exit():
    code = "from lfw.tempdirs import make_temp_dir; print(make_temp_dir('lfw-test-'))"
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60,
                          env={**os.environ, "PYTHONPATH": SRC})
    folder = Path(proc.stdout.strip())
    assert proc.returncode == 0 and folder.name.startswith("lfw-test-") and not folder.exists()


# --- textures: same values as the general formula, far less memory --------------------------

def _texture_by_formula(img: np.ndarray) -> np.ndarray:
    """The plain definition: code / max -> srgb_to_linear, BGR(A) -> RGB, alpha multiplies."""
    from lfw.color.srgb import srgb_to_linear
    img = img.astype(np.float32) / (255.0 if img.dtype == np.uint8 else 65535.0)
    if img.ndim == 2:
        return srgb_to_linear(img)
    rgb = srgb_to_linear(img[..., 2::-1])
    if img.shape[2] == 4:
        rgb = rgb * img[..., 3:4]
    if np.allclose(rgb[..., 0], rgb[..., 1]) and np.allclose(rgb[..., 1], rgb[..., 2]):
        return rgb[..., 0]
    return rgb


@settings(max_examples=60, deadline=None, derandomize=True)
@given(channels=st.sampled_from([0, 3, 4]), dtype=st.sampled_from([np.uint8, np.uint16]),
       h=st.integers(1, 24), w=st.integers(1, 24), grey=st.booleans(), seed=st.integers(0, 2**32 - 1))
def test_texture_conversion_equals_the_formula(channels, dtype, h, w, grey, seed):
    from lfw.textures.library import texture_from_decoded
    rng = np.random.default_rng(seed)
    top = np.iinfo(dtype).max
    img = rng.integers(0, top + 1, (h, w) if channels == 0 else (h, w, channels), dtype=dtype)
    if grey and channels:
        img[..., 1] = img[..., 0]
        img[..., 2] = img[..., 0]
    got, want = texture_from_decoded(img), _texture_by_formula(img)
    assert got.dtype == np.float32 and got.shape == want.shape
    assert np.array_equal(got, want)


def test_disk_full_with_workers_logs_every_sample_left_on_disk_and_counts_it(tmp_path, capsys, monkeypatch):
    import re
    import time as _time

    import lfw.io.atomic as atomicio
    real = atomicio.fill

    def disk_full(f, data, path):  # in every forked worker too
        if path.name.startswith("lf_0003"):
            raise OSError(errno.ENOSPC, "No space left on device")
        if path.suffix != ".jsonl":
            _time.sleep(0.15)  # the other worker's samples are still being written when lf_0003 fails
        real(f, data, path)

    monkeypatch.setattr(atomicio, "fill", disk_full)
    out = tmp_path / "out"
    assert main(["gen", "-s", "12", "-o", str(out), "-rx", "48", "-ry", "32", "--seed", "1",
                 "--workers", "2"]) == 2
    err = capsys.readouterr().err
    assert "No space left on device" in err
    logged = {json.loads(line)["file_name"] for line in (out / "metadata.jsonl").read_text().splitlines()}
    on_disk = {p.name for p in out.glob("lf_*.jpg")}
    assert on_disk == logged and "lf_0003.jpg" not in on_disk
    written = int(re.search(r"stopped after writing (\d+) image", err).group(1))
    assert written == len(logged)
