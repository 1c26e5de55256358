"""A camera sensor's noise on the composite: photon shot noise and read noise, in linear light.

Smooth synthetic glare quantised to 8 bits bands (an 8x gain shows contour
rings); a real photo's glare carries the sensor's noise. The model, per pixel
and channel, for linear light ``x`` (1 = the sensor clips):

* a frame collects ``E = full_well / gain`` electrons at clipping
  (``full_well`` in electrons at base ISO, ``gain`` = ISO / base ISO);
* shot noise (Poisson, here Gaussian) has variance ``x / E`` and read noise
  ``(read_noise / E) ** 2`` (``read_noise`` in electrons rms, referred to the
  input); a night mode that averages ``frames`` frames divides both by
  ``frames``: ``variance(x) = (x / E + (read_noise / E) ** 2) / frames``;
* the noisy value is clipped at 0 and 1 by the encode, as a sensor clips.

Pairs stay exact (:func:`expose`): the scene's light reaches the sensor in
both pictures, the flare's only in the flared one. So ``gt`` is
``scene + sigma(scene) * z_scene`` and ``input`` is that same noisy scene plus
``flare + sqrt(flare / (E * frames)) * z_flare``: one scene field ``z_scene``
shared by both pictures, and the flare's own shot noise from an independent
field ``z_flare`` (independent photons add their variances, so ``input``'s
noise is exactly ``sigma(scene + flare)`` in distribution, and
``input - gt`` is the flare plus its shot noise alone). With ``scene_noise``
off, only the flare's shot noise is added: gt/ is the source unchanged (real
photos already carry their own noise).

The fields are standard normal, float32 (looked up from 16 random bits each), drawn from the named streams
``sensor.scene`` and ``sensor.flare`` of the sample seed
(:func:`noise_fields`): the same for any worker count. Everything else here
is a pure function.
"""
from __future__ import annotations

import math
import numbers
from dataclasses import asdict, dataclass
from functools import lru_cache

import numpy as np

from lfw.render.elements._declare import flag, integer, number
from lfw.streams import stream

#: The spec's sensor settings (globals of the object form; see :mod:`lfw.spec.properties`).
#: Defaults: a phone at night (a small-pixel sensor at ISO ~400 of base 50, a night
#: mode averaging 10 frames): about the noise of a phone's denoised night photo.
PROPERTIES = {
    "sensor": flag(0, "add sensor noise (shot + read, linear light) to input/ and gt/; see docs/sensor.md"),
    "sensor_full_well": number(6000.0, 100.0, 1.0e6, "electrons a pixel holds when it clips, at base ISO",
                               unit="e-", ui=(500.0, 50000.0)),
    "sensor_gain": number(8.0, 1.0, 100.0, "analog gain: ISO over base ISO (electrons at clipping = "
                          "full well / gain)", ui=(1.0, 64.0)),
    "sensor_read_noise": number(1.0, 0.0, 1000.0, "read noise, electrons rms (input-referred)", unit="e-",
                                ui=(0.0, 20.0)),
    "sensor_frames": integer(10, 1, 1000, "frames a night mode averages (noise variance / frames)", ui=(1, 32)),
    "sensor_grain": number(0.0, 0.0, 8.0, "the noise's grain size, px (Gaussian sigma of its spatial "
                           "correlation; a phone's denoise leaves soft blotches); 0: independent pixels",
                           unit="px", ui=(0.0, 3.0)),
    "sensor_grain_share": number(0.5, 0.0, 1.0, "share of the noise's variance in the grain's blotches "
                                 "(the rest per pixel)", ui=(0.0, 1.0), needs={"sensor": 1, "sensor_grain": 1.5}),
    "sensor_channel_correlation": number(0.0, 0.0, 0.95, "correlation of the noise between R, G and B "
                                         "(demosaicing and a denoiser's chroma smoothing); 0: independent",
                                         ui=(0.0, 0.9), needs={"sensor": 1}),
    "sensor_scene_noise": flag(1, "noise on the scene too (gt/ and input/ share it); 0: only the flare's "
                               "shot noise, gt/ stays the source"),
}


