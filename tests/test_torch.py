"""lfw.torch.FlareDataset: deterministic per index, same tensors with DataLoader workers."""
import subprocess
import sys

import cv2
import numpy as np
import pytest

torch = pytest.importorskip("torch")
from lfw.torch import FlareDataset  # noqa: E402


def make_sources(folder, n=4):
    folder.mkdir(parents=True, exist_ok=True)
    rng = np.random.default_rng(5)
    for i in range(n):
        img = rng.integers(0, 150, (40 + 8 * i, 70, 3), dtype=np.uint8)
        cv2.circle(img, (35, 20), 3, (255, 255, 255), -1)
        cv2.imwrite(str(folder / f"t{i}.png"), img)
    return folder


def test_items_are_chw_float_in_0_1_and_deterministic(tmp_path):
    ds = FlareDataset(make_sources(tmp_path / "src"), size=(32, 48), seed=3, lights=(1, 2), origin="auto")
    assert len(ds) == 4
    item = ds[1]
    assert set(item) == {"flared", "clean", "flare", "mask"}
    for key, channels in (("flared", 3), ("clean", 3), ("flare", 3), ("mask", 1)):
        t = item[key]
        assert t.dtype == torch.float32 and t.shape == (channels, 32, 48)
        assert float(t.min()) >= 0 and float(t.max()) <= 1
    assert float((item["flared"] - item["clean"]).abs().max()) > 0.1
    again = FlareDataset(tmp_path / "src", size=(32, 48), seed=3, lights=(1, 2), origin="auto")[1]
    assert all(torch.equal(item[k], again[k]) for k in item)
    other = FlareDataset(tmp_path / "src", size=(32, 48), seed=4, lights=(1, 2), origin="auto")[1]
    assert not torch.equal(item["flare"], other["flare"])


def test_dataloader_two_workers_matches_single_process(tmp_path):
    ds = FlareDataset(make_sources(tmp_path / "src"), size=24, seed=1)
    ref = list(torch.utils.data.DataLoader(ds, batch_size=2, num_workers=0))
    par = list(torch.utils.data.DataLoader(ds, batch_size=2, num_workers=2))
    assert len(ref) == len(par) == 2
    for a, b in zip(ref, par):
        assert a["flared"].shape == (2, 3, 24, 24)
        assert all(torch.equal(a[k], b[k]) for k in a)


def test_black_samples_and_list_of_paths(tmp_path):
    black = FlareDataset(3, size=(16, 20), seed=0)
    item = black[2]
    assert float(item["clean"].max()) == 0 and item["flared"].shape == (3, 16, 20)
    paths = sorted(make_sources(tmp_path / "src", n=2).iterdir())
    assert len(FlareDataset([str(p) for p in paths], size=8)) == 2
    with pytest.raises(IndexError):
        black[3]


def test_import_lfw_does_not_import_torch_and_missing_torch_is_explained():
    code = ("import sys, lfw, lfw.options, lfw.dataset, lfw.cli.main\n"
            "assert 'torch' not in sys.modules, 'lfw imported torch'\n"
            "sys.modules['torch'] = None\n"
            "try:\n    import lfw.torch\nexcept ImportError as e:\n    print(e)\n")
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert run.returncode == 0, run.stderr
    assert "pip install lfw[torch]" in run.stdout


LAMP_SPEC = {"elements": [{"type": "LIGHT_SOURCE"}, {"type": "STREAKS", "intensity": 0.6}, {"type": "GHOSTS"}]}


def test_layers_on_request_match_the_flare(tmp_path):
    from lfw.color.srgb import srgb_to_linear
    ds = FlareDataset(4, spec=LAMP_SPEC, size=(48, 64), seed=2, origin="centre",
                      layers=("light", "scatter", "reflect", "flare_hdr"))
    item = ds[0]
    assert set(item) == {"flared", "clean", "flare", "mask", "light", "scatter", "reflect", "flare_hdr"}
    for key in ("light", "scatter", "reflect", "flare_hdr"):
        assert item[key].shape == (3, 48, 64) and item[key].dtype == torch.float32
        assert float(item[key].max()) > 0
    assert float(item["flare_hdr"].max()) > 2  # linear, unclipped
    lin = {k: srgb_to_linear(item[k].numpy()) for k in ("light", "scatter", "reflect", "flare")}
    unclipped = item["flare_hdr"].numpy().max(axis=0) < 1
    total = lin["light"] + lin["scatter"] + lin["reflect"]
    assert np.allclose(total[:, unclipped], lin["flare"][:, unclipped], atol=1e-4)
    assert np.allclose(np.clip(item["flare_hdr"].numpy(), 0, 1), lin["flare"], atol=1e-4)
    # without layers the same sample has the same flare
    plain = FlareDataset(4, spec=LAMP_SPEC, size=(48, 64), seed=2, origin="centre")[0]
    assert set(plain) == {"flared", "clean", "flare", "mask"}
    assert torch.allclose(plain["flare"], item["flare"], atol=1e-5)
    with pytest.raises(ValueError, match="unknown layer 'glare'"):
        FlareDataset(2, layers=("glare",))


def test_gt_light_puts_the_lamp_in_clean():
    ds = FlareDataset(2, spec=LAMP_SPEC, size=(48, 64), seed=2, origin="centre", gt_light=True, layers=("light",))
    item = ds[1]
    assert float(item["clean"].max()) == 1.0  # black source, saturated lamp
    assert torch.allclose(item["clean"], item["light"], atol=1 / 255)


def test_readme_training_step_runs(tmp_path, monkeypatch):
    import re
    from pathlib import Path
    readme = (Path(__file__).parents[1] / "README.md").read_text(encoding="utf-8")
    blocks = [b for b in re.findall(r"```python\n(.*?)```", readme, re.S) if "optimizer.step()" in b]
    assert len(blocks) == 1, "README shows one FlareDataset training step"
    make_sources(tmp_path / "photos", n=4)
    monkeypatch.chdir(tmp_path)
    scope = {}
    exec(compile(blocks[0], "README.md", "exec"), scope)
    assert scope["loss"].item() > 0 and scope["batch"]["flared"].shape[0] == 4
