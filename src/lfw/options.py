"""How a flare is drawn and composited, parsed and checked once for every front end.

``lfw gen`` (:mod:`lfw.cli.gen_cmd`), :func:`lfw.dataset.generate`,
:class:`lfw.torch.FlareDataset` and :class:`lfw.albumentations.LensFlare` all
build one :class:`FlareOptions` with :meth:`FlareOptions.parse`; a bad value
raises :class:`OptionError`, whose message each front end prints under its own
name for the option (``origin`` in Python, ``--origin`` on the command line),
so the same bad value reads the same everywhere.

    FlareOptions.parse(lights="1-3", origin="auto", color="auto", mode="linear")

``origin``: ``random`` (uniform over the frame enlarged by ``outside_image``
percent, the paper), ``auto`` (the source's own lamps), ``center`` (light 0
within :data:`lfw.origins.CENTER_JITTER` of the frame size of the centre;
``centre`` is accepted for it), or ``X,Y`` / ``(x, y)`` pixels (column, row).
"""
from __future__ import annotations

import re
from dataclasses import dataclass

from lfw.color.composite import MODES
from lfw.origins import parse_origin as _parse_xy

#: origins drawn per sample (a fixed X,Y origin is ``origin_mode="fixed"``)
ORIGIN_MODES = ("random", "auto", "center")
#: other spellings accepted for an origin mode
ORIGIN_ALIASES = {"centre": "center"}
COLOR_MODES = ("spec", "auto")
#: most flares a sample may have
MAX_LIGHTS = 64
#: ``outside_image`` range, percent of the frame size
OUTSIDE_RANGE = (0.0, 1000.0)


class OptionError(ValueError):
    """A bad option value, or options that do not go together.

    ``options``: the Python names of the options at fault (the first is the
    subject of the sentence); ``problem``: the rest of the sentence, where
    ``{name}`` stands for another option's name. ``str(err)`` names options
    as Python callers spell them; :meth:`named` as a front end does
    (``--origin``), so every front end gives the same sentence.
    """

    def __init__(self, options: str | tuple[str, ...], problem: str):
        self.options = (options,) if isinstance(options, str) else tuple(options)
        self.problem = problem
        super().__init__(self.named({}))

    def named(self, labels: dict[str, str]) -> str:
        """The message with each option called by its label (``labels[name]``, else its name)."""
        problem = re.sub(r"\{(\w+)\}", lambda m: labels.get(m.group(1), m.group(1)), self.problem)
        return f"{', '.join(labels.get(o, o) for o in self.options)} {problem}"


def parse_lights(value) -> tuple[int, int]:
    """``K``, ``"K"``, ``"A-B"`` or ``(A, B)`` -> (min, max) flares per sample, 1..64, A <= B."""
    bounds = _lights_bounds(value)
    if bounds is None:
        raise OptionError("lights", f"must be K or A-B (e.g. 2 or 1-3), got {value!r}")
    lo, hi = bounds
    if not 1 <= lo <= hi <= MAX_LIGHTS:
        raise OptionError("lights", f"must be between 1 and {MAX_LIGHTS} with A <= B, got {value!r}")
    return lo, hi


def _lights_bounds(value) -> tuple[int, int] | None:
    """(A, B) of ``K``, ``"A-B"`` or a pair, unchecked; None if it is none of those."""
    if isinstance(value, bool):
        return None
    if isinstance(value, int):
        return value, value
    parts = value.replace(" ", "").split("-") if isinstance(value, str) else value
    try:
        if len(parts) not in (1, 2) or any(isinstance(v, (bool, float)) for v in parts):
            return None
        return int(parts[0]), int(parts[-1])
    except (TypeError, ValueError):
        return None


def parse_origin(value) -> tuple[str, tuple[float, float] | None]:
    """``random`` | ``auto`` | ``center`` (``centre``) | ``"X,Y"`` | ``(x, y)`` -> (mode, (x, y) or None)."""
    if isinstance(value, str):
        mode = ORIGIN_ALIASES.get(value.strip(), value.strip())
        if mode in ORIGIN_MODES:
            return mode, None
        try:
            return "fixed", _parse_xy(value)
        except ValueError as exc:
            raise OptionError("origin", f"must be random, auto, center or X,Y: {exc}") from None
    try:
        x, y = (float(v) for v in value)
    except (TypeError, ValueError):
        raise OptionError("origin", f"must be random, auto, center, X,Y or (x, y) pixels, got {value!r}") from None
    return parse_origin(f"{x!r},{y!r}")


