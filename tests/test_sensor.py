"""lfw.sensor: shot + read noise in linear light, exact pairs, no 8-bit contour rings."""
import json

import cv2
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from lfw.cli.main import main
from lfw.color.encode import decode_srgb8, encode_srgb8
from lfw.pipeline import FlareSample, draw_sample, render_sample
from lfw.sensor import Sensor, expose, expose_images, noise_fields, sensor_from_values
from lfw.spec import SpecError, dumps_spec, parse_spec
from lfw.spec.sample import sample_sensor_values

W, H = 96, 64


def make_sources(folder, n=3):
    folder.mkdir(parents=True, exist_ok=True)
    rng = np.random.default_rng(4)
    for i in range(n):
        img = rng.integers(20, 120, (H, W, 3), dtype=np.uint8)
        cv2.imwrite(str(folder / f"s{i}.png"), img)
    return folder


def read(path):
    return cv2.imread(str(path), cv2.IMREAD_UNCHANGED)


def test_noise_variance_grows_with_the_signal_as_shot_noise_predicts():
    sensor = Sensor(full_well=5000.0, gain=10.0, read_noise=3.0, frames=2)
    levels = np.array([0.0, 0.02, 0.1, 0.3, 0.6], np.float32)
    scene = np.broadcast_to(levels[:, None, None], (5, 20000, 3)).copy()
    z_scene, z_flare = noise_fields(11, 5, 20000)
    gt, _ = expose(sensor, scene, np.zeros_like(scene), z_scene, z_flare)
    var = (gt - scene).reshape(5, -1).var(axis=1)
    electrons = 5000.0 / 10.0
    slope, intercept = np.polyfit(levels, var, 1)
    # Poisson: variance = signal / (electrons x frames); read noise: a constant floor
    assert slope == pytest.approx(1.0 / (electrons * 2), rel=0.03)
    assert intercept == pytest.approx((3.0 / electrons) ** 2 / 2, rel=0.1)
    assert np.all(np.diff(var) > 0)


def test_input_minus_gt_is_the_flare_and_its_own_shot_noise_alone():
    sensor = Sensor(full_well=3000.0, gain=4.0, read_noise=2.0, frames=1)
    rng = np.random.default_rng(0)
    scene = rng.uniform(0.0, 0.5, (64, 512, 3)).astype(np.float32)
    flare = np.full_like(scene, 0.2)
    z_scene, z_flare = noise_fields(3, 64, 512)
    gt, inp = expose(sensor, scene, flare, z_scene, z_flare)
    extra = inp - gt - flare
    # the flare's photons: their own variance, independent of the scene's noise
    assert extra.var() == pytest.approx(0.2 / 750.0, rel=0.03)
    assert abs(np.corrcoef(extra.ravel(), (gt - scene).ravel())[0, 1]) < 0.02
    # the flared picture's noise is that of scene + flare, as one exposure would have it
    assert (inp - scene - flare).var() == pytest.approx(sensor.variance(scene + flare).mean(), rel=0.03)


def test_without_scene_noise_gt_is_the_source_itself_and_only_the_flare_is_noisy():
    sensor = Sensor(scene_noise=False)
    bg = np.random.default_rng(1).integers(0, 200, (40, 50, 3), dtype=np.uint8)
    flare = np.zeros((40, 50, 3), np.float32)
    flare[:, 25:] = 0.3
    gt, image = expose_images(sensor, 5, bg, flare)
    assert gt is bg
    assert np.array_equal(image[:, :25], bg[:, :25])
    assert not np.array_equal(image[:, 25:], encode_srgb8(decode_srgb8(bg[:, 25:]) + 0.3))


def test_a_sample_draws_one_sensor_from_the_spec_with_ranges_and_logs_it():
    template = parse_spec({"sensor": 1, "sensor_gain": {"uniform": [2, 32]}, "sensor_frames": 4,
                           "elements": [{"type": "GLOW"}]})
    gains = {sensor_from_values(sample_sensor_values(template, s)).gain for s in range(5)}
    assert len(gains) == 5 and all(2 <= g <= 32 for g in gains)
    sample = draw_sample(template, 9, 64, 48)
    assert sample.record()["sensor"] == {**sample.sensor.to_json(), "frames": 4}
    back = FlareSample.from_record(json.loads(json.dumps(sample.record())))
    assert back.sensor == sample.sensor
    bg = np.full((48, 64, 3), 40, np.uint8)
    a, b = render_sample(sample, bg), render_sample(back, bg)
    assert np.array_equal(a.image, b.image) and np.array_equal(a.gt, b.gt)
    assert sensor_from_values(sample_sensor_values(parse_spec({"elements": []}), 0)) is None


