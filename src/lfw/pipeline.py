"""The one sampling pipeline: (template, sample seed, options) -> one flare sample.

Every caller goes through it: ``lfw gen`` (the dataset runner, the only one
that writes files), ``lfw render`` (and ``--from-metadata``), ``lfw preview``,
the editor, :class:`lfw.torch.FlareDataset` and :class:`lfw.albumentations.LensFlare`.

1. :func:`draw_sample` draws a :class:`FlareSample`: how many lights, where
   (random, fixed, near the centre or on the source's own lamps), each
   light's concrete spec and colour. Plain data: it is what ``lfw gen`` logs
   (:meth:`FlareSample.record`) and :meth:`FlareSample.from_record` reads back.
2. :func:`render_sample` renders it as a :class:`RenderRequest` asks: the
   linear HDR flare, on request its per-component layers, and the 8-bit (or
   float) image composited onto a background (or encoded on black).

Random streams: every draw comes from a named stream of the sample seed.
``light_count`` (how many lights) and ``origin`` (a light's position, of the
light's own seed) are streams of :mod:`lfw.streams`; light ``j > 0`` has its own seed
``sample_seed(seed, j)`` (light 0: the sample seed); each light's spec draws
each property from its own stream (:func:`lfw.spec.sample_spec`: keyed by
element index and property name). Adding a light, an element or a range never
moves another draw.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lfw.options import FlareOptions
from lfw.origins import center_origin, random_origin
from lfw.sensor import Sensor
from lfw.spec import FlareSpec, FlareTemplate, sample_seed, sample_spec
from lfw.streams import stream
from lfw.workspace import Workspace

DEFAULT_OPTIONS = FlareOptions()


@dataclass
class FlareSample:
    """One drawn sample: size, and per light its seed, origin (px), lamp and concrete spec."""

    seed: int
    width: int
    height: int
    light_seeds: list[int]
    origins: list[tuple[float, float]]
    specs: list[FlareSpec]
    lamps: list | None = None  # the Lamp under each light (origin_mode auto), None otherwise
    layered: bool = False  # drawn for (and logged as) a layered render
    sensor: Sensor | None = None  # the sensor whose noise the pictures get, None: no noise

    @property
    def flares(self) -> list[tuple[FlareSpec, tuple[float, float]]]:
        """(spec, origin px) per light: what the renderer draws."""
        return list(zip(self.specs, self.origins))

    def fades(self) -> list[float]:
        """Each light's border fade (1 inside the frame; see ``detect_borders``)."""
        from lfw.render.renderer import light_fade
        return [light_fade(s, self.width, self.height, o) for s, o in self.flares]

    def record(self) -> dict:
        """The sample as JSON-ready parameters (what ``lfw gen`` logs per image, see
        :class:`lfw.dataset.record.SampleRecord`): :meth:`params`, then ``lamps``
        (with ``origin_mode="auto"``) and ``layered`` (when true)."""
        return {**self.params(), **self.extras()}

    def params(self) -> dict:
        """Seed, size, lights, light seeds, origins (px), border fades, concrete specs and the
        sensor (where there is one), JSON-ready."""
        return {"seed": int(self.seed), "width": int(self.width), "height": int(self.height),
                "lights": len(self.specs), "light_seeds": [int(s) for s in self.light_seeds],
                "origins": [[float(o[0]), float(o[1])] for o in self.origins],
                "fades": [round(f, 4) for f in self.fades()],
                "specs": [s.to_json() for s in self.specs],
                **({"sensor": self.sensor.to_json()} if self.sensor is not None else {})}

    def extras(self) -> dict:
        """``lamps`` (per light the lamp under it, or None) where drawn on lamps; ``layered`` when true."""
        rec: dict = {}
        if self.lamps is not None:
            rec["lamps"] = [lamp.to_json() if lamp is not None else None for lamp in self.lamps]
        if self.layered:
            rec["layered"] = True
        return rec

    @classmethod
    def from_record(cls, rec: dict) -> FlareSample:
        """A logged sample (:meth:`record`) back; KeyError/TypeError/ValueError if it is not one."""
        from lfw.spec import concrete_from_json
        specs = [concrete_from_json(s) for s in rec["specs"]]
        origins = [(float(o[0]), float(o[1])) for o in rec["origins"]]
        from lfw.sensor import Sensor
        seeds = [int(s) for s in rec.get("light_seeds", [0] * len(specs))]
        sensor = Sensor.from_json(rec["sensor"]) if rec.get("sensor") is not None else None
        return cls(seed=int(rec.get("seed", 0)), width=int(rec["width"]), height=int(rec["height"]),
                   light_seeds=seeds, origins=origins, specs=specs, layered=bool(rec.get("layered")),
                   sensor=sensor)


