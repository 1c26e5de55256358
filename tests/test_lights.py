"""--origin auto finds the image's own bright light; several lights per image."""
import json

import cv2
import numpy as np

from lfw.cli.main import main
from lfw.color.encode import decode_srgb8, encode_srgb8
from lfw.lights import find_lights, light_mask

W, H = 96, 64


def spot_image(spots, base=60):
    img = np.full((H, W, 3), base, np.uint8)
    for (x, y, r) in spots:
        cv2.circle(img, (x, y), r, (255, 255, 255), -1)
    return img


def test_find_lights_ranks_blobs_and_ignores_dim_or_huge():
    img = spot_image([(70, 15, 4), (20, 28, 2)])
    # the small light glows all round (a 2 px dot without a glow is a glint: lfw.lamps)
    yy, xx = np.mgrid[0:H, 0:W]
    d = np.maximum(np.hypot(xx - 20, yy - 28) - 2, 0)
    img = encode_srgb8(decode_srgb8(img) + (0.8 * (1 + (d / 2.6) ** 2) ** -1.2)[..., None].astype(np.float32))
    img[50:64, 0:96] = 200  # bright-ish but not near saturation
    found = find_lights(img, max_lights=3)
    assert len(found) == 2
    (x0, y0), (x1, y1) = found
    assert abs(x0 - 20.5) < 1 and abs(y0 - 28.5) < 1  # the glowing lamp first, centroid in px centres
    assert abs(x1 - 70.5) < 1 and abs(y1 - 15.5) < 1  # then the larger hard-edged disc
    assert find_lights(np.full((H, W, 3), 255, np.uint8)) == []  # an all-white frame is not a light
    assert find_lights(np.full((H, W, 3), 100, np.uint8)) == []


def test_origin_auto_lands_on_the_bright_spot(tmp_path):
    src = tmp_path / "src"
    src.mkdir()
    cv2.imwrite(str(src / "a.png"), spot_image([(62, 21, 3)]))
    cv2.imwrite(str(src / "b.png"), spot_image([]))  # nothing bright: random fallback
    out = tmp_path / "out"
    assert main(["gen", "-s", str(src), "-o", str(out), "--origin", "auto", "--pairs", "--format", "png",
                 "--seed", "1", "--workers", "1"]) == 0
    recs = {json.loads(x)["file_name"]: json.loads(x) for x in (out / "metadata.jsonl").read_text().splitlines()}
    x, y = recs["input/a.png"]["origins"][0]
    assert abs(x - 62.5) < 2 and abs(y - 21.5) < 2
    mask = cv2.imread(str(out / "mask" / "a.png"), cv2.IMREAD_UNCHANGED)
    ys, xs = np.nonzero(mask)
    assert len(xs) and abs(xs.mean() + 0.5 - x) < 3 and abs(ys.mean() + 0.5 - y) < 3
    assert len(recs["input/b.png"]["origins"]) == 1


def test_several_lights_are_logged_and_masked(tmp_path):
    src = tmp_path / "src"
    src.mkdir()
    cv2.imwrite(str(src / "two.png"), spot_image([(20, 20, 3), (75, 45, 3)]))
    out = tmp_path / "out"
    assert main(["gen", "-s", str(src), "-o", str(out), "--origin", "auto", "--lights", "2", "--pairs",
                 "--format", "png", "--seed", "3", "--workers", "1"]) == 0
    rec = json.loads((out / "metadata.jsonl").read_text())
    assert rec["lights"] == 2 and len(rec["origins"]) == 2 and len(rec["specs"]) == 2
    assert len(set(rec["light_seeds"])) == 2
    mask = cv2.imread(str(out / "mask" / "two.png"), cv2.IMREAD_UNCHANGED)
    for x, y in rec["origins"]:
        assert mask[int(y), int(x)] == 255
    near = sorted((round(x), round(y)) for x, y in rec["origins"])
    assert near[0][0] in range(19, 23) and near[1][0] in range(74, 78)


def test_light_range_varies_count_per_image(tmp_path):
    out = tmp_path / "out"
    assert main(["gen", "-s", "12", "-o", str(out), "-rx", "32", "-ry", "24", "--lights", "1-3",
                 "--seed", "5", "--workers", "1"]) == 0
    counts = [json.loads(x)["lights"] for x in (out / "metadata.jsonl").read_text().splitlines()]
    assert set(counts) <= {1, 2, 3} and len(set(counts)) > 1


def test_light_mask_threshold():
    flare = np.zeros((4, 4, 3), np.float32)
    flare[1, 1] = 1.2
    flare[2, 2] = 0.5
    m = light_mask(flare)
    assert m.dtype == np.uint8 and m[1, 1] == 255 and m.sum() == 255
