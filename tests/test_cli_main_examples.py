"""Every example in `lfw --help`, in each command's help and in the README (its tour and its
indented command lines) runs and exits 0.

The lines are read from the help text and the README themselves, so an example that
drifts from the code fails here. They run in a folder holding the files they name
(photos/, night_photos/, photo.jpg, my_flare.json ...); only sizes and counts are made small
(see ``shrink``) and a Dask scheduler address is replaced by a local cluster.
"""
from __future__ import annotations

import re
import shlex
from pathlib import Path

import cv2
import numpy as np
import pytest

from lfw.cli.main import build_parser, main
from lfw.cli.typos import find_typo, subcommands
from lfw.io.images import read_rgb8
from lfw.spec import load_spec
from tests.conftest import write_json, write_photo

README = Path(__file__).resolve().parents[1] / "README.md"
SIZE_OPTIONS = ("-rx", "--res_x", "--res-x", "-ry", "--res_y", "--res-y")


def help_examples() -> dict[str, list[str]]:
    """``{"lfw --help": [line, ...], "lfw gen --help": [...], ...}``: the `lfw ...` lines of each help."""
    parser = build_parser()
    texts = {"lfw --help": parser.format_help()}
    for name, sub in subcommands(parser).items():
        texts[f"lfw {name} --help"] = sub.format_help()
    blocks = {}
    for title, text in texts.items():
        lines = [re.split(r"\s{2,}", m.group(1))[0] for m in re.finditer(r"^\s+(lfw [a-z].*)$", text, re.M)]
        if lines:
            blocks[title] = lines
    return blocks


def readme_tour() -> list[str]:
    """The tour's commands in order: ``lfw ...`` and ``cd DIR`` (a line may chain them with ``&&``)."""
    text = README.read_text(encoding="utf-8")
    block = re.search(r"^## A short tour.*?```bash\n(.*?)```", text, re.M | re.S)
    assert block, "README.md has no '## A short tour' bash block"
    lines = [line.split(" #")[0].strip() for line in block.group(1).splitlines() if line.startswith("lfw ")]
    return [part.strip() for line in lines for part in line.split("&&")]


#: the Blender (Flares Wizard) reference render the tour compares with, in a clone
REFERENCE = Path(__file__).resolve().parent / "data" / "lf_basic_512_light_358_154.jpg"


def readme_indented_examples() -> list[str]:
    """The README's other examples: indented code lines ``    lfw ...`` (lines eliding with ``...`` excepted)."""
    lines = re.findall(r"^ {4}(lfw [a-z].*)$", README.read_text(encoding="utf-8"), re.M)
    return [line.split(" #")[0].strip() for line in lines if "..." not in line]


def make_fixtures(folder: Path) -> None:
    """The files the examples name, small."""
    photos = folder / "photos"
    photos.mkdir()
    for i, name in enumerate(("beach.jpg", "street.png", "room.jpeg")):
        write_photo(photos / name, 96, 64, i)
    night = folder / "night_photos"
    night.mkdir()
    lamp = np.full((64, 96, 3), 12, np.uint8)
    cv2.circle(lamp, (70, 18), 3, (255, 255, 255), -1)  # a street lamp for --origin auto
    cv2.imwrite(str(night / "lamp.png"), cv2.GaussianBlur(lamp, (0, 0), 1.5))
    for name in ("photo.jpg", "street.jpg", "blender.jpg", "flare_on_black.jpg"):
        write_photo(folder / name, 96, 64, 7)
    spec = {"format": "lfw-spec/1", "elements": [{"type": "GLOW", "intensity": 1.0},
                                                 {"type": "STREAKS", "streaks_count": 4}]}
    for name in ("my_flare.json", "my_spec.json"):
        write_json(folder / name, spec)
    (folder / "tests" / "data").mkdir(parents=True)  # a clone's tests/data, for the tour's `cd tour/` lines
    (folder / "tests" / "data" / REFERENCE.name).write_bytes(REFERENCE.read_bytes())


