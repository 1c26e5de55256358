"""lfw gen for flare-removal research: Flare7K++ library, exact pairs, HDR, components, --gt-light."""
import json

import cv2
import numpy as np
import pytest

from lfw.cli.main import main
from lfw.color.composite import NO_VISIBLE_CHANGE
from lfw.color.encode import decode_srgb8, encode_srgb8, encode_srgb16
from lfw.color.srgb import srgb_to_linear
from tests.exr_reader import decode_exr

SPEC = {"elements": [{"type": "LIGHT_SOURCE"}, {"type": "STREAKS", "intensity": 0.6},
                     {"type": "GHOSTS", "ghosts_count": 4}]}
F7K = {"compound": "Scattering_Flare/Compound_Flare", "light": "Scattering_Flare/Light_Source",
       "reflective": "Reflective_Flare"}


@pytest.fixture
def spec_file(tmp_path):
    path = tmp_path / "research.json"
    path.write_text(json.dumps(SPEC))
    return path


def rgb(path, flags=cv2.IMREAD_UNCHANGED):
    img = cv2.imread(str(path), flags)
    assert img is not None, path
    return img[..., ::-1] if img.ndim == 3 else img


def decode16(img):
    return srgb_to_linear(img.astype(np.float32) / 65535.0)


def photo_sources(folder, w=160, h=112):
    """A dark PNG and a JPEG photo (noisy, so a lossy re-encode would show)."""
    folder.mkdir()
    rng = np.random.default_rng(4)
    for name in ("p.png", "j.jpg"):
        img = np.clip(rng.normal(50, 20, (h, w, 3)), 0, 255).astype(np.uint8)
        assert cv2.imwrite(str(folder / name), img)
    return folder


def gen(*args):
    return main(["gen", *map(str, args), "--workers", "1"])


def log_records(out):
    return [json.loads(x) for x in (out / "metadata.jsonl").read_text().splitlines()]


def test_flare7k_layout_folders_names_sizes_and_component_sum(tmp_path, spec_file):
    out = tmp_path / "lib"
    assert gen("-lf", spec_file, "-s", 3, "-o", out, "--layout", "flare7k", "-rx", 240, "-ry", 200,
               "--seed", 2) == 0
    names = {role: sorted(p.name for p in (out / rel).iterdir()) for role, rel in F7K.items()}
    assert names["compound"] == names["light"] == names["reflective"] == [f"lf_000{i}.png" for i in range(3)]
    recs = log_records(out)
    assert [r["file_name"] for r in recs] == [f"{F7K['compound']}/lf_000{i}.png" for i in range(3)]
    for i, rec in enumerate(recs):
        name = f"lf_000{i}.png"
        compound, light, reflective = (rgb(out / F7K[r] / name) for r in ("compound", "light", "reflective"))
        for img in (compound, light, reflective):
            assert img.shape == (200, 240, 3) and img.dtype == np.uint8
        for img in (compound, reflective):
            assert img[:3, :3].max() == 0 and img[-3:, -3:].max() == 0  # on black
        # the light near the centre (the Flare7K++ loader crops around it), saturated there
        x, y = rec["origins"][0]
        assert abs(x - 120) <= 24 and abs(y - 100) <= 20
        assert light[int(y), int(x)].min() == 255 and compound[int(y), int(x)].min() == 255
        assert light.max() > 0 and reflective.max() > 0
        # the light source is part of the compound flare
        assert (decode_srgb8(light) <= decode_srgb8(compound) + 1e-3).all()
        # compound + reflective, in linear light, is the whole flare that --from-metadata renders
        whole_png = tmp_path / f"whole{i}.png"
        assert main(["render", "--from-metadata", str(out / "metadata.jsonl"), "--index", str(i),
                     "-o", str(whole_png)]) == 0
        rebuilt = encode_srgb8(decode_srgb8(compound) + decode_srgb8(reflective))
        assert np.abs(rebuilt.astype(int) - rgb(whole_png).astype(int)).max() <= 1


