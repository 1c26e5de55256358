"""The one sampling pipeline: every caller gives the pipeline's flare for the same sample;
named random streams; paths looked up once; no import cycle."""
from __future__ import annotations

import json
import subprocess
import sys

import cv2
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from lfw.cli.main import main
from lfw.options import FlareOptions
from lfw.pipeline import FlareSample, RenderRequest, draw_sample, render_sample
from lfw.spec import load_spec, parse_spec, sample_seed

W, H = 96, 64


def pipeline_image(template, seed, options=None, background=None, w=W, h=H):
    options = options or FlareOptions()
    return render_sample(draw_sample(template, seed, w, h, options, background), background).image


def test_gen_writes_the_pipeline_sample(tmp_path):
    out = tmp_path / "out"
    assert main(["gen", "-s", "3", "-o", str(out), "-lf", "vintage_lens", "--format", "png", "-rx", str(W),
                 "-ry", str(H), "--seed", "5", "--lights", "1-3", "--workers", "1"]) == 0
    template = load_spec("vintage_lens")
    for line in (out / "metadata.jsonl").read_text().splitlines():
        rec = json.loads(line)
        seed = sample_seed(5, rec["index"])
        assert rec["seed"] == seed
        sample = draw_sample(template, seed, W, H, FlareOptions(lights=(1, 3)))
        assert sample.origins == [tuple(o) for o in rec["origins"]]
        written = cv2.cvtColor(cv2.imread(str(out / rec["file_name"])), cv2.COLOR_BGR2RGB)
        assert np.array_equal(render_sample(sample).image, written)


def test_logged_sample_reads_back_as_the_drawn_one(tmp_path):
    template = load_spec("vintage_lens")
    sample = draw_sample(template, 77, W, H, FlareOptions(lights=(2, 2)), layered=True)
    again = FlareSample.from_record(json.loads(json.dumps(sample.record())))
    assert again.origins == sample.origins and again.layered
    a, b = render_sample(sample), render_sample(again)
    assert np.array_equal(a.flare, b.flare)
    assert set(a.layers) == {"source", "scattering", "reflective"}


def test_render_command_is_the_pipeline_sample_at_a_fixed_origin(tmp_path):
    out = tmp_path / "r.png"
    assert main(["render", "-lf", "vintage_lens", "-o", str(out), "-rx", str(W), "-ry", str(H),
                 "--seed", "9", "--origin", "30,20"]) == 0
    want = pipeline_image(load_spec("vintage_lens"), 9, FlareOptions(origin_mode="fixed", origin=(30, 20)))
    assert np.array_equal(cv2.cvtColor(cv2.imread(str(out)), cv2.COLOR_BGR2RGB), want)


def test_preview_tile_is_the_pipeline_sample():
    from lfw.preview import render_tile
    template = load_spec("vintage_lens")
    tile = render_tile(template, 4, W, H, outside_percent=10.0, label=False)
    assert np.array_equal(tile, pipeline_image(template, 4, FlareOptions(outside_image=10.0)))


def test_editor_preview_is_the_pipeline_sample_at_its_size():
    from lfw.editor.render_service import RenderService
    template = load_spec("vintage_lens")
    background = np.full((2 * H, 2 * W, 3), 50, np.uint8)
    service = RenderService(2 * W, 2 * H, background)
    view = service.render_view(template, 6, (60.0, 40.0), max_width=W)  # half size: light at (30, 20)
    want = pipeline_image(template, 6, FlareOptions(origin_mode="fixed", origin=(30.0, 20.0)),
                          np.full((H, W, 3), 50, np.uint8))
    assert np.array_equal(view, want)


def test_flare_dataset_item_is_the_pipeline_sample():
    torch = pytest.importorskip("torch")
    from lfw.torch import FlareDataset
    ds = FlareDataset(4, spec="vintage_lens", size=(H, W), seed=2, lights=(1, 2), layers=("flare_hdr",))
    item = ds[3]
    sample = draw_sample(load_spec("vintage_lens"), sample_seed(2, 3), W, H, FlareOptions(lights=(1, 2)))
    rendered = render_sample(sample, np.zeros((H, W, 3), np.uint8))
    assert torch.equal(item["flare_hdr"], torch.from_numpy(rendered.flare.transpose(2, 0, 1).copy()))
    flared = torch.round(item["flared"] * 255.0).to(torch.uint8).numpy().transpose(1, 2, 0)
    assert np.array_equal(flared, rendered.image)


@pytest.mark.parametrize("dtype", [np.uint8, np.float32])
def test_lens_flare_is_the_pipeline_sample(dtype):
    pytest.importorskip("albumentations")
    from lfw.albumentations import LensFlare
    img = np.random.default_rng(0).integers(0, 120, (H, W, 3)).astype(np.uint8)
    if dtype == np.float32:
        img = img.astype(np.float32) / 255.0
    transform = LensFlare(spec="vintage_lens", lights=(1, 3), p=1.0)
    out = transform.apply(img, flare_seed=12345)
    assert out.dtype == dtype
    assert np.array_equal(out, pipeline_image(load_spec("vintage_lens"), 12345, FlareOptions(lights=(1, 3)), img))


def test_more_lights_keep_the_first_lights_draws():
    template = load_spec("vintage_lens")
    one = draw_sample(template, 31, W, H, FlareOptions(lights=(1, 1)))
    three = draw_sample(template, 31, W, H, FlareOptions(lights=(3, 3)))
    assert three.origins[0] == one.origins[0] and three.light_seeds[0] == one.light_seeds[0] == 31
    assert three.specs[0].to_json() == one.specs[0].to_json()
    assert len(set(three.origins)) == 3


