"""Every source gets its own sample: colliding stems are renamed (with a warning), hidden files too."""
import json
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from lfw.cli.main import main
from lfw.dataset.plan import unique_stems
from tests.conftest import write_photo

NAMES = ["a.jpg", "a.png", "a_jpg.png", "b.JPG", "b.jpg"]


def _sources(folder: Path, names) -> Path:
    folder.mkdir()
    for i, name in enumerate(names):
        write_photo(folder / name, 32, 24, seed=i)
    return folder


def _log(out: Path) -> list[dict]:
    return [json.loads(line) for line in (out / "metadata.jsonl").read_text().splitlines()]


@pytest.mark.parametrize("layout", [[], ["--pairs"]])
def test_five_sources_with_colliding_stems_give_five_samples(tmp_path, capsys, layout):
    src = _sources(tmp_path / "src", NAMES)
    out = tmp_path / "out"
    assert main(["gen", "-s", str(src), "-o", str(out), "--seed", "1", "--workers", "1"] + layout) == 0
    err = capsys.readouterr().err
    records = _log(out)
    assert sorted(Path(r["source"]).name for r in records) == sorted(NAMES)
    inputs = sorted(out.rglob("input/*") if layout else out.glob("*_lf.jpg"))
    assert len(inputs) == 5 and len({r["file_name"] for r in records}) == 5
    if layout:
        for folder in ("gt", "flare", "mask"):
            assert len(list((out / folder).iterdir())) == 5, folder  # no orphan, none lost
    assert "wrote 5 images" in err
    assert "renamed so that every source gets its own files" in err
    for name in ("a.jpg -> a_jpg_2", "a.png -> a_png", "b.JPG -> b_jpg", "b.jpg -> b_jpg_2"):
        assert name in err
    assert "a_jpg.png ->" not in err  # kept its own name


def test_a_hidden_source_is_rendered_under_a_visible_name(tmp_path, capsys):
    src = _sources(tmp_path / "src", [".hidden.jpg", "c.jpg"])
    out = tmp_path / "out"
    assert main(["gen", "-s", str(src), "-o", str(out), "--seed", "1", "--workers", "1"]) == 0
    assert sorted(p.name for p in out.iterdir()) == ["c_lf.jpg", "hidden_lf.jpg", "metadata.jsonl"]
    assert ".hidden.jpg -> hidden_lf.jpg" in capsys.readouterr().err


_name = st.text(alphabet="aAbB._-1", min_size=1, max_size=6)


@given(st.lists(st.tuples(_name, st.sampled_from([".jpg", ".JPG", ".png", ".jpeg", ".bmp"])),
                max_size=12, unique_by=lambda t: t[0] + t[1]))
def test_stems_are_unique_ignoring_case_and_never_hidden(parts):
    images = sorted(Path(stem + ext) for stem, ext in parts)
    stems = unique_stems(images)
    assert len(stems) == len(images)
    assert len({s.casefold() for s in stems}) == len(stems)
    assert not any(s.startswith(".") or not s for s in stems)
    assert unique_stems(images) == stems


def test_black_jpgs_wider_than_jpeg_can_hold_are_refused_before_anything_is_written(tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["gen", "-s", "2", "-rx", "70000", "-ry", "4", "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert "--format" in err and "65500" in err and "70000x4" in err and "png" in err, err
    assert not out.exists() or not any(out.iterdir())


def test_a_wide_frame_with_the_light_far_outside_renders_every_sample(tmp_path, capsys):
    """-oi 1000 on a 300000 px frame draws lights up to 1.5 million px out: they are kept
    within the renderer's bound (where they cast nothing) instead of stopping the run."""
    out = tmp_path / "out"
    assert main(["gen", "-s", "4", "-rx", "300000", "-ry", "2", "-oi", "1000", "--format", "png",
                 "--seed", "1", "-o", str(out)]) == 0
    assert sorted(p.name for p in out.glob("lf_*.png")) == [f"lf_000{i}.png" for i in range(4)]
    lights = [json.loads(line)["lights"] for line in (out / "metadata.jsonl").read_text().splitlines()]
    assert len(lights) == 4


@given(width=st.integers(1, 10 ** 7), height=st.integers(1, 10 ** 7), outside=st.floats(0, 1000), seed=st.integers(0, 99))
def test_random_origins_stay_within_the_renderers_bound(width, height, outside, seed):
    import numpy as np

    from lfw.origins import MAX_ORIGIN_PX, random_origin
    x, y = random_origin(np.random.default_rng(seed), width, height, outside)
    assert abs(x) <= MAX_ORIGIN_PX and abs(y) <= MAX_ORIGIN_PX
    if width * (1 + outside / 100) < MAX_ORIGIN_PX and height * (1 + outside / 100) < MAX_ORIGIN_PX:
        m = outside / 200
        assert -m * width <= x <= width * (1 + m) and -m * height <= y <= height * (1 + m)
