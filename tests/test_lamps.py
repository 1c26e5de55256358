"""--origin auto finds the lamp, not the lit wall, the leaves or a glint; --color auto takes its colour.

Every scene is made here, in linear light, with known lamps: a clipped core with a
glow that falls off around it, on a dark night background.
"""
import json

import cv2
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from lfw.cli.main import main
from lfw.color.encode import encode_srgb8
from lfw.color.srgb import srgb_to_linear
from lfw.io.images import write_image
from lfw.lamps import find_lamps
from lfw.lights import find_lights
from tests import lamp_scenes

W, H = 256, 192
WHITE = (1.0, 1.0, 1.0)
SODIUM = (1.0, 0.45, 0.08)   # low-pressure / high-pressure sodium: orange
LED = (0.72, 0.84, 1.0)      # cold-white LED: bluish white


def night(seed=0, level=0.003):
    """Dark, slightly noisy night background, linear RGB (H, W, 3)."""
    rng = np.random.default_rng(seed)
    return (level * (1 + 0.5 * rng.standard_normal((H, W, 1)))).clip(0).repeat(3, 2).astype(np.float32)


def add_lamp(lin, x, y, r, color=WHITE, gain=0.8):
    """A lamp at (x, y) continuous px: clipped core of radius ``r`` px plus a glow in ``color``."""
    yy, xx = np.mgrid[0:lin.shape[0], 0:lin.shape[1]]
    d = np.hypot(xx + 0.5 - x, yy + 0.5 - y)
    glow = gain * (1 + (np.maximum(d - r, 0) / (1.0 + 0.8 * r)) ** 2) ** -1.2
    lin += glow[..., None] * np.asarray(color, np.float32)
    lin[d <= r] = 4.0
    return int((d <= r).sum())


def add_wall(lin, x0, y0, x1, y1, top=0.85, hot=None):
    """A large lit wall, brightest at its top centre (``top``: linear, below clipping),
    with an optional clipped hot spot ``hot`` = (x, y, radius) where the light hits it."""
    yy, xx = np.mgrid[y0:y1, x0:x1]
    f = np.exp(-((((xx - (x0 + x1) / 2) / (x1 - x0)) ** 2 + ((yy - y0) / (y1 - y0)) ** 2) * 2))
    lin[y0:y1, x0:x1] = (top * f)[..., None] * np.array([1.0, 0.9, 0.75], np.float32)
    if hot is None:
        return 0
    hx, hy, hr = hot
    m = np.hypot(xx - hx, (yy - hy) * 1.6) <= hr
    lin[y0:y1, x0:x1][m] = 1.5
    return int(m.sum())


def add_leaves(lin, rng, n=120, clipped=12):
    """Sunlit leaves: ``n`` ellipses, mid-bright green, ``clipped`` of them clipped white-green."""
    img = np.zeros(lin.shape[:2], np.float32)
    for i in range(n):
        c = (int(rng.integers(0, W)), int(rng.integers(0, H)))
        axes = (int(rng.integers(3, 9)), int(rng.integers(2, 5)))
        v = 2.0 if i < clipped else float(rng.uniform(0.2, 0.75))
        cv2.ellipse(img, c, axes, float(rng.uniform(0, 180)), 0, 360, v, -1)
    m = img > 0
    lin[m] = img[m][:, None] * np.array([0.8, 1.0, 0.6], np.float32)


def add_glints(lin, rng, n=20, keep_away=None):
    """Specular glints: 1-2 px clipped dots with no glow (``keep_away`` = (x, y, px) to avoid)."""
    placed = 0
    while placed < n:
        x, y = int(rng.integers(2, lin.shape[1] - 3)), int(rng.integers(2, lin.shape[0] - 3))
        if keep_away and np.hypot(x - keep_away[0], y - keep_away[1]) < keep_away[2]:
            continue
        s = int(rng.integers(1, 3))
        lin[y:y + s, x:x + s] = 3.0
        placed += 1


