"""The --pairs files: the exact 16-bit encode, the flare/mask pass, uncompressed PNGs, --png-level."""
import io
import json

import cv2
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp
from PIL import Image

from lfw import jit, pairs_pass
from lfw.cli.main import main
from lfw.color.codes import srgb16_code_tables, srgb16_codes, srgb16_formula
from lfw.color.composite import composite_linear
from lfw.color.encode import encode_srgb16
from lfw.io.pngstore import adler32, adler32_blocks, encode_stored_png, finish, layout
from lfw.lights import light_mask
from tests.conftest import random_canvas


def edge_floats() -> np.ndarray:
    """Every 16-bit threshold and its float32 neighbours (3 ulps either side),
    special values, and a sample of all float32 from 0 to 1 (every 4099th)."""
    thresholds = srgb16_code_tables()[0][1:65536]
    near = [thresholds]
    for direction in (-np.inf, np.inf):
        x = thresholds
        for _ in range(3):
            x = np.nextafter(x, np.float32(direction))
            near.append(x)
    one = int(np.float32(1.0).view(np.int32))
    spread = (np.arange(0, one + 1, 4099, dtype=np.int64)).astype(np.int32).view(np.float32)
    special = np.array([0.0, -0.0, 1.0, np.nextafter(1, 2), np.nextafter(1, 0), 1e-45, -1e-45, 0.0031308,
                        -1.0, 2.0, 1e30, -1e30, np.inf, -np.inf, np.finfo(np.float32).max], np.float32)
    return np.concatenate(near + [spread, special]).astype(np.float32)


def test_the_16bit_tables_hold_one_threshold_a_bucket_and_rise_one_code_at_a_time():
    thresholds, table, base = srgb16_code_tables()
    t = thresholds[1:65536]
    assert (np.diff(t) > 0).all()
    codes = srgb16_formula(t).astype(np.int64)
    below = srgb16_formula(np.nextafter(t, np.float32(-np.inf))).astype(np.int64)
    assert np.array_equal(codes, np.arange(1, 65536)) and np.array_equal(below, np.arange(0, 65535))
    assert table[0] == 0 and table[-1] == 65535


def test_encode16_equals_the_formula_at_every_threshold_and_edge_value(path):
    x = edge_floats()
    assert np.array_equal(encode_srgb16(x), srgb16_formula(x))
    assert np.array_equal(srgb16_codes(x), srgb16_formula(x))


def test_encode16_maps_nan_to_black_and_clips(path):
    x = np.array([np.nan, -np.nan, np.inf, -np.inf, -3.0, 7.0, 0.5], np.float32)
    out = encode_srgb16(x)
    assert out.tolist()[:6] == [0, 0, 65535, 0, 0, 65535] and out[6] == srgb16_formula(x[6:])[0]


@settings(max_examples=60, deadline=None)
@given(hnp.arrays(np.float32, st.integers(1, 400),
                  elements=st.one_of(st.floats(-2, 3, width=32), st.floats(width=32), st.just(np.nan))))
def test_encode16_equals_the_formula_for_any_values(values):
    assert np.array_equal(srgb16_codes(values), srgb16_formula(values))
    assert np.array_equal(encode_srgb16(values), srgb16_formula(values))


def test_flare_pass_gives_the_encode_and_the_light_mask_exactly(path):
    rng = np.random.default_rng(3)
    flare = (rng.random((37, 53, 3), dtype=np.float32) ** 4 * 3).astype(np.float32)
    flare[0, 0] = (np.nan, 1.0, 5.0)
    flare[1, 1] = (1.0, 1.0, 1.0)  # luminance exactly at the limit
    codes, mask = pairs_pass.flare16_mask(flare)
    assert np.array_equal(codes, srgb16_formula(flare)[..., ::-1])
    assert np.array_equal(mask, light_mask(flare)) and mask[1, 1] == 255 and 0 < mask.mean() < 255
    png = layout(37, 53, 3, np.uint16)
    adler, mask2 = pairs_pass.flare16_mask(flare, png)
    assert np.array_equal(mask2, mask) and adler == adler32(png)  # the kernel's checksum is zlib's
    data = finish(png, adler)
    assert np.array_equal(cv2.imdecode(np.frombuffer(data, np.uint8), cv2.IMREAD_UNCHANGED), codes)
    assert np.array_equal(np.asarray(Image.open(io.BytesIO(bytes(data)))), (codes[..., ::-1] >> 8).astype(np.uint8))