def load_template(spec) -> FlareTemplate:
    """None (default preset), a path or preset name, a dict (spec JSON) or a FlareTemplate
    -> a template whose user texture and lens paths are resolved (once, here)."""
    from lfw.presets import DEFAULT_PRESET
    from lfw.spec import load_spec, parse_spec
    if spec is None:
        template = load_spec(DEFAULT_PRESET)
    elif isinstance(spec, FlareTemplate):
        template = spec
    elif isinstance(spec, dict):
        template = parse_spec(spec)
    else:
        template = load_spec(spec)
    return resolve_template(template)


def resolve_template(template: FlareTemplate) -> FlareTemplate:
    """``template`` with its user texture and lens paths looked up on disk (once; see
    :func:`lfw.spec.resolve_paths`), so that drawing samples reads no folder."""
    from lfw.spec import resolve_paths
    resolve_paths(template)
    return template


def light_count(seed: int, lights: tuple[int, int]) -> int:
    """Number of flares in a sample: ``lights`` is (min, max), inclusive (stream ``light_count``)."""
    lo, hi = int(lights[0]), int(lights[1])
    if lo >= hi:
        return lo
    return int(stream("light_count", seed).integers(lo, hi + 1))


def light_seed(seed: int, j: int) -> int:
    """Seed of light ``j`` of a sample (light 0: the sample seed itself)."""
    return int(seed) if j == 0 else sample_seed(seed, j)


def plan_light_sources(seed: int, options: FlareOptions, width: int, height: int,
                       clean: np.ndarray | None = None,
                       fade=None) -> list[tuple[int, tuple[float, float], object]]:
    """(light seed, origin px, the :class:`~lfw.lamps.Lamp` it sits on or None) per light.

    With ``origin_mode="auto"`` light j goes on the j-th best lamp of ``clean``;
    lights beyond the lamps found (or with no source) get random origins.
    ``fade(light_seed, origin)``: with ``options.visible``, a random origin
    where it is 0 is drawn again (see :data:`MAX_REDRAWS`).
    """
    count = light_count(seed, options.lights)
    placed: list[tuple[tuple[float, float], object]] = []
    mode = options.origin_mode
    if mode == "fixed" and options.origin is not None:
        placed = [((float(options.origin[0]), float(options.origin[1])), None)]
    elif mode == "auto" and clean is not None:
        from lfw.lamps import find_lamps
        placed = [((lamp.x, lamp.y), lamp) for lamp in find_lamps(clean, max_lamps=count)]
    out = []
    for j in range(count):
        ls = light_seed(seed, j)
        if j < len(placed):
            origin, lamp = placed[j]
        elif j == 0 and mode == "center":
            origin, lamp = center_origin(stream("origin", ls), width, height), None
        else:
            rng = stream("origin", ls)
            origin, lamp = random_origin(rng, width, height, options.outside_image), None
            if options.visible and fade is not None:
                origin = _visible_origin(rng, origin, lambda o, ls=ls: fade(ls, o), width, height, options.outside_image)
        out.append((ls, origin, lamp))
    return out


#: ``visible``: redraws of a random origin before one inside the frame is taken
MAX_REDRAWS = 64


def _visible_origin(rng, origin, fade, width: int, height: int, outside: float) -> tuple[float, float]:
    """``origin``, or the next draw of ``rng`` whose ``fade`` is above 0 (after
    :data:`MAX_REDRAWS` draws, one inside the frame, where nothing fades)."""
    for _ in range(MAX_REDRAWS):
        if fade(origin) > 0:
            return origin
        origin = random_origin(rng, width, height, outside)
    return origin if fade(origin) > 0 else random_origin(rng, width, height, 0.0)


def light_spec(template: FlareTemplate, seed: int, lamp, color_mode: str = "spec") -> FlareSpec:
    """The concrete spec of one light; with ``color_mode="auto"`` and a lamp, its
    global colour is the lamp's halo colour (linear RGB, max channel 1)."""
    spec = sample_spec(template, seed)
    if color_mode == "auto" and lamp is not None:
        spec.globals["color"] = tuple(float(c) for c in lamp.color)
    return spec


