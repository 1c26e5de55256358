"""FlareDataset over epochs: fresh flares each epoch, the same ones again for a seed, no repeats across workers."""
import numpy as np
import pytest

torch = pytest.importorskip("torch")
from lfw.torch import EpochSampler, FlareDataset  # noqa: E402
from tests.test_torch import make_sources  # noqa: E402


def flares(ds):
    return [ds[i]["flare"] for i in range(len(ds))]


def test_two_epochs_differ_on_every_image_and_rerun_identically(tmp_path):
    src = make_sources(tmp_path / "src", n=3)
    ds = FlareDataset(src, size=24, seed=7)
    first = flares(ds)
    ds.set_epoch(1)
    second = flares(ds)
    assert all(not torch.equal(a, b) for a, b in zip(first, second))
    again = FlareDataset(src, size=24, seed=7, epoch=1)
    assert all(torch.equal(a, b) for a, b in zip(second, flares(again)))
    again.set_epoch(0)
    assert all(torch.equal(a, b) for a, b in zip(first, flares(again)))


def test_samples_per_epoch_draws_several_flares_per_image(tmp_path):
    src = make_sources(tmp_path / "src", n=2)
    ds = FlareDataset(src, size=24, seed=1, samples_per_epoch=6)
    assert len(ds) == 6
    items = [ds[i] for i in range(6)]
    # item i shows image i % 2, each time with its own flare
    assert torch.equal(items[0]["clean"], items[2]["clean"]) and torch.equal(items[1]["clean"], items[5]["clean"])
    assert not torch.equal(items[0]["clean"], items[1]["clean"])
    assert len({items[i]["flare"].numpy().tobytes() for i in range(6)}) == 6
    with pytest.raises(IndexError):
        ds[6]
    with pytest.raises(ValueError, match="samples_per_epoch"):
        FlareDataset(src, samples_per_epoch=0)


def test_dataloader_workers_never_repeat_each_other_and_follow_set_epoch(tmp_path):
    ds = FlareDataset(make_sources(tmp_path / "src", n=2), size=16, seed=3, samples_per_epoch=4)
    seen, epochs = [], []
    for epoch in range(2):
        ds.set_epoch(epoch)
        batches = list(torch.utils.data.DataLoader(ds, batch_size=2, num_workers=2))
        epochs.append(torch.cat([b["flare"] for b in batches]))
        seen += [f.numpy().tobytes() for f in epochs[-1]]
    assert len(set(seen)) == 8  # 2 epochs x 4 items, no two alike
    ds.set_epoch(1)
    single = torch.stack(flares(ds))
    assert torch.equal(single, epochs[1])


def test_epoch_sampler_carries_the_epoch_to_persistent_workers(tmp_path):
    ds = FlareDataset(make_sources(tmp_path / "src", n=2), size=16, seed=3, samples_per_epoch=4)
    sampler = EpochSampler(ds, shuffle=True, seed=0)
    loader = torch.utils.data.DataLoader(ds, batch_size=4, sampler=sampler, num_workers=1, persistent_workers=True)
    got = []
    for epoch in range(2):
        sampler.set_epoch(epoch)
        (batch,) = list(loader)
        order = [i for _, i in sampler]
        expected = torch.stack([ds[(epoch, i)]["flare"] for i in order])
        assert torch.equal(batch["flare"], expected)
        got.append(batch["flare"])
    assert not any(torch.equal(a, b) for a in got[0] for b in got[1])
    assert sorted(i for _, i in sampler) == [0, 1, 2, 3]


def test_bad_epochs_are_refused(tmp_path):
    ds = FlareDataset(2, size=8)
    for bad in (-1, 1.5, True):
        with pytest.raises(ValueError, match="epoch"):
            ds.set_epoch(bad)
    assert np.isfinite(ds[(3, 1)]["flare"].numpy()).all()