def u8(lin):
    return encode_srgb8(lin)


def near(found, x, y, tol=2.0):
    return found and np.hypot(found[0][0] - x, found[0][1] - y) <= tol


def test_lamp_beats_a_big_lit_wall_with_a_clipped_hot_spot():
    lin = night()
    wall_clipped = add_wall(lin, 120, 20, 250, 180, top=0.85, hot=(185, 40, 18))
    lamp_clipped = add_lamp(lin, 50.5, 60.5, 3)
    img = u8(lin)
    # brightness x area would pick the wall: its clipped hot spot is far larger than the lamp
    assert wall_clipped > 10 * lamp_clipped
    assert (img[20:180, 120:250].astype(int).sum(axis=2) > 3 * 200).sum() > 2000  # the wall is bright
    lamps = find_lamps(img, 3)
    assert np.hypot(lamps[0].x - 50.5, lamps[0].y - 60.5) < 1.0
    assert near(find_lights(img, 1), 50.5, 60.5, 1.0)
    # the wall without a hot spot is bright but not clipped: never a light
    lin = night()
    add_wall(lin, 0, 0, 256, 192, top=0.8)
    assert find_lamps(u8(lin), 3) == []


def test_lamp_beats_sunlit_leaves():
    lin = night()
    add_leaves(lin, np.random.default_rng(1))
    add_lamp(lin, 200.5, 150.5, 3)
    img = u8(lin)
    n_clipped, _, stats, _ = cv2.connectedComponentsWithStats((img.min(axis=2) >= 250).astype(np.uint8))
    # many clipped leaves, some far bigger than the lamp core (brightness x area would pick one)
    assert n_clipped > 10 and stats[1:, cv2.CC_STAT_AREA].max() > 60
    lamps = find_lamps(img, 1)
    assert np.hypot(lamps[0].x - 200.5, lamps[0].y - 150.5) < 1.0


def test_glints_are_not_lamps():
    rng = np.random.default_rng(2)
    lin = night()
    add_glints(lin, rng, 25, keep_away=(80, 120, 12))
    add_lamp(lin, 80.5, 120.5, 2.5)
    lamps = find_lamps(u8(lin), 5)
    assert len(lamps) == 1 and np.hypot(lamps[0].x - 80.5, lamps[0].y - 120.5) < 1.0
    # glints only: no lamp at all, so --origin auto falls back to random origins
    lin = night()
    add_glints(lin, rng, 25)
    assert find_lamps(u8(lin), 5) == []


def test_glints_on_spacecraft_panels_are_not_lamps():
    """Black space, grey solar panels, the sun's glints on them: dots and thin lines along edges."""
    rng = np.random.default_rng(6)
    lin = np.zeros((H, W, 3), np.float32)
    for x0, y0 in ((20, 30), (140, 30), (20, 110), (140, 110)):
        lin[y0:y0 + 60, x0:x0 + 100] = np.array([0.12, 0.14, 0.25], np.float32)
        lin[y0:y0 + 60:12, x0:x0 + 100] = 0.05  # cell gaps
    add_glints(lin, rng, 30)
    lin[30, 25:60] = 3.0            # glare along a panel's top edge
    lin[112:114, 150:170] = 3.0     # and a two-pixel line
    lin[60:90, 20] = 3.0
    assert find_lamps(u8(lin), 5) == []
    add_lamp(lin, 128.5, 100.5, 3)  # the sun itself, between the panels
    lamps = find_lamps(u8(lin), 5)
    assert len(lamps) == 1 and np.hypot(lamps[0].x - 128.5, lamps[0].y - 100.5) < 1.0


