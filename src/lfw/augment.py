"""Training augmentations of the background, in linear light, as the Flare7K++ loader does them.

Three steps, kept apart: :class:`Augment` holds the validated options (the
official loader's defaults are :meth:`Augment.flare7k`); :func:`draw_augment`
draws one sample's random values, each from its own named stream of the sample
seed (:mod:`lfw.streams`), so that turning one option on moves no other draw;
the plain functions below apply them to arrays.

The official loader decodes a photo with ``x ** gamma`` (gamma uniform in
1.8..2.2), adds the flare there, and encodes every output with
``x ** (1 / gamma)``, returning ``gamma`` so that the model can undo it:
``lq ** gamma == clip(gt ** gamma + flare ** gamma)``. With ``gamma`` set, lfw
does the same with its own linear flare; without it the background is decoded
as exact sRGB and the outputs are sRGB-encoded.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lfw.streams import stream

CROPS = ("fit", "random")
#: mask types: lfw's light core, and the official loader's three (``mask_type``)
MASKS = ("core", "luminance", "color", "flare")
#: the official loader's mask thresholds, as encoded values (it compares linear
#: values with ``threshold ** gamma``)
MASK_THRESHOLDS = {"luminance": 0.99, "color": 0.99, "flare": 0.7}
#: the official loader's luminance weights (R, G, B) for ``mask_type="luminance"``
LUMINANCE_WEIGHTS = (0.3, 0.59, 0.11)


def _range(name: str, value, lo_limit: float, hi_limit: float) -> tuple[float, float] | None:
    if value is None:
        return None
    lo, hi = (value, value) if isinstance(value, (int, float)) else value
    lo, hi = float(lo), float(hi)
    if not (lo_limit <= lo <= hi <= hi_limit):
        raise ValueError(f"{name} must be a number or (min, max) with {lo_limit} <= min <= max <= {hi_limit}, "
                         f"got {value!r}")
    return lo, hi


@dataclass(frozen=True)
class Augment:
    """Background augmentations and outputs of :class:`lfw.torch.FlareDataset`.

    ``gamma``: None (exact sRGB decode and encode) or a number / (min, max)
    range of the transfer exponent (decode ``x ** gamma``, encode
    ``x ** (1 / gamma)``; the item gets ``gamma``). ``gain``: None or
    (min, max), the exposure gain on the linear background, clipped at 1.
    ``crop``: ``"fit"`` (scale to cover the size, centre crop) or
    ``"random"`` (a random window at the source's own scale, mirrored at the
    borders where the source is smaller). ``flip``: random horizontal and
    vertical flips of the background (each with probability 1/2). ``mask``:
    ``"core"`` (lfw's: 1 channel, 1 where the flare alone saturates) or the
    official ``"luminance"``, ``"color"``, ``"flare"`` (3 channels; see
    :func:`official_mask`). ``noise``: None or an :class:`lfw.sensor.Sensor`,
    whose shot and read noise the linear pictures get (after the gain; a spec
    with ``sensor`` on gives its own).
    """

    gamma: tuple[float, float] | float | None = None
    gain: tuple[float, float] | None = None
    crop: str = "fit"
    flip: bool = False
    mask: str = "core"
    noise: object | None = None

    def __post_init__(self):
        object.__setattr__(self, "gamma", _range("gamma", self.gamma, 0.1, 10.0))
        object.__setattr__(self, "gain", _range("gain", self.gain, 0.0, 100.0))
        if self.crop not in CROPS:
            raise ValueError(f"crop must be one of {', '.join(CROPS)}, got {self.crop!r}")
        if self.mask not in MASKS:
            raise ValueError(f"mask must be one of {', '.join(MASKS)}, got {self.mask!r}")
        if not isinstance(self.flip, bool):
            raise TypeError(f"flip must be True or False, got {self.flip!r}")
        from lfw.sensor import Sensor
        if self.noise is not None and not isinstance(self.noise, Sensor):
            raise TypeError(f"noise must be None or an lfw.sensor.Sensor, got {type(self.noise).__name__}")

    @classmethod
    def flare7k(cls, **changes) -> Augment:
        """The official Flare7K++ loader's background defaults: gamma 1.8..2.2, gain
        0.5..1.2, random crop and flips, no mask (``mask_type: ~``; pass ``mask=``)."""
        values = {"gamma": (1.8, 2.2), "gain": (0.5, 1.2), "crop": "random", "flip": True}
        values.update(changes)
        return cls(**values)

    @property
    def linear(self) -> bool:
        """Whether the background goes through linear light (gamma, gain or noise)."""
        return self.gamma is not None or self.gain is not None or self.noise is not None


@dataclass(frozen=True)
class AugmentDraw:
    """One sample's random values: ``gamma`` (None: sRGB), ``gain``, the crop's
    top-left corner (row, col; None: fit), the flips, and the sample seed (the
    sensor noise fields are its streams ``sensor.*``)."""

    gamma: float | None
    gain: float
    corner: tuple[int, int] | None
    flip_h: bool
    flip_v: bool
    seed: int


def draw_augment(aug: Augment, seed: int, source_hw: tuple[int, int], size_hw: tuple[int, int]) -> AugmentDraw:
    """The random values of sample ``seed`` for a source of ``source_hw`` cropped to
    ``size_hw`` (rows, cols); streams ``augment.*`` of the sample seed."""
    gamma = None if aug.gamma is None else float(stream("augment.gamma", seed).uniform(*aug.gamma))
    gain = 1.0 if aug.gain is None else float(stream("augment.gain", seed).uniform(*aug.gain))
    corner = None
    if aug.crop == "random":
        rng = stream("augment.crop", seed)
        corner = tuple(int(rng.integers(0, max(s, c) - c + 1)) for s, c in zip(source_hw, size_hw))
    flip_h = flip_v = False
    if aug.flip:
        flip_h, flip_v = (bool(b) for b in stream("augment.flip", seed).integers(0, 2, 2))
    return AugmentDraw(gamma, gain, corner, flip_h, flip_v, int(seed))


def crop_and_flip(image: np.ndarray, draw: AugmentDraw, size_hw: tuple[int, int]) -> np.ndarray:
    """The window of ``image`` at ``draw.corner`` (mirrored at the borders where the
    image is smaller than ``size_hw``), flipped as drawn. ``corner`` None: no crop."""
    out = image
    if draw.corner is not None:
        h, w = size_hw
        pad_h, pad_w = max(0, h - image.shape[0]), max(0, w - image.shape[1])
        if pad_h or pad_w:  # as torchvision's RandomCrop(pad_if_needed, padding_mode="reflect")
            out = np.pad(out, ((pad_h, pad_h), (pad_w, pad_w), (0, 0)), mode="reflect")
        r, c = draw.corner
        out = out[r:r + h, c:c + w]
    if draw.flip_h:
        out = out[:, ::-1]
    if draw.flip_v:
        out = out[::-1]
    return np.ascontiguousarray(out)


def decode(image: np.ndarray, gamma: float | None) -> np.ndarray:
    """uint8 or float (0..1) encoded RGB -> float32 linear: ``x ** gamma``, or exact sRGB for None."""
    from lfw.color.srgb import srgb_to_linear
    x = image.astype(np.float32) / np.float32(255.0) if image.dtype == np.uint8 else image.astype(np.float32)
    if gamma is None:
        return srgb_to_linear(x).astype(np.float32)
    return np.power(x, np.float32(gamma)).astype(np.float32)


def encode(linear: np.ndarray, gamma: float | None) -> np.ndarray:
    """float32 linear -> encoded in 0..1 (clipped): ``x ** (1 / gamma)``, or exact sRGB for None."""
    from lfw.color.srgb import linear_to_srgb
    x = np.clip(linear, 0.0, 1.0).astype(np.float32)
    if gamma is None:
        return linear_to_srgb(x).astype(np.float32)
    return np.power(x, np.float32(1.0 / gamma)).astype(np.float32)


def augment_background(linear: np.ndarray, draw: AugmentDraw) -> np.ndarray:
    """The linear background times the drawn exposure gain, clipped to 0..1."""
    return np.clip(linear * np.float32(draw.gain), 0.0, 1.0).astype(np.float32)


def compose(background: np.ndarray, flare: np.ndarray, light: np.ndarray | None, *, gt_light: bool,
            flare_light: bool, sensor=None, seed: int = 0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(flared, target, flare) in linear light, each clipped to 0..1.

    ``background``, ``flare`` and ``light`` (the flare's light-source layer, or
    None) are linear float32 (H, W, 3). ``gt_light``: the target keeps the light;
    ``flare_light``: the returned flare keeps it. ``sensor`` (an
    :class:`lfw.sensor.Sensor`): its shot and read noise on the scene, shared by
    both pictures, and the flare's own shot noise in the flared one
    (:func:`lfw.sensor.expose`; fields of sample ``seed``).
    """
    scene, extra = background, flare
    if gt_light:
        scene, extra = background + light, flare - light
    if sensor is None:
        target, flared = scene, scene + extra
    else:
        from lfw.sensor import expose
        h, w = background.shape[:2]
        z_scene, z_flare = sensor.fields(seed, h, w)
        target, flared = expose(sensor, scene, extra, z_scene, z_flare)
    flare_out = flare if flare_light else flare - light
    return tuple(np.clip(x, 0.0, 1.0).astype(np.float32) for x in (flared, target, flare_out))


def official_mask(kind: str, flare_lin: np.ndarray, merged_lin: np.ndarray, gamma: float | None) -> np.ndarray:
    """The official loader's mask (float32 (H, W, 3), 0 or 1) from linear layers:
    ``luminance``: the flare's luminance (weights 0.3, 0.59, 0.11) above
    ``decode(0.99)``; ``color``: each channel of the flared image above
    ``decode(0.99)``; ``flare``: each channel of the flare above ``decode(0.7)``."""
    threshold = float(decode(np.array([MASK_THRESHOLDS[kind]], np.float32), gamma)[0])
    if kind == "luminance":
        lum = flare_lin @ np.asarray(LUMINANCE_WEIGHTS, np.float32)
        hit = np.repeat((lum > threshold)[:, :, None], 3, axis=2)
    elif kind == "color":
        hit = merged_lin > threshold
    else:
        hit = flare_lin > threshold
    return hit.astype(np.float32)