def test_flare7k_default_size_is_1440(tmp_path, spec_file):
    out = tmp_path / "lib"
    assert gen("-lf", spec_file, "-s", 1, "-o", out, "--layout", "flare7k", "--seed", 1) == 0
    for rel in F7K.values():
        img = cv2.imread(str(out / rel / "lf_0000.png"), cv2.IMREAD_UNCHANGED)
        assert img.shape == (1440, 1440, 3) and img.dtype == np.uint8


def test_pairs_gt_is_the_decoded_source_exactly_and_input_is_png(tmp_path, spec_file):
    from PIL import Image
    src = photo_sources(tmp_path / "src")
    out = tmp_path / "out"
    assert gen("-lf", spec_file, "-s", src, "-o", out, "--pairs", "--seed", 3) == 0
    recs = {r["file_name"]: r for r in log_records(out)}
    for source, stem, gt_name in ((src / "p.png", "p", "gt/p.png"), (src / "j.jpg", "j", "gt/j.jpg")):
        assert recs[f"input/{stem}.png"]["gt_file_name"] == gt_name
        # gt is the source file itself: every reader decodes it to the pixels the flare went onto
        assert (out / gt_name).read_bytes() == source.read_bytes()
        decoded = cv2.imread(str(source))
        assert np.array_equal(cv2.imread(str(out / gt_name), cv2.IMREAD_UNCHANGED), decoded)
        assert np.array_equal(np.asarray(Image.open(out / gt_name))[..., ::-1], decoded)
        assert (out / "input" / f"{stem}.png").is_file()
    # --format jpg: the flared image is JPEG, gt stays exact
    out_jpg = tmp_path / "out_jpg"
    assert gen("-lf", spec_file, "-s", src, "-o", out_jpg, "--pairs", "--format", "jpg", "--seed", 3) == 0
    assert sorted(p.name for p in (out_jpg / "input").iterdir()) == ["j.jpg", "p.jpg"]
    assert (out_jpg / "gt" / "j.jpg").read_bytes() == (src / "j.jpg").read_bytes()


def test_hdr_is_linear_unclipped_and_consistent_with_input_and_gt(tmp_path, spec_file):
    src = photo_sources(tmp_path / "src")
    out = tmp_path / "out"
    assert gen("-lf", spec_file, "-s", src, "-o", out, "--pairs", "--hdr", "--seed", 5, "--origin", "60,50") == 0
    rec = log_records(out)[0]
    assert rec["flare_hdr_file_name"] == "flare_hdr/j.exr"
    for stem, gt_name in (("j", "j.jpg"), ("p", "p.png")):
        hdr = decode_exr((out / "flare_hdr" / f"{stem}.exr").read_bytes())
        gt, inp = rgb(out / "gt" / gt_name), rgb(out / "input" / f"{stem}.png")
        assert hdr.shape == gt.shape and hdr.dtype == np.float32
        assert hdr.max() > 2.0 and hdr.min() >= 0  # unclipped: the light core is far above 1
        assert hdr[50, 60].min() > 1.0
        rebuilt = encode_srgb8(np.clip(decode_srgb8(gt) + hdr, 0, 1))
        assert np.abs(rebuilt.astype(int) - inp.astype(int)).max() <= 1
        # the 16-bit flare/ layer is the same flare, clipped at 1
        assert np.abs(encode_srgb16(hdr).astype(int) - rgb(out / "flare" / f"{stem}.png").astype(int)).max() <= 1


def test_hdr_file_opens_in_the_openexr_library_when_installed(tmp_path, spec_file):
    OpenEXR = pytest.importorskip("OpenEXR")
    out = tmp_path / "out"
    assert gen("-lf", spec_file, "-s", 1, "-o", out, "--pairs", "--hdr", "-rx", 64, "-ry", 48, "--seed", 1) == 0
    path = out / "flare_hdr" / "lf_0000.exr"
    with OpenEXR.File(str(path)) as f:
        ch = f.channels()
        pixels = np.dstack([ch[c].pixels for c in "RGB"]) if "R" in ch else ch["RGB"].pixels
    assert np.array_equal(pixels.astype(np.float32), decode_exr(path.read_bytes()))