def test_sensor_settings_round_trip_through_the_spec_file(tmp_path):
    data = {"format": "lfw-spec/1", "sensor": 1, "sensor_full_well": 9000.0,
            "sensor_gain": {"uniform": [4.0, 16.0]}, "sensor_scene_noise": 0, "elements": [{"type": "GLOW"}]}
    assert json.loads(dumps_spec(parse_spec(data))) == data
    src, dst = tmp_path / "in.json", tmp_path / "out.json"
    src.write_text(json.dumps(data))
    assert main(["convert", "-lf", str(src), "-o", str(dst)]) == 0
    assert json.loads(dst.read_text()) == data


@pytest.mark.parametrize("key, value, words", [
    ("sensor_gain", 0, "sensor_gain: must be >= 1"),
    ("sensor_full_well", -5, "sensor_full_well: must be >= 100"),
    ("sensor_read_noise", "lots", "sensor_read_noise: expected a number"),
    ("sensor_frames", 2.5, "sensor_frames"),
    ("sensor", 3, "sensor:"),
    ("sensor_grain", 9, "sensor_grain: must be <= 8"),
    ("sensor_grain_share", -0.5, "sensor_grain_share: must not be negative"),
    ("sensor_channel_correlation", 1.0, "sensor_channel_correlation: must be <= 0.95"),
])
def test_bad_sensor_values_are_named_in_the_spec_message(key, value, words):
    with pytest.raises(SpecError) as info:
        parse_spec({"sensor": 1, key: value, "elements": []})
    assert words in str(info.value)


def test_lfw_gen_names_the_file_and_property_of_a_bad_sensor_setting(tmp_path, capsys):
    spec = tmp_path / "noisy.json"
    spec.write_text(json.dumps({"sensor": 1, "sensor_gain": 1000, "elements": [{"type": "GLOW"}]}))
    code = main(["gen", "-lf", str(spec), "-s", "1", "-rx", "32", "-ry", "32", "-o", str(tmp_path / "o")])
    err = capsys.readouterr().err
    assert code != 0 and "noisy.json" in err and "sensor_gain" in err and "Traceback" not in err


def test_the_sensor_needs_the_linear_composite(tmp_path, capsys):
    code = main(["gen", "-s", "1", "-rx", "32", "-ry", "32", "-o", str(tmp_path / "o"), "--sensor", "on",
                 "--composite", "max"])
    assert code != 0 and "--composite linear" in capsys.readouterr().err


def test_pairs_with_the_sensor_share_the_scene_noise_and_keep_the_flare_clean(tmp_path):
    src = make_sources(tmp_path / "src")
    args = ["gen", "-lf", "night_street_light", "-s", str(src), "--pairs", "--hdr", "--seed", "3",
            "--origin", "40,30", "--workers", "1"]
    assert main(args + ["-o", str(tmp_path / "clean")]) == 0
    assert main(args + ["-o", str(tmp_path / "noisy"), "--sensor", "on"]) == 0
    clean, noisy = tmp_path / "clean", tmp_path / "noisy"
    for i in range(3):
        name = f"s{i}.png"
        source = read(src / name)
        gt, inp, flare = read(noisy / "gt" / name), read(noisy / "input" / name), read(noisy / "flare" / name)
        assert not np.array_equal(gt, source)  # gt/ carries the scene's noise: no longer the source
        # the flare, its mask and its HDR layer stay the clean flare
        for folder in ("flare", "mask"):
            assert (noisy / folder / name).read_bytes() == (clean / folder / name).read_bytes()
        assert (noisy / "flare_hdr" / f"s{i}.exr").read_bytes() == (clean / "flare_hdr" / f"s{i}.exr").read_bytes()
        # where the flare is below a 16-bit code, input/ is gt/ (one noise field in both; a value
        # on a rounding edge may move by one code)
        dark = flare.max(axis=2) == 0
        diff = np.abs(inp[dark].astype(int) - gt[dark])
        assert dark.sum() > 100 and diff.max() <= 1 and (diff == 0).mean() > 0.99
        assert not np.array_equal(inp[~dark], gt[~dark])
    rec = json.loads((noisy / "metadata.jsonl").read_text().splitlines()[0])
    assert rec["sensor"]["full_well"] == Sensor().full_well and rec["gt_file_name"].endswith(".png")


