"""lfw gen on black: flares put out by the border fade are counted, and --visible redraws their origins."""
import re

import cv2
import numpy as np

from lfw.cli.main import main


def run(out, *extra):
    return main(["gen", "-lf", "lf_spark", "-s", "40", "-o", str(out), "-rx", "40", "-ry", "30", "--seed", "2",
                 "--workers", "1", "--format", "png", *extra])


def images(out):
    return {p.name: cv2.imread(str(p), cv2.IMREAD_UNCHANGED) for p in sorted(out.glob("lf_*.png"))}


def test_black_flares_are_counted_and_visible_redraws_only_them(tmp_path, capsys):
    assert run(tmp_path / "paper") == 0
    err = capsys.readouterr().err
    paper = images(tmp_path / "paper")
    black = {name for name, img in paper.items() if not img.any()}
    assert black, "lf_spark with -oi 20 should put some flares out"
    found = re.search(r"(\d+) of 40 flares fall outside the frame", err)
    assert found and int(found.group(1)) == len(black), err
    assert "--visible" in err

    assert run(tmp_path / "visible", "--visible") == 0
    err = capsys.readouterr().err
    visible = images(tmp_path / "visible")
    assert all(img.any() for img in visible.values())
    assert "fall outside the frame" not in err
    for name, img in paper.items():
        if name not in black:  # a flare that showed keeps its first origin: the same bytes
            assert np.array_equal(img, visible[name]), name
