"""Hostile specs (issue 9, spec and render side): each defect found by the fuzzer, pinned down."""
from __future__ import annotations

import json
import math
import os
import threading

import cv2
import numpy as np
import pytest

from lfw import SpecError, load_spec, render_flare, sample_spec
from lfw.cli.main import main
from lfw.io.textfiles import MAX_SPEC_BYTES
from lfw.optics.lens import LensError, load_lens_file
from lfw.render.backend import CPU
from lfw.render.elements import streaks
from lfw.render.elements.image import feathered_texture
from lfw.spec import FlareSpec, loads_spec, parse_spec
from lfw.spec.properties import MAX_ELEMENTS, POSITION_LIMIT, SEED_MAX
from lfw.textures import TextureError
from lfw.textures.library import load_texture
from tests.conftest import write_json

ORANGE = {"hsv": [30, 0.5, 1.0]}  # the editor's HSV colour control sends this shape


def render(data, w=64, h=48, light=(20.0, 16.0), seed=0):
    return render_flare(sample_spec(parse_spec(data), seed), w, h, light)


def problem(data) -> str:
    with pytest.raises(SpecError) as err:
        parse_spec(data, source="s.json")
    return str(err.value)


def one_line_error(capsys, argv) -> str:
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "Traceback" not in err, err
    return err


# -- defect 1: a plain HSV colour ----------------------------------------------------------------------

@pytest.mark.parametrize("data", [
    [{"type": "GLOW", "color": ORANGE}],
    {"color": ORANGE, "elements": [{"type": "GLOW"}]},
], ids=["element", "global"])
def test_a_fixed_hsv_colour_renders_orange(data):
    img = render(data)
    r, g, b = img.reshape(-1, 3).max(axis=0)
    assert r > g > b > 0  # orange: hue 30 degrees, half saturated


def test_a_fixed_hsv_colour_renders_through_the_cli(tmp_path, capsys):
    spec = write_json(tmp_path / "hsv.json", [{"type": "GLOW", "color": ORANGE, "scale_x": 3, "scale_y": 3}])
    out = tmp_path / "hsv.png"
    assert main(["render", "-lf", str(spec), "-o", str(out), "-rx", "64", "-ry", "48", "--origin", "32,24"]) == 0
    b, g, r = cv2.imread(str(out))[24, 32].astype(int)
    assert r > g > b


def test_a_fixed_hsv_colour_generates_a_dataset(tmp_path):
    spec = write_json(tmp_path / "hsv.json", {"color": ORANGE, "elements": [{"type": "GLOW", "color": ORANGE}]})
    out = tmp_path / "out"
    assert main(["gen", "-lf", str(spec), "-s", "2", "-o", str(out), "-rx", "48", "-ry", "32", "-oi", "0"]) == 0
    records = (out / "metadata.jsonl").read_text().splitlines()
    assert len(records) == 2 and all(json.loads(r)["specs"] for r in records)


def test_a_fixed_hsv_colour_previews_in_the_editor(tmp_path):
    from fastapi.testclient import TestClient

    from lfw.editor.server import create_app
    spec = {"elements": [{"type": "GLOW", "color": ORANGE}]}
    client = TestClient(create_app(parse_spec(spec), save_path=tmp_path / "s.json", upload_dir=tmp_path / "u"),
                        base_url="http://127.0.0.1:8765")
    r = client.post("/api/preview", json={"spec": spec})
    assert r.status_code == 200 and r.content[:3] == b"\xff\xd8\xff"


# -- defect 2: NaN flares --------------------------------------------------------------------------------

def test_streaks_random_scale_is_bounded_and_never_gives_nan():
    assert "elements[0] (STREAKS).random_scale: must be <= 1.0" in problem(
        [{"type": "STREAKS", "random_scale": 2.0, "light_falloff": 1.5}])
    img = render([{"type": "STREAKS", "random_scale": 1.0, "light_falloff": 1.5, "streaks_count": 7}])
    assert np.isfinite(img).all() and img.max() > 1