def test_glints_only_fall_back_to_the_random_origin(tmp_path):
    src = tmp_path / "src"
    src.mkdir()
    lin = night()
    add_glints(lin, np.random.default_rng(3), 30)
    write_image(src / "panel.png", u8(lin))
    records = {}
    for origin in ("auto", "random"):
        out = tmp_path / origin
        assert main(["gen", "-s", str(src), "-o", str(out), "--origin", origin, "--format", "png",
                     "--seed", "4", "--workers", "1"]) == 0
        records[origin] = json.loads((out / "metadata.jsonl").read_text())
    assert records["auto"]["lamps"] == [None]  # logged: this light sits on no lamp
    assert records["auto"]["origins"] == records["random"]["origins"]
    assert "lamps" not in records["random"]


def test_several_lights_take_distinct_lamps_best_first():
    lin = night()
    add_wall(lin, 140, 100, 256, 192, top=0.8, hot=(200, 110, 14))
    add_lamp(lin, 40.5, 40.5, 4)
    add_lamp(lin, 110.5, 60.5, 2)
    lin[58:64, 110] = 0.003  # a pole across the small lamp's core: two pieces, still one lamp
    lamps = find_lamps(u8(lin), 2)
    assert len(lamps) == 2
    assert np.hypot(lamps[0].x - 40.5, lamps[0].y - 40.5) < 1.0  # the bigger lamp first
    assert np.hypot(lamps[1].x - 110.5, lamps[1].y - 60.5) < 2.0
    assert all(lamp.radius < 6 for lamp in lamps)


@pytest.mark.parametrize("color, check", [
    (SODIUM, lambda c: c[0] > c[1] > c[2] and c[0] == 1.0 and c[2] < 0.3),
    (LED, lambda c: c[2] == 1.0 and c[2] > c[1] > c[0] > 0.5),
    (WHITE, lambda c: min(c) > 0.95),
])
def test_halo_colour_follows_the_lamp(color, check):
    lin = night()
    add_lamp(lin, 128.5, 96.5, 3, color)
    (lamp,) = find_lamps(u8(lin), 1)
    assert check(lamp.color), lamp.color
    assert max(lamp.color) == 1.0


def test_halo_colour_ignores_the_background():
    lin = night()
    lin[:] = np.array([0.02, 0.15, 0.03], np.float32)  # a lamp in front of a green-lit tree
    add_lamp(lin, 128.5, 96.5, 3, SODIUM)
    (lamp,) = find_lamps(u8(lin), 1)
    r, g, b = lamp.color
    assert r == 1.0 and r > g > b


def sodium_folder(tmp_path):
    """A folder holding one night scene with a sodium lamp at (90.5, 70.5)."""
    src = tmp_path / "src"
    src.mkdir()
    lin = night()
    add_lamp(lin, 90.5, 70.5, 3, SODIUM)
    write_image(src / "sodium.png", u8(lin))
    return src


def test_color_auto_gives_the_flare_the_lamps_colour(tmp_path):
    src = sodium_folder(tmp_path)
    recs, flares = {}, {}
    for color in ("spec", "auto", "auto"):
        out = tmp_path / f"out_{color}_{len(recs)}"
        assert main(["gen", "-lf", "lf_basic", "-s", str(src), "-o", str(out), "--origin", "auto",
                     "--color", color, "--pairs", "--format", "png", "--seed", "9", "--workers", "1"]) == 0
        rec = json.loads((out / "metadata.jsonl").read_text())
        flare = cv2.imread(str(out / "flare" / "sodium.png"), cv2.IMREAD_UNCHANGED)[:, :, ::-1]
        if color in recs:  # deterministic: the same colour and pixels again
            assert rec["specs"] == recs[color]["specs"] and np.array_equal(flare, flares[color])
        recs[color], flares[color] = rec, flare
    auto, spec = recs["auto"], recs["spec"]
    x, y = auto["origins"][0]
    assert abs(x - 90.5) < 1 and abs(y - 70.5) < 1
    logged = auto["specs"][0]["color"]
    assert logged == auto["lamps"][0]["color"]
    assert logged[0] == 1.0 and logged[0] > logged[1] > logged[2]
    assert spec["specs"][0]["color"] != logged  # --color spec keeps the spec's own colour
    # the flare layer itself turned orange: red over blue grows
    lin_auto, lin_spec = (srgb_to_linear(f / 65535.0).reshape(-1, 3).sum(axis=0) for f in
                          (flares["auto"], flares["spec"]))
    assert lin_auto[0] / lin_auto[2] > 2 * lin_spec[0] / lin_spec[2]
    # the logged spec re-renders the same flare
    again = tmp_path / "again.png"
    assert main(["render", "--from-metadata", str(tmp_path / "out_auto_1" / "metadata.jsonl"),
                 "--index", "0", "-o", str(again)]) == 0
    first = cv2.imread(str(tmp_path / "out_auto_1" / "input" / "sodium.png"))
    assert np.array_equal(cv2.imread(str(again)), first)