def read_both(data):
    """(cv2 decode as RGB, PIL decode) of PNG bytes."""
    cv = cv2.imdecode(np.frombuffer(bytes(data), np.uint8), cv2.IMREAD_UNCHANGED)
    return (cv[..., ::-1] if cv.ndim == 3 else cv), np.asarray(Image.open(io.BytesIO(bytes(data))))


@settings(max_examples=40, deadline=None)
@given(st.integers(1, 70), st.integers(1, 90), st.sampled_from([1, 3]), st.sampled_from([np.uint8, np.uint16]),
       st.integers(0, 2**32 - 1))
def test_stored_png_decodes_to_the_pixels_in_opencv_and_pillow(h, w, channels, dtype, seed):
    shape = (h, w) if channels == 1 else (h, w, channels)
    pixels = np.random.default_rng(seed).integers(0, np.iinfo(dtype).max + 1, shape, dtype=dtype)
    cv, pil = read_both(encode_stored_png(pixels))
    assert cv.dtype == dtype and np.array_equal(cv, pixels)
    if dtype == np.uint8 or channels == 1:
        assert np.array_equal(pil, pixels)
    else:  # Pillow reads 16-bit RGB as 8 bits: the high bytes
        assert np.array_equal(pil, (pixels >> 8).astype(np.uint8))


def test_stored_png_of_a_1080p_frame_spans_many_blocks_and_falls_back_when_rows_are_too_long():
    frame = np.random.default_rng(1).integers(0, 256, (1080, 1920, 3), dtype=np.uint8)
    data = encode_stored_png(frame)
    assert len(data) < frame.nbytes * 1.002  # stored: the pixels and a few bytes
    cv, pil = read_both(data)
    assert np.array_equal(cv, frame) and np.array_equal(pil, frame)
    assert layout(2, 21844, 3, np.uint8) is not None and layout(2, 21845, 3, np.uint8) is None
    assert encode_stored_png(np.zeros((2, 10923, 3), np.uint16)) is None


def sources(folder, n=3, w=96, h=64):
    folder.mkdir(parents=True, exist_ok=True)
    rng = np.random.default_rng(2)
    for i in range(n):
        img = np.clip(rng.normal(90, 30, (h, w, 3)), 0, 255).astype(np.uint8)
        cv2.imwrite(str(folder / f"s{i}.jpg"), img)
    return folder


@pytest.mark.parametrize("level", [None, "0", "1", "6"])
def test_png_level_is_recorded_and_every_level_decodes_to_the_same_pixels(tmp_path, level):
    src = sources(tmp_path / "src")
    ref = tmp_path / "ref"
    assert main(["gen", "-s", str(src), "-o", str(ref), "--pairs", "--seed", "4", "--workers", "1",
                 "--png-level", "9"]) == 0
    out = tmp_path / "out"
    extra = [] if level is None else ["--png-level", level]
    assert main(["gen", "-s", str(src), "-o", str(out), "--pairs", "--seed", "4", "--workers", "1"] + extra) == 0
    recs = [json.loads(x) for x in (out / "metadata.jsonl").read_text().splitlines()]
    assert [r["png_level"] for r in recs] == [int(level or 0)] * 3
    for rec in recs:
        for role in ("file_name", "flare_file_name", "mask_file_name"):
            a = cv2.imread(str(out / rec[role]), cv2.IMREAD_UNCHANGED)
            b = cv2.imread(str(ref / rec[role]), cv2.IMREAD_UNCHANGED)
            assert a is not None and a.dtype == b.dtype and np.array_equal(a, b), rec[role]
        stored = (out / rec["flare_file_name"]).stat().st_size
        if level in (None, "0"):  # 16-bit RGB, uncompressed
            assert stored >= 96 * 64 * 6
        else:
            assert stored < 96 * 64 * 6
        assert (out / rec["mask_file_name"]).stat().st_size < 1000  # always compressed


