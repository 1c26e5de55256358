"""metadata.jsonl: JSON lines with file_name; `lfw render --from-metadata` re-renders bit for bit."""
import json

import cv2
import numpy as np
import pytest

from lfw.cli.main import main

W, H = 96, 64


def make_sources(folder, n=3):
    folder.mkdir(parents=True, exist_ok=True)
    rng = np.random.default_rng(4)
    for i in range(n):
        cv2.imwrite(str(folder / f"m{i}.jpg"), rng.integers(0, 180, (H, W, 3), dtype=np.uint8))
    return folder


@pytest.mark.parametrize("fmt", ["png", "jpg"])
def test_rerender_from_log_matches_written_file(tmp_path, fmt, capsys):
    src = make_sources(tmp_path / "src")
    out = tmp_path / "out"
    assert main(["gen", "-s", str(src), "-o", str(out), "--format", fmt, "--seed", "8", "--lights", "1-3",
                 "--composite", "screen", "--origin", "40,20", "--workers", "1"]) == 0
    recs = [json.loads(x) for x in (out / "metadata.jsonl").read_text().splitlines()]
    for rec in recs:
        again = tmp_path / f"again_{rec['index']}.{fmt}"
        assert main(["render", "--from-metadata", str(out / "metadata.jsonl"), "--index", str(rec["index"]),
                     "-o", str(again)]) == 0
        written = cv2.imread(str(out / rec["file_name"]), cv2.IMREAD_UNCHANGED)
        assert np.array_equal(cv2.imread(str(again), cv2.IMREAD_UNCHANGED), written)
        assert rec["origins"][0] == [40.0, 20.0] and len(rec["origins"]) == rec["lights"] == len(rec["specs"])
        assert rec["composite"] == "screen"


def test_rerender_black_pairs_sample(tmp_path):
    out = tmp_path / "out"
    assert main(["gen", "-s", "3", "-o", str(out), "--pairs", "--format", "png", "-rx", str(W), "-ry", str(H),
                 "--seed", "2", "--lights", "2", "--workers", "1"]) == 0
    again = tmp_path / "x.png"
    assert main(["render", "--from-metadata", str(out / "metadata.jsonl"), "--index", "1", "-o", str(again)]) == 0
    assert np.array_equal(cv2.imread(str(again)), cv2.imread(str(out / "input" / "lf_0001.png")))


def test_metadata_is_imagefolder_jsonl(tmp_path):
    out = tmp_path / "out"
    assert main(["gen", "-s", "2", "-o", str(out), "-rx", str(W), "-ry", str(H), "--seed", "2",
                 "--workers", "1"]) == 0
    for line in (out / "metadata.jsonl").read_text(encoding="utf-8").splitlines():
        rec = json.loads(line)
        assert (out / rec["file_name"]).is_file()
        assert rec["source"] is None and rec["composite"] is None
        assert isinstance(rec["seed"], int) and rec["width"] == W and rec["height"] == H
        assert all(len(o) == 2 for o in rec["origins"])


def test_from_metadata_errors_are_one_line(tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["gen", "-s", "1", "-o", str(out), "-rx", "32", "-ry", "32", "--seed", "2", "--workers", "1"]) == 0
    capsys.readouterr()
    log = str(out / "metadata.jsonl")
    assert main(["render", "--from-metadata", log, "--index", "5", "-o", str(tmp_path / "x.png")]) == 2
    assert "has no sample with index 5" in capsys.readouterr().err
    assert main(["render", "--from-metadata", log, "-o", str(tmp_path / "x.png")]) == 2
    assert "needs --index" in capsys.readouterr().err
    assert main(["render", "--from-metadata", str(tmp_path / "nope.jsonl"), "--index", "0",
                 "-o", str(tmp_path / "x.png")]) == 2
    assert "no such file" in capsys.readouterr().err
    assert not (tmp_path / "x.png").exists()