@dataclass(frozen=True)
class Sensor:
    """A sensor's noise parameters (see the module docstring; units: electrons).

    ``full_well`` e- at clipping (base ISO), ``gain`` ISO / base ISO,
    ``read_noise`` e- rms, ``frames`` averaged frames, ``grain`` px and
    ``grain_share`` (the noise's texture, see :func:`grained`), ``channel_correlation``
    (:func:`correlated`), ``scene_noise``: noise on
    the scene as well as on the flare.
    """

    full_well: float = PROPERTIES["sensor_full_well"].default
    gain: float = PROPERTIES["sensor_gain"].default
    read_noise: float = PROPERTIES["sensor_read_noise"].default
    frames: int = PROPERTIES["sensor_frames"].default
    scene_noise: bool = True
    grain: float = PROPERTIES["sensor_grain"].default
    grain_share: float = PROPERTIES["sensor_grain_share"].default
    channel_correlation: float = PROPERTIES["sensor_channel_correlation"].default

    def __post_init__(self):
        for name in ("full_well", "gain", "read_noise", "frames", "grain", "grain_share", "channel_correlation"):
            prop = PROPERTIES["sensor_" + name]
            value = getattr(self, name)
            if isinstance(value, bool) or not (isinstance(value, numbers.Real) and prop.lo <= value <= prop.hi):
                raise ValueError(f"sensor_{name} must be a number in {prop.lo:g}..{prop.hi:g}, got {value!r}")

    @property
    def electrons(self) -> float:
        """Electrons one frame collects at clipping (linear 1): ``full_well / gain``."""
        return float(self.full_well) / float(self.gain)

    def variance(self, linear: np.ndarray) -> np.ndarray:
        """Noise variance (linear light squared) of a pixel receiving ``linear`` light."""
        e = self.electrons
        x = np.maximum(np.asarray(linear, np.float32), np.float32(0.0))
        return (x / np.float32(e) + np.float32((self.read_noise / e) ** 2)) / np.float32(self.frames)

    def shot_sigma(self, linear: np.ndarray) -> np.ndarray:
        """Shot noise alone (no read noise) of ``linear`` light: ``sqrt(x / (E * frames))``."""
        x = np.maximum(np.asarray(linear, np.float32), np.float32(0.0))
        return np.sqrt(x / np.float32(self.electrons * self.frames))

    def fields(self, seed: int, height: int, width: int) -> tuple[np.ndarray | None, np.ndarray]:
        """:func:`noise_fields` of sample ``seed`` with this sensor's texture (and no scene field
        with ``scene_noise`` off)."""
        return noise_fields(seed, height, width, scene=self.scene_noise, grain=self.grain,
                            grain_share=self.grain_share, channel_correlation=self.channel_correlation)

    def to_json(self) -> dict:
        """The settings as logged (``sensor`` of a sample's record)."""
        out = asdict(self)
        out["scene_noise"] = bool(self.scene_noise)
        return out

    @classmethod
    def from_json(cls, data: dict) -> Sensor:
        """:meth:`to_json` back (missing keys: the defaults); ValueError/TypeError if not one."""
        return cls(full_well=float(data.get("full_well", cls.full_well)), gain=float(data.get("gain", cls.gain)),
                   read_noise=float(data.get("read_noise", cls.read_noise)),
                   frames=int(data.get("frames", cls.frames)), scene_noise=bool(data.get("scene_noise", True)),
                   grain=float(data.get("grain", cls.grain)),
                   grain_share=float(data.get("grain_share", cls.grain_share)),
                   channel_correlation=float(data.get("channel_correlation", cls.channel_correlation)))