def draw_sample(template: FlareTemplate, seed: int, width: int, height: int,
                options: FlareOptions = DEFAULT_OPTIONS, clean: np.ndarray | None = None,
                layered: bool = False) -> FlareSample:
    """Draw one sample of ``template`` with sample seed ``seed`` at ``width`` x ``height`` px.

    ``clean``: the uint8 RGB source (lamps for ``origin_mode="auto"``), or None on black.
    """
    from lfw.sensor import sensor_from_values
    from lfw.spec.sample import sample_sensor_values
    fade_specs: dict[int, FlareSpec] = {}

    def fade(ls: int, origin) -> float:
        from lfw.render.renderer import light_fade
        if ls not in fade_specs:
            fade_specs[ls] = light_spec(template, ls, None)
        return light_fade(fade_specs[ls], width, height, origin)

    lights = plan_light_sources(seed, options, width, height, clean, fade)
    return FlareSample(seed=int(seed), width=int(width), height=int(height),
                       light_seeds=[ls for ls, _, _ in lights], origins=[o for _, o, _ in lights],
                       specs=[light_spec(template, ls, lamp, options.color_mode) for ls, _, lamp in lights],
                       lamps=[lamp for _, _, lamp in lights] if options.origin_mode == "auto" else None,
                       layered=layered, sensor=sensor_from_values(sample_sensor_values(template, seed)))


@dataclass
class RenderedSample:
    """A rendered sample: ``flare`` the linear HDR float32 layer (None when not asked
    for), ``layers`` the flare by component (``source``, ``scattering``,
    ``reflective``; None unless asked for), ``image`` the composite (uint8, or
    float32 for a float background; None when not asked for) and ``gt`` the
    training target: the background (None on black), or with ``gt_light`` the
    background plus the light-source layer, composited as the image.
    ``flare16`` (when asked for): (the flare's 16-bit sRGB codes, uint16 BGR
    (H, W, 3), or for ``flare16="stored"`` the whole uncompressed PNG file of
    them; the light-core mask, uint8 (H, W)), as ``--pairs`` writes them."""

    sample: FlareSample
    flare: np.ndarray | None
    layers: dict | None = None
    image: np.ndarray | None = None
    gt: np.ndarray | None = None
    flare16: tuple | None = None


def render_flare_of(sample: FlareSample, layered: bool = False):
    """-> (flare, layers): the sample's linear flare; with ``layered`` also its
    components, the flare then being their sum (so a logged layered sample
    re-renders bit for bit)."""
    from lfw.render import render_flares, render_flares_layers, sum_layers
    if not layered:
        return render_flares(sample.flares, sample.width, sample.height), None
    layers = render_flares_layers(sample.flares, sample.width, sample.height)
    return sum_layers(layers), layers


@dataclass(frozen=True)
class RenderRequest:
    """What :func:`render_sample` makes besides the flare's pixels.

    ``mode``: the compositing mode. ``layers`` (None: the sample's
    ``layered``): the per-component layers too. ``image``: the composite (or,
    on black, the flare encoded to 8 bits). ``gt_light``: ``gt`` is the
    background plus the light-source layer, composited as the image.
    ``keep_flare``: keep the float layer; without it, where only the image is
    wanted (no layers, and a linear composite onto 8 bits or black), the image
    comes from the canvas in one fused pass and ``flare`` is None: the same
    bytes, faster. ``flare16``: ``"array"`` or ``"stored"`` adds
    :attr:`RenderedSample.flare16` (made in that same pass when the image is;
    :func:`lfw.pairs_pass.flare16_mask`). With a ``sample.sensor``, ``image``
    and ``gt`` carry its noise (:func:`lfw.sensor.expose_images`; linear
    composite only); ``flare``, the layers and ``flare16`` stay the clean flare.
    """

    mode: str = "linear"
    layers: bool | None = None
    image: bool = True
    gt_light: bool = False
    keep_flare: bool = True
    flare16: str | None = None

    def __post_init__(self):
        if self.flare16 not in (None, "array", "stored"):
            raise ValueError(f"flare16 must be None, 'array' or 'stored', got {self.flare16!r}")

    def layered(self, sample: FlareSample) -> bool:
        """True when the render splits the flare by component."""
        return bool(sample.layered if self.layers is None else self.layers) or self.gt_light

    def fused(self, sample: FlareSample, background: np.ndarray | None) -> bool:
        """True when the image can come from the canvas in one pass, without the float layer."""
        return (self.image and not self.keep_flare and not self.layered(sample) and sample.sensor is None
                and (background is None or (background.dtype == np.uint8 and self.mode == "linear")))


