"""The cheaper I/O paths of `lfw gen` keep what users rely on: RGB pixels, whole log lines."""
import json

import cv2
import numpy as np
import pytest

from lfw.dataset.metadata import MetadataLog, read_log
from lfw.io.images import read_rgb8
from lfw.spec.properties import element_props


@pytest.mark.parametrize("kind", ["jpg", "png", "png16", "png_alpha", "gray_png", "bmp"])
def test_read_rgb8_gives_the_sources_pixels_in_rgb_order(tmp_path, kind):
    rng = np.random.default_rng(3)
    rgb = rng.integers(0, 256, (40, 56, 3), dtype=np.uint8)
    rgb[:, :8] = (255, 0, 0)  # a red band: the channel order shows
    bgr = rgb[..., ::-1]
    data = {"jpg": bgr, "png": bgr, "bmp": bgr, "png16": bgr.astype(np.uint16) * 257,
            "png_alpha": np.dstack([bgr, np.full(bgr.shape[:2], 200, np.uint8)]), "gray_png": bgr[..., 1]}[kind]
    path = tmp_path / f"src.{kind.split('_')[0].replace('gray', 'png').replace('16', '')}"
    assert cv2.imwrite(str(path), data)
    got = read_rgb8(path)
    expected = cv2.cvtColor(cv2.imread(str(path), cv2.IMREAD_COLOR), cv2.COLOR_BGR2RGB)
    assert got.dtype == np.uint8 and got.shape == (40, 56, 3)
    assert np.array_equal(got, expected)
    if kind in ("png", "png16", "png_alpha", "bmp"):  # lossless: the very pixels
        assert np.array_equal(got, rgb)
    elif kind == "jpg":
        assert got[20, 2, 0] > 200 and got[20, 2, 2] < 60


def test_log_lines_are_whole_on_disk_after_each_append_and_fsynced_at_close(tmp_path, monkeypatch):
    """A killed run keeps every appended line (each is flushed); the file is fsynced once, at the end."""
    import lfw.dataset.metadata as metadata
    synced = []
    monkeypatch.setattr(metadata.os, "fsync", lambda fd: synced.append(fd))
    path = tmp_path / "metadata.jsonl"
    with MetadataLog(path) as log:
        for i in range(3):
            log.append({"file_name": f"a{i}.jpg", "index": i})
            records, clean = read_log(path)  # what another process (or a resume after a kill) sees now
            assert clean and [r["index"] for r in records] == list(range(i + 1))
        assert synced == []
    assert len(synced) == 1
    assert [json.loads(line)["file_name"] for line in path.read_text().splitlines()] == ["a0.jpg", "a1.jpg", "a2.jpg"]


def test_log_close_survives_a_failing_fsync(tmp_path, monkeypatch):
    import lfw.dataset.metadata as metadata

    def refuse(fd):
        raise OSError(5, "Input/output error")
    monkeypatch.setattr(metadata.os, "fsync", refuse)
    path = tmp_path / "metadata.jsonl"
    log = MetadataLog(path)
    log.append({"file_name": "a.jpg"})
    log.close()
    assert read_log(path)[0] == [{"file_name": "a.jpg"}]


def test_element_props_are_built_once_but_handed_out_as_fresh_dicts():
    first = element_props("GLOW")
    first["intensity"] = None  # a caller's change stays its own
    second = element_props("GLOW")
    assert second["intensity"] is not None and second is not first
    assert second["intensity"] is element_props("GLOW")["intensity"]  # the Prop objects are shared (frozen)


def test_a_jpeg_wider_than_libjpeg_allows_is_an_error_naming_the_limit_and_size():
    from lfw.io.images import encode_image
    with pytest.raises(OSError, match=r"65500 px a side, the image is 65501x1: write it as PNG"):
        encode_image(np.zeros((1, 65501, 3), np.uint8), ".jpg")
