"""The official Flare7K++ loader, unmodified, on what lfw writes (skipped without it).

Set ``LFW_FLARE7K`` to a checkout of https://github.com/ykdai/Flare7K (its licence is
non-commercial: it is read from there, never copied here) and install torchvision.
The loader reads an lfw ``--layout flare7k`` library (with ``--transfer gamma2.2``) and
returns the keys ``FlareDataset(keys="flare7k")`` returns, with the same shapes and types.
"""
import importlib.util
import os
import sys
import types
from pathlib import Path

import cv2
import numpy as np
import pytest

from lfw.cli.main import main

CHECKOUT = os.environ.get("LFW_FLARE7K")
LOADER = Path(CHECKOUT or ".") / "basicsr" / "data" / "flare7kpp_dataset.py"
pytestmark = pytest.mark.skipif(not CHECKOUT or not LOADER.is_file(),
                                reason="LFW_FLARE7K names no checkout of the Flare7K repository")
SIZE = 96


def official_module(monkeypatch):
    """flare7kpp_dataset.py as it is; only its registry import is stood in for (basicsr's
    package __init__ pulls in its whole training stack)."""
    pytest.importorskip("torchvision")
    registry = types.ModuleType("basicsr.utils.registry")
    registry.DATASET_REGISTRY = types.SimpleNamespace(register=lambda: (lambda cls: cls))
    for name, module in (("basicsr", types.ModuleType("basicsr")), ("basicsr.utils", types.ModuleType("basicsr.utils")),
                         ("basicsr.utils.registry", registry)):
        monkeypatch.setitem(sys.modules, name, module)
    spec = importlib.util.spec_from_file_location("flare7kpp_dataset", LOADER)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_official_loader_reads_an_lfw_library_with_the_keys_flaredataset_returns(tmp_path, monkeypatch):
    torch = pytest.importorskip("torch")
    lib = tmp_path / "lib"
    assert main(["gen", "-lf", "smartphone_night", "-s", "3", "-o", str(lib), "--layout", "flare7k", "-rx", "192",
                 "-ry", "192", "--seed", "1", "--transfer", "gamma2.2", "--workers", "1"]) == 0
    photos = tmp_path / "photos"
    photos.mkdir()
    rng = np.random.default_rng(0)
    for i in range(2):
        cv2.imwrite(str(photos / f"p{i}.png"), rng.integers(0, 200, (128, 128, 3), dtype=np.uint8))
    official = official_module(monkeypatch)
    loader = official.Flare_Image_Loader(str(photos), {"img_size": SIZE},
                                         {"scale_min": 0.8, "scale_max": 1.5, "translate": 300, "shear": 20})
    loader.load_scattering_flare("lfw", str(lib / "Scattering_Flare" / "Compound_Flare"))
    loader.load_reflective_flare("lfw", str(lib / "Reflective_Flare"))
    loader.load_light_source("lfw", str(lib / "Scattering_Flare" / "Light_Source"))
    loader.data_ratio = [1]
    item = loader[0]
    assert len(loader.flare_list[0]) == len(loader.light_list[0]) == 3  # paired by position, all there

    from lfw.augment import Augment
    from lfw.torch import FlareDataset
    ours = FlareDataset(photos, spec="smartphone_night", size=SIZE, seed=1, gt_light=True, flare_light=False,
                        keys="flare7k", augment=Augment.flare7k())[0]
    assert set(ours) == set(item) == {"gt", "flare", "lq", "gamma"}
    for key in ("gt", "flare", "lq"):
        assert item[key].shape == ours[key].shape == (3, SIZE, SIZE)
        assert item[key].dtype == ours[key].dtype == torch.float32
    assert 1.8 <= float(item["gamma"]) <= 2.2 and 1.8 <= ours["gamma"] <= 2.2
    def sum_error(sample):  # the sum the official 6-channel loss assumes, where nothing clips
        g = float(sample["gamma"])
        lq, gt, flare = (sample[k].double() ** g for k in ("lq", "gt", "flare"))
        unclipped = (gt + flare) < 0.99
        return float((lq - (gt + flare))[unclipped].abs().max())
    assert sum_error(ours) < 1e-5  # (the official loader blurs its flare, not the light it subtracts from it)
