"""lfw.io.pngruns: run-deflated grey PNGs (the --pairs mask) decode to their pixels everywhere,
compiled and NumPy give the same bytes, and noise falls back to zlib."""
import io

import cv2
import numpy as np
import pytest
from hypothesis import given, settings, strategies as st
from hypothesis.extra import numpy as hnp
from PIL import Image

from lfw import jit
from lfw.io import pngruns


def both_paths(image, monkeypatch):
    compiled = pngruns.encode_runs_png(image)
    with monkeypatch.context() as m:
        m.setenv("LFW_NO_NUMBA", "1")
        twin = pngruns.encode_runs_png(image)
    return compiled, twin


def decoded(data):
    cv = cv2.imdecode(np.frombuffer(data, np.uint8), cv2.IMREAD_UNCHANGED)
    return cv, np.asarray(Image.open(io.BytesIO(data)))


def discs(h, w, centres):
    y, x = np.mgrid[:h, :w]
    out = np.zeros((h, w), np.uint8)
    for cy, cx, r in centres:
        out[(y - cy) ** 2 + (x - cx) ** 2 <= r * r] = 255
    return out


@pytest.mark.parametrize("image", [
    np.zeros((1, 1), np.uint8), np.zeros((40, 300), np.uint8), np.full((3, 600), 255, np.uint8),
    discs(120, 200, [(30, 40, 12), (90, 190, 25)]), np.arange(256, dtype=np.uint8).reshape(4, 64)])
def test_run_pngs_decode_to_the_pixels_in_opencv_and_pillow(image, monkeypatch):
    compiled, twin = both_paths(image, monkeypatch)
    assert compiled == twin
    cv, pil = decoded(compiled)
    assert cv.dtype == np.uint8 and np.array_equal(cv, image) and np.array_equal(pil, image)


def test_a_1080p_mask_is_small_and_noise_is_left_to_zlib(monkeypatch):
    mask = discs(1080, 1920, [(300, 500, 40), (700, 1500, 90)])
    compiled, twin = both_paths(mask, monkeypatch)
    assert compiled == twin and len(compiled) < 30000 and np.array_equal(decoded(compiled)[0], mask)
    noise = (np.random.default_rng(1).random((300, 300)) < 0.5).astype(np.uint8) * 255
    assert both_paths(noise, monkeypatch) == (None, None)


@settings(max_examples=40, deadline=None)
@given(hnp.arrays(np.uint8, st.tuples(st.integers(1, 40), st.integers(1, 700)),
                  elements=st.sampled_from([0, 0, 0, 255, 7])))
def test_any_small_image_round_trips(image):
    data = pngruns.encode_runs_png(image)
    with jit.numpy_only():
        assert pngruns.encode_runs_png(image) == data
    if data is None:
        assert pngruns.deflate_image_runs(image) is None
        return
    cv, pil = decoded(data)
    assert np.array_equal(cv, image) and np.array_equal(pil, image)