def shrink(argv: list[str], scheduler: str | None) -> list[str]:
    """The same command with small images and counts; unchanged otherwise."""
    out, i = [], 0
    while i < len(argv):
        word = argv[i]
        value = argv[i + 1] if i + 1 < len(argv) else None
        if word in SIZE_OPTIONS and value and int(value) > 512:
            out += [word, str(int(value) // 10)]  # 1280 x 720 -> 128 x 72
        elif word in ("-s", "--source", "-n", "--count") and value and value.isdigit():
            out += [word, str(min(int(value), 3))]
        elif word == "--workers":
            out += [word, "2"]
        elif word == "--scheduler":
            out += [word, scheduler]
        elif word.startswith("/"):
            out.append(word.lstrip("/"))  # an absolute output folder: the same under the test folder
            i += 1
            continue
        else:
            out.append(word)
            i += 1
            continue
        i += 2
    if out[0] in ("gen", "render") and not any(o in out for o in SIZE_OPTIONS + ("-ri", "--ref_image")):
        if not (out[0] == "gen" and Path(out[out.index("-s" if "-s" in out else "--source") + 1]).is_dir()):
            out += ["-rx", "96", "-ry", "54"]  # on black: 96 x 54 instead of the default 1920 x 1080
    return out


def output_of(argv: list[str]) -> str | None:
    for flag in ("-o", "--output"):
        if flag in argv:
            return argv[argv.index(flag) + 1]
    return None


BLOCKS = {**help_examples(), "README.md's tour": readme_tour(), "README.md's other examples": readme_indented_examples()}


def test_the_help_and_the_tour_have_examples():
    assert len(BLOCKS["lfw --help"]) >= 5
    assert len(BLOCKS["lfw gen --help"]) >= 3 and len(BLOCKS["lfw preview --help"]) >= 2
    assert len(BLOCKS["README.md's tour"]) >= 8 and len(BLOCKS["README.md's other examples"]) >= 3


@pytest.mark.parametrize("title", sorted(BLOCKS))
def test_every_example_runs(title, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    make_fixtures(tmp_path)
    parser = build_parser()
    for line in BLOCKS[title]:
        if line.startswith("cd "):
            monkeypatch.chdir(line[3:].strip())
            continue
        argv = shlex.split(line)[1:]
        assert find_typo(parser, argv) is None, f"{title}: {line}: {find_typo(parser, argv)}"
        if argv[0] == "setup":  # a server that runs until stopped (the browser test runs it): its inputs load
            args = parser.parse_args(argv)
            load_spec(args.lf_params or "default")
            if args.ref_image:
                read_rgb8(args.ref_image)
            continue
        scheduler = None
        if "--scheduler" in argv:
            distributed = pytest.importorskip("distributed")
            cluster = distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=False,
                                               protocol="tcp", host="127.0.0.1", scheduler_port=0,
                                               dashboard_address=None)
            scheduler = cluster.scheduler_address
        try:
            small = shrink(argv, scheduler)
            code = main(small)
        finally:
            if scheduler:
                cluster.close()
        err = capsys.readouterr().err
        assert code == 0, f"{title}: `{line}` (run as `lfw {' '.join(small)}`) exited {code}: {err}"
        out = output_of(small)
        if out:
            assert Path(out).exists(), f"{title}: `{line}` did not write {out}"


def test_the_readmes_library_example_runs(tmp_path, monkeypatch):
    """README.md's "Library use" block, as written, on a photo-sized array: the flare, the
    composite and the whole sample have the frame's shape."""
    import shutil

    from lfw.presets import preset_path
    blocks = [b for b in re.findall(r"```python\n(.*?)```", README.read_text(encoding="utf-8"), re.S)
              if "render_flare(" in b]
    assert len(blocks) == 1, "README shows one library example"
    monkeypatch.chdir(tmp_path)
    shutil.copy(preset_path("lf_delta"), tmp_path / "lf_delta.json")
    scope = {"photo_rgb_uint8": np.full((1080, 1920, 3), 40, np.uint8)}
    exec(compile(blocks[0], "README.md", "exec"), scope)
    assert scope["flare"].shape == (1080, 1920, 3) and scope["flare"].dtype == np.float32
    assert scope["flared"].shape == (1080, 1920, 3) and scope["flared"].dtype == np.uint8
    assert (scope["flared"] >= 40).all() and scope["flared"].max() > 40  # light only adds


@pytest.mark.slow
def test_the_tour_runs_as_written_on_a_fresh_clone(tmp_path, monkeypatch, capsys):
    """Only a clone's tests/data and the files `lfw demo` makes: every line as the README has it."""
    (tmp_path / "tests" / "data").mkdir(parents=True)
    (tmp_path / "tests" / "data" / REFERENCE.name).write_bytes(REFERENCE.read_bytes())
    monkeypatch.chdir(tmp_path)
    for line in readme_tour():
        if line.startswith("cd "):
            monkeypatch.chdir(line[3:].strip())
            continue
        code = main(shlex.split(line)[1:])
        out = capsys.readouterr()
        assert code == 0, f"`{line}` exited {code}: {out.err}"
        if line.startswith("lfw compare"):
            gray_ssim = float(re.search(r"([01]\.\d+)", out.out).group(1))
            assert gray_ssim > 0.8, out.out  # lfw's render of lf_basic against the add-on's
    assert len(list(Path("out").glob("*_lf.jpg"))) == 3 and len(list(Path("flares").glob("lf_*.jpg"))) == 100