def render_sample(sample: FlareSample, background: np.ndarray | None = None,
                  request: RenderRequest = RenderRequest(), workspace: Workspace | None = None) -> RenderedSample:
    """Render ``sample``: its flare and what ``request`` asks for.

    ``background``: uint8 or float32 (0..1 sRGB) RGB of the sample's size, or
    None (the image is the flare encoded on black). With a ``sample.sensor``,
    ``image`` and ``gt`` carry its noise (:func:`lfw.sensor.expose_images`; linear
    composite only); ``flare``, the layers and ``flare16`` stay the clean flare.
    ``workspace`` (a dataset worker's, :mod:`lfw.workspace`): the fused pass's outputs
    and work arrays come from it, valid until its next sample; None (library use): fresh arrays.
    """
    sensor = sample.sensor if request.image else None  # its noise goes on the image and gt
    if sensor is not None and request.mode != "linear":
        raise ValueError("the sensor model adds light in linear light: it needs the linear composite, "
                         f"not {request.mode!r}")
    if request.fused(sample, background):
        return _render_fused(sample, background, request, workspace)
    from lfw.color.composite import composite_image
    from lfw.color.encode import encode_srgb8

    flare, parts = render_flare_of(sample, request.layered(sample))
    out = RenderedSample(sample=sample, flare=flare, layers=parts, gt=background)
    if request.flare16:
        out.flare16 = flare16_of(flare, request.flare16, workspace)
    if sensor is not None:
        from lfw.sensor import expose_images
        out.gt, out.image = expose_images(sensor, sample.seed, background, flare,
                                          parts["source"] if request.gt_light else None)
        return out
    if request.image:
        out.image = encode_srgb8(flare) if background is None else composite_image(background, flare, request.mode)
    if request.gt_light:
        base = background if background is not None else np.zeros((sample.height, sample.width, 3), np.uint8)
        out.gt = composite_image(base, parts["source"], request.mode)
    return out


def _render_fused(sample: FlareSample, background: np.ndarray | None, request: RenderRequest,
                  workspace: Workspace | None = None) -> RenderedSample:
    """The image (and the flare16 files) straight from the canvas, without the float layer."""
    from lfw.pairs_pass import pair_files_onto
    from lfw.render import render_canvas

    canvas = render_canvas(sample.flares, sample.width, sample.height, workspace)
    if request.flare16:
        png = _flare16_layout(request.flare16, sample.width, sample.height, workspace)
        composed, codes, mask = pair_files_onto(canvas, background, png)
        return RenderedSample(sample=sample, flare=None, image=composed, gt=background,
                              flare16=_flare16_result(png, codes, mask))
    composed = canvas.encode_srgb8() if background is None else canvas.composite_onto(background)
    return RenderedSample(sample=sample, flare=None, image=composed, gt=background)


def flare16_of(flare: np.ndarray, kind: str = "array", workspace: Workspace | None = None) -> tuple:
    """:attr:`RenderedSample.flare16` of a float32 linear layer (``kind``
    ``"array"`` or ``"stored"``, as :func:`render_sample`'s ``flare16``)."""
    from lfw.pairs_pass import flare16_mask
    png = _flare16_layout(kind, flare.shape[1], flare.shape[0], workspace)
    return _flare16_result(png, *flare16_mask(flare, png))


def _flare16_layout(kind: str, width: int, height: int, workspace: Workspace | None = None):
    """The uncompressed 16-bit PNG to write the codes into (``"stored"``; None
    where rows are too long for it, or for ``"array"``)."""
    from lfw.io.pngstore import layout
    return layout(height, width, 3, np.uint16, workspace, "png.flare") if kind == "stored" else None


def _flare16_result(png, codes_or_adler, mask) -> tuple:
    from lfw.io.pngstore import finish
    return (finish(png, codes_or_adler) if png is not None else codes_or_adler), mask
