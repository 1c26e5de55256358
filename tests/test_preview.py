"""Contact sheets: grid size, tile variety, CLI output and clean errors."""
from __future__ import annotations

import cv2
import numpy as np
import pytest

from lfw.cli.main import main
from lfw.io.images import read_rgb8
from lfw.preview import GAP, contact_sheet, sheet_layout
from lfw.spec import load_spec


def test_sheet_has_the_grid_size():
    sheet = contact_sheet(load_spec("default"), 5, cols=3, tile_width=64)
    assert sheet.dtype == np.uint8
    assert sheet.shape == (2 * 36 + GAP, 3 * 64 + 2 * GAP, 3)
    assert sheet[38:, 2 * (64 + GAP):].max() == 0  # the sixth cell is empty


def test_tiles_differ_and_repeat_with_the_seed():
    a = contact_sheet(load_spec("vintage_lens"), 4, cols=4, tile_width=64, seed=3)
    b = contact_sheet(load_spec("vintage_lens"), 4, cols=4, tile_width=64, seed=3)
    assert np.array_equal(a, b)
    t0, t1 = a[:, :64], a[:, 64 + GAP:128 + GAP]
    assert np.abs(t0.astype(int) - t1).max() > 20


def test_background_sets_tile_aspect():
    bg = np.full((100, 100, 3), 60, np.uint8)
    sheet = contact_sheet(load_spec("default"), 2, cols=2, tile_width=50, background=bg)
    assert sheet.shape == (50, 2 * 50 + GAP, 3)
    assert sheet[45:, :45].min() >= 55  # the background shows through where there is little flare


def test_layout_rejects_bad_counts():
    with pytest.raises(ValueError):
        sheet_layout(0, None, 64, 36)
    assert sheet_layout(16, None, 10, 10)[:2] == (4, 4)
    assert sheet_layout(3, 8, 10, 10)[:2] == (3, 1)


def test_cli_writes_the_sheet(tmp_path, capsys):
    out = tmp_path / "sheet.png"
    assert main(["preview", "-lf", "hoop_and_ring", "-n", "6", "--cols", "3", "--tile-width", "64",
                 "-o", str(out), "--seed", "5"]) == 0
    img = read_rgb8(out)
    assert img.shape == (2 * 36 + GAP, 3 * 64 + 2 * GAP, 3)
    assert "seeds 5..10" in capsys.readouterr().out


def test_cli_with_ref_image(tmp_path):
    ref = tmp_path / "ref.png"
    cv2.imwrite(str(ref), np.full((60, 80, 3), 90, np.uint8))
    out = tmp_path / "sheet.jpg"
    assert main(["preview", "-n", "2", "--tile-width", "40", "--ref_image", str(ref), "-o", str(out)]) == 0
    assert read_rgb8(out).shape == (30, 2 * 40 + GAP, 3)


@pytest.mark.parametrize("args,message", [
    (["-lf", "no_such_preset"], "not a preset"),
    (["-n", "0"], "-n must be a positive number"),
    (["-n", "-3"], "-n must be a positive number"),
    (["--cols", "0"], "--cols"),
])
def test_cli_errors_are_clean(tmp_path, capsys, args, message):
    rc = main(["preview", *args, "-o", str(tmp_path / "s.png")])
    err = capsys.readouterr().err
    assert rc == 2
    assert message in err and "Traceback" not in err
    assert not (tmp_path / "s.png").exists()


def test_cli_unreadable_ref_image(tmp_path, capsys):
    bad = tmp_path / "notes.png"
    bad.write_text("not an image")
    rc = main(["preview", "-n", "2", "--ref_image", str(bad), "-o", str(tmp_path / "s.png")])
    err = capsys.readouterr().err
    assert rc == 2 and "notes.png" in err and "Traceback" not in err
    rc = main(["preview", "-n", "2", "--ref_image", str(tmp_path / "missing.png"), "-o", str(tmp_path / "s.png")])
    assert rc == 2 and "missing.png" in capsys.readouterr().err
