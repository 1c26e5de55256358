"""The exact sRGB encode and linear composite, and the compiled kernels against their NumPy twins."""
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from lfw import jit
from lfw.color.codes import srgb8_code_tables
from lfw.color.composite import composite
from lfw.color.encode import encode_srgb8
from lfw.color.srgb import srgb8_reference_codes, srgb8_reference_decode
from lfw.render import pixel_kernels, render_canvas
from lfw.render.canvas import Canvas
from lfw.render.canvas_pass import trim_level
from lfw.render.frame import Frame
from lfw.spec import load_spec, sample_spec
from tests.conftest import random_canvas

SRC = Path(__file__).parent.parent / "src"
DECODE = srgb8_reference_decode()


def reference_composite(target_u8, flare_f32):
    """Decode sRGB in float64, add the float32 flare, clip, encode in float64, round half up."""
    return srgb8_reference_codes(DECODE[target_u8] + flare_f32.astype(np.float64)).astype(np.uint8)


def test_every_threshold_is_the_exact_decision_point_of_the_reference():
    thresholds, _, _ = srgb8_code_tables()
    t = thresholds[1:256]
    below = np.nextafter(t, -np.inf)
    assert np.array_equal(srgb8_reference_codes(t), np.arange(1, 256))
    assert np.array_equal(srgb8_reference_codes(below), np.arange(0, 255))


def test_float32_thresholds_reproduce_every_float64_decision():
    """For float32 values, comparing with the float32 thresholds decides as the
    float64 reference does, at every threshold."""
    from lfw.color.codes import srgb8_code_tables32
    t32, table = srgb8_code_tables32()
    k = np.arange(1, 256)
    below = np.nextafter(t32[1:256], np.float32(-np.inf))
    assert np.array_equal(srgb8_reference_codes(t32[1:256]), k)
    assert np.array_equal(srgb8_reference_codes(below), k - 1)
    assert table.size == 16257 and table[-1] == 255


def test_encode_is_exact_at_every_threshold_in_float64_and_float32(path):
    thresholds, _, _ = srgb8_code_tables()
    t = thresholds[1:256]
    steps = np.arange(-3, 4)
    near64 = (t.view(np.int64)[:, None] + steps).view(np.float64)   # 3 float64 ulps either side
    t32 = t.astype(np.float32)
    near32 = (t32.view(np.int32)[:, None] + steps.astype(np.int32)).view(np.float32)
    for values in (near64, near32, np.array([[0.0, -0.0, -1.0, 1.0, 2.0, np.inf, -np.inf]])):
        assert np.array_equal(encode_srgb8(values), srgb8_reference_codes(values)), values.dtype


def test_encode_round_trips_every_code_and_maps_nan_to_black(path):
    codes = np.arange(256, dtype=np.uint8)
    assert np.array_equal(encode_srgb8(DECODE[codes]), codes)
    assert encode_srgb8(np.array([np.nan], np.float32)).tolist() == [0]


def test_composite_is_exact_where_the_float64_sum_meets_a_threshold(path):
    """For each source code c and each higher threshold, flares that put
    decode(c) + flare within a few float32 steps of the decision point."""
    thresholds, _, _ = srgb8_code_tables()
    c, k = np.meshgrid(np.arange(256), np.arange(1, 256), indexing="ij")
    keep = k > c
    c, k = c[keep], k[keep]
    edge = (thresholds[k] - DECODE[c]).astype(np.float32)
    steps = np.arange(-2, 3, dtype=np.int32)
    flare = (edge.view(np.int32)[:, None] + steps).view(np.float32)
    target = np.repeat(c.astype(np.uint8)[:, None], steps.size, 1).reshape(-1)
    n = target.size // 3 * 3  # as an image: one column of RGB pixels
    flare, target = flare.reshape(-1)[:n].reshape(-1, 1, 3), target[:n].reshape(-1, 1, 3)
    assert np.array_equal(composite(target, flare, "linear"), reference_composite(target, flare))


