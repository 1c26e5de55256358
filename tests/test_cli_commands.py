"""`lfw gen`, `render`, `composite`, `compare`, `presets`: files, sizes, messages."""
import hashlib
import json
import subprocess
import sys

import cv2
import numpy as np
import pytest

from lfw.cli.main import main
from tests.conftest import write_photo


def digest(folder):
    return {p.name: hashlib.sha256(p.read_bytes()).hexdigest() for p in sorted(folder.iterdir()) if p.is_file()}


def test_gen_over_a_folder_writes_lf_jpgs_at_source_size(photo_folder, tmp_path, paper_specs):
    before = digest(photo_folder)
    out = tmp_path / "out"
    assert main(["gen", "-lf", str(paper_specs["lf_spark"]), "-s", str(photo_folder), "-o", str(out), "--seed", "3"]) == 0
    names = sorted(p.name for p in out.iterdir() if p.name != "metadata.jsonl")
    assert names == ["B_lf.jpg", "a_lf.jpg", "c_lf.jpg"]
    assert cv2.imread(str(out / "B_lf.jpg")).shape == (40, 80, 3)
    assert cv2.imread(str(out / "c_lf.jpg")).shape == (50, 50, 3)
    assert digest(photo_folder) == before  # sources untouched


def test_gen_on_black_writes_n_flare_only_images(tmp_path, paper_specs, capsys):
    out = tmp_path / "black"
    assert main(["gen", "--lf-params", str(paper_specs["lf_delta"]), "--source", "3", "--output", str(out),
                 "-rx", "64", "-ry", "36", "--seed", "1", "-oi", "0"]) == 0
    assert sorted(p.name for p in out.iterdir() if p.name != "metadata.jsonl") == ["lf_0000.jpg", "lf_0001.jpg", "lf_0002.jpg"]
    img = cv2.imread(str(out / "lf_0000.jpg"))
    assert img.shape == (36, 64, 3) and img.max() > 200  # the light is inside the frame (-oi 0)
    assert "wrote 3 images" in capsys.readouterr().err


def test_gen_ref_image_sets_the_size_on_black(tmp_path):
    ref = write_photo(tmp_path / "ref.png", 72, 30)
    out = tmp_path / "o"
    assert main(["gen", "-s", "1", "-o", str(out), "-ri", str(ref), "--format", "png"]) == 0
    assert cv2.imread(str(out / "lf_0000.png")).shape == (30, 72, 3)


def test_same_seed_gives_byte_identical_outputs(photo_folder, tmp_path):
    for name in ("r1", "r2"):
        assert main(["gen", "-s", str(photo_folder), "-o", str(tmp_path / name), "--seed", "11"]) == 0
    assert digest(tmp_path / "r1") == digest(tmp_path / "r2")
    assert main(["gen", "-s", str(photo_folder), "-o", str(tmp_path / "r3"), "--seed", "12"]) == 0
    assert digest(tmp_path / "r3") != digest(tmp_path / "r1")


def test_all_the_paper_files_run_through_gen(photo_folder, tmp_path, paper_specs):
    for name, path in paper_specs.items():
        assert main(["gen", "-lf", str(path), "-s", str(photo_folder), "-o", str(tmp_path / name)]) == 0
        assert main(["gen", "-lf", str(path), "-s", "2", "-o", str(tmp_path / f"{name}_black"),
                     "-rx", "48", "-ry", "32"]) == 0
        assert len(list((tmp_path / f"{name}_black").glob("*.jpg"))) == 2


def test_unreadable_source_is_skipped_with_a_warning_and_nonzero_exit(photo_folder, tmp_path, capsys):
    (photo_folder / "broken.jpg").write_bytes(b"not really a jpeg")
    out = tmp_path / "out"
    assert main(["gen", "-s", str(photo_folder), "-o", str(out)]) == 1
    err = capsys.readouterr().err
    assert "skipping" in err and "broken.jpg" in err and "skipped 1 unreadable" in err
    assert len(list(out.glob("*.jpg"))) == 3