def test_sensor_noise_is_the_same_for_any_number_of_workers(tmp_path):
    src = make_sources(tmp_path / "src", n=4)
    outs = []
    for workers in ("1", "2"):
        out = tmp_path / f"w{workers}"
        assert main(["gen", "-s", str(src), "-o", str(out), "--pairs", "--sensor", "on", "--seed", "8",
                     "--workers", workers]) == 0
        outs.append(out)
    for folder in ("input", "gt"):
        for i in range(4):
            assert (outs[0] / folder / f"s{i}.png").read_bytes() == (outs[1] / folder / f"s{i}.png").read_bytes()


def _longest_run(codes: np.ndarray) -> int:
    """Longest run of equal neighbouring values."""
    change = np.flatnonzero(np.diff(codes.astype(np.int64)) != 0)
    edges = np.concatenate(([-1], change, [codes.size - 1]))
    return int(np.diff(edges).max())


def _smooth_glare(size=400):
    """A veiling-glare-like tail, falling as r^-2 from a lamp at the centre, on a dark scene."""
    yy, xx = np.mgrid[0:size, 0:size] + 0.5
    r = np.hypot(xx - size / 2, yy - size / 2)
    flare = (0.05 / (1.0 + (r / 12.0) ** 2)).astype(np.float32)
    return np.repeat(flare[:, :, None], 3, axis=2), np.full((size, size, 3), 8, np.uint8)


def test_no_contour_rings_after_an_eight_times_gain_on_smooth_glare():
    flare, scene = _smooth_glare()
    plain = encode_srgb8(decode_srgb8(scene) + flare)
    _, noisy = expose_images(Sensor(), 2, scene, flare)
    for image, banded in ((plain, True), (noisy, False)):
        gained = np.clip(image[:, :, 1].astype(np.int64) * 8, 0, 255)
        radius = gained[200, 200 + 30:]          # where the gain leaves the glare unclipped
        assert radius.max() < 255
        ring = gained[100:300, 100:300]
        # a contour ring: the same code along a long stretch of radius, and few levels on a circle
        if banded:
            assert _longest_run(radius) >= 20
        else:
            assert _longest_run(radius) <= 5
            yy, xx = np.mgrid[100:300, 100:300] + 0.5
            circle = np.abs(np.hypot(xx - 200, yy - 200) - 90) < 0.5
            assert len(np.unique(ring[circle])) >= 6


def test_smartphone_night_glare_shows_no_contour_rings_after_an_eight_times_gain():
    """Contour rings are flat 8-bit plateaus: after an 8x gain, the share of 5 x 5 windows of
    one code in the glare annulus (the benchmark's ``flat%``; a run length along a line would
    also count the denoise texture's soft blotches)."""
    from lfw.options import FlareOptions
    from lfw.spec import load_spec
    template = load_spec("smartphone_night")
    bg = np.full((256, 256, 3), 6, np.uint8)
    yy, xx = np.mgrid[0:256, 0:256]
    radius = np.hypot(xx + 0.5 - 128, yy + 0.5 - 128)
    window = np.ones((5, 5), np.uint8)
    shares = {}
    for sensor in (0, 1):
        template.globals["sensor"] = sensor
        sample = draw_sample(template, 4, 256, 256, FlareOptions(origin=(128.0, 128.0)), clean=bg)
        gained = np.clip(render_sample(sample, bg).image[:, :, 1].astype(np.int64) * 8, 0, 255).astype(np.uint8)
        flat = cv2.erode(gained, window) == cv2.dilate(gained, window)
        annulus = (radius > 24) & (radius < 120) & (gained < 255)   # the glare's unclipped tail
        shares[sensor] = float(flat[annulus].mean())
    assert shares[0] >= 0.05 and shares[1] <= 0.01, shares


