"""lfw.augment and FlareDataset(augment=...): the Flare7K++ loader's augmentations in linear light."""
import cv2
import numpy as np
import pytest

from lfw.augment import Augment, AugmentDraw, crop_and_flip, decode, encode, official_mask

torch = pytest.importorskip("torch")
from lfw.torch import FlareDataset  # noqa: E402

LAMP_SPEC = {"elements": [{"type": "LIGHT_SOURCE", "intensity": 60.0},
                          {"type": "STREAKS", "intensity": 0.6}, {"type": "GHOSTS"}]}


def gradient_source(folder, h=40, w=56):
    folder.mkdir(parents=True, exist_ok=True)
    y, x = np.mgrid[0:h, 0:w]
    img = np.stack([x * 4 % 256, y * 6 % 256, (x + y) * 2 % 256], axis=2).astype(np.uint8)
    cv2.imwrite(str(folder / "g.png"), img[:, :, ::-1])
    return folder, img


@pytest.mark.parametrize("kwargs, message", [
    ({"gamma": (2.2, 1.8)}, "gamma"), ({"gain": -1}, "gain"), ({"crop": "centre"}, "crop"),
    ({"mask": "light"}, "mask"), ({"flip": "yes"}, "flip")])
def test_bad_options_name_the_option(kwargs, message):
    with pytest.raises((ValueError, TypeError), match=message):
        Augment(**kwargs)


def test_flare7k_defaults_are_the_official_loaders():
    aug = Augment.flare7k()
    assert (aug.gamma, aug.gain, aug.crop, aug.flip, aug.mask) == ((1.8, 2.2), (0.5, 1.2), "random", True, "core")
    assert Augment.flare7k(mask="flare").mask == "flare"


def test_gamma_items_decode_to_a_linear_sum_and_carry_their_gamma():
    ds = FlareDataset(3, spec=LAMP_SPEC, size=(32, 40), seed=2, origin="centre", keys="flare7k",
                      augment=Augment(gamma=(1.8, 2.2)))
    gammas = []
    for i in range(3):
        item = ds[i]
        assert set(item) == {"lq", "gt", "flare", "mask", "gamma"}
        g = item["gamma"]
        gammas.append(g)
        assert 1.8 <= g <= 2.2
        lq, gt, flare = (item[k].double() ** g for k in ("lq", "gt", "flare"))
        assert float((lq - torch.clamp(gt + flare, 0, 1)).abs().max()) < 1e-5
    assert len(set(gammas)) == 3
    batch = next(iter(torch.utils.data.DataLoader(ds, batch_size=3)))
    assert batch["gamma"].shape == (3,) and batch["lq"].shape == (3, 3, 32, 40)


def test_flare7k_keys_need_a_gamma():
    with pytest.raises(ValueError, match="needs a gamma"):
        FlareDataset(2, keys="flare7k")


def test_gain_scales_the_linear_background(tmp_path):
    src, img = gradient_source(tmp_path / "src")
    ds = FlareDataset(src, spec=LAMP_SPEC, size=(40, 56), seed=1,
                      augment=Augment(gamma=2.0, gain=0.5))
    item = ds[0]
    expected = encode(decode(img, 2.0) * 0.5, 2.0).transpose(2, 0, 1)
    assert np.abs(item["clean"].numpy() - expected).max() < 1e-6


def test_random_crop_and_flips_show_a_window_of_the_source(tmp_path):
    src, img = gradient_source(tmp_path / "src")
    ds = FlareDataset(src, size=(16, 24), seed=0, augment=Augment(crop="random", flip=True), samples_per_epoch=12)
    windows = {(r, c, fh, fv): crop_and_flip(img, AugmentDraw(None, 1.0, (r, c), fh, fv, 0), (16, 24))
               for r in range(25) for c in range(33) for fh in (False, True) for fv in (False, True)}
    found = set()
    for i in range(12):
        clean = (ds[i]["clean"].numpy().transpose(1, 2, 0) * 255 + 0.5).astype(np.uint8)
        match = [key for key, win in windows.items() if np.array_equal(win, clean)]
        assert match, f"item {i} is no window of the source"
        found.add(match[0])
    assert len({k[:2] for k in found}) > 6 and {k[2] for k in found} == {False, True}


def test_crop_mirrors_a_source_smaller_than_the_size():
    img = np.arange(4 * 5 * 3, dtype=np.uint8).reshape(4, 5, 3)
    # padded by the shortfall on each side (2 rows, 4 columns), as torchvision's reflect padding
    out = crop_and_flip(img, AugmentDraw(None, 1.0, (2, 4), False, False, 0), (6, 9))
    assert out.shape == (6, 9, 3)
    assert np.array_equal(out[:4, :5], img)
    assert np.array_equal(out[4, :5], img[2]) and np.array_equal(out[:4, 5], img[:, 3])


