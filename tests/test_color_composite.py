"""Compositing modes and comparison metrics."""
import numpy as np
import pytest

from lfw.color.composite import MODES, composite, composite_srgb
from lfw.color.encode import encode_srgb8
from lfw.color.srgb import linear_to_srgb, srgb_to_linear
from lfw.compare import color_ssim, gray_ssim, psnr


def test_linear_mode_adds_light_in_linear_space():
    rng = np.random.default_rng(0)
    target = rng.integers(0, 256, (40, 50, 3), dtype=np.uint8)
    flare = rng.uniform(0, 0.5, (40, 50, 3)).astype(np.float32)
    out = composite(target, flare, "linear")
    expected = np.round(linear_to_srgb(srgb_to_linear(target.astype(np.float64) / 255) + flare) * 255)
    assert np.abs(out.astype(int) - expected).max() <= 1


def test_linear_mode_differs_from_a_saturating_srgb_add():
    target = np.full((4, 4, 3), 128, np.uint8)
    flare = np.full((4, 4, 3), 0.2, np.float32)  # 0.2 linear = 124 in sRGB
    assert composite(target, flare, "linear")[0, 0, 0] == 173  # sRGB(0.2158 + 0.2) = 0.677
    assert composite(target, flare, "add")[0, 0, 0] == 252


def test_zero_flare_leaves_the_image_unchanged_in_every_mode():
    target = np.random.default_rng(1).integers(0, 256, (16, 16, 3), dtype=np.uint8)
    zero = np.zeros((16, 16, 3), np.float32)
    for mode in MODES:
        assert np.array_equal(composite(target, zero, mode), target), mode


def test_srgb_modes():
    a = np.array([[[100, 200, 30]]], np.uint8)
    b = np.array([[[150, 100, 255]]], np.uint8)
    assert composite_srgb(a, b, "max").tolist() == [[[150, 200, 255]]]
    assert composite_srgb(a, b, "add").tolist() == [[[250, 255, 255]]]
    screen = composite_srgb(a, b, "screen")[0, 0]
    assert screen[0] == round(255 * (1 - (1 - 100 / 255) * (1 - 150 / 255)))
    alpha = composite_srgb(a, b, "alpha")[0, 0]  # alpha = 1 (max channel 255) -> the flare
    assert alpha.tolist() == [150, 100, 255]


def test_bad_mode_and_size_mismatch_are_clear():
    t = np.zeros((4, 4, 3), np.uint8)
    with pytest.raises(ValueError, match="unknown compositing mode 'sum'"):
        composite(t, np.zeros((4, 4, 3), np.float32), "sum")
    with pytest.raises(ValueError, match="does not match"):
        composite(t, np.zeros((5, 4, 3), np.float32))


def test_srgb_encode_round_trips_every_code():
    codes = np.arange(256, dtype=np.uint8).reshape(1, -1, 1).repeat(3, 2)
    assert np.array_equal(encode_srgb8(srgb_to_linear(codes / 255.0)), codes)


def test_metrics():
    rng = np.random.default_rng(2)
    a = rng.integers(0, 256, (64, 64, 3), dtype=np.uint8)
    assert gray_ssim(a, a) == pytest.approx(1.0) and color_ssim(a, a) == pytest.approx(1.0)
    assert psnr(a, a) == float("inf")
    b = np.clip(a.astype(int) + rng.integers(-10, 11, a.shape), 0, 255).astype(np.uint8)
    assert 20 < psnr(a, b) < 40 and gray_ssim(a, b) < 1.0


def test_skipping_flare_free_blocks_gives_the_full_computation_exactly():
    from lfw.color.encode import decode_srgb8
    rng = np.random.default_rng(5)
    for _ in range(10):
        h, w = rng.integers(1, 150, 2)
        target = rng.integers(0, 256, (h, w, 3), dtype=np.uint8)
        flare = np.zeros((h, w, 3), np.float32)
        hit = rng.random((h, w, 3)) < 0.05
        flare[hit] = rng.choice([1e-5, 1.4e-4, 1.6e-4, 1e-3, 0.3], hit.sum())
        assert np.array_equal(composite(target, flare), encode_srgb8(decode_srgb8(target) + flare))