def test_dust_count_does_not_move_the_scratches():
    from lfw.optics import ApertureSpec
    from lfw.optics.aperture import make_pupil

    def pupil(dust, scratches):
        return np.abs(make_pupil(ApertureSpec(size=96, blades=6, dust_count=dust, scratch_count=scratches,
                                              scratch_width=0.03, scratch_opacity=1.0, seed=4)))

    clear = pupil(0, 0)
    inside = clear == 1.0
    scratches = pupil(0, 3)
    assert (scratches[inside] < 0.5).sum() > 20  # the scratches are there
    for dust in (5, 40):  # dust and scratches multiply: each stays where it was
        both, dust_only = pupil(dust, 3), pupil(dust, 0)
        assert np.allclose(both[inside], dust_only[inside] * scratches[inside], atol=1e-6)


def test_scratches_do_not_move_the_dust():
    from lfw.optics import ApertureSpec
    from lfw.optics.aperture import make_pupil
    a = make_pupil(ApertureSpec(size=64, dust_count=10, scratch_count=0, seed=2))
    b = make_pupil(ApertureSpec(size=64, dust_count=10, scratch_count=4, scratch_opacity=1.0, seed=2))
    clear = np.abs(make_pupil(ApertureSpec(size=64, scratch_count=4, scratch_opacity=1.0, seed=2)))
    untouched = clear == np.abs(make_pupil(ApertureSpec(size=64, seed=2)))
    assert np.array_equal(a[untouched], b[untouched])


def test_texture_paths_are_looked_up_once_per_template(tmp_path, monkeypatch):
    import lfw.spec.sample as sampling
    tex = tmp_path / "a.png"
    cv2.imwrite(str(tex), np.full((16, 16), 200, np.uint8))
    cv2.imwrite(str(tmp_path / "b.png"), np.full((16, 16), 100, np.uint8))
    template = parse_spec([{"type": "GHOSTS", "image": {"choice": ["a.png", "b.png"]}, "ghosts_count": 1}],
                          base_dir=tmp_path)
    calls = []
    real = sampling.resolve_texture_path
    monkeypatch.setattr(sampling, "resolve_texture_path", lambda *a: calls.append(a) or real(*a))
    drawn = {sampling.sample_spec(template, s).elements[0]["image"] for s in range(12)}
    assert drawn == {str(tex.resolve()), str((tmp_path / "b.png").resolve())}
    assert len(calls) == 2  # once per path, not once per sample


def test_the_pipeline_does_not_import_the_dataset_package():
    code = ("import sys, lfw.options, lfw.pipeline\n"
            "assert not any(m.startswith('lfw.dataset') for m in sys.modules), sorted(sys.modules)\n"
            "import lfw.dataset.runner\n")
    subprocess.run([sys.executable, "-c", code], check=True)


def test_float_and_8bit_blend_modes_agree():
    from lfw.color.composite import MODES, composite, composite_float
    rng = np.random.default_rng(1)
    img = rng.integers(0, 256, (8, 8, 3)).astype(np.uint8)
    flare = (rng.random((8, 8, 3)) ** 3).astype(np.float32)
    for mode in MODES:
        u8 = composite(img, flare, mode).astype(int)
        f = composite_float(img.astype(np.float32) / 255.0, flare, mode)
        assert np.abs(np.round(f * 255.0) - u8).max() <= 1, mode


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**64 - 1), lo=st.integers(1, 3), extra=st.integers(0, 3),
       outside=st.floats(0, 200), mode=st.sampled_from(["random", "center", "centre"]))
def test_drawn_lights_stay_in_their_ranges_and_repeat(seed, lo, extra, outside, mode):
    template = load_spec("default")
    options = FlareOptions(origin_mode=mode, lights=(lo, lo + extra), outside_image=outside)
    a = draw_sample(template, seed, 40, 30, options)
    assert lo <= len(a.origins) <= lo + extra == options.lights[1]
    mx, my = 40 * outside / 200, 30 * outside / 200
    assert all(-mx <= x <= 40 + mx and -my <= y <= 30 + my for x, y in a.origins)
    assert a.record() == draw_sample(template, seed, 40, 30, options).record()


def test_the_fused_image_is_the_image_of_the_flare():
    sample = draw_sample(load_spec("lf_spark"), 3, W, H, FlareOptions(lights=(2, 2)))
    photo = np.random.default_rng(3).integers(0, 256, (H, W, 3)).astype(np.uint8)
    for background in (None, photo):
        fused = render_sample(sample, background, RenderRequest(keep_flare=False))
        kept = render_sample(sample, background)
        assert fused.flare is None and kept.flare is not None
        assert np.array_equal(fused.image, kept.image)


def test_a_non_finite_render_is_an_error_on_the_fused_path_too(monkeypatch):
    from lfw.render import renderer
    from lfw.spec import SpecError

    def broken(layout, canvas):
        canvas.whole(2).pixels[:] = np.nan

    monkeypatch.setattr(renderer.ELEMENT_RENDERERS["GLOW"], "draw", broken)
    sample = draw_sample(parse_spec([{"type": "GLOW"}]), 0, W, H)
    for keep_flare in (True, False):
        with pytest.raises(SpecError, match=r"elements\[0\] \(GLOW\)"):
            render_sample(sample, np.zeros((H, W, 3), np.uint8), RenderRequest(keep_flare=keep_flare))
