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

from lfw.options import FlareOptions

__all__ = ["LensFlare"]


class LensFlare(ImageOnlyTransform):
    """Add a lens flare rendered from an lfw spec.

    Parameters
    ----------
    spec : None (default preset), a spec path or preset name, spec JSON (dict) or FlareTemplate.
    lights, mode, origin, outside_image, color : how flares are drawn and composited, checked
        as everywhere (:meth:`lfw.options.FlareOptions.parse`): K or (min, max) flares per
        image; the compositing mode (``linear``: additive light, the default; ``max``,
        ``screen``, ...); ``"random"`` (over the frame enlarged by ``outside_image``
        percent), ``"auto"`` (the image's own lamps, random where there are none),
        ``"center"`` (``"centre"``) or (x, y) px; ``"spec"`` (the spec's global colour) or
        ``"auto"`` (with ``origin="auto"``, a flare on a lamp takes the lamp's halo colour).
    p : probability of applying.

    Images: RGB (H, W, 3), uint8 (0..255) or float32 (0..1, sRGB); the result has the
    same dtype, shape and range. All randomness is one seed drawn in
    ``get_params`` from the transform's generator (so ``A.Compose(seed=...)`` is
    reproducible); ``apply`` is a pure function of image and seed.
    """

    def __init__(self, spec=None, lights=FlareOptions.lights, mode: str = FlareOptions.mode, origin="random",
                 outside_image: float = FlareOptions.outside_image, color: str = FlareOptions.color_mode,
                 p: float = 0.5):
        super().__init__(p=p)
        from lfw.pipeline import load_template

        self._options = FlareOptions.parse(lights=lights, origin=origin, outside_image=outside_image, color=color,
                                           mode=mode)
        self.spec, self.lights, self.mode, self.origin, self.outside_image = spec, lights, mode, origin, outside_image
        self.color = color
        self.template = load_template(spec)

    def get_params(self) -> dict:
        return {"flare_seed": int(self.random_generator.integers(0, 2**63 - 1))}

    def apply(self, img: np.ndarray, flare_seed: int = 0, **params) -> np.ndarray:
        return self.render(img, flare_seed).image

    def render(self, img: np.ndarray, flare_seed: int):
        """The :class:`~lfw.pipeline.RenderedSample` whose image :meth:`apply` returns (no float flare kept)."""
        from lfw.pipeline import RenderRequest, draw_sample, render_sample

        if img.ndim != 3 or img.shape[2] != 3:
            raise ValueError(f"LensFlare needs RGB images (H, W, 3), got shape {img.shape}")
        if img.dtype not in (np.uint8, np.float32):
            raise TypeError(f"LensFlare takes uint8 or float32 images, got {img.dtype}")
        h, w = img.shape[:2]
        probe = img if img.dtype == np.uint8 else np.clip(img * 255.0 + 0.5, 0, 255).astype(np.uint8)
        sample = draw_sample(self.template, flare_seed, w, h, self._options, probe)
        return render_sample(sample, img, RenderRequest(mode=self._options.mode, keep_flare=False))

    def get_transform_init_args_names(self) -> tuple[str, ...]:
        return ("spec", "lights", "mode", "origin", "outside_image", "color")