def test_color_auto_needs_origin_auto(tmp_path, capsys):
    code = main(["gen", "-s", "2", "-o", str(tmp_path / "o"), "--color", "auto", "-rx", "32", "-ry", "24"])
    assert code != 0
    assert "--color auto" in capsys.readouterr().err
    assert not (tmp_path / "o").exists()


def test_full_size_photo_is_searched_at_reduced_size_but_located_exactly():
    big_w, big_h = 2400, 1600  # pooled 3x3 for the search
    lin = np.full((big_h, big_w, 3), 0.003, np.float32)
    yy, xx = np.mgrid[1000:1100, 1600:1700]
    d = np.hypot(xx + 0.5 - 1650.5, yy + 0.5 - 1050.5)
    glow = 0.8 * (1 + (np.maximum(d - 4, 0) / 4.2) ** 2) ** -1.2
    lin[1000:1100, 1600:1700] += glow[..., None] * np.array(LED, np.float32)
    lin[1000:1100, 1600:1700][d <= 4] = 4.0
    rng = np.random.default_rng(5)
    for _ in range(40):  # glints: one full-res pixel each
        lin[rng.integers(0, big_h), rng.integers(0, big_w)] = 3.0
    lamps = find_lamps(encode_srgb8(lin), 3)
    assert len(lamps) == 1
    assert np.hypot(lamps[0].x - 1650.5, lamps[0].y - 1050.5) < 0.5
    assert lamps[0].color[2] == 1.0 and lamps[0].color[0] < lamps[0].color[1] < 1.0


@settings(derandomize=True, max_examples=40, deadline=None)
@given(x=st.floats(16, W - 16), y=st.floats(16, H - 16), r=st.floats(1.5, 6.0),
       color=st.sampled_from([WHITE, SODIUM, LED]), clutter=st.integers(0, 2**31 - 1),
       kind=st.sampled_from(["wall", "leaves", "glints"]))
def test_origin_lands_on_the_lamp(x, y, r, color, clutter, kind):
    rng = np.random.default_rng(clutter)
    lin = night(clutter % 997)
    if kind == "wall":  # on the other half of the frame, with a clipped hot spot
        x0 = 0 if x > W / 2 else W // 2 + 8
        x1 = W // 2 - 8 if x > W / 2 else W
        add_wall(lin, x0, 10, x1, H - 10, top=float(rng.uniform(0.6, 0.87)),
                 hot=((x0 + x1) / 2, 30, float(rng.uniform(8, 20))))
    elif kind == "leaves":
        add_leaves(lin, rng, n=100, clipped=10)
        yy, xx = np.mgrid[0:H, 0:W]
        lin[np.hypot(xx - x, yy - y) < 4 * r + 8] = 0.003  # the lamp stands clear of the foliage
    else:
        add_glints(lin, rng, 30, keep_away=(x, y, 3 * r + 6))
    add_lamp(lin, x, y, r, color)
    found = find_lights(u8(lin), 1)
    assert found, "no lamp found"
    assert np.hypot(found[0][0] - x, found[0][1] - y) <= 1.5, (found, (x, y))


