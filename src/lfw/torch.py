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

__all__ = ["LAYERS", "FlareDataset", "fit_to_size"]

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
    size : (H, W) or int; sources are scaled to cover it and centre-cropped.
    seed : root seed; sample ``i`` uses ``sample_seed(seed, i)``, no global RNG, so any
        DataLoader worker count gives the same tensors.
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

    ``ds[i]`` is a dict of float32 CHW tensors in 0..1: ``flared`` and ``clean`` (3, H, W,
    sRGB), ``flare`` (3, H, W, the flare layer sRGB-encoded, clipped at 1; as the 16-bit
    ``flare/`` PNGs of ``lfw gen --pairs``), ``mask`` (1, H, W, 1 where the flare core
    saturates), plus the ``layers`` asked for.
    """

    def __init__(self, images, spec=None, size=256, seed: int = 0, lights=FlareOptions.lights,
                 mode: str = FlareOptions.mode, origin="random", outside_image: float = FlareOptions.outside_image,
                 color: str = FlareOptions.color_mode, layers=(), gt_light: bool = False):
        self.options = FlareOptions.parse(lights=lights, origin=origin, outside_image=outside_image, color=color,
                                          mode=mode)
        self.paths, self.count = _sources(images)
        self.size = _size(size)
        self.layers = _layers(layers)
        self.template = load_template(spec)
        self.seed = int(seed)
        self._cv2_set = False
        self.gt_light = bool(gt_light)
        self.layered = any(LAYERS[name] for name in self.layers) or self.gt_light

    def __len__(self) -> int:
        return self.count

    def __getitem__(self, index: int) -> dict:
        from lfw.io.images import read_rgb8
        from lfw.lights import light_mask
        from lfw.spec import sample_seed

        if not -self.count <= index < self.count:
            raise IndexError(f"index {index} out of range for {self.count} samples")
        index = index % self.count
        if torch.utils.data.get_worker_info() is not None and not self._cv2_set:
            # one OpenCV thread per DataLoader worker; 0 (not 1): in a forked child
            # setNumThreads(1) can hang on the parent's inherited thread pool
            cv2.setNumThreads(0)
            self._cv2_set = True
        h, w = self.size
        if self.paths is None:
            clean = np.zeros((h, w, 3), np.uint8)
        else:
            clean = fit_to_size(read_rgb8(self.paths[index]), h, w)
        sample = draw_sample(self.template, sample_seed(self.seed, index), w, h, self.options, clean,
                             layered=self.layered)
        rendered = render_sample(sample, clean, RenderRequest(mode=self.options.mode, gt_light=self.gt_light))
        gt = rendered.gt if self.gt_light else clean
        item = {"flared": _chw(rendered.image, 1 / 255.0), "clean": _chw(gt, 1 / 255.0),
                "flare": _chw(linear_to_srgb(rendered.flare), 1.0),
                "mask": _chw(light_mask(rendered.flare), 1 / 255.0)}
        for name in self.layers:
            component = LAYERS[name]
            if component is None:
                item[name] = _chw(rendered.flare, 1.0)
            else:
                item[name] = _chw(linear_to_srgb(rendered.layers[component]), 1.0)
        return item