def parse_choice(option: str, value, choices: tuple[str, ...]) -> str:
    """``value`` if it is one of ``choices``, else OptionError naming them."""
    if not isinstance(value, str) or value not in choices:
        raise OptionError(option, f"must be one of {', '.join(choices)}, got {value!r}")
    return value


def parse_flag(option: str, value) -> bool:
    """``value`` if it is True or False, else OptionError."""
    if not isinstance(value, bool):
        raise OptionError(option, f"must be True or False, got {value!r}")
    return value


def parse_outside(value) -> float:
    """``outside_image``: percent of the frame size the light may go beyond it, 0..1000."""
    try:
        out = float(value)
    except (TypeError, ValueError):
        out = None
    lo, hi = OUTSIDE_RANGE
    if out is None or isinstance(value, bool) or not lo <= out <= hi:
        raise OptionError("outside_image", f"must be a percentage between {lo:g} and {hi:g}, got {value!r}")
    return out


@dataclass(frozen=True)
class FlareOptions:
    """How a sample's lights are drawn and composited (the same for every sample of a run).

    ``origin_mode``: ``random``, ``fixed`` (light 0 at ``origin``, pixels),
    ``auto`` or ``center`` (see the module); lights not placed so are random.
    ``lights``: (min, max) per sample, inclusive. ``outside_image``: percent.
    ``color_mode``: ``spec`` or ``auto`` (a light on a lamp takes the lamp's
    halo colour as its global colour; needs ``origin_mode="auto"`` where the
    options are parsed). ``mode``: the compositing mode (:data:`lfw.color.composite.MODES`).
    ``visible``: a random origin whose flare the border fade puts out is drawn
    again (from the same stream) until the flare shows; not the paper's
    behaviour (it keeps such black samples).
    Build it from user input with :meth:`parse`; the fields are already parsed values.
    """

    origin_mode: str = "random"
    origin: tuple[float, float] | None = None
    lights: tuple[int, int] = (1, 1)
    outside_image: float = 20.0
    color_mode: str = "spec"
    mode: str = "linear"
    visible: bool = False

    def __post_init__(self):
        if self.origin is not None and self.origin_mode == "random":
            object.__setattr__(self, "origin_mode", "fixed")  # an origin given is a fixed one
        object.__setattr__(self, "origin_mode", ORIGIN_ALIASES.get(self.origin_mode, self.origin_mode))
        if self.origin_mode not in ORIGIN_MODES + ("fixed",) or (self.origin_mode == "fixed") != (self.origin is not None):
            raise OptionError("origin", f"mode must be one of {', '.join(ORIGIN_MODES)} or fixed with an "
                                        f"(x, y) origin, got {self.origin_mode!r} with origin {self.origin!r}")

    @classmethod
    def parse(cls, *, lights=lights, origin=origin_mode, outside_image=outside_image, color=color_mode,
              mode=mode, visible=visible, allowed_origins: tuple[str, ...] | None = None) -> FlareOptions:
        """Options from user values (see the module); OptionError on the first bad one.

        ``allowed_origins``: the origin modes a front end can honour (None: all, and ``fixed``).
        """
        origin_mode, xy = parse_origin(origin)
        if allowed_origins is not None and origin_mode not in allowed_origins:
            raise OptionError("origin", f"must be {' or '.join(allowed_origins)} here, got {origin!r}")
        color = parse_choice("color", color, COLOR_MODES)
        if color == "auto" and origin_mode != "auto":
            raise OptionError("color", "auto takes each flare's colour from the lamp it sits on; use it with "
                                       f"{{origin}} auto (got {{origin}} {origin})")
        return cls(origin_mode=origin_mode, origin=xy, lights=parse_lights(lights),
                   outside_image=parse_outside(outside_image), color_mode=color,
                   mode=parse_choice("mode", mode, MODES), visible=parse_flag("visible", visible))
