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

The fields are standard normal, float32, drawn from the named streams
``sensor.scene`` and ``sensor.flare`` of the sample seed
(:func:`noise_fields`): the same for any worker count. Everything else here
is a pure function.
"""
from __future__ import annotations

import numbers
from dataclasses import asdict, dataclass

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
    "sensor_scene_noise": flag(1, "noise on the scene too (gt/ and input/ share it); 0: only the flare's "
                               "shot noise, gt/ stays the source"),
}


@dataclass(frozen=True)
class Sensor:
    """A sensor's noise parameters (see the module docstring; units: electrons).

    ``full_well`` e- at clipping (base ISO), ``gain`` ISO / base ISO,
    ``read_noise`` e- rms, ``frames`` averaged frames, ``scene_noise``: noise on
    the scene as well as on the flare.
    """

    full_well: float = PROPERTIES["sensor_full_well"].default
    gain: float = PROPERTIES["sensor_gain"].default
    read_noise: float = PROPERTIES["sensor_read_noise"].default
    frames: int = PROPERTIES["sensor_frames"].default
    scene_noise: bool = True

    def __post_init__(self):
        for name in ("full_well", "gain", "read_noise", "frames"):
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
                   frames=int(data.get("frames", cls.frames)), scene_noise=bool(data.get("scene_noise", True)))


def sensor_from_values(values: dict) -> Sensor | None:
    """The :class:`Sensor` of concrete spec settings (``sensor``, ``sensor_full_well``, ...;
    missing ones take their defaults), or None when ``sensor`` is 0."""
    get = {name: values.get(name, prop.default) for name, prop in PROPERTIES.items()}
    if not get["sensor"]:
        return None
    return Sensor(full_well=float(get["sensor_full_well"]), gain=float(get["sensor_gain"]),
                  read_noise=float(get["sensor_read_noise"]), frames=int(get["sensor_frames"]),
                  scene_noise=bool(get["sensor_scene_noise"]))


def noise_fields(seed: int, height: int, width: int, scene: bool = True) -> tuple[np.ndarray | None, np.ndarray]:
    """(scene field or None, flare field): standard-normal float32 (H, W, 3) fields of
    sample ``seed`` (streams ``sensor.scene`` and ``sensor.flare``)."""
    shape = (int(height), int(width), 3)
    z_flare = stream("sensor.flare", seed).standard_normal(shape, dtype=np.float32)
    z_scene = stream("sensor.scene", seed).standard_normal(shape, dtype=np.float32) if scene else None
    return z_scene, z_flare


def expose(sensor: Sensor, scene: np.ndarray, flare: np.ndarray, z_scene: np.ndarray | None,
           z_flare: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(gt, input) in linear light, unclipped float32, of a ``scene`` and a ``flare``
    (linear float32 (H, W, 3)) with the fields of :func:`noise_fields`.

    ``gt = scene + sigma(scene) z_scene`` (``scene`` itself when ``z_scene`` is None
    or the sensor has ``scene_noise`` off); ``input = gt + flare + shot_sigma(flare) z_flare``.
    """
    scene = np.asarray(scene, np.float32)
    gt = scene
    if sensor.scene_noise and z_scene is not None:
        gt = scene + np.sqrt(sensor.variance(scene)) * z_scene
    light = np.asarray(flare, np.float32)
    return gt, gt + light + sensor.shot_sigma(light) * z_flare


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
    z_scene, z_flare = noise_fields(seed, h, w, scene=sensor.scene_noise)
    gt, image = expose(sensor, scene, extra, z_scene, z_flare)
    as_float = background is not None and background.dtype == np.float32
    encode = linear_to_srgb if as_float else encode_srgb8
    unchanged = z_scene is None and scene_light is None
    return (background if unchanged else encode(gt)), encode(image)
