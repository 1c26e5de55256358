"""lfw.io.exr: float RGB OpenEXR files written and read without an OpenEXR library."""
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from lfw.io.exr import NO_COMPRESSION, ZIP_COMPRESSION, ExrError, decode_exr, encode_exr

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


@settings(max_examples=150, deadline=None)
@given(st.data())
def test_damaged_files_raise_exr_error_only(data):
    img = np.linspace(0, 5, 6 * 7 * 3, dtype=np.float32).reshape(6, 7, 3)
    good = bytearray(encode_exr(img, data.draw(st.sampled_from([NO_COMPRESSION, ZIP_COMPRESSION]))))
    cut = data.draw(st.integers(0, len(good)))
    damaged = good[:cut] if data.draw(st.booleans()) else good
    for _ in range(data.draw(st.integers(0, 4))):
        if damaged:
            damaged[data.draw(st.integers(0, len(damaged) - 1))] = data.draw(st.integers(0, 255))
    try:
        out = decode_exr(bytes(damaged))
    except ExrError:
        return
    assert out.dtype == np.float32 and out.ndim == 3


def test_bad_arrays_are_refused():
    with pytest.raises(ValueError, match=r"\(H, W, 3\)"):
        encode_exr(np.zeros((4, 4), np.float32))
    with pytest.raises(ExrError, match="not an OpenEXR file"):
        decode_exr(b"\x89PNG\r\n\x1a\n")


def test_decode_exr_reads_a_file_path_as_its_bytes(tmp_path):
    img = np.random.default_rng(3).random((5, 7, 3), dtype=np.float32)
    path = tmp_path / "f.exr"
    path.write_bytes(encode_exr(img))
    assert np.array_equal(decode_exr(path), img) and np.array_equal(decode_exr(str(path)), img)
    with pytest.raises(OSError):
        decode_exr(tmp_path / "missing.exr")