def test_components_sum_to_the_flare(tmp_path, spec_file):
    out = tmp_path / "out"
    assert gen("-lf", spec_file, "-s", 2, "-o", out, "--pairs", "--components", "-rx", 160, "-ry", 112,
               "--seed", 6) == 0
    rec = log_records(out)[0]
    assert [rec[f"{k}_file_name"] for k in ("light", "scatter", "reflect")] == \
        ["light/lf_0000.png", "scatter/lf_0000.png", "reflect/lf_0000.png"]
    for name in ("lf_0000.png", "lf_0001.png"):
        flare = rgb(out / "flare" / name)
        layers = [rgb(out / folder / name) for folder in ("light", "scatter", "reflect")]
        assert all(layer.dtype == np.uint16 and layer.shape == (112, 160, 3) for layer in layers)
        assert all(layer.max() > 0 for layer in layers)
        total = sum(decode16(layer) for layer in layers)
        unclipped = (flare < 65535).all(axis=2)
        assert unclipped.mean() > 0.9
        diff = np.abs(encode_srgb16(total).astype(int) - flare.astype(int))[unclipped]
        assert diff.max() <= 2  # 16-bit quantisation of three layers


def test_gt_light_keeps_the_lamp_and_nothing_else(tmp_path, spec_file):
    src = photo_sources(tmp_path / "src", w=256, h=160)
    out = tmp_path / "out"
    assert gen("-lf", spec_file, "-s", src, "-o", out, "--pairs", "--gt-light", "--components",
               "--origin", "40.5,40.5", "--seed", 7) == 0
    assert log_records(out)[0]["gt_light"] is True
    for source, stem in ((src / "p.png", "p"), (src / "j.jpg", "j")):
        clean = cv2.imread(str(source))[..., ::-1]
        gt, inp = rgb(out / "gt" / f"{stem}.png"), rgb(out / "input" / f"{stem}.png")
        light = decode16(rgb(out / "light" / f"{stem}.png"))
        assert gt[40, 40].min() == 255 and clean[40, 40].max() < 200  # saturated at the lamp
        far = light.max(axis=2) < NO_VISIBLE_CHANGE / 2
        assert far[100:, 180:].all()
        assert np.array_equal(gt[far], clean[far])  # unchanged away from it
        # the flare (streaks, ghosts) is in input only
        assert (inp.astype(int) - gt.astype(int)).max() > 30
        assert np.abs(gt.astype(int) - encode_srgb8(decode_srgb8(clean) + light).astype(int)).max() <= 1


def test_layered_sample_re_renders_bit_for_bit(tmp_path, spec_file):
    src = photo_sources(tmp_path / "src")
    out = tmp_path / "out"
    assert gen("-lf", spec_file, "-s", src, "-o", out, "--pairs", "--components", "--seed", 8) == 0
    rec = log_records(out)[0]
    assert rec["layered"] is True
    again = tmp_path / "again.png"
    assert main(["render", "--from-metadata", str(out / "metadata.jsonl"), "--index", str(rec["index"]),
                 "-o", str(again)]) == 0
    assert np.array_equal(rgb(again), rgb(out / rec["file_name"]))


def test_resume_keeps_every_file_of_a_sample(tmp_path, spec_file, capsys):
    out = tmp_path / "out"
    args = ["-lf", spec_file, "-s", 3, "-o", out, "--pairs", "--hdr", "--components", "-rx", 48, "-ry", 32,
            "--seed", 9]
    assert gen(*args) == 0
    (out / "reflect" / "lf_0001.png").unlink()
    capsys.readouterr()
    assert gen(*args) == 0
    assert "wrote 1 image" in capsys.readouterr().err and (out / "reflect" / "lf_0001.png").is_file()


@pytest.mark.parametrize("args, message", [
    (["--hdr"], "--hdr adds files to training pairs"),
    (["--components", "--gt-light"], "--components, --gt-light add files to training pairs"),
    (["--pairs", "--layout", "flare7k"], "--pairs is --layout pairs"),
    (["--layout", "flare7k", "--format", "jpg"], "--layout flare7k writes PNG"),
])
def test_research_options_misused_are_one_line_errors(tmp_path, capsys, args, message):
    assert main(["gen", "-s", "2", "-o", str(tmp_path / "o")] + args) == 2
    err = capsys.readouterr().err
    assert f"lfw gen: error: {message}" in err and "Traceback" not in err