def test_streak_lengths_are_never_negative_even_past_the_bound():
    el = sample_spec(parse_spec([{"type": "STREAKS", "streaks_count": 8}]), 0).elements[0]
    el = {**el, "random_scale": 3.0, "light_falloff": 1.5}  # past the bound, as a hand-built concrete spec could be
    angles, lengths = streaks.streak_angles(el, 0.0)
    assert (lengths >= 0).all() and (lengths == 0).any()
    img = render_flare(FlareSpec(globals=sample_spec(parse_spec([]), 0).globals, elements=[el]), 48, 32, (24.0, 16.0))
    assert np.isfinite(img).all() and img.max() > 0


@pytest.mark.parametrize("etype", ["SHIMMER", "HOOP", "STREAKS", "GHOSTS"])
def test_huge_rotations_are_rejected_with_the_path(etype):
    text = problem([{"type": etype, "rotation": 3.5e38}])
    assert f"elements[0] ({etype}).rotation: must be <= 1e+06" in text and text.startswith("s.json: ")


@pytest.mark.parametrize("etype", ["SHIMMER", "HOOP", "STREAKS", "IRIS"])
def test_large_rotations_are_reduced_in_float64(etype):
    turns = 2 * math.pi * 100_000  # 628318 rad: in float32 the angle would be off by a few hundredths
    base = render([{"type": etype, "rotation": 0.3, "scale_x": 3, "scale_y": 3}])
    far = render([{"type": etype, "rotation": 0.3 + turns, "scale_x": 3, "scale_y": 3}])
    assert np.isfinite(far).all()
    np.testing.assert_allclose(far, base, atol=1e-3 * base.max())


def test_the_renderer_never_returns_nan_it_names_the_element():
    spec = sample_spec(parse_spec([{"type": "GLOW"}, {"type": "RING"}]), 0)
    bad = FlareSpec(globals=spec.globals, elements=[spec.elements[0], {**spec.elements[1], "intensity": math.nan}])
    with pytest.raises(SpecError, match=r"elements\[1\] \(RING\): the renderer produced NaN"):
        render_flare(bad, 32, 32, (16.0, 16.0))


# -- defect 3: numbers ----------------------------------------------------------------------------------

def test_an_integer_literal_beyond_float_range_is_a_spec_error():
    with pytest.raises(SpecError, match=r"elements\[0\] \(GLOW\)\.intensity: out of range: an integer of 401 digits"):
        loads_spec('[{"type": "GLOW", "intensity": 1' + "0" * 400 + "}]")
    with pytest.raises(SpecError, match="malformed JSON"):  # past Python's 4300-digit limit
        loads_spec('[{"type": "GLOW", "intensity": ' + "9" * 5000 + "}]")


@pytest.mark.parametrize("name", ["location_x", "location_y", "position"])
def test_positions_are_bounded(name):
    assert f"elements[0] (GLOW).{name}: must be <= 1000.0" in problem([{"type": "GLOW", name: 1e300}])
    img = render([{"type": "GLOW", name: POSITION_LIMIT}])
    assert np.isfinite(img).all()


def test_ghost_jitter_is_bounded():
    assert "(GHOSTS).ghosts_random_x: must be <= 1000.0" in problem([{"type": "GHOSTS", "ghosts_random_x": 1e300}])
    assert np.isfinite(render([{"type": "GHOSTS", "ghosts_random_x": -POSITION_LIMIT}])).all()


def test_seeds_lie_in_0_to_2_63():
    assert "random_rot_seed: must be <= 2**63 - 1" in problem([{"type": "STREAKS", "random_rot_seed": 2 ** 63}])
    assert "random_rot_seed: must not be negative" in problem([{"type": "STREAKS", "random_rot_seed": -1}])
    for el in ({"type": "STREAKS", "random_rot": 0.5, "random_rot_seed": SEED_MAX, "random_scale_seed": SEED_MAX},
               {"type": "GHOSTS", "ghosts_random_loc_seed": SEED_MAX, "random_rot_seed": SEED_MAX, "random_rot": 1},
               {"type": "SHIMMER", "shimmer_length_seed": SEED_MAX}, {"type": "RING", "ring_width_seed": SEED_MAX},
               {"type": "SCATTER_STREAK", "streak_seed": SEED_MAX, "streak_count": 3, "streak_angle_spread": 1}):
        img = render([el])
        assert np.isfinite(img).all() and img.max() > 0