def test_library_transforms_take_color_auto(tmp_path):
    A = pytest.importorskip("albumentations")
    from lfw.albumentations import LensFlare

    lin = night()
    add_lamp(lin, 90.5, 70.5, 3, SODIUM)
    src = u8(lin)
    outs = {}
    for color in ("spec", "auto"):
        t = A.Compose([LensFlare(spec="lf_basic", origin="auto", color=color, p=1.0)], seed=2)
        outs[color] = srgb_to_linear(t(image=src)["image"] / 255.0) - srgb_to_linear(src / 255.0)
    ratio = {c: o[..., 0].sum() / max(o[..., 2].sum(), 1e-6) for c, o in outs.items()}
    assert ratio["auto"] > 2 * ratio["spec"]  # the added light turned orange
    with pytest.raises(ValueError, match="color"):
        LensFlare(color="sodium")
    with pytest.raises(ValueError, match="color"):
        from lfw.dataset import generate
        generate(2, tmp_path / "out", color="blue")
    assert not (tmp_path / "out").exists()


def test_resuming_with_another_color_mode_renders_again(tmp_path):
    src = sodium_folder(tmp_path)
    out = tmp_path / "out"
    args = ["gen", "-lf", "lf_basic", "-s", str(src), "-o", str(out), "--origin", "auto", "--format", "png",
            "--seed", "9", "--workers", "1"]
    assert main(args) == 0
    first = json.loads((out / "metadata.jsonl").read_text())
    assert main(args + ["--color", "auto"]) == 0  # same folder, other colour: not "already present"
    lines = (out / "metadata.jsonl").read_text().splitlines()
    assert len(lines) == 1
    second = json.loads(lines[0])
    assert second["run"] != first["run"] and second["specs"][0]["color"] == second["lamps"][0]["color"]


# --- daylight glints, foliage highlights, heavy glare, a white LED before leaves (tests/lamp_scenes.py)

@pytest.mark.parametrize("scene", sorted(lamp_scenes.GLINT_SCENES))
@pytest.mark.parametrize("seed", range(4))
def test_daylight_glints_and_leaf_highlights_are_never_lamps(scene, seed):
    image, _ = lamp_scenes.GLINT_SCENES[scene](seed)
    assert find_lamps(image, 3) == []


def test_a_far_small_lamp_at_night_is_still_a_lamp_where_a_glint_of_its_size_is_not():
    lin = night(2)
    lamp_scenes.lamp_glow(lin, 60.5, 50.5, 1.5)              # a 3 px lamp with its glow
    lin[120:122, 180:182] = 3.0                              # a glint of the same size, no glow
    lamps = find_lamps(u8(lin), 3)
    assert len(lamps) == 1 and np.hypot(lamps[0].x - 60.5, lamps[0].y - 50.5) < 1.0


@pytest.mark.parametrize("gain, veil", [(6.0, 0.25), (40.0, 0.8), (120.0, 1.2)])
def test_a_lamp_inside_heavy_glare_is_found_at_its_core_not_on_the_lit_pole_beside_it(gain, veil):
    image, (x, y) = lamp_scenes.heavy_glare_with_pole(0, gain=gain, veil=veil)
    clipped = (image.min(axis=2) >= 250).sum()
    lamps = find_lamps(image, 1)
    assert lamps, f"no lamp in glare clipping {clipped} px"
    assert np.hypot(lamps[0].x - x, lamps[0].y - y) < 2.0
    assert lamps[0].radius < 60


@pytest.mark.parametrize("seed", range(4))
def test_color_auto_keeps_a_white_led_before_lit_leaves_white(seed):
    image, (x, y) = lamp_scenes.led_before_leaves(seed)
    lamps = find_lamps(image, 1)
    assert lamps and np.hypot(lamps[0].x - x, lamps[0].y - y) < 1.5
    r, g, b = lamps[0].color
    assert min(r, g, b) > 0.9, lamps[0].color                # not green: the leaves are the LED's surface
