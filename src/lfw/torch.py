"""On-the-fly flare pairs for PyTorch: :class:`FlareDataset`.

Needs PyTorch (``pip install lfw[torch]``); ``import lfw`` never imports torch.
"""
from __future__ import annotations

try:
    import torch
    from torch.utils.data import Dataset
except ImportError as _exc:  # pragma: no cover - exercised in a subprocess test
    raise ImportError("lfw.torch needs PyTorch, which is not installed: pip install lfw[torch]") from _exc

import os
from pathlib import Path

import cv2
import numpy as np

from lfw.color.srgb import linear_to_srgb
from lfw.options import FlareOptions
from lfw.pipeline import RenderRequest, draw_sample, load_template, render_sample
from lfw.streams import stream

__all__ = ["KEYS", "LAYERS", "EpochSampler", "FlareDataset", "fit_to_size"]

#: item key sets: lfw's, and the official Flare7K++ loader's
KEYS = ("lfw", "flare7k")

#: extra tensors ``FlareDataset(layers=...)`` can return -> renderer component (None: the whole flare)
LAYERS = {"light": "source", "scatter": "scattering", "reflect": "reflective", "flare_hdr": None}


def fit_to_size(image: np.ndarray, height: int, width: int) -> np.ndarray:
    """Scale ``image`` to cover (height, width) keeping its aspect ratio, then centre-crop."""
    h, w = image.shape[:2]
    if (h, w) == (height, width):
        return image
    scale = max(height / h, width / w)
    nh, nw = max(height, round(h * scale)), max(width, round(w * scale))
    interp = cv2.INTER_AREA if scale < 1 else cv2.INTER_LINEAR
    resized = cv2.resize(image, (nw, nh), interpolation=interp)
    y0, x0 = (nh - height) // 2, (nw - width) // 2
    return np.ascontiguousarray(resized[y0:y0 + height, x0:x0 + width])


def _chw(array: np.ndarray, scale: float) -> torch.Tensor:
    if array.ndim == 2:
        array = array[:, :, None]
    t = torch.from_numpy(np.ascontiguousarray(array.transpose(2, 0, 1)))
    return t.to(torch.float32).mul_(scale) if scale != 1.0 else t.to(torch.float32)


def _sources(images) -> tuple[list[Path] | None, int]:
    """(source paths or None for samples on black, sample count) of ``images``."""
    from lfw.dataset.plan import list_source_images

    if isinstance(images, bool):
        raise TypeError("images must be a folder, a list of paths or an int")
    if isinstance(images, int):
        if images <= 0:
            raise ValueError(f"number of samples must be positive, got {images}")
        return None, int(images)
    if isinstance(images, (str, os.PathLike)) and Path(images).is_dir():
        paths = list_source_images(Path(images))
    elif isinstance(images, (str, os.PathLike)):
        raise FileNotFoundError(f"{images}: not a folder (give a folder, a list of paths or an int)")
    else:
        paths = [Path(p) for p in images]
    return paths, len(paths)


def _size(size) -> tuple[int, int]:
    """(H, W) from an int or a pair; ValueError unless positive."""
    pair = (size, size) if isinstance(size, int) else size
    out = (int(pair[0]), int(pair[1]))
    if min(out) <= 0:
        raise ValueError(f"size must be positive, got {size}")
    return out


def _layers(layers) -> tuple[str, ...]:
    """The extra tensors asked for, each one of :data:`LAYERS`."""
    names = (layers,) if isinstance(layers, str) else tuple(layers)
    unknown = [name for name in names if name not in LAYERS]
    if unknown:
        raise ValueError(f"unknown layer {unknown[0]!r}; layers are {', '.join(LAYERS)}")
    return names


