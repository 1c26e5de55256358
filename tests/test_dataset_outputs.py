"""lfw gen --pairs: paired layout, flare/mask encodings, paper layout, metadata, bad sources."""
import json

import cv2
import numpy as np
import pytest

from lfw.cli.main import main
from lfw.color.encode import decode_srgb8, encode_srgb8
from lfw.color.srgb import srgb_to_linear

W, H = 96, 64


def make_sources(folder, n=3, bright=True):
    folder.mkdir(parents=True, exist_ok=True)
    rng = np.random.default_rng(1)
    for i in range(n):
        img = rng.integers(20, 120, (H, W, 3), dtype=np.uint8)
        if bright:
            cv2.circle(img, (20 + 15 * i, 30), 3, (255, 255, 255), -1)
        cv2.imwrite(str(folder / f"s{i}.png"), img)
    return folder


def read_any(path):
    return cv2.imread(str(path), cv2.IMREAD_UNCHANGED)


def test_pairs_layout_and_encodings(tmp_path):
    src = make_sources(tmp_path / "src")
    out = tmp_path / "out"
    assert main(["gen", "-s", str(src), "-o", str(out), "--pairs", "--format", "png", "--seed", "5",
                 "--origin", "auto", "--workers", "1"]) == 0
    for i in range(3):
        name = f"s{i}.png"
        inp, gt = read_any(out / "input" / name), read_any(out / "gt" / name)
        flare, mask = read_any(out / "flare" / name), read_any(out / "mask" / name)
        assert inp.shape == gt.shape == flare.shape == (H, W, 3)
        assert inp.dtype == gt.dtype == np.uint8
        assert flare.dtype == np.uint16 and mask.dtype == np.uint8 and mask.shape == (H, W)
        assert set(np.unique(mask)) <= {0, 255} and (mask == 255).any()
        # gt is the untouched source pixels
        assert np.array_equal(gt, read_any(src / name))
        # input == encode(decode(gt) + decode16(flare)) up to rounding (linear mode)
        flare_lin = srgb_to_linear(flare[..., ::-1].astype(np.float32) / 65535.0)
        rebuilt = encode_srgb8(decode_srgb8(gt[..., ::-1]) + flare_lin)
        assert np.abs(rebuilt.astype(int) - inp[..., ::-1].astype(int)).max() <= 1
        # the flare is somewhere faint: 16 bits keep levels below one 8-bit step
        faint = (flare > 0) & (flare < 257)
        assert faint.any()
    lines = (out / "metadata.jsonl").read_text().splitlines()
    assert len(lines) == 3
    recs = [json.loads(x) for x in lines]
    assert [r["file_name"] for r in recs] == [f"input/s{i}.png" for i in range(3)]
    assert recs[0]["mask_file_name"] == "mask/s0.png" and recs[0]["flare_encoding"] == "srgb16"
    for r in recs:
        assert r["lfw_version"] and r["composite"] == "linear" and r["source"].endswith(r["file_name"][6:])
        assert len(r["origins"]) == len(r["specs"]) == 1 and "elements" in r["specs"][0]


def test_pairs_on_black_have_black_gt(tmp_path):
    out = tmp_path / "out"
    assert main(["gen", "-s", "2", "-o", str(out), "--pairs", "-rx", str(W), "-ry", str(H), "--seed", "1", "--origin", "48,32",
                 "--workers", "1"]) == 0
    for name in ("lf_0000", "lf_0001"):
        gt = read_any(out / "gt" / f"{name}.png")
        assert gt.shape == (H, W, 3) and gt.max() == 0
        assert read_any(out / "input" / f"{name}.png").max() > 0
        assert read_any(out / "flare" / f"{name}.png").dtype == np.uint16


def test_paper_layout_without_pairs(tmp_path):
    src = make_sources(tmp_path / "src", n=2)
    out = tmp_path / "out"
    assert main(["gen", "-s", str(src), "-o", str(out), "--seed", "2", "--workers", "1"]) == 0
    names = sorted(p.name for p in out.iterdir())
    assert names == ["metadata.jsonl", "s0_lf.jpg", "s1_lf.jpg"]
    recs = [json.loads(x) for x in (out / "metadata.jsonl").read_text().splitlines()]
    assert [r["file_name"] for r in recs] == ["s0_lf.jpg", "s1_lf.jpg"]
    assert all(r["root_seed"] == 2 for r in recs)


def test_unreadable_sources_are_listed_and_exit_1(tmp_path, capsys):
    src = make_sources(tmp_path / "src", n=2)
    (src / "broken.jpg").write_bytes(b"not a jpeg")
    before = (src / "broken.jpg").read_bytes()
    out = tmp_path / "out"
    assert main(["gen", "-s", str(src), "-o", str(out), "--seed", "2", "--workers", "1"]) == 1
    err = capsys.readouterr().err
    assert "skipped 1 unreadable: broken.jpg" in err and "Traceback" not in err
    assert (src / "broken.jpg").read_bytes() == before
    assert len((out / "metadata.jsonl").read_text().splitlines()) == 2


@pytest.mark.parametrize("args, message", [
    (["--lights", "3-1"], "--lights"), (["--lights", "x"], "--lights"),
    (["--origin", "12"], "--origin"), (["--workers", "0"], None)])
def test_bad_options_are_one_line_errors(tmp_path, capsys, args, message):
    src = make_sources(tmp_path / "src", n=1)
    with pytest.raises(SystemExit) if message is None else _noop():
        code = main(["gen", "-s", str(src), "-o", str(tmp_path / "o")] + args)
        assert code == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err
    if message:
        assert f"lfw gen: error: {message}" in err


class _noop:
    def __enter__(self):
        return self

    def __exit__(self, *exc):
        return False