def test_a_randint_past_int64_is_rejected_and_one_up_to_it_samples():
    assert "ghosts_random_loc_seed.randint[1]: must be <= 2**63 - 1" in problem(
        [{"type": "GHOSTS", "ghosts_random_loc_seed": {"randint": [0, 2 ** 63]}}])
    spec = sample_spec(parse_spec([{"type": "GHOSTS", "ghosts_random_loc_seed": {"randint": [0, SEED_MAX]}}]), 5)
    assert 0 <= spec.elements[0]["ghosts_random_loc_seed"] <= SEED_MAX


def test_ghosts_random_rot_huge_is_rejected():
    assert "(GHOSTS).random_rot: must be <= 1e+06" in problem([{"type": "GHOSTS", "random_rot": 1e308}])
    assert np.isfinite(render([{"type": "GHOSTS", "random_rot": 1e6}])).all()


def test_deep_nesting_is_a_spec_error_not_a_recursion_error(tmp_path):
    deep = tmp_path / "deep.json"
    deep.write_text("[" * 10000 + "]" * 10000)
    with pytest.raises(SpecError, match=f"{deep}: nested too deeply"):
        load_spec(deep)
    choice = 1
    for _ in range(400):
        choice = {"choice": [choice]}
    with pytest.raises(SpecError, match="nested more than 32 levels deep"):
        parse_spec([{"type": "GLOW", "intensity": choice}])
    three = {"choice": [{"choice": [{"choice": [0.5, {"uniform": [1, 2]}]}]}]}
    assert 0.5 <= sample_spec(parse_spec([{"type": "GLOW", "intensity": three}]), 1).elements[0]["intensity"] <= 2


@pytest.mark.parametrize("blades", [1, 2])
def test_one_or_two_aperture_blades_render_as_a_circular_aperture(blades):
    circle = render([{"type": "DIFFRACTION", "aperture_blades": 0}])
    img = render([{"type": "DIFFRACTION", "aperture_blades": blades}])
    np.testing.assert_array_equal(img, circle)
    assert np.isfinite(render([{"type": "LENS_GHOSTS", "aperture_blades": blades}])).all()


@pytest.mark.parametrize("name", ["a" * 5000, "bad\x00name.png", "~no-such-user-here/x.png"])
def test_unusable_texture_names_are_spec_errors_with_the_path(name):
    assert "elements[0] (IMAGE).image: texture" in problem([{"type": "IMAGE", "image": name}])


def test_a_texture_that_is_not_an_image_fails_validation_not_render(tmp_path):
    junk = tmp_path / "notes.png"
    junk.write_text("not an image")
    spec = write_json(tmp_path / "s.json", [{"type": "GHOSTS", "image": "notes.png"}])
    with pytest.raises(SpecError, match=r"elements\[0\] \(GHOSTS\)\.image: texture .*notes\.png.*not a readable image"):
        load_spec(spec)


