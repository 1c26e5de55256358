"""The property table, built from the element modules.

Each element type is one module in :mod:`lfw.render.elements` that declares
its own properties (``PROPERTIES``), the shared ones below it honours
(``HONOURS``), its defaults for shared ones (``DEFAULTS``) and per-type notes
on them (``NOTES``). The shared properties (:data:`COMMON`) and the flare's
global ones (:data:`GLOBAL`, and the sensor model's :data:`SENSOR`) are declared here, once. Units follow the
add-on: lengths in frame units (frame width = 10 units), angles in radians.
A saved file holds only what the user changed; a missing key means the
default.

Every type accepts every shared property (Flares Wizard files set them all),
but only the honoured ones change its pixels; the editor shows only those
(:func:`shown_props`).
"""
from __future__ import annotations

import math
from dataclasses import replace
from typing import Any

from lfw import sensor as _sensor
from lfw.render.elements import COMPONENTS, ELEMENT_MODULES
from lfw.render.elements._declare import (  # noqa: F401  (re-exported: the spec's limits)
    CURVES,
    FLOAT_LIMIT,
    INT_MAX,
    INT_MIN,
    POSITION_LIMIT,
    SEED_MAX,
    Prop,
    choice,
    color,
    flag,
    number,
    offset,
)

MAX_ELEMENTS = 256  # elements in one spec

WHITE = (1.0, 1.0, 1.0, 1.0)

COMMON = {
    "intensity": number(1.0, 0.0, 10000.0, "brightness (linear light)", ui=(0.0, 5.0)),
    "color": color(WHITE, "element colour, linear RGB(A) 0..1"),
    "use_global_color": number(1.0, 0.0, 1.0, "mix factor towards the flare's global colour"),
    "light_falloff": number(1.0, 0.0, 100.0, "power of the brightness decrease", ui=(0.0, 10.0)),
    "interpolation": choice(0, CURVES, "falloff curve"),
    "position": offset(0.0, "along the light-centre axis: 0 light, 1 centre, 2 mirrored", unit="", ui=(-1.0, 3.0)),
    "location_x": offset(0.0, "offset"),
    "location_y": offset(0.0, "offset"),
    "lock_x": number(0.0, 0.0, 1.0, "how much the element ignores axis movement in x", needs={"position": 1.0}),
    "lock_y": number(0.0, 0.0, 1.0, "how much the element ignores axis movement in y", needs={"position": 1.0}),
    "rotation": number(0.0, doc="counter-clockwise", unit="rad", ui=(-math.pi, math.pi)),
    "track_target": flag(0, "rotate with the light's angle around the centre"),
    "scale_x": number(1.0, 0.0, 50.0, "size", unit="units", ui=(0.0, 10.0)),
    "scale_y": number(1.0, 0.0, 50.0, "size", unit="units", ui=(0.0, 10.0)),
    "proximity_trigger": flag(0, "ramp intensity with the light's distance to the borders",
                              needs={"proximity_intensity": 0.0}),
    "proximity_intensity": number(1.0, 0.0, 10000.0, "intensity with the light at the borders", ui=(0.0, 5.0),
                                  needs={"proximity_trigger": 1}),
    "hide": flag(0, "element disabled"),
}

# Shared properties the renderer itself applies to every type.
RENDERER_HONOURS = ("hide",)

# Labels and add-on properties that the renderer accepts and ignores.
LABELS = ("name", "ui_name", "type", "flare")

GLOBAL = {
    "color": color(WHITE, "global flare colour"),
    "scale": number(1.0, 0.0, 100.0, "global scale", ui=(0.0, 5.0)),
    "intensity": number(1.0, 0.0, 10000.0, "global intensity", ui=(0.0, 5.0)),
    "detect_borders": flag(1, "fade the flare when the light leaves the frame"),
    "border_distance": number(0.25, 0.0, 100.0, "beyond the border where the flare reaches zero", unit="units",
                              ui=(0.0, 2.0)),
}

#: The sensor model's settings (:mod:`lfw.sensor`): globals of the object form, drawn once
#: per sample (with the sample seed), not per light; not part of a light's spec.
SENSOR: dict[str, Prop] = dict(_sensor.PROPERTIES)

#: Every key the object form accepts beside ``elements``.
GLOBAL_KEYS: dict[str, Prop] = {**GLOBAL, **SENSOR}


def _check(name: str, module) -> None:
    """A module's declaration is complete and names only shared properties that exist."""
    for attr in ("PROPERTIES", "HONOURS", "COMPONENT", "layout", "draw"):
        if not hasattr(module, attr):
            raise TypeError(f"element module {module.__name__} ({name}) declares no {attr}")
    shared = set(module.HONOURS) | set(getattr(module, "NOTES", {}))
    unknown = (shared - set(COMMON)) | (set(getattr(module, "DEFAULTS", {})) - set(COMMON) - set(module.PROPERTIES))
    clash = set(module.PROPERTIES) & set(COMMON)
    if unknown or clash or module.COMPONENT not in COMPONENTS:
        raise TypeError(f"{name}: {sorted(unknown)} are not its properties; {sorted(clash)} re-declare shared ones; "
                        f"component {module.COMPONENT!r} (one of {COMPONENTS})")


for _name, _module in ELEMENT_MODULES.items():
    _check(_name, _module)

ELEMENT_TYPES = tuple(ELEMENT_MODULES)
SPECIAL: dict[str, dict[str, Prop]] = {t: dict(m.PROPERTIES) for t, m in ELEMENT_MODULES.items()}
TYPE_DEFAULTS: dict[str, dict[str, Any]] = {t: dict(getattr(m, "DEFAULTS", {})) for t, m in ELEMENT_MODULES.items()}
HONOURS: dict[str, tuple[str, ...]] = {t: tuple(m.HONOURS) + RENDERER_HONOURS for t, m in ELEMENT_MODULES.items()}
NOTES: dict[str, dict[str, dict]] = {t: dict(getattr(m, "NOTES", {})) for t, m in ELEMENT_MODULES.items()}


def element_props(element_type: str) -> dict[str, Prop]:
    """All properties a type accepts (every shared one, then its own), with its defaults and notes
    (a new dict each call; the Prop objects are frozen and built once per type)."""
    props = _ELEMENT_PROPS.get(element_type)
    if props is None:
        props = {**COMMON, **SPECIAL[element_type]}
        for name, changes in NOTES[element_type].items():
            props[name] = replace(props[name], **changes)
        for name, value in TYPE_DEFAULTS[element_type].items():
            props[name] = replace(props[name], default=value)
        _ELEMENT_PROPS[element_type] = props
    return dict(props)


_ELEMENT_PROPS: dict[str, dict[str, Prop]] = {}  # sample_spec asks for every element of every sample


def honoured_props(element_type: str) -> dict[str, Prop]:
    """The properties that change a type's pixels: the shared ones it honours and its own."""
    honours = set(HONOURS[element_type])
    return {n: p for n, p in element_props(element_type).items() if n in SPECIAL[element_type] or n in honours}


def shown_props(element_type: str) -> dict[str, Prop]:
    """What the editor shows: the honoured properties that can show in a still image."""
    return {n: p for n, p in honoured_props(element_type).items() if not p.inert}