def sensor_from_values(values: dict) -> Sensor | None:
    """The :class:`Sensor` of concrete spec settings (``sensor``, ``sensor_full_well``, ...;
    missing ones take their defaults), or None when ``sensor`` is 0."""
    get = {name: values.get(name, prop.default) for name, prop in PROPERTIES.items()}
    if not get["sensor"]:
        return None
    return Sensor(full_well=float(get["sensor_full_well"]), gain=float(get["sensor_gain"]),
                  read_noise=float(get["sensor_read_noise"]), frames=int(get["sensor_frames"]),
                  scene_noise=bool(get["sensor_scene_noise"]), grain=float(get["sensor_grain"]),
                  grain_share=float(get["sensor_grain_share"]),
                  channel_correlation=float(get["sensor_channel_correlation"]))


#: Resolution of the noise fields: a standard-normal value is the inverse normal CDF at
#: the centre of one of this many equal-probability bins (|z| <= 4.3), looked up from
#: 16 random bits: a table look-up instead of drawing Gaussians, the same distribution
#: to 1 part in 65536.
FIELD_LEVELS = 1 << 16


@lru_cache(maxsize=1)
def _normal_table() -> np.ndarray:
    """float32 inverse normal CDF at (k + 0.5) / FIELD_LEVELS, k = 0 .. FIELD_LEVELS - 1."""
    from statistics import NormalDist
    inv = NormalDist().inv_cdf
    return np.array([inv((k + 0.5) / FIELD_LEVELS) for k in range(FIELD_LEVELS)], np.float32)


def _field(name: str, seed: int, shape: tuple[int, int, int]) -> np.ndarray:
    bits = stream(name, seed).integers(0, FIELD_LEVELS, shape, dtype=np.uint16)
    return _normal_table()[bits]