def test_composite_of_a_1080p_frame_equals_the_reference_bit_for_bit(path):
    rng = np.random.default_rng(9)
    target = rng.integers(0, 256, (1080, 1920, 3), dtype=np.uint8)
    flare = (rng.random((1080, 1920, 3), dtype=np.float32) ** 3 * 0.6)
    flare[:, :600] = 0  # flare-free columns, as beside a real flare
    assert np.array_equal(composite(target, flare, "linear"), reference_composite(target, flare))


@settings(max_examples=60, deadline=None, derandomize=True)
@given(target=hnp.arrays(np.uint8, (5, 7, 3)),
       flare=hnp.arrays(np.float32, (5, 7, 3),
                        elements=st.floats(-1.0, 4.0, width=32, allow_nan=False)))
def test_composite_equals_the_reference_for_any_image_and_flare(target, flare):
    assert np.array_equal(composite(target, flare, "linear"), reference_composite(target, flare))


def _cv2_result(canvas):
    """The float layer as before the fused pass: cascaded cv2 bilinear resizes, then the patches."""
    coarse, factor = canvas._coarse_sum()
    h, w = canvas.frame.height, canvas.frame.width
    out = np.zeros((h, w, 3), np.float32) if coarse is None else canvas._upsample(coarse, factor, 1).copy()
    for i0, j0, pixels in canvas._patches:
        out[i0:i0 + pixels.shape[0], j0:j0 + pixels.shape[1]] += pixels
    return out


def test_canvas_pass_matches_cv2_upsampling_and_the_numpy_twin_exactly(monkeypatch):
    if not jit.available():
        pytest.skip("numba not importable")
    rng = np.random.default_rng(4)
    for _ in range(25):
        width, height = (int(v) for v in rng.integers(20, 150, 2))
        canvas = random_canvas(rng, width, height)
        target = rng.integers(0, 256, (height, width, 3), dtype=np.uint8)
        compiled = canvas.result(), canvas.composite_onto(target), canvas.encode_srgb8()
        monkeypatch.setenv("LFW_NO_NUMBA", "1")
        twin = canvas.result(), canvas.composite_onto(target), canvas.encode_srgb8()
        monkeypatch.delenv("LFW_NO_NUMBA")
        expected = _cv2_result(canvas)
        assert np.allclose(compiled[0], expected, rtol=1e-5, atol=1e-6 * max(1.0, float(expected.max())))
        for a, b in zip(compiled, twin):
            assert a.dtype == b.dtype and np.array_equal(a, b)


def test_fused_composite_and_encode_equal_the_float_layer_route(path):
    spec = sample_spec(load_spec("lf_spark"), 3)
    canvas = render_canvas([(spec, (150.0, 40.0))], 240, 135)
    target = np.random.default_rng(1).integers(0, 256, (135, 240, 3), dtype=np.uint8)
    layer = canvas.result()
    assert layer.dtype == np.float32 and layer.max() > 1.0
    assert np.array_equal(canvas.composite_onto(target), reference_composite(target, layer))
    assert np.array_equal(canvas.encode_srgb8(), srgb8_reference_codes(layer))


def test_a_small_coarse_window_leaves_the_rest_of_the_frame_untouched(path):
    canvas = Canvas(Frame(320, 200))
    region = canvas.region(4, 100, 60, 140, 90)
    region.pixels += 0.5
    target = np.full((200, 320, 3), 77, np.uint8)
    layer, flared = canvas.result(), canvas.composite_onto(target)
    ys, xs = np.nonzero(layer.max(axis=2))
    assert ys.min() >= 60 - 8 and ys.max() < 90 + 8 and xs.min() >= 100 - 8 and xs.max() < 140 + 8
    assert layer[75, 120].tolist() == [0.5, 0.5, 0.5]
    assert np.array_equal(flared, reference_composite(target, layer))
    assert (flared[layer.max(axis=2) == 0] == 77).all()


def test_kernels_import_with_no_writable_numba_cache(tmp_path):
    """With every cache location refused, the kernels fall back to a private temporary cache."""
    if not jit.available():
        pytest.skip("numba not importable")
    code = (
        "import numba, numba.core.caching as c\n"
        "c.CacheImpl._locator_classes = [c.UserProvidedCacheLocator]\n"
        "numba.config.CACHE_DIR = ''\n"
        "from lfw import jit\n"
        "from lfw.color import encode\n"
        "assert encode.compiled() is not None\n"
        "print(numba.config.CACHE_DIR)\n"
    )
    env = {**os.environ, "PYTHONPATH": str(SRC), "TMPDIR": str(tmp_path)}
    env.pop("NUMBA_CACHE_DIR", None)
    env.pop("LFW_NO_NUMBA", None)
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip().startswith(str(tmp_path))