def test_png_level_of_a_paper_png_run_defaults_to_1_and_jpg_runs_record_none(tmp_path):
    src = sources(tmp_path / "src", n=1)
    assert main(["gen", "-s", str(src), "-o", str(tmp_path / "p"), "--format", "png", "--seed", "1",
                 "--workers", "1"]) == 0
    assert json.loads((tmp_path / "p" / "metadata.jsonl").read_text())["png_level"] == 1
    assert main(["gen", "-s", str(src), "-o", str(tmp_path / "j"), "--seed", "1", "--workers", "1"]) == 0
    assert "png_level" not in json.loads((tmp_path / "j" / "metadata.jsonl").read_text())


@pytest.mark.parametrize("value", ["10", "-1", "1.5", "fast", ""])
def test_bad_png_level_is_one_clear_line_and_exit_2(tmp_path, capsys, value):
    assert main(["gen", "-s", "1", "-o", str(tmp_path / "o"), "--pairs", "--png-level", value]) == 2
    err = capsys.readouterr().err
    assert f"--png-level must be an integer from 0 (stored, fastest) to 9 (smallest), got {value!r}" in err
    assert "Traceback" not in err and not (tmp_path / "o").exists()


def test_changing_png_level_renders_a_resumed_run_again(tmp_path, capsys):
    src = sources(tmp_path / "src", n=2)
    out = tmp_path / "out"
    args = ["gen", "-s", str(src), "-o", str(out), "--pairs", "--seed", "3", "--workers", "1"]
    assert main(args) == 0
    capsys.readouterr()
    assert main(args) == 0
    assert "wrote 0 images" in capsys.readouterr().err
    assert main(args + ["--png-level", "1"]) == 0
    assert "wrote 2 images" in capsys.readouterr().err


def pil_bytes(img, fmt, **kw):
    buf = io.BytesIO()
    img.save(buf, fmt, **kw)
    return buf.getvalue()


def test_gt_is_a_copy_of_plain_jpeg_and_png_sources_and_decodes_to_what_the_flare_went_onto(tmp_path):
    from lfw.io.images import read_rgb8
    src = tmp_path / "src"
    src.mkdir()
    rng = np.random.default_rng(5)
    photo = np.clip(rng.normal(100, 40, (72, 104, 3)), 0, 255).astype(np.uint8)
    cv2.imwrite(str(src / "cv420.jpg"), photo)  # OpenCV: 4:2:0
    pil = Image.fromarray(photo)
    (src / "pil444.jpeg").write_bytes(pil_bytes(pil, "JPEG", quality=90, subsampling=0))
    (src / "progressive.JPG").write_bytes(pil_bytes(pil, "JPEG", quality=80, progressive=True))
    cv2.imwrite(str(src / "plain.png"), photo)
    (src / "jpeg_named.png").write_bytes(pil_bytes(pil, "JPEG"))  # content decides the suffix
    before = {p.name: (p.read_bytes(), p.stat().st_mtime_ns) for p in src.iterdir()}
    out = tmp_path / "out"
    assert main(["gen", "-s", str(src), "-o", str(out), "--pairs", "--seed", "2", "--workers", "1"]) == 0
    recs = {json.loads(x)["source"]: json.loads(x) for x in (out / "metadata.jsonl").read_text().splitlines()}
    expected = {"cv420.jpg": "gt/cv420.jpg", "pil444.jpeg": "gt/pil444.jpg", "progressive.JPG": "gt/progressive.jpg",
                "plain.png": "gt/plain.png", "jpeg_named.png": "gt/jpeg_named.jpg"}
    for name, gt_name in expected.items():
        rec = recs[str(src / name)]
        assert rec["gt_file_name"] == gt_name
        assert (out / gt_name).read_bytes() == before[name][0]
        composited_onto = read_rgb8(src / name)
        assert np.array_equal(cv2.imread(str(out / gt_name))[..., ::-1], composited_onto)
        assert np.array_equal(np.asarray(Image.open(out / gt_name).convert("RGB")), composited_onto)
        flared = cv2.imread(str(out / rec["file_name"]))
        assert flared.shape == composited_onto.shape and not np.array_equal(flared[..., ::-1], composited_onto)
    assert sorted(p.name for p in (out / "gt").iterdir()) == sorted(v[3:] for v in expected.values())
    assert {p.name: (p.read_bytes(), p.stat().st_mtime_ns) for p in src.iterdir()} == before