class FlareDataset(Dataset):
    """Flared / clean / flare-only / mask tensors made on the fly, deterministic per index.

    Parameters
    ----------
    images : a folder of images, a list of image paths, or an int N (N samples on black).
    spec : None (default preset), a spec path or preset name, spec JSON (dict) or FlareTemplate.
    size : (H, W) or int; sources are scaled to cover it and centre-cropped (see ``augment``).
    seed : root seed; item ``i`` of epoch ``e`` is sample number ``n = e * len(ds) + i``
        and uses ``sample_seed(seed, n)``, no global RNG, so any DataLoader worker count
        gives the same tensors and no two items of a run share a flare.
    samples_per_epoch : items per epoch (default: one per image); item ``i`` shows image
        ``i % images``, so more items than images give each image several flares.
    epoch : the first epoch (see :meth:`set_epoch`).
    lights, origin, outside_image, color, mode : how flares are drawn and composited,
        checked as everywhere (:meth:`lfw.options.FlareOptions.parse`): K or (min, max)
        flares per sample; ``"random"``, ``"auto"`` (the source's own lamps), ``"center"``
        (``"centre"``) or (x, y) px; percent; ``"spec"`` or ``"auto"`` (with ``origin="auto"``,
        a flare on a lamp takes the lamp's halo colour); the compositing mode.
    layers : extra tensors per item, any of :data:`LAYERS`: ``light``, ``scatter``,
        ``reflect`` (the flare's source, scattering and reflective components, encoded as
        ``flare``; as ``lfw gen --components``) and ``flare_hdr`` (3, H, W, the flare in
        linear light, unclipped; as ``--hdr``). One render gives them all.
    gt_light : ``clean`` keeps the light source (clean + light layer, the Flare7K++
        target; as ``--gt-light``).
    flare_light : whether ``flare`` contains the light source (default True). With
        ``gt_light`` and a loss that adds ``gt`` and ``flare`` (the official 6-channel
        one), pass False, or the lamp's halo counts twice.
    augment : an :class:`lfw.augment.Augment` (gamma, gain, noise, crop, flips, mask
        type); :meth:`lfw.augment.Augment.flare7k` has the official loader's values.
    keys : ``"lfw"`` (``flared``, ``clean``, ``flare``, ``mask``) or ``"flare7k"`` (the
        official loader's ``lq``, ``gt``, ``flare``, ``mask``, ``gamma``; needs a gamma).
    light_info : add ``light_xy`` (L, 2: each light's centre, px, x right, y down) and
        ``light_radius`` (L: its saturated core's radius, px, 0 where none), L the most
        lights per sample, rows past the sample's lights NaN.

    ``ds[i]`` is a dict of float32 CHW tensors in 0..1: ``flared`` and ``clean`` (3, H, W,
    encoded: sRGB, or ``x ** (1 / gamma)`` with a gamma, then ``gamma`` is in the item
    too), ``flare`` (3, H, W, the flare layer encoded the same way, clipped at 1; as the
    16-bit ``flare/`` PNGs of ``lfw gen --pairs``), ``mask`` (1, H, W, 1 where the flare
    core saturates; 3 channels for the official mask types), plus the ``layers`` asked
    for. ``ds[(epoch, i)]`` is item ``i`` of that epoch (:class:`EpochSampler` yields
    such keys, for persistent DataLoader workers).
    """

    def __init__(self, images, spec=None, size=256, seed: int = 0, lights=FlareOptions.lights,
                 mode: str = FlareOptions.mode, origin="random", outside_image: float = FlareOptions.outside_image,
                 color: str = FlareOptions.color_mode, layers=(), gt_light: bool = False, *,
                 samples_per_epoch: int | None = None, epoch: int = 0, flare_light: bool = True,
                 augment=None, keys: str = "lfw", light_info: bool = False):
        from lfw.augment import Augment

        self.options = FlareOptions.parse(lights=lights, origin=origin, outside_image=outside_image, color=color,
                                          mode=mode)
        self.paths, self.count = _sources(images)
        self.size = _size(size)
        self.layers = _layers(layers)
        self.augment = Augment() if augment is None else augment
        if not isinstance(self.augment, Augment):
            raise TypeError(f"augment must be an lfw.augment.Augment, got {type(augment).__name__}")
        if self.augment.linear and mode != "linear":
            raise ValueError(f"gamma, gain and noise work in linear light: mode must be 'linear', got {mode!r}")
        if keys not in KEYS:
            raise ValueError(f"keys must be one of {', '.join(KEYS)}, got {keys!r}")
        if keys == "flare7k" and self.augment.gamma is None:
            raise ValueError("keys='flare7k' needs a gamma (the official model decodes its outputs with it): "
                             "pass augment=Augment.flare7k() or Augment(gamma=2.2)")
        self.keys = keys
        if samples_per_epoch is None:
            samples_per_epoch = self.count
        if (isinstance(samples_per_epoch, bool) or not isinstance(samples_per_epoch, int)
                or samples_per_epoch <= 0):
            raise ValueError(f"samples_per_epoch must be a positive integer, got {samples_per_epoch!r}")
        self.samples_per_epoch = samples_per_epoch
        self.set_epoch(epoch)
        self.template = load_template(spec)
        self.seed = int(seed)
        self._cv2_set = False
        self.gt_light, self.flare_light, self.light_info = bool(gt_light), bool(flare_light), bool(light_info)
        self.layered = (any(LAYERS[name] for name in self.layers) or self.gt_light or not self.flare_light
                        or self.light_info)

    def __len__(self) -> int:
        return self.samples_per_epoch

    def set_epoch(self, epoch: int) -> None:
        """Make the items those of ``epoch`` (0, 1, ...): every epoch draws fresh flares,
        the same ones again for the same seed and epoch. Call it before each epoch, as
        with ``DistributedSampler``; with ``persistent_workers=True`` the workers keep
        their own copy, so use :class:`EpochSampler` there."""
        if isinstance(epoch, bool) or int(epoch) != epoch or epoch < 0:
            raise ValueError(f"epoch must be a non-negative integer, got {epoch!r}")
        self.epoch = int(epoch)

    def sample_number(self, index) -> int:
        """The run-wide sample number of item ``index`` (or ``(epoch, index)``)."""
        epoch = self.epoch
        if isinstance(index, tuple):
            epoch, index = index
            if int(epoch) < 0:
                raise IndexError(f"epoch {epoch} is negative")
        if not -self.samples_per_epoch <= index < self.samples_per_epoch:
            raise IndexError(f"index {index} out of range for {self.samples_per_epoch} samples")
        return int(epoch) * self.samples_per_epoch + index % self.samples_per_epoch

    def __getitem__(self, index) -> dict:
        from lfw.spec import sample_seed

        number = self.sample_number(index)
        if torch.utils.data.get_worker_info() is not None and not self._cv2_set:
            # one OpenCV thread per DataLoader worker; 0 (not 1): in a forked child
            # setNumThreads(1) can hang on the parent's inherited thread pool
            cv2.setNumThreads(0)
            self._cv2_set = True
        seed = sample_seed(self.seed, number)
        clean, draw = self._background(number % self.samples_per_epoch % self.count, seed)
        h, w = self.size
        sample = draw_sample(self.template, seed, w, h, self.options, clean, layered=self.layered)
        aug = self.augment
        if aug.linear or aug.mask != "core" or not self.flare_light:
            item = self._linear_item(sample, clean, draw)
        else:
            item = self._srgb_item(sample, clean)
        if self.light_info:
            item.update(self._light_info(sample, item.pop("_source")))
        item.pop("_source", None)
        return item

    def _background(self, image_index: int, seed: int):
        """(the sample's uint8 RGB background, its augmentation draw)."""
        from lfw.augment import crop_and_flip, draw_augment
        from lfw.io.images import read_rgb8

        h, w = self.size
        if self.paths is None:
            source = np.zeros((h, w, 3), np.uint8)
        else:
            source = read_rgb8(self.paths[image_index])
            if self.augment.crop == "fit":
                source = fit_to_size(source, h, w)
        draw = draw_augment(self.augment, seed, source.shape[:2], self.size)
        return crop_and_flip(source, draw, self.size), draw

    def _srgb_item(self, sample, clean) -> dict:
        """The item composited on 8 bits (no gamma, gain or noise; lfw's core mask)."""
        from lfw.lights import light_mask

        rendered = render_sample(sample, clean, RenderRequest(mode=self.options.mode, gt_light=self.gt_light))
        gt = rendered.gt if self.gt_light else clean
        item = {"flared": _chw(rendered.image, 1 / 255.0), "clean": _chw(gt, 1 / 255.0),
                "flare": _chw(linear_to_srgb(rendered.flare), 1.0),
                "mask": _chw(light_mask(rendered.flare), 1 / 255.0)}
        self._add_layers(item, rendered, None)
        item["_source"] = rendered.layers["source"] if rendered.layers else None
        return item

    def _linear_item(self, sample, clean, draw) -> dict:
        """The item made in linear light (gamma, gain or a sensor), or on 8 bits
        (for the official masks or the flare without the light alone)."""
        from lfw.augment import augment_background, compose, decode, encode, official_mask
        from lfw.color.composite import composite_image
        from lfw.lights import light_mask

        aug, gamma = self.augment, draw.gamma
        rendered = render_sample(sample, None, RenderRequest(mode=self.options.mode, image=False))
        flare, parts = rendered.flare, rendered.layers
        light = parts["source"] if parts else None
        sensor = aug.noise if aug.noise is not None else sample.sensor
        if aug.linear or sensor is not None:
            background = augment_background(decode(clean, gamma), draw)
            merged, gt, flare_out = compose(background, flare, light, gt_light=self.gt_light,
                                            flare_light=self.flare_light, sensor=sensor, seed=sample.seed)
            flared_t, gt_t = _chw(encode(merged, gamma), 1.0), _chw(encode(gt, gamma), 1.0)
        else:  # 8-bit composite, as _srgb_item
            image = composite_image(clean, flare, self.options.mode)
            gt = composite_image(clean, light, self.options.mode) if self.gt_light else clean
            merged = decode(image, None)
            flared_t, gt_t = _chw(image, 1 / 255.0), _chw(gt, 1 / 255.0)
            flare_out = np.clip(flare if self.flare_light else flare - light, 0.0, 1.0)
        item = {"flared": flared_t, "clean": gt_t, "flare": _chw(encode(flare_out, gamma), 1.0)}
        if aug.mask == "core":
            item["mask"] = _chw(light_mask(flare), 1 / 255.0)
        else:
            item["mask"] = _chw(official_mask(aug.mask, flare_out, merged, gamma), 1.0)
        if gamma is not None:
            item["gamma"] = gamma
        self._add_layers(item, rendered, gamma)
        if self.keys == "flare7k":
            item["lq"], item["gt"] = item.pop("flared"), item.pop("clean")
        item["_source"] = light
        return item

    def _add_layers(self, item: dict, rendered, gamma) -> None:
        from lfw.augment import encode
        for name in self.layers:
            component = LAYERS[name]
            if component is None:
                item[name] = _chw(rendered.flare, 1.0)
            elif gamma is None:
                item[name] = _chw(linear_to_srgb(rendered.layers[component]), 1.0)
            else:
                item[name] = _chw(encode(rendered.layers[component], gamma), 1.0)

    def _light_info(self, sample, source) -> dict:
        from lfw.lights import core_radii
        most = self.options.lights[1]
        xy = np.full((most, 2), np.nan, np.float32)
        radius = np.full(most, np.nan, np.float32)
        count = len(sample.origins)
        xy[:count] = np.asarray(sample.origins, np.float32).reshape(count, 2)
        radius[:count] = core_radii(source, sample.origins)
        return {"light_xy": torch.from_numpy(xy), "light_radius": torch.from_numpy(radius)}


class EpochSampler(torch.utils.data.Sampler):
    """A sampler of ``(epoch, index)`` keys for a :class:`FlareDataset`: the epoch
    travels with each key, so persistent DataLoader workers draw fresh flares too.

    ``shuffle``: a fresh order of the items each epoch (seeded by ``seed`` and the
    epoch). Call :meth:`set_epoch` before each epoch.
    """

    def __init__(self, dataset: FlareDataset, shuffle: bool = True, seed: int = 0):
        self.length, self.shuffle, self.seed, self.epoch = len(dataset), bool(shuffle), int(seed), 0

    def set_epoch(self, epoch: int) -> None:
        if isinstance(epoch, bool) or int(epoch) != epoch or epoch < 0:
            raise ValueError(f"epoch must be a non-negative integer, got {epoch!r}")
        self.epoch = int(epoch)

    def __len__(self) -> int:
        return self.length

    def __iter__(self):
        order = (stream("epoch.order", self.seed, self.epoch).permutation(self.length) if self.shuffle
                 else np.arange(self.length))
        return iter([(self.epoch, int(i)) for i in order])
