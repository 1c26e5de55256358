"""Template values: fixed numbers, ranges, choices and colours.

A template value is one of

* a plain ``float`` / ``int`` / ``str`` / tuple (fixed),
* :class:`Uniform` (floats, uniform in ``[lo, hi]``),
* :class:`RandInt` (integers, inclusive ``lo..hi``),
* :class:`Choice` (one of several options),
* :class:`RGB` (linear RGB(A) whose components may be ranges),
* :class:`HSV` (hue degrees 0..360, saturation and value 0..1, each may be a
  range; sampled in HSV, converted to linear RGB; hue ranges wrap).

:func:`sample_value` turns any of them into a concrete value.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from lfw.color.srgb import hsv_to_linear_rgb


class _Range:
    """A ``lo``..``hi`` range, written as ``{KEY: [lo, hi]}``."""

    KEY: ClassVar[str]
    lo: float  # declared by each subclass (a dataclass field there)
    hi: float

    def to_json(self):
        return {self.KEY: [self.lo, self.hi]}


@dataclass(frozen=True)
class Uniform(_Range):
    lo: float
    hi: float
    KEY: ClassVar[str] = "uniform"


@dataclass(frozen=True)
class RandInt(_Range):
    lo: int
    hi: int
    KEY: ClassVar[str] = "randint"


@dataclass(frozen=True)
class Choice:
    options: tuple

    def to_json(self):
        return {"choice": [to_json(o) for o in self.options]}


@dataclass(frozen=True)
class RGB:
    components: tuple  # 3 or 4 entries, each float or Uniform

    def to_json(self):
        return [to_json(c) for c in self.components]


@dataclass(frozen=True)
class HSV:
    h: Any
    s: Any
    v: Any

    def to_json(self):
        return {"hsv": [_hue_json(self.h), to_json(self.s), to_json(self.v)]}


def _hue_json(h):
    if isinstance(h, Uniform):
        return [h.lo, h.hi]
    return h


def to_json(value):
    """Template value -> its canonical JSON form."""
    if hasattr(value, "to_json"):
        return value.to_json()
    if isinstance(value, tuple):
        return [to_json(v) for v in value]
    return value


def is_random(value) -> bool:
    """True if the value holds any range or choice."""
    if isinstance(value, (Uniform, RandInt, Choice)):
        return True
    if isinstance(value, RGB):
        return any(is_random(c) for c in value.components)
    if isinstance(value, HSV):
        return any(is_random(c) for c in (value.h, value.s, value.v))
    return False


def sample_value(value, rng: np.random.Generator | None):
    """Draw one concrete value from a template value (``rng`` may be None
    for a value with no randomness in it, such as a fixed HSV colour)."""
    if isinstance(value, Uniform):
        if value.lo == value.hi:
            return float(value.lo)
        return float(_needs(rng).uniform(value.lo, value.hi))
    if isinstance(value, RandInt):
        return int(_needs(rng).integers(value.lo, value.hi, endpoint=True))
    if isinstance(value, Choice):
        return sample_value(value.options[int(_needs(rng).integers(len(value.options)))], rng)
    if isinstance(value, RGB):
        return tuple(float(sample_value(c, rng)) for c in value.components[:3])
    if isinstance(value, HSV):
        h = _sample_hue(value.h, rng)
        s = float(sample_value(value.s, rng))
        v = float(sample_value(value.v, rng))
        return hsv_to_linear_rgb(h, s, v)
    return value  # fixed: a number, a name or a tuple


def _needs(rng: np.random.Generator | None) -> np.random.Generator:
    """The generator a random value draws from (None is only for values without randomness)."""
    if rng is None:
        raise TypeError("a random template value needs a generator to draw from")
    return rng


def _sample_hue(h, rng) -> float:
    """Hue in degrees; a range with lo > hi wraps through 360 (330..30)."""
    if isinstance(h, Uniform):
        lo, hi = h.lo, h.hi
        if hi < lo:
            hi += 360.0
        return float(_needs(rng).uniform(lo, hi)) % 360.0
    return float(sample_value(h, rng))