def test_gt_is_encoded_where_a_copy_would_not_decode_to_the_same_rgb_pixels(tmp_path):
    from lfw.io.images import read_rgb8
    src = tmp_path / "src"
    src.mkdir()
    rng = np.random.default_rng(6)
    photo = rng.integers(0, 256, (40, 56, 3), dtype=np.uint8)
    pil = Image.fromarray(photo)
    turned = Image.Exif()
    turned[0x0112] = 6  # rotate 90: OpenCV turns the pixels, Pillow does not
    (src / "rotated.jpg").write_bytes(pil_bytes(pil, "JPEG", exif=turned.tobytes()))
    (src / "grey.jpg").write_bytes(pil_bytes(pil.convert("L"), "JPEG"))
    (src / "cmyk.jpg").write_bytes(pil_bytes(pil.convert("CMYK"), "JPEG"))
    (src / "alpha.png").write_bytes(pil_bytes(pil.convert("RGBA"), "PNG"))
    (src / "palette.png").write_bytes(pil_bytes(pil.convert("P"), "PNG"))
    cv2.imwrite(str(src / "deep.png"), photo.astype(np.uint16) * 257)
    cv2.imwrite(str(src / "bitmap.bmp"), photo)
    out = tmp_path / "out"
    assert main(["gen", "-s", str(src), "-o", str(out), "--pairs", "--seed", "2", "--workers", "1"]) == 0
    recs = [json.loads(x) for x in (out / "metadata.jsonl").read_text().splitlines()]
    assert len(recs) == 7
    for rec in recs:
        stem = rec["file_name"][len("input/"):-len(".png")]
        assert rec["gt_file_name"] == f"gt/{stem}.png"
        gt = cv2.imread(str(out / rec["gt_file_name"]), cv2.IMREAD_UNCHANGED)
        assert gt.dtype == np.uint8 and np.array_equal(gt[..., ::-1], read_rgb8(rec["source"])), stem
    assert cv2.imread(str(out / "gt" / "rotated.png")).shape == (56, 40, 3)  # as OpenCV turned it


def test_gt_light_writes_png_even_for_a_jpeg_source(tmp_path):
    src = sources(tmp_path / "src", n=1)
    out = tmp_path / "out"
    assert main(["gen", "-s", str(src), "-o", str(out), "--pairs", "--gt-light", "--seed", "1", "--workers", "1"]) == 0
    rec = json.loads((out / "metadata.jsonl").read_text())
    assert rec["gt_file_name"] == "gt/s0.png" and (out / "gt" / "s0.png").is_file()


@pytest.mark.parametrize("level, hdr, black", [(0, False, False), (1, False, False), (0, True, False),
                                               (1, True, False), (0, False, True)])
def test_pairs_write_the_same_bytes_with_compiled_kernels_and_numpy_twins(tmp_path, monkeypatch, photo_folder,
                                                                          level, hdr, black):
    """Without --hdr the compiled run makes input/, flare/ and mask/ in one pass over the canvas (no
    float layer), the NumPy run from the float layer; with --hdr both keep the layer."""
    if not jit.available():
        pytest.skip("numba not importable")
    from lfw.dataset import generate
    source, size = (3, (72, 40)) if black else (photo_folder, None)
    monkeypatch.setattr(jit, "COMPILE_MIN_SAMPLES", 1)  # compiled even for this small run
    generate(source, tmp_path / "compiled", "default", seed=3, workers=1, pairs=True, hdr=hdr, png_level=level,
             size=size)
    monkeypatch.setenv("LFW_NO_NUMBA", "1")
    generate(source, tmp_path / "numpy", "default", seed=3, workers=1, pairs=True, hdr=hdr, png_level=level,
             size=size)
    files = sorted(p.relative_to(tmp_path / "compiled") for p in (tmp_path / "compiled").rglob("*.*")
                   if p.name != "metadata.jsonl")
    assert len(files) == 3 * (5 if hdr else 4)
    for rel in files:
        assert (tmp_path / "compiled" / rel).read_bytes() == (tmp_path / "numpy" / rel).read_bytes(), rel


def pair_canvas(rng, width, height):
    """Random windows on random levels, full-resolution patches (one bright: a light core),
    a glow whose tails fall below both trim levels, and a NaN."""
    canvas = random_canvas(rng, width, height, windows=(1, 5), peak=0.8)
    glow = canvas.whole(4)
    x, y = (glow.xs / width)[None, :, None], (glow.ys / height)[:, None, None]
    glow.pixels += (0.6 * np.exp(-40.0 * ((x - 0.4) ** 2 + (y - 0.5) ** 2))).astype(np.float32)
    core = canvas.region(1, width * 0.3, height * 0.4, width * 0.3 + 5, height * 0.4 + 4).pixels
    core += 2.0
    if core.size:
        core[0, 0, 1] = np.nan
    return canvas


