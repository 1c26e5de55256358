"""lfw.io.maskpng: the --pairs mask as a standard PNG that every decoder reads as the same uint8 pixels."""
import io
import struct

import cv2
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp
from PIL import Image

from lfw.io.maskpng import encode_mask_png


def decoded(data: bytes):
    """(OpenCV's pixels, Pillow's pixels) of a PNG file."""
    by_cv2 = cv2.imdecode(np.frombuffer(data, np.uint8), cv2.IMREAD_UNCHANGED)
    by_pil = np.asarray(Image.open(io.BytesIO(data)))
    return by_cv2, by_pil


def bit_depth(data: bytes) -> int:
    return struct.unpack(">IIB", data[16:25])[2]


@settings(max_examples=60, deadline=None)
@given(hnp.arrays(np.uint8, hnp.array_shapes(min_dims=2, max_dims=2, min_side=1, max_side=70),
                  elements=st.sampled_from([0, 255])))
def test_a_binary_mask_is_a_2bit_png_both_decoders_read_as_its_uint8_pixels(mask):
    data = encode_mask_png(mask)
    assert bit_depth(data) == 2
    for pixels in decoded(data):
        assert pixels.dtype == np.uint8 and pixels.shape == mask.shape and np.array_equal(pixels, mask)


@settings(max_examples=30, deadline=None)
@given(hnp.arrays(np.uint8, hnp.array_shapes(min_dims=2, max_dims=2, min_side=1, max_side=40)))
def test_any_other_mask_is_an_8bit_png_with_the_same_pixels(mask):
    data = encode_mask_png(mask)
    assert bit_depth(data) == (2 if np.isin(mask, (0, 255)).all() else 8)
    for pixels in decoded(data):
        assert pixels.dtype == np.uint8 and np.array_equal(pixels, mask)


def test_a_1080p_mask_of_a_few_lights_is_a_few_kilobytes():
    mask = np.zeros((1080, 1920), np.uint8)
    yy, xx = np.mgrid[:1080, :1920]
    for cx, cy, r in ((400, 300, 30), (1500, 700, 12)):
        mask[(xx - cx) ** 2 + (yy - cy) ** 2 <= r * r] = 255
    data = encode_mask_png(mask)
    assert len(data) < 10_000
    assert all(np.array_equal(p, mask) for p in decoded(data))


def test_a_mask_must_be_a_2d_image():
    with pytest.raises(ValueError, match="non-empty"):
        encode_mask_png(np.zeros((2, 2, 3), np.uint8))