def test_faint_flare_never_changes_a_code():
    """Below NO_VISIBLE_CHANGE (either sign) a flare leaves every 8-bit code as it is
    (a bound other code relies on to skip flare-free parts)."""
    from lfw.color.composite import NO_VISIBLE_CHANGE
    below = np.float64(np.nextafter(np.float32(NO_VISIBLE_CHANGE), np.float32(0)))
    codes = np.arange(256)
    assert np.array_equal(srgb8_reference_codes(DECODE[codes] + below), codes)
    assert np.array_equal(srgb8_reference_codes(DECODE[codes] - below), codes)


def test_gen_writes_the_same_bytes_with_compiled_kernels_and_numpy_twins(tmp_path, monkeypatch, photo_folder):
    if not jit.available():
        pytest.skip("numba not importable")
    from lfw.dataset import generate
    monkeypatch.setattr(jit, "COMPILE_MIN_SAMPLES", 1)  # compiled even for this small run
    generate(photo_folder, tmp_path / "compiled", "lf_spark", seed=3, workers=1)
    generate(4, tmp_path / "compiled_black", "lf_spark", seed=3, size=(96, 64), workers=1)
    monkeypatch.setenv("LFW_NO_NUMBA", "1")
    generate(photo_folder, tmp_path / "numpy", "lf_spark", seed=3, workers=1)
    generate(4, tmp_path / "numpy_black", "lf_spark", seed=3, size=(96, 64), workers=1)
    for a, b in (("compiled", "numpy"), ("compiled_black", "numpy_black")):
        names = sorted(p.name for p in (tmp_path / a).glob("*.jpg"))
        assert len(names) >= 3
        for name in names:
            assert (tmp_path / a / name).read_bytes() == (tmp_path / b / name).read_bytes(), name


def test_linear_code_buckets_decide_as_the_reference_at_every_threshold():
    """The compiled kernels' tables: one threshold a 1/4096 bucket, exact on either side of each."""
    from lfw.color.codes import CODE_BUCKETS, srgb8_bucket_tables
    t64, c64, t32, c32 = srgb8_bucket_tables()
    for t, codes, dtype in ((t64, c64, np.float64), (t32, c32, np.float32)):
        edge = t[1:256]
        values = np.concatenate([edge, np.nextafter(edge, dtype(-np.inf)), [0.0, 1.0]]).astype(dtype)
        c = codes[(values * dtype(CODE_BUCKETS)).astype(np.int64)].astype(np.int64)
        c += values >= t[c + 1]
        assert np.array_equal(c, srgb8_reference_codes(values)), dtype
        assert codes.size == CODE_BUCKETS + 1 and codes[-1] == 255


def _faint_tailed_canvas(width, height, patches=True):
    """A coarse glow whose far end falls to 1e-9 (below the trim level), and patches on some rows."""
    canvas = Canvas(Frame(width, height))
    region = canvas.whole(4)
    x = (region.xs / width)[None, :, None]
    y = (region.ys / height)[:, None, None]
    region.pixels += (0.6 * np.exp(-30.0 * (x ** 2 + (y - 0.3) ** 2))).astype(np.float32)
    region.pixels[region.pixels < 1e-9] = 0
    if patches:
        canvas.region(1, width * 0.6, 2, width * 0.7, 12).pixels[:] = 0.25
        canvas.region(1, width - 9, height * 0.5, width, height * 0.5 + 5).pixels[:] = 1e-6
    return canvas