def test_a_truncated_texture_with_a_good_header_fails_validation_not_render(tmp_path):
    ok, buf = cv2.imencode(".png", (np.random.default_rng(0).random((256, 256, 3)) * 255).astype(np.uint8))
    (tmp_path / "cut.png").write_bytes(buf.tobytes()[: len(buf) // 2])  # the header is intact, the data is not
    spec = write_json(tmp_path / "s.json", [{"type": "IMAGE", "image": "cut.png"}])
    with pytest.raises(SpecError, match=r"elements\[0\] \(IMAGE\)\.image: texture .*cut\.png"):
        load_spec(spec)


def test_texture_and_lens_errors_are_spec_errors(tmp_path):
    assert issubclass(TextureError, SpecError) and issubclass(LensError, SpecError)
    with pytest.raises(TextureError):
        load_texture(str(tmp_path / "missing.png"))
    bad = write_json(tmp_path / "lens.json", {"surfaces": []})
    with pytest.raises(LensError, match="lens.json: missing field"):
        load_lens_file(str(bad))
    assert "elements[0] (LENS_GHOSTS).lens: lens" in problem([{"type": "LENS_GHOSTS", "lens": str(bad)}])


def test_the_element_count_is_capped_and_problems_listed_are_capped():
    assert f"at most {MAX_ELEMENTS} are allowed" in problem([{"type": "GLOW"}] * (MAX_ELEMENTS + 1))
    text = problem([{"type": "GLOW", "intensity": -1}] * 100)
    assert text.startswith("s.json: 100 problems:") and text.endswith("... and 80 more")


# -- defect 4: bounded cost -----------------------------------------------------------------------------

def test_a_wide_feather_blurs_a_reduced_texture_with_the_same_result():
    tex = load_texture("Glow.jpg")
    fast, growth = feathered_texture(CPU, "Glow.jpg", 0, 20.0)
    assert max(fast.shape) < max(tex.shape)  # the wide blur ran on a smaller copy
    sigma = 0.2 * tex.shape[1]  # the reference: the full texture blurred directly
    pad = int(math.ceil(3 * sigma))
    exact = cv2.GaussianBlur(cv2.copyMakeBorder(tex, pad, pad, pad, pad, cv2.BORDER_CONSTANT, value=0), (0, 0), sigma)
    assert abs(growth - exact.shape[1] / tex.shape[1]) < 0.02
    up = cv2.resize(fast, exact.shape[1::-1], interpolation=cv2.INTER_LINEAR)
    assert np.abs(up - exact).max() < 0.02 * exact.max()


def test_the_slowest_image_element_renders_and_is_blurred():
    img = render([{"type": "IMAGE", "scale_x": 10, "scale_y": 10, "feather": 100}], light=(32.0, 24.0))
    assert np.isfinite(img).all()
    assert img[24, 32, 0] > 0 and img[0, 0, 0] > 0.5 * img[24, 32, 0]  # a very wide, soft blob


def test_random_length_streaks_match_the_analytic_profile():
    el = {"type": "STREAKS", "streaks_count": 5, "random_scale": 0.8, "random_scale_seed": 3, "scale_x": 4,
          "scale_y": 0.3, "light_falloff": 1.7, "use_global_color": 0}
    spec = sample_spec(parse_spec({"detect_borders": 0, "elements": [el]}), 0)
    w = h = 64
    img = render_flare(spec, w, h, (32.0, 32.0))[..., 0]
    e = spec.elements[0]
    unit = w / 10
    xs = (np.arange(w) + 0.5 - 32.0) / unit
    dx, dy = xs[None, :], -xs[:, None]
    d = np.sqrt(np.maximum(dx * dx + dy * dy, (0.5 / unit) ** 2))
    ww = streaks.ANGULAR * e["scale_y"] / e["scale_x"]
    angles, lengths = streaks.streak_angles(e, 0.0)
    assert not np.allclose(lengths, lengths[0])  # the per-streak (table) path
    exact = np.zeros_like(d)
    for a, length in zip(angles, lengths):
        u, v = dx * math.cos(a) + dy * math.sin(a), dy * math.cos(a) - dx * math.sin(a)
        exact += u * u / (u * u + v * v / ww ** 2 + 1e-12) * streaks._radial(
            d.astype(np.float32), e["scale_x"] * length, e["light_falloff"], 0)
    np.testing.assert_allclose(img, exact, rtol=0.02, atol=1e-3 * exact.max())


# -- defect 6 (spec side): special files ----------------------------------------------------------------

def _returns_within(fn, seconds=30):
    box = {}

    def run():
        try:
            fn()
        except BaseException as exc:  # noqa: BLE001 - handed to the test
            box["error"] = exc
    t = threading.Thread(target=run, daemon=True)
    t.start()
    t.join(seconds)
    assert not t.is_alive(), "blocked"
    return box.get("error")


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="needs FIFOs")
def test_a_fifo_spec_is_refused_without_blocking(tmp_path, capsys):
    fifo = tmp_path / "spec.json"
    os.mkfifo(fifo)
    error = _returns_within(lambda: load_spec(fifo))
    assert isinstance(error, SpecError) and "is not a regular file" in str(error)
    err = one_line_error(capsys, ["validate", "-lf", str(fifo)])
    assert str(fifo) in err and "not a regular file" in err
    lens = tmp_path / "lens.json"
    os.mkfifo(lens)
    error = _returns_within(lambda: load_lens_file(str(lens)))
    assert isinstance(error, LensError) and "not a regular file" in str(error)


@pytest.mark.skipif(not os.path.exists("/dev/zero"), reason="needs /dev/zero")
def test_dev_zero_as_a_spec_is_refused(capsys):
    with pytest.raises(SpecError, match="/dev/zero: is not a regular file"):
        load_spec("/dev/zero")
    one_line_error(capsys, ["render", "-lf", "/dev/zero", "-o", "x.png"])


def test_a_spec_file_over_16_mb_is_refused(tmp_path):
    big = tmp_path / "big.json"
    with open(big, "wb") as fh:
        fh.truncate(MAX_SPEC_BYTES + 1)  # sparse: no 16 MB written
    with pytest.raises(SpecError, match=f"is {MAX_SPEC_BYTES + 1} bytes; a spec file may have at most"):
        load_spec(big)


def test_a_folder_and_non_utf8_bytes_are_spec_errors(tmp_path):
    with pytest.raises(SpecError, match="is a folder"):
        load_spec(tmp_path)
    bad = tmp_path / "latin.json"
    bad.write_bytes(b'[{"type": "GLOW", "name": "\xe9"}]')
    with pytest.raises(SpecError, match="is not UTF-8 text"):
        load_spec(bad)


# -- CLI: one line, exit status 2 -----------------------------------------------------------------------

@pytest.mark.parametrize("text, expected", [
    ('[{"type": "GLOW", "intensity": 1' + "0" * 400 + "}]", "out of range"),
    ("[" * 10000 + "]" * 10000, "nested too deeply"),
    ('[{"type": "SHIMMER", "rotation": 3.5e38}]', "rotation: must be <="),
    ('[{"type": "IMAGE", "image": "' + "a" * 5000 + '"}]', "image: texture"),
    ('[{"type": "GLOW", "color": {"hsv": [30, 0.5]}}]', "color.hsv: expected [hue, saturation, value]"),
    ('[{"type": "STREAKS", "random_rot_seed": 9223372036854775808}]', "must be <= 2**63 - 1"),
])
@pytest.mark.parametrize("command", ["validate", "render"])
def test_the_cli_prints_one_line_and_exits_2(tmp_path, capsys, text, expected, command):
    spec = tmp_path / "bad.json"
    spec.write_text(text)
    argv = [command, "-lf", str(spec)] + (["-o", str(tmp_path / "o.png"), "-rx", "32", "-ry", "32"]
                                         if command == "render" else [])
    err = one_line_error(capsys, argv)
    assert err.startswith(f"lfw {command}: error: {spec}: ") and expected in err
    assert not (tmp_path / "o.png").exists()


def test_a_large_light_disc_on_a_tiny_diffraction_element_stays_small():
    # source_size in PSF samples grows as the element shrinks: 1e-3 units asked for a 61 GiB kernel
    img = render([{"type": "DIFFRACTION", "source_size": 5.0, "scale_x": 1e-3, "scale_y": 1e-3}])
    assert np.isfinite(img).all()
    big = render([{"type": "DIFFRACTION", "source_size": 5.0, "scale_x": 2, "scale_y": 2}], light=(32.0, 24.0))
    assert np.isfinite(big).all() and big[24, 32].max() > 0


@pytest.mark.parametrize("text, expected", [
    ("[" * 10000 + "]" * 10000, "nested too deeply"),
    ('[{"type": "GLOW", "intensity": ' + "9" * 5000 + "}]", "malformed JSON"),
    ('[{"type": "GLOW", "color": {"hsv": [30, 0.5, 1.0]}}, {"type": "GLOW", "rotation": 1e300}]',
     "elements[1] (GLOW).rotation"),
])
def test_the_editor_open_answers_422_for_hostile_spec_text(tmp_path, text, expected):
    from fastapi.testclient import TestClient

    from lfw.editor.server import create_app
    client = TestClient(create_app(parse_spec([{"type": "GLOW"}]), save_path=tmp_path / "s.json",
                                   upload_dir=tmp_path / "u"), base_url="http://127.0.0.1:8765")
    r = client.post("/api/open", json={"text": text})
    assert r.status_code == 422 and expected in json.dumps(r.json())


def test_a_million_unknown_keys_give_one_short_warning():
    el = {"type": "GLOW", **{f"k{i}x": 1 for i in range(5000)}, "intensty": 2}
    warning, = parse_spec([el], source="s.json").warnings
    assert "(GLOW).k0x" in warning and "(GLOW).k19x" in warning and "(GLOW).k20x" not in warning
    assert warning.endswith("... and 4981 more")
    with pytest.raises(SpecError) as err:
        parse_spec([{"type": "GLOW", "intensty": 2, "x" * 5000: 1}], source="s.json", strict=True)
    assert "did you mean intensity?" in str(err.value) and len(str(err.value)) < 1000


def test_a_choice_has_at_most_1000_options():
    assert "intensity.choice: 1001 options; a choice may have at most 1000" in problem(
        [{"type": "GLOW", "intensity": {"choice": [1.0] * 1001}}])
    assert "image.choice: 1001 options" in problem([{"type": "IMAGE", "image": {"choice": ["Glow.jpg"] * 1001}}])
    spec = sample_spec(parse_spec([{"type": "GLOW", "intensity": {"choice": [1.0] * 999 + [2.0]}}]), 0)
    assert spec.elements[0]["intensity"] in (1.0, 2.0)


def test_a_huge_scatter_streak_is_cut_to_the_frame():
    # half its strip was 8 million px across (a 26 GiB array at 1920x1080): now only what reaches the frame
    el = {"type": "SCATTER_STREAK", "scale_x": 50, "scale_y": 50, "streak_widening": 20, "spectral_spread": 2,
          "streak_haze": 10, "streak_count": 8, "streak_angle_spread": 3.2}
    img = render({"scale": 100, "detect_borders": 0, "elements": [el]}, light=(5.0, 5.0))
    assert np.isfinite(img).all() and img.min() > 0  # the streak's core covers the whole frame


def test_a_long_thin_scatter_streak_has_a_bounded_strip():
    from lfw.render.elements.scatter_streak import MAX_STRIP_SAMPLES, strip
    image, half_u, half_v = strip(24000.0, 7.2, 1.0, 2.0, 2.0, step_u=1.0, step_v=1.0, haze=10.0)
    assert image.shape[0] * image.shape[1] <= MAX_STRIP_SAMPLES and np.isfinite(image).all()
    assert half_u == 24000.0 and image[:, image.shape[1] // 2].max() > 0.5  # still the whole streak, bright at the light


def test_a_light_far_outside_the_frame_is_a_clear_error_through_the_library_api():
    from lfw.spec import parse_spec
    spec = sample_spec(parse_spec({"elements": [{"type": "VEILING_GLARE"}]}), 1)
    with pytest.raises(ValueError, match=r"light position must be two finite pixel coordinates within \+-1e\+06"):
        render_flare(spec, 48, 32, (1e39, 0.0))
    assert np.isfinite(render_flare(spec, 48, 32, (1e6, 0.0))).all()  # the bound itself renders