def test_the_pairs_pass_gives_the_layer_routes_bytes(path):
    """Composite (or encode on black), 16-bit codes (array, or into a stored PNG with its Adler-32)
    and mask in one pass: byte for byte what the float layer gives through the separate kernels."""
    rng = np.random.default_rng(11)
    for _ in range(12):
        width, height = (int(v) for v in rng.integers(16, 140, 2))
        canvas = pair_canvas(rng, width, height)
        layer = canvas.result()
        target = rng.integers(0, 256, (height, width, 3), dtype=np.uint8)
        for onto in (target, None):
            image = composite_linear(onto, layer) if onto is not None else encode_srgb8_codes(layer)
            codes, mask = pairs_pass.flare16_mask(layer)
            got = pairs_pass.pair_files_onto(canvas, onto)
            assert np.array_equal(got[0], image) and np.array_equal(got[1], codes) and np.array_equal(got[2], mask)
            png = layout(height, width, 3, np.uint16)
            got_image, adler, got_mask = pairs_pass.pair_files_onto(canvas, onto, png)
            assert adler == adler32(png) and np.array_equal(got_image, image) and np.array_equal(got_mask, mask)
            assert np.array_equal(read_both(finish(png, adler))[0], codes[..., ::-1])
        assert mask.any() and (codes == 0).any() and (codes > 0).any()


def encode_srgb8_codes(layer):
    """The flare on black as the pipeline encodes the float layer."""
    from lfw.color.encode import encode_srgb8
    return encode_srgb8(layer)


@settings(max_examples=30, deadline=None)
@given(st.binary(min_size=0, max_size=20000), st.lists(st.integers(0, 20000), max_size=6))
def test_adler32_of_blocks_is_zlibs(data, cuts):
    import zlib
    buf = np.frombuffer(data, np.uint8)
    edges = sorted({0, len(data), *[min(c, len(data)) for c in cuts]})
    blocks = np.array(list(zip(edges[:-1], edges[1:])) or [(0, 0)], np.int64)
    assert adler32_blocks(buf, blocks) == zlib.adler32(data)


@settings(max_examples=25, deadline=None)
@given(st.integers(1, 40), st.integers(1, 3000), st.sampled_from([1, 3]), st.integers(0, 2**32 - 1))
def test_stored_8bit_png_is_the_same_file_compiled_and_in_numpy(h, w, channels, seed):
    """The compiled Adler-32 makes the same file as zlib's, and zlib inflates it (checking the sum)."""
    import zlib
    shape = (h, w) if channels == 1 else (h, w, channels)
    pixels = np.random.default_rng(seed).integers(0, 256, shape, dtype=np.uint8)
    compiled = bytes(encode_stored_png(pixels))
    with jit.numpy_only():
        twin = bytes(encode_stored_png(pixels))
    assert compiled == twin
    png = layout(h, w, channels, np.uint8)
    rows = b"".join(bytes(png.buffer[b0:b1]) for b0, b1 in png.blocks.tolist())  # as laid out
    stream = twin[png.idat_type + 4:png.idat_end]
    assert zlib.decompress(stream) == b"".join(b"\0" + pixels.reshape(h, -1)[y].tobytes() for y in range(h))
    assert len(rows) == h * (w * channels + 1)


def _chunk(kind: bytes, body: bytes, good_crc=True) -> bytes:
    import struct
    import zlib
    crc = zlib.crc32(kind + body) ^ (0 if good_crc else 1)
    return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", crc)