@pytest.mark.parametrize("args, message", [
    (["gen", "-s", "nope", "-o", "x"], "--source 'nope' is neither a folder nor a number"),
    (["gen", "-s", "0", "-o", "x"], "--source must be a positive number"),
    (["gen", "-s", "2", "-o", "x", "-lf", "no_such_spec"], "not a preset name"),
    (["gen", "-s", "2", "-o", "x", "--quality", "0"], "--quality must be between 1 and 100"),
    (["render", "-lf", "default", "-o", "x.gif"], "must end in .png"),
    (["render", "-lf", "default", "-o", "x.png", "--origin", "12"], "origin must be X,Y"),
    (["render", "-lf", "default", "-o", "x.png", "--origin", "1" + "0" * 308 + ",5"], "each within +-1e6"),
    (["gen", "-s", "1", "-o", "x", "--origin", "5,-2e6"], "each within +-1e6"),
    (["presets", "show", "nothing_like_this"], "no preset named 'nothing_like_this'"),
])
def test_bad_arguments_give_one_clear_line(args, message, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(args) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err


def test_output_equal_to_source_is_refused(photo_folder, capsys):
    assert main(["gen", "-s", str(photo_folder), "-o", str(photo_folder)]) == 2
    assert "is the --source folder" in capsys.readouterr().err


def test_bad_spec_file_messages_through_the_cli(tmp_path, capsys):
    bad = tmp_path / "bad.json"
    bad.write_text('[{"type": "GHOSTS", "ghosts_count": -2}]')
    assert main(["gen", "-lf", str(bad), "-s", "1", "-o", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert "bad.json" in err and "elements[0] (GHOSTS).ghosts_count" in err
    broken = tmp_path / "broken.json"
    broken.write_text("[{\"type\": \"GLOW\",}]")
    assert main(["render", "-lf", str(broken), "-o", str(tmp_path / "x.png")]) == 2
    assert "line 1, column" in capsys.readouterr().err


def test_no_arguments_prints_usage_without_traceback():
    run = subprocess.run([sys.executable, "-m", "lfw.cli.main"], capture_output=True, text=True)
    assert run.returncode == 2 and "lfw gen" in run.stderr and "Traceback" not in run.stderr
    run = subprocess.run([sys.executable, "-m", "lfw.cli.main", "gen"], capture_output=True, text=True)
    assert run.returncode == 2 and "required" in run.stderr


def test_render_puts_the_light_where_asked(tmp_path):
    out = tmp_path / "one.png"
    assert main(["render", "-lf", "lf_basic", "-o", str(out), "-rx", "160", "-ry", "90", "--origin", "40,30"]) == 0
    img = cv2.imread(str(out))
    assert img.shape == (90, 160, 3)
    assert img[30, 40].min() > 200 and img[80, 150].max() < 60


def test_composite_and_compare_commands(tmp_path, capsys):
    flare = tmp_path / "flare.png"
    assert main(["render", "-lf", "lf_spark", "-o", str(flare), "-rx", "64", "-ry", "48"]) == 0
    target = write_photo(tmp_path / "t.png", 64, 48)
    out = tmp_path / "c.png"
    assert main(["composite", str(flare), str(target), "-o", str(out), "--mode", "max"]) == 0
    a, b, c = (cv2.imread(str(p)) for p in (flare, target, out))
    assert np.array_equal(c, np.maximum(a, b))
    capsys.readouterr()
    assert main(["compare", str(out), str(out)]) == 0
    assert "gray SSIM 1.0000" in capsys.readouterr().out
    small = write_photo(tmp_path / "s.png", 10, 10)
    assert main(["composite", str(flare), str(small), "-o", str(out)]) == 2
    assert "sizes must match" in capsys.readouterr().err


def test_compare_without_scikit_image_says_which_extra_to_install(tmp_path, monkeypatch, capsys):
    image = write_photo(tmp_path / "a.png", 16, 12)
    monkeypatch.setitem(sys.modules, "skimage", None)  # as if scikit-image were not installed
    monkeypatch.setitem(sys.modules, "skimage.metrics", None)
    monkeypatch.delitem(sys.modules, "lfw.compare", raising=False)
    assert main(["compare", str(image), str(image)]) == 2
    err = capsys.readouterr().err
    assert "lfw compare: error:" in err and "pip install 'lfw[compare]'" in err and "Traceback" not in err


def test_presets_list_show_and_convert(tmp_path, capsys):
    assert main(["presets"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert any(line.startswith("default ") for line in lines)
    assert main(["presets", "show", "default"]) == 0
    assert "elements" in json.loads(capsys.readouterr().out)
    out = tmp_path / "spark.json"
    assert main(["convert", "-lf", "lf_spark", "-o", str(out)]) == 0
    assert json.loads(out.read_text())["format"] == "lfw-spec/1"
    legacy = tmp_path / "legacy.json"
    assert main(["convert", "-lf", str(out), "-o", str(legacy), "--legacy"]) == 0
    assert isinstance(json.loads(legacy.read_text()), list)


def test_render_from_a_record_without_specs_names_the_missing_field(tmp_path, capsys):
    log = tmp_path / "metadata.jsonl"
    log.write_text(json.dumps({"file_name": "lf_0000.jpg", "index": 0, "width": 8, "height": 8,
                               "origins": [[1, 1]]}) + "\n")
    assert main(["render", "--from-metadata", str(log), "--index", "0", "-o", str(tmp_path / "o.png")]) == 2
    err = capsys.readouterr().err
    assert "the line of sample 0 has no 'specs' field" in err and str(log) in err


def test_render_writes_through_a_symlink_and_keeps_it(tmp_path):
    target = tmp_path / "real" / "image.png"
    target.parent.mkdir()
    target.write_bytes(b"old")
    link = tmp_path / "link.png"
    link.symlink_to(target)
    assert main(["render", "-lf", "lf_spark", "-o", str(link), "-rx", "32", "-ry", "24"]) == 0
    assert link.is_symlink() and link.resolve() == target
    assert cv2.imread(str(target)).shape == (24, 32, 3)
    assert sorted(p.name for p in target.parent.iterdir()) == ["image.png"]


def test_validate_says_ok_with_its_warnings_and_shows_them(tmp_path, capsys):
    spec = tmp_path / "typo.json"
    spec.write_text(json.dumps({"elements": [{"type": "GLOW", "intensty": 2}]}))
    assert main(["validate", "-lf", str(spec)]) == 0
    captured = capsys.readouterr()
    assert "OK, 1 warning (1 element: GLOW" in captured.out
    assert "lfw: warning: " in captured.err and "intensty" in captured.err and "intensity" in captured.err


@pytest.mark.parametrize("command", ["render", "gen"])
def test_an_origin_whose_flare_fades_out_warns_that_images_have_no_flare(tmp_path, capsys, command):
    out = tmp_path / ("o.png" if command == "render" else "out")
    args = [command, "-lf", "lf_spark", "-o", str(out), "-rx", "64", "-ry", "48", "--origin", "5000,5000"]
    assert main(args + (["-s", "1", "--seed", "1"] if command == "gen" else [])) == 0
    err = capsys.readouterr().err
    assert "--origin 5000,5000 lies outside the 64x48 frame" in err and "no flare" in err
    assert main([a if a != "5000,5000" else "60,40" for a in args]
                + (["-s", "1", "--seed", "2", "-o", str(tmp_path / "b")] if command == "gen" else [])) == 0
    assert "lies outside" not in capsys.readouterr().err


def test_convert_short_writes_the_shortest_decimal_of_each_float32_value(tmp_path):
    import re

    import numpy as np

    from lfw.spec import load_spec, template_to_json
    out = tmp_path / "delta.json"
    assert main(["convert", "-lf", "lf_delta", "-o", str(out), "--short"]) == 0
    text = out.read_text()
    assert "0.4000000059604645" not in text and '"scale_y": 0.4,' in text
    assert not re.search(r"\d\.\d{10,}", text), "float32 noise left in the file"  # float32: <= 9 digits

    def floats(data):
        if isinstance(data, float):
            yield data
        elif isinstance(data, list):
            for v in data:
                yield from floats(v)
        elif isinstance(data, dict):
            for v in data.values():
                yield from floats(v)
    before = list(floats(template_to_json(load_spec("lf_delta"))))
    after = list(floats(json.loads(text)))
    assert len(before) == len(after)
    assert all(np.float32(a) == np.float32(b) for a, b in zip(before, after))  # the add-on's float32 values


def test_convert_keeps_every_number_exactly_so_a_reload_renders_the_same_bytes(tmp_path):
    out = tmp_path / "delta.json"
    assert main(["convert", "-lf", "lf_delta", "-o", str(out)]) == 0
    assert "0.4000000059604645" in out.read_text()  # the add-on's float32, as the paper's file has it


def test_demo_into_an_unwritable_folder_is_one_line_naming_it(tmp_path, capsys):
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    assert main(["demo", str(blocker / "tour")]) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err and err.count("\n") == 1
    assert "cannot write the tour's files into" in err and str(blocker / "tour") in err and "Not a directory" in err