def test_flare7k_from_a_folder_is_refused(tmp_path, capsys):
    src = photo_sources(tmp_path / "src")
    assert main(["gen", "-s", str(src), "-o", str(tmp_path / "o"), "--layout", "flare7k"]) == 2
    assert "give -s N" in capsys.readouterr().err


@pytest.mark.parametrize("preset, args, warned", [
    ("smartphone", ["--layout", "flare7k"], "Light_Source/ will be all black"),
    ("smartphone", ["--pairs", "--gt-light"], "--gt-light adds nothing"),
    ("smartphone_night", ["--layout", "flare7k"], None),
    ("smartphone", ["--pairs"], None)])
def test_a_light_output_without_a_light_source_element_is_warned_of(tmp_path, capsys, preset, args, warned):
    assert gen("-lf", preset, "-s", 1, "-o", tmp_path / "o", "-rx", 32, "-ry", 24, "--seed", 1, *args) == 0
    err = capsys.readouterr().err
    if warned:
        assert f"spec {preset} has no LIGHT_SOURCE element" in err and warned in err
    else:
        assert "LIGHT_SOURCE" not in err


def test_a_gamma22_library_decodes_as_x_to_the_2_2_to_the_linear_flare(tmp_path, spec_file):
    from lfw.pipeline import FlareSample, render_flare_of
    out = tmp_path / "lib"
    assert gen("-lf", spec_file, "-s", 2, "-o", out, "--layout", "flare7k", "-rx", 96, "-ry", 80,
               "--seed", 4, "--transfer", "gamma2.2") == 0
    srgb = tmp_path / "srgb"
    assert gen("-lf", spec_file, "-s", 2, "-o", srgb, "--layout", "flare7k", "-rx", 96, "-ry", 80, "--seed", 4) == 0
    for i, rec in enumerate(log_records(out)):
        assert rec["transfer"] == "gamma2.2"
        _, layers = render_flare_of(FlareSample.from_record(rec), layered=True)
        name = f"lf_000{i}.png"
        for folder, linear in ((F7K["compound"], layers["source"] + layers["scattering"]),
                               (F7K["light"], layers["source"]), (F7K["reflective"], layers["reflective"])):
            codes = rgb(out / folder / name).astype(np.float64)
            decoded = (codes / 255.0) ** 2.2  # what the Flare7K++ loader does, at gamma 2.2
            exact = np.clip(linear.astype(np.float64), 0, 1)
            # within one 8-bit code: the code of the exact value is at most 1 away
            assert np.abs(codes - 255.0 * exact ** (1 / 2.2)).max() <= 0.5 + 1e-6
            upper = (np.minimum(codes + 1, 255) / 255.0) ** 2.2
            lower = (np.maximum(codes - 1, 0) / 255.0) ** 2.2
            assert ((exact >= lower - 1e-7) & (exact <= upper + 1e-7)).all()
            assert decoded.max() > (0.9 if folder != F7K["reflective"] else 0)  # the core is there
        # the sRGB library decoded so is off by far more in the faint tail
        faint = rgb(srgb / F7K["compound"] / name).astype(np.float64)
        tail = (faint > 0) & (faint < 40)
        if tail.any():
            srgb_as_gamma = (faint[tail] / 255.0) ** 2.2
            exact = np.clip((layers["source"] + layers["scattering"]).astype(np.float64), 0, 1)[tail]
            assert np.median(exact / np.maximum(srgb_as_gamma, 1e-12)) > 1.5


def test_transfer_needs_the_flare7k_layout(tmp_path, capsys):
    assert gen("-s", 1, "-o", tmp_path / "o", "--pairs", "--transfer", "gamma2.2") == 2
    assert "use it with --layout flare7k" in capsys.readouterr().err
