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
        from lfw.color.composite import MODES
        from lfw.pipeline import COLOR_MODES, SampleOptions, load_template

        if mode not in MODES:
            raise ValueError(f"unknown compositing mode {mode!r}; expected one of {', '.join(MODES)}")
        if origin not in ("random", "auto"):
            raise ValueError(f"origin must be 'random' or 'auto', got {origin!r}")
        if color not in COLOR_MODES:
            raise ValueError(f"color must be 'spec' or 'auto', got {color!r}")
        lo, hi = (lights, lights) if isinstance(lights, int) else lights
        self.spec, self.lights, self.mode, self.origin, self.outside_image = spec, lights, mode, origin, outside_image
        self.color = color
        self.template = load_template(spec)
        self._options = SampleOptions(outside_image=outside_image, origin_mode=origin,
                                      lights=(int(lo), int(hi)), color_mode=color)

    def get_params(self) -> dict:
        return {"flare_seed": int(self.random_generator.integers(0, 2**63 - 1))}

    def apply(self, img: np.ndarray, flare_seed: int = 0, **params) -> np.ndarray:
        return self.render(img, flare_seed).image

    def render(self, img: np.ndarray, flare_seed: int):
        """The :class:`~lfw.pipeline.RenderedSample` whose image :meth:`apply` returns (no float flare kept)."""
        from lfw.pipeline import draw_sample, render_sample

        if img.ndim != 3 or img.shape[2] != 3:
            raise ValueError(f"LensFlare needs RGB images (H, W, 3), got shape {img.shape}")
        if img.dtype not in (np.uint8, np.float32):
            raise TypeError(f"LensFlare takes uint8 or float32 images, got {img.dtype}")
        h, w = img.shape[:2]
        probe = img if img.dtype == np.uint8 else np.clip(img * 255.0 + 0.5, 0, 255).astype(np.uint8)
        sample = draw_sample(self.template, flare_seed, w, h, self._options, probe)
        return render_sample(sample, img, self.mode, keep_flare=False)

    def get_transform_init_args_names(self) -> tuple[str, ...]:
        return ("spec", "lights", "mode", "origin", "outside_image", "color")

