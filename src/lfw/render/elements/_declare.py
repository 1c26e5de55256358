"""How an element module declares its properties.

A :class:`Prop` holds everything about one property: its kind (``float``,
``int``, ``bool``, ``enum``, ``color``, ``texture``, ``lens``), default,
hard bounds (validation), unit, a one-line doc, the editor's slider range
(``ui``), enum labels, and what the registry test needs to know: ``needs``
(settings under which a change shows in the pixels, e.g. a seed needs its
random amount > 0) or ``inert`` (why it never shows in a still image).

Every float and int is bounded: a property that leaves ``lo`` / ``hi`` out
gets the finite limits below, so no value can overflow a kernel.

This module imports nothing from lfw: element modules and the spec's
property table (:mod:`lfw.spec.properties`) both build on it.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

FLOAT_LIMIT = 1.0e6          # |x| of any float property without declared bounds
POSITION_LIMIT = 1000.0      # |x| of positions and offsets, units (frame width = 10)
INT_MIN, INT_MAX = -(2 ** 63), 2 ** 63 - 1   # integers without declared bounds (int64)
SEED_MAX = 2 ** 63 - 1       # seeds lie in [0, 2**63)
SEED_UI = (0.0, 999.0)       # slider range of every seed
UI_SPAN = 1000.0             # bounds at most this far apart double as the slider range

KINDS = ("float", "int", "bool", "enum", "color", "texture", "lens")
NUMERIC = ("float", "int")


@dataclass(frozen=True)
class Prop:
    """One property: kind, default, hard bounds, doc and editor hints.

    ``lo`` / ``hi`` left out of a number get finite limits (``FLOAT_LIMIT``,
    int64); ``ui`` left out of a number whose bounds are at most ``UI_SPAN``
    apart is the bounds. ``labels``: an enum's label per value ``lo..hi``.
    ``needs``: ``((name, value), ...)`` settings that let a change show;
    ``inert``: why a change never shows (then the editor hides it);
    ``probe``: a changed value that shows, where a step along the slider
    range would not (the registry test's; e.g. a threshold).
    """

    kind: str
    default: Any
    lo: float | None = None
    hi: float | None = None
    doc: str = ""
    unit: str = ""
    ui: tuple[float, float] | None = None
    labels: tuple[str, ...] = ()
    needs: tuple[tuple[str, Any], ...] = field(default=())
    inert: str = ""
    probe: Any = None

    def __post_init__(self):
        if self.kind not in KINDS:
            raise ValueError(f"unknown property kind {self.kind!r}")
        if isinstance(self.needs, dict):
            object.__setattr__(self, "needs", tuple(self.needs.items()))
        if self.kind == "float":
            limits = (-FLOAT_LIMIT, FLOAT_LIMIT)
        elif self.kind in ("int", "enum", "bool"):
            limits = (INT_MIN, INT_MAX)
        else:
            return
        if self.lo is None:
            object.__setattr__(self, "lo", limits[0])
        if self.hi is None:
            object.__setattr__(self, "hi", limits[1])
        if self.ui is None and self.kind in NUMERIC and self.hi - self.lo <= UI_SPAN:
            object.__setattr__(self, "ui", (float(self.lo), float(self.hi)))


def number(default, lo=None, hi=None, doc="", *, unit="", ui=None, needs=(), inert="", probe=None) -> Prop:
    """A float property."""
    return Prop("float", float(default), lo, hi, doc, unit, ui, (), needs, inert, probe)


def integer(default, lo=None, hi=None, doc="", *, unit="", ui=None, needs=()) -> Prop:
    """An int property."""
    return Prop("int", int(default), lo, hi, doc, unit, ui, (), needs)


def offset(default, doc="", *, unit="units", ui=(-5.0, 5.0), needs=()) -> Prop:
    """A float position or distance, bounded by ``POSITION_LIMIT``."""
    return Prop("float", float(default), -POSITION_LIMIT, POSITION_LIMIT, doc, unit, ui, (), needs)


def seed(doc: str, *, needs=()) -> Prop:
    """A seed of the cell noise, 0 .. ``SEED_MAX``."""
    return Prop("int", 0, 0, SEED_MAX, doc, "", SEED_UI, (), needs)


def flag(default, doc: str, *, needs=()) -> Prop:
    """A 0 / 1 switch."""
    return Prop("bool", int(default), 0, 1, doc, "", None, ("off", "on"), needs)


def choice(default: int, labels: tuple[str, ...], doc: str, *, needs=()) -> Prop:
    """An enum: value ``i`` is ``labels[i]``."""
    return Prop("enum", int(default), 0, len(labels) - 1, doc, "", None, tuple(labels), needs)


def color(default, doc: str, *, needs=()) -> Prop:
    """A linear RGB(A) colour, 0..1 per channel."""
    return Prop("color", tuple(float(c) for c in default), doc=doc, needs=needs)


def texture(default: str, doc: str, *, needs=()) -> Prop:
    """A texture: a built-in name or an image path."""
    return Prop("texture", (default,), doc=doc, needs=needs)


def lens(default: str, doc: str) -> Prop:
    """A lens: a built-in name or a prescription JSON file."""
    return Prop("lens", default, doc=doc)


CURVES = ("linear", "stepped", "smooth", "smoother")  # labels of lfw.render.context.shape_curve's modes

# Shared properties, grouped by the helper in lfw.render.context that reads them;
# an element's HONOURS lists the groups (and single names) it really uses.
GAIN = ("intensity", "proximity_trigger", "proximity_intensity")                # element_gain
COLORED = ("color", "use_global_color")                                      # element_color
PLACED = ("position", "location_x", "location_y", "lock_x", "lock_y")         # element_center
TURNED = ("rotation", "track_target")                                         # element_rotation
SIZED = ("scale_x", "scale_y")                                                # element_scale
PROFILE = ("light_falloff", "interpolation")                                  # the element's own profile