def grained(field: np.ndarray, grain: float, share: float = 1.0) -> np.ndarray:
    """A standard-normal ``field`` (H, W, 3) made spatially correlated: ``share`` of its
    variance in soft blotches (the field blurred by a Gaussian of sigma ``grain`` px), the
    rest per pixel, scaled back to unit variance: noise of the same strength per pixel
    with a phone denoiser's texture. ``grain`` 0 or ``share`` 0: ``field`` unchanged."""
    if grain <= 0.0 or share <= 0.0:
        return field
    import cv2
    kernel = cv2.getGaussianKernel(2 * int(np.ceil(3.0 * grain)) + 1, grain, cv2.CV_64F)[:, 0]
    norm = float(kernel @ kernel)                      # ||k|| of the 2-D kernel (k k^T)
    blotches = cv2.GaussianBlur(field, (kernel.size, kernel.size), grain, borderType=cv2.BORDER_REFLECT_101)
    a, b = math.sqrt(1.0 - share), math.sqrt(share) / norm   # b: the blur back to unit variance
    centre = float(kernel[kernel.size // 2]) ** 2      # the blur's weight on the pixel itself
    scale = 1.0 / math.sqrt(a * a + share + 2.0 * a * b * centre)
    return cv2.addWeighted(blotches, b * scale, field, a * scale, 0.0, dst=blotches)


def correlated(field: np.ndarray, correlation: float) -> np.ndarray:
    """A standard-normal ``field`` (H, W, 3) with independent channels made to correlate
    ``correlation`` between any two of R, G, B: each channel moves towards the
    three's mean, ``z + t (mean - z)``, and is scaled back to unit variance. 0: unchanged."""
    if correlation <= 0.0:
        return field
    import cv2
    rho = float(correlation)
    keep = math.sqrt((1.0 - rho) / (1.0 + 2.0 * rho))   # 1 - t; then cov / var = rho
    common = 1.0 - keep * keep                           # t (2 - t): the mean's share of the variance
    scale = 1.0 / math.sqrt(keep * keep + common / 3.0)
    mix = np.full((3, 3), (1.0 - keep) * scale / 3.0) + np.eye(3) * keep * scale  # per pixel: mix @ rgb
    return cv2.transform(field, mix.astype(np.float32))


def noise_fields(seed: int, height: int, width: int, scene: bool = True, grain: float = 0.0,
                 grain_share: float = 1.0, channel_correlation: float = 0.0) -> tuple[np.ndarray | None, np.ndarray]:
    """(scene field or None, flare field): standard-normal float32 (H, W, 3) fields of
    sample ``seed`` (streams ``sensor.scene`` and ``sensor.flare``; see :data:`FIELD_LEVELS`),
    of grain ``grain`` px holding ``grain_share`` of the variance (:func:`grained`) and
    channels correlating ``channel_correlation`` (:func:`correlated`)."""
    shape = (int(height), int(width), 3)

    def make(name: str) -> np.ndarray:
        return correlated(grained(_field(name, seed, shape), grain, grain_share), channel_correlation)
    z_flare = make("sensor.flare")
    z_scene = make("sensor.scene") if scene else None
    return z_scene, z_flare


def expose(sensor: Sensor, scene: np.ndarray, flare: np.ndarray, z_scene: np.ndarray | None,
           z_flare: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(gt, input) in linear light, unclipped float32, of a ``scene`` and a ``flare``
    (linear float32 (H, W, 3)) with the fields of :func:`noise_fields`.

    ``gt = scene + sigma(scene) z_scene`` (``scene`` itself when ``z_scene`` is None
    or the sensor has ``scene_noise`` off); ``input = gt + flare + shot_sigma(flare) z_flare``.
    """
    scene = np.asarray(scene, np.float32)
    light = np.asarray(flare, np.float32)
    per = np.float32(1.0 / (sensor.electrons * sensor.frames))      # variance per unit of light
    gt = scene
    if sensor.scene_noise and z_scene is not None:
        gt = np.maximum(scene, np.float32(0.0))                       # in place from here: 1080p
        gt *= per                                                     # frames are 25 MB a plane
        gt += np.float32((sensor.read_noise / sensor.electrons) ** 2 / sensor.frames)
        np.sqrt(gt, out=gt)
        gt *= z_scene
        gt += scene
    image = np.maximum(light, np.float32(0.0))
    image *= per
    np.sqrt(image, out=image)
    image *= z_flare
    image += light
    image += gt
    return gt, image


def expose_images(sensor: Sensor, seed: int, background: np.ndarray | None, flare: np.ndarray,
                  scene_light: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """(gt, image) with sensor noise: the pictures :func:`lfw.pipeline.render_sample` returns.

    ``background``: uint8 or float32 (0..1 sRGB) RGB, or None (black); ``flare``:
    the linear flare; ``scene_light``: a part of the flare that belongs to the
    scene (``gt_light``'s light-source layer: in gt/ and input/ alike), or None.
    Returns images of ``background``'s type (uint8 on black); gt is ``background``
    itself (None on black) where the sensor leaves the scene as it is.
    """
    from lfw.color.encode import decode_srgb8, encode_srgb8
    from lfw.color.srgb import linear_to_srgb, srgb_to_linear

    h, w = flare.shape[:2]
    if background is None:
        scene = np.zeros((h, w, 3), np.float32)
    elif background.dtype == np.uint8:
        scene = decode_srgb8(background)
    else:
        scene = srgb_to_linear(np.clip(background, 0.0, 1.0))
    extra = flare
    if scene_light is not None:
        scene = scene + scene_light
        extra = flare - scene_light
    z_scene, z_flare = sensor.fields(seed, h, w)
    gt, image = expose(sensor, scene, extra, z_scene, z_flare)
    as_float = background is not None and background.dtype == np.float32
    encode = linear_to_srgb if as_float else encode_srgb8
    unchanged = z_scene is None and scene_light is None
    return (background if unchanged else encode(gt)), encode(image)