def test_float_backgrounds_get_the_same_noise_in_float():
    sensor = Sensor()
    bg8 = np.random.default_rng(2).integers(30, 200, (32, 40, 3), dtype=np.uint8)
    flare = np.full((32, 40, 3), 0.05, np.float32)
    gt8, im8 = expose_images(sensor, 7, bg8, flare)
    gtf, imf = expose_images(sensor, 7, bg8.astype(np.float32) / 255.0, flare)
    assert gtf.dtype == imf.dtype == np.float32
    assert np.abs(np.rint(gtf * 255) - gt8).max() <= 1 and np.abs(np.rint(imf * 255) - im8).max() <= 1


def _lag_correlation(field, lag):
    return float((field[:, :-lag] * field[:, lag:]).mean() / field.var())


def test_grain_puts_the_noise_in_soft_blotches_of_the_same_strength():
    """A phone's denoise texture: neighbours correlate, the per-pixel variance stays."""
    _, white = noise_fields(5, 128, 512)
    _, grained = noise_fields(5, 128, 512, grain=1.5, grain_share=0.5)
    _, blotchy = noise_fields(5, 128, 512, grain=1.5, grain_share=1.0)
    for field in (white, grained, blotchy):
        assert field.dtype == np.float32 and field.var() == pytest.approx(1.0, abs=0.06)
    assert abs(_lag_correlation(white, 1)) < 0.02
    assert 0.45 <= _lag_correlation(grained, 1) <= 0.65 and 0.25 <= _lag_correlation(grained, 2) <= 0.45
    assert _lag_correlation(blotchy, 1) > 0.85 and abs(_lag_correlation(grained, 8)) < 0.05


@given(grain=st.floats(0.0, 8.0), share=st.floats(0.0, 1.0), rho=st.floats(0.0, 0.95), seed=st.integers(0, 2 ** 32))
@settings(max_examples=25, deadline=None)
def test_any_grain_keeps_the_fields_finite_and_of_unit_variance(grain, share, rho, seed):
    z_scene, z_flare = noise_fields(seed, 96, 160, grain=grain, grain_share=share, channel_correlation=rho)
    for field in (z_scene, z_flare):
        assert field.shape == (96, 160, 3) and np.isfinite(field).all()
        # a blotch of sigma 8 px leaves few independent values in 96 x 160 px: a loose bound
        assert 0.4 <= field.var() <= 1.6


def test_pairs_with_grain_stay_exact_and_the_grain_is_logged(tmp_path):
    sensor = Sensor(full_well=3000.0, gain=4.0, read_noise=2.0, frames=1, grain=1.5, grain_share=0.5)
    scene = np.full((32, 48, 3), 0.1, np.float32)
    z_scene, z_flare = noise_fields(2, 32, 48, grain=1.5, grain_share=0.5)
    gt, inp = expose(sensor, scene, np.zeros_like(scene), z_scene, z_flare)
    assert np.array_equal(gt, inp)  # no flare: the flared picture is the clean one, noise and all
    values = {"sensor": 1, "sensor_grain": 1.5, "sensor_grain_share": 0.5}
    assert sensor_from_values(values).to_json()["grain"] == 1.5
    assert Sensor.from_json(sensor.to_json()) == sensor


@pytest.mark.parametrize("rho", [0.0, 0.3, 0.8])
def test_channel_correlation_makes_r_g_b_noise_move_together(rho):
    """Demosaicing and chroma denoise: no coloured confetti, the same variance per channel."""
    _, field = noise_fields(8, 128, 256, channel_correlation=rho)
    pixels = field.reshape(-1, 3)
    corr = np.corrcoef(pixels.T)
    for a, b in ((0, 1), (0, 2), (1, 2)):
        assert corr[a, b] == pytest.approx(rho, abs=0.03)
    assert pixels.var(axis=0) == pytest.approx([1.0, 1.0, 1.0], abs=0.03)