@pytest.mark.parametrize("kind", ["luminance", "color", "flare"])
def test_official_masks_follow_their_thresholds(kind):
    ds = FlareDataset(2, spec=LAMP_SPEC, size=(48, 48), seed=4, origin="centre", keys="flare7k",
                      augment=Augment(gamma=2.2, mask=kind))
    item = ds[0]
    mask = item["mask"].numpy()
    assert mask.shape == (3, 48, 48) and set(np.unique(mask)) == {0.0, 1.0}
    flare, lq = item["flare"].double().numpy(), item["lq"].double().numpy()
    if kind == "luminance":
        lum = np.tensordot([0.3, 0.59, 0.11], flare ** 2.2, axes=1)
        expected = np.repeat((lum > 0.99 ** 2.2)[None], 3, axis=0)
    elif kind == "color":
        expected = lq > 0.99
    else:
        expected = flare > 0.7
    assert (mask.astype(bool) == expected).mean() > 0.999


def test_official_mask_counts_pixels_above_threshold_only():
    flare = np.zeros((2, 2, 3), np.float32)
    flare[0, 0] = 1.0
    flare[1, 1] = (0.69, 0.8, 0.8)
    m = official_mask("flare", flare, flare, 1.0)  # gamma 1: the thresholds are linear
    assert m[0, 0].tolist() == [1, 1, 1] and m[1, 1].tolist() == [0, 1, 1] and m[0, 1].sum() == 0


def test_flare_without_the_light_adds_up_with_a_lit_target():
    common = {"spec": LAMP_SPEC, "size": (40, 40), "seed": 5, "origin": "centre", "gt_light": True,
              "augment": Augment(gamma=2.2), "layers": ("light",)}
    with_light = FlareDataset(2, **common)[0]
    without = FlareDataset(2, flare_light=False, **common)[0]
    assert torch.equal(with_light["clean"], without["clean"])
    g = 2.2
    lq, gt, flare = (without[k].double() ** g for k in ("flared", "clean", "flare"))
    assert float((lq - torch.clamp(gt + flare, 0, 1)).abs().max()) < 1e-5
    # with the light in both, the lamp counts twice
    double = torch.clamp(gt + with_light["flare"].double() ** g, 0, 1)
    assert float((lq - double).abs().max()) > 0.1


def test_light_info_gives_centres_and_core_radii():
    ds = FlareDataset(2, spec=LAMP_SPEC, size=(48, 64), seed=2, origin="centre", lights=(1, 3), light_info=True)
    radii = []
    for i in range(2):
        item = ds[i]
        xy, radius = item["light_xy"].numpy(), item["light_radius"].numpy()
        assert xy.shape == (3, 2) and radius.shape == (3,)
        n = int(np.isfinite(radius).sum())
        assert 1 <= n <= 3 and np.isnan(xy[n:]).all()
        assert abs(xy[0, 0] - 32) < 8 and abs(xy[0, 1] - 24) < 8  # light 0 near the centre
        core = item["mask"][0].numpy() > 0
        area = core[int(xy[0, 1]) - 10:int(xy[0, 1]) + 10, int(xy[0, 0]) - 10:int(xy[0, 0]) + 10].sum()
        radii.append(radius[0])
        assert radius[0] > 0 and area >= 0.5 * np.pi * radius[0] ** 2
    batch = next(iter(torch.utils.data.DataLoader(ds, batch_size=2)))
    assert batch["light_xy"].shape == (2, 3, 2)


def test_lights_without_a_light_source_have_radius_zero():
    ds = FlareDataset(1, spec={"elements": [{"type": "GHOSTS"}]}, size=32, origin="centre", light_info=True)
    assert ds[0]["light_radius"].tolist() == [0.0]


def test_default_items_are_unchanged_by_the_new_options(tmp_path):
    src, _ = gradient_source(tmp_path / "src")
    plain = FlareDataset(src, size=32, seed=9)[0]
    same = FlareDataset(src, size=32, seed=9, augment=Augment(), light_info=True)[0]
    assert all(torch.equal(plain[k], same[k]) for k in plain)


def test_sensor_noise_keeps_the_pair_consistent_and_reruns_identically():
    from lfw.sensor import Sensor
    sensor = Sensor(gain=64.0, frames=1)
    ds = FlareDataset(2, spec=LAMP_SPEC, size=(32, 32), seed=3, origin="centre", keys="flare7k",
                      augment=Augment(gamma=2.2, noise=sensor))
    item = ds[0]
    assert torch.equal(item["lq"], ds[0]["lq"])
    clean = FlareDataset(2, spec=LAMP_SPEC, size=(32, 32), seed=3, origin="centre", keys="flare7k",
                         augment=Augment(gamma=2.2))[0]
    assert torch.equal(item["flare"], clean["flare"])  # the flare target stays clean
    noise = (item["lq"].double() ** 2.2 - clean["lq"].double() ** 2.2)
    assert float(noise.std()) > 1e-3
    with pytest.raises(TypeError, match="Sensor"):
        Augment(noise=0.01)