def test_the_pass_leaves_out_faint_row_ends_with_the_same_bytes(monkeypatch):
    """Columns where the coarse level stays below trim_level() are skipped by the compiled
    pass (rows without patches): the bytes equal the twin's and the float64 reference's."""
    if not jit.available():
        pytest.skip("numba not importable")
    rng = np.random.default_rng(5)
    for patches in (True, False):
        canvas = _faint_tailed_canvas(320, 120, patches)
        layer = canvas.result()
        faint = (layer > 0) & (layer < trim_level())
        assert faint.any() and (layer > 0.1).any()  # the case is there: tails to trim, a visible core
        target = rng.integers(0, 256, (120, 320, 3), dtype=np.uint8)
        target[:, -40:] = 0  # black under the faintest part (the steepest code step)
        compiled = canvas.composite_onto(target), canvas.encode_srgb8()
        monkeypatch.setenv("LFW_NO_NUMBA", "1")
        twin = canvas.composite_onto(target), canvas.encode_srgb8(), canvas.result()
        monkeypatch.delenv("LFW_NO_NUMBA")
        assert np.array_equal(compiled[0], twin[0]) and np.array_equal(compiled[1], twin[1])
        assert np.array_equal(twin[2], layer)
        assert np.array_equal(compiled[0], reference_composite(target, layer))
        assert np.array_equal(compiled[1], srgb8_reference_codes(layer))


def test_compiled_tables_are_the_live_ones():
    if not jit.available():
        pytest.skip("numba not importable")
    from lfw.color import encode
    from lfw.color.codes import srgb8_bucket_tables
    k = encode.compiled()
    baked = k.baked_tables()
    for a, b in zip(baked, (DECODE, *srgb8_bucket_tables())):
        assert np.array_equal(a, b, equal_nan=True)
    assert k.TABLES_CURRENT


def test_kernels_with_stale_compiled_tables_are_rebuilt_from_the_live_ones():
    """Numba's disk cache does not see a change of lfw.color.codes: the module compares the
    tables compiled into its kernels with the live ones and recompiles on a difference."""
    if not jit.available():
        pytest.skip("numba not importable")
    code = (
        "import numpy as np\n"
        "from lfw.color import _encode_nb as k\n"
        "assert k.TABLES_CURRENT\n"
        "k.C32 = k.C32.copy(); k.C32[0] = 7\n"  # as if lfw.color.codes had changed since the cache
        "assert k._check_baked_tables() is False\n"
        "out = np.zeros(2, np.uint8)\n"
        "k.encode_flat32(np.array([0.0, 1.0], np.float32), out)\n"
        "assert out.tolist() == [7, 255], out\n"
        "assert k._check_baked_tables() is True\n"
    )
    env = {**os.environ, "PYTHONPATH": str(SRC)}
    env.pop("LFW_NO_NUMBA", None)
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr


def test_add_rgb_compiled_equals_numpy_for_every_value_shape_and_dtype(monkeypatch):
    """Elements add value x colour into a level's window: the compiled kernel gives NumPy's bytes
    (whole values, a broadcast row or column, a scalar, float64 values; colours with a 0 channel)."""
    if not jit.available():
        pytest.skip("numba not importable")
    monkeypatch.setattr(pixel_kernels, "ADD_RGB_MIN_VALUES", 1)
    rng = np.random.default_rng(11)
    base = rng.random((70, 90, 3), dtype=np.float32)
    values = [rng.random((40, 60), dtype=np.float32), rng.random((1, 60), dtype=np.float32),
              rng.random((40, 1), dtype=np.float32), np.float32(0.3), 0.7,
              rng.random((40, 60)), rng.random((40, 60), dtype=np.float32)[::-1]]
    for value in values:
        for rgb in (np.array([1.5, 0.25, 3.0]), np.array([0.0, 2.0, 0.0], np.float32), (0.5, 0.5, 0.0)):
            results = []
            for env in ("0", "1"):
                monkeypatch.setenv("LFW_NO_NUMBA", env)
                buf = base.copy()
                pixel_kernels.add_rgb(buf[5:45, 10:70], value, rgb)
                results.append(buf)
            assert np.array_equal(results[0], results[1]), (np.shape(value), rgb)
            assert not np.array_equal(results[0], base)
            assert np.array_equal(results[0][:5], base[:5]) and np.array_equal(results[0][:, 70:], base[:, 70:])


