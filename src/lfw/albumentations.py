"""``LensFlare``: an albumentations transform adding a rendered lens flare.

A richer drop-in for ``A.RandomSunFlare``: any lfw spec (default preset),
additive compositing in linear light, several lights, flares on the image's
own bright lights. Needs albumentations 2.x (``pip install lfw[albumentations]``).
"""
from __future__ import annotations

try:
    from albumentations.core.transforms_interface import ImageOnlyTransform
except ImportError as _exc:  # pragma: no cover
    raise ImportError("lfw.albumentations needs albumentations: pip install lfw[albumentations]") from _exc

import numpy as np

__all__ = ["LensFlare"]


class LensFlare(ImageOnlyTransform):
    """Add a lens flare rendered from an lfw spec.

    Parameters
    ----------
    spec : None (default preset), a spec path or preset name, spec JSON (dict) or FlareTemplate.
    lights : K or (min, max) flares per image.
    mode : compositing mode (``linear``: additive light, the default; ``max``, ``screen``, ...).
    origin : ``"random"`` (over the frame enlarged by ``outside_image`` percent) or ``"auto"``
        (the image's own lamps, random where there are none).
    color : ``"spec"`` (the spec's global colour) or ``"auto"`` (with ``origin="auto"``, a
        flare on a lamp takes the lamp's halo colour).
    p : probability of applying.

    Images: RGB (H, W, 3), uint8 (0..255) or float32 (0..1, sRGB); the result has the
    same dtype, shape and range. All randomness is one seed drawn in
    ``get_params`` from the transform's generator (so ``A.Compose(seed=...)`` is
    reproducible); ``apply`` is a pure function of image and seed.
    """

    def __init__(self, spec=None, lights=1, mode: str = "linear", origin: str = "random",
                 outside_image: float = 20.0, color: str = "spec", p: float = 0.5):
        super().__init__(p=p)
        from lfw.composite import MODES
        from lfw.generate import COLOR_MODES, GenOptions, load_template_arg

        if mode not in MODES:
            raise ValueError(f"unknown compositing mode {mode!r}; expected one of {', '.join(MODES)}")
        if origin not in ("random", "auto"):
            raise ValueError(f"origin must be 'random' or 'auto', got {origin!r}")
        if color not in COLOR_MODES:
            raise ValueError(f"color must be 'spec' or 'auto', got {color!r}")
        lo, hi = (lights, lights) if isinstance(lights, int) else lights
        self.spec, self.lights, self.mode, self.origin, self.outside_image = spec, lights, mode, origin, outside_image
        self.color = color
        self.template = load_template_arg(spec)
        self._options = GenOptions(outside_image=outside_image, mode=mode, origin_mode=origin,
                                   lights=(int(lo), int(hi)), color_mode=color)

    def get_params(self) -> dict:
        return {"flare_seed": int(self.random_generator.integers(0, 2**63 - 1))}

    def apply(self, img: np.ndarray, flare_seed: int = 0, **params) -> np.ndarray:
        from lfw.composite import composite
        from lfw.generate import light_spec, plan_light_sources
        from lfw.render import render_flares

        if img.ndim != 3 or img.shape[2] != 3:
            raise ValueError(f"LensFlare needs RGB images (H, W, 3), got shape {img.shape}")
        h, w = img.shape[:2]
        if img.dtype == np.uint8:
            u8 = img
        elif img.dtype == np.float32:
            u8 = None
        else:
            raise TypeError(f"LensFlare takes uint8 or float32 images, got {img.dtype}")
        probe = u8 if u8 is not None else np.clip(img * 255.0 + 0.5, 0, 255).astype(np.uint8)
        lights = plan_light_sources(flare_seed, self._options, w, h, probe)
        flare = render_flares([(light_spec(self.template, ls, lamp, self.color), o) for ls, o, lamp in lights], w, h)
        if u8 is not None:
            return composite(u8, flare, self.mode)
        return _composite_float(img, flare, self.mode)

    def get_transform_init_args_names(self) -> tuple[str, ...]:
        return ("spec", "lights", "mode", "origin", "outside_image", "color")


def _composite_float(img: np.ndarray, flare: np.ndarray, mode: str) -> np.ndarray:
    """Composite a linear flare onto a float32 sRGB image in 0..1, in float (no 8-bit step)."""
    from lfw.colorspace import linear_to_srgb, srgb_to_linear

    a = np.clip(img, 0.0, 1.0)
    if mode == "linear":
        return linear_to_srgb(srgb_to_linear(a) + flare)
    b = linear_to_srgb(flare)
    if mode == "max":
        out = np.maximum(a, b)
    elif mode == "add":
        out = np.minimum(a + b, 1.0)
    elif mode == "screen":
        out = 1.0 - (1.0 - a) * (1.0 - b)
    else:  # alpha
        alpha = b.max(axis=2, keepdims=True)
        out = b * alpha + a * (1.0 - alpha)
    return out.astype(np.float32)
