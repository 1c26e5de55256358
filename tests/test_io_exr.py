"""lfw.io.exr: float RGB OpenEXR files written without an OpenEXR library, read back exactly."""
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from lfw.io.exr import NO_COMPRESSION, ZIP_COMPRESSION, encode_exr
from tests.exr_reader import decode_exr, read_with_openexr

FLOATS = st.floats(-2.0**100, 2.0**100, allow_nan=False, allow_infinity=False, width=32, exclude_min=False)


@settings(max_examples=40, deadline=None)
@given(arrays(np.float32, st.tuples(st.integers(1, 40), st.integers(1, 40), st.just(3)), elements=FLOATS),
       st.sampled_from([NO_COMPRESSION, ZIP_COMPRESSION]))
def test_round_trip_is_exact(img, compression):
    data = encode_exr(img, compression)
    assert data[:4] == (20000630).to_bytes(4, "little")
    assert np.array_equal(decode_exr(data), img)


def test_zip_compresses_a_smooth_image_and_stays_exact():
    y, x = np.mgrid[0:64, 0:80].astype(np.float32)
    img = np.dstack([x, y, x * 0]).astype(np.float32)
    zipped = encode_exr(img, ZIP_COMPRESSION)
    assert len(zipped) < len(encode_exr(img)) / 2
    assert np.array_equal(decode_exr(zipped), img)


def test_the_openexr_library_reads_the_same_pixels(tmp_path):
    pytest.importorskip("OpenEXR")
    img = np.linspace(-3, 70, 9 * 11 * 3, dtype=np.float32).reshape(9, 11, 3)
    for compression in (NO_COMPRESSION, ZIP_COMPRESSION):
        path = tmp_path / f"f{compression}.exr"
        path.write_bytes(encode_exr(img, compression))
        assert np.array_equal(read_with_openexr(path), img)


def test_bad_arrays_are_refused():
    with pytest.raises(ValueError, match=r"\(H, W, 3\)"):
        encode_exr(np.zeros((4, 4), np.float32))