def test_table_product_sum_compiled_equals_numpy(monkeypatch):
    if not jit.available():
        pytest.skip("numba not importable")
    rng = np.random.default_rng(12)
    ia = rng.integers(0, 64, (30, 40)).astype(np.int32)
    ib = rng.integers(0, 100, (30, 40)).astype(np.int32)
    for n in (1, 2, 5):
        ta = [rng.random(64, dtype=np.float32) for _ in range(n)]
        tb = [rng.random(100, dtype=np.float32) * 50 for _ in range(n)]
        got = pixel_kernels.table_product_sum(ia, ib, ta, tb)
        monkeypatch.setenv("LFW_NO_NUMBA", "1")
        twin = pixel_kernels.table_product_sum(ia, ib, ta, tb)
        monkeypatch.delenv("LFW_NO_NUMBA")
        assert got.dtype == twin.dtype == np.float32 and np.array_equal(got, twin)
        assert np.allclose(got, sum(a[ia].astype(np.float64) * b[ib] for a, b in zip(ta, tb)), rtol=1e-5)


def test_streaks_of_unequal_lengths_render_the_same_compiled_and_in_numpy(monkeypatch):
    """STREAKS sums one angular x radial table product per ray (compiled: one pass)."""
    if not jit.available():
        pytest.skip("numba not importable")
    from lfw.render import render_flare
    from lfw.spec import parse_spec
    spec = sample_spec(parse_spec({"elements": [{"type": "STREAKS", "streaks_count": 5, "random_scale": 0.6,
                                                 "random_scale_seed": 3, "scale_x": 4.0}]}), 1)
    compiled = render_flare(spec, 320, 180, (120.0, 80.0))
    monkeypatch.setenv("LFW_NO_NUMBA", "1")
    twin = render_flare(spec, 320, 180, (120.0, 80.0))
    assert compiled.max() > 0.1 and np.array_equal(compiled, twin)


def assert_compiled_equals_twin(monkeypatch, etype: str, props: dict, least: float) -> None:
    """One element rendered at 320x180 with the light inside, at the border and outside
    the frame: the compiled kernels and the NumPy twins give the same bits (and some light)."""
    if not jit.available():
        pytest.skip("numba not importable")
    from lfw.render import render_flare
    from lfw.spec import parse_spec
    spec = sample_spec(parse_spec({"globals": {"detect_borders": 0},
                                   "elements": [{"type": etype, **props}]}), 1)
    for light in ((160.0, 90.0), (10.0, 170.0), (-1.5, 40.0)):
        compiled = render_flare(spec, 320, 180, light)
        monkeypatch.setenv("LFW_NO_NUMBA", "1")
        twin = render_flare(spec, 320, 180, light)
        monkeypatch.delenv("LFW_NO_NUMBA")
        assert compiled.max() > least and np.array_equal(compiled, twin), light


@pytest.mark.parametrize("props", [{}, {"scale_x": 0.1, "scale_y": 0.05, "rotation": 0.7},
                                   {"light_falloff": 1.3, "bloom": 0.0},
                                   {"light_falloff": 6.0, "intensity": 500.0, "temperature": 2700.0},
                                   {"scale_x": 0.001}])
def test_light_source_renders_the_same_compiled_and_in_numpy(monkeypatch, props):
    """LIGHT_SOURCE's compiled disc and bloom (light_source.lamp_draw) against its NumPy code, bit for bit,
    with the light inside, at the border and outside the frame (the coarse tail alone)."""
    assert_compiled_equals_twin(monkeypatch, "LIGHT_SOURCE", props, 0.0)


@pytest.mark.parametrize("props", [{}, {"shimmer_complexity": 90, "shimmer_length": 0.6, "scale_x": 1.2,
                                        "interpolation2": 2, "light_falloff": 2.0},
                                   {"shimmer_complexity": 3, "shimmer_width": 7.0, "rotation": 2.5,
                                    "circular_completion": 0.4},
                                   {"shimmer_complexity": 1000, "scale_x": 3.0}])
def test_shimmer_renders_the_same_compiled_and_in_numpy(monkeypatch, props):
    """SHIMMER's ray layers in one compiled pass (shimmer.ray_layers) against its NumPy loop, bit for bit."""
    assert_compiled_equals_twin(monkeypatch, "SHIMMER", props, 0.05)