def _png_with(photo, before_idat=b"", after_idat=b"", split_idat=b"", tail=b""):
    """An 8-bit RGB PNG of ``photo`` with extra chunks put before or after its image data."""
    import struct
    data = cv2.imencode(".png", photo[..., ::-1])[1].tobytes()
    chunks, pos = [], 8
    while pos < len(data):
        length = struct.unpack(">I", data[pos:pos + 4])[0]
        chunks.append(data[pos:pos + 12 + length])
        pos += 12 + length
    head, idat, end = chunks[:1], [c for c in chunks if c[4:8] == b"IDAT"], chunks[-1:]
    if split_idat:  # the image data in two IDATs with a chunk between them
        body = b"".join(c[8:-4] for c in idat)
        idat = [_chunk(b"IDAT", body[:len(body) // 2]), split_idat, _chunk(b"IDAT", body[len(body) // 2:])]
    return data[:8] + b"".join(head) + before_idat + b"".join(idat) + after_idat + b"".join(end) + tail


def _exif(orientation: int) -> bytes:
    tags = Image.Exif()
    tags[0x0112] = orientation
    return tags.tobytes()[6:] if tags.tobytes().startswith(b"Exif\0\0") else tags.tobytes()


def _crafted_pngs(photo):
    import zlib
    bomb = zlib.compress(b"\0" * (4 << 20), 9)  # 4 MB of text once inflated: past Pillow's 1 MB limit
    return {
        "bad_text_crc": (_png_with(photo, before_idat=_chunk(b"tEXt", b"Comment\0hi", good_crc=False)), None),
        "exif_turned_after_idat": (_png_with(photo, after_idat=_chunk(b"eXIf", _exif(6))), None),
        "ztxt_bomb": (_png_with(photo, after_idat=_chunk(b"zTXt", b"Comment\0\0" + bomb)), None),
        "itxt": (_png_with(photo, before_idat=_chunk(b"iTXt", b"Comment\0\1\0\0\0" + bomb)), None),
        "iccp": (_png_with(photo, before_idat=_chunk(b"iCCP", b"icc\0\0" + bomb)), None),
        "private_chunk": (_png_with(photo, before_idat=_chunk(b"prVt", b"x")), None),
        "after_iend": (_png_with(photo, tail=b"garbage"), None),
        "split_idat": (_png_with(photo, split_idat=_chunk(b"tEXt", b"a\0b")), None),
        "text_after_idat": (_png_with(photo, after_idat=_chunk(b"tEXt", b"Comment\0fine")), ".png"),
        "exif_upright_after_idat": (_png_with(photo, after_idat=_chunk(b"eXIf", _exif(1))), ".png"),
        "plain_ancillary": (_png_with(photo, before_idat=_chunk(b"gAMA", b"\0\0\xb1\x8f")
                                      + _chunk(b"pHYs", b"\0\0\x0b\x13\0\0\x0b\x13\1")), ".png"),
    }


def test_a_png_is_copied_only_when_every_chunk_is_whole_and_plain():
    from lfw.io.images import exact_copy_suffix
    photo = np.random.default_rng(8).integers(0, 256, (24, 32, 3), dtype=np.uint8)
    for name, (data, expected) in _crafted_pngs(photo).items():
        assert exact_copy_suffix(data) == expected, name
        if expected:  # what is copied, Pillow and OpenCV both read as the pixels
            assert np.array_equal(np.asarray(Image.open(io.BytesIO(data)).convert("RGB")), photo), name
            assert np.array_equal(cv2.imdecode(np.frombuffer(data, np.uint8), cv2.IMREAD_COLOR)[..., ::-1],
                                  photo), name


def test_crafted_png_sources_get_a_gt_that_pillow_and_opencv_read_as_the_composited_pixels(tmp_path):
    from lfw.io.images import read_rgb8
    src = tmp_path / "src"
    src.mkdir()
    photo = np.random.default_rng(9).integers(0, 256, (24, 32, 3), dtype=np.uint8)
    crafted = _crafted_pngs(photo)
    del crafted["split_idat"]  # OpenCV cannot read it: a skipped source
    for name, (data, _) in crafted.items():
        (src / f"{name}.png").write_bytes(data)
    out = tmp_path / "out"
    assert main(["gen", "-s", str(src), "-o", str(out), "--pairs", "--seed", "2", "--workers", "1"]) == 0
    for rec in map(json.loads, (out / "metadata.jsonl").read_text().splitlines()):
        gt = out / rec["gt_file_name"]
        name = gt.stem
        copied = gt.read_bytes() == crafted[name][0]
        assert copied == (crafted[name][1] is not None), name
        pixels = read_rgb8(rec["source"])
        assert np.array_equal(np.asarray(Image.open(gt).convert("RGB")), pixels), name
        assert np.array_equal(cv2.imread(str(gt))[..., ::-1], pixels), name
