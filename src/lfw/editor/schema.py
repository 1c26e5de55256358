"""The property table as JSON for the page.

Controls are generated from this, so a property or element type declared in
an element module appears in the editor without touching the page. Slider
ranges (``ui``) and enum labels come from the declarations; the numeric field
accepts any value inside the hard bounds (``lo``/``hi``). Each type lists only
the properties that change its pixels (:func:`lfw.spec.properties.shown_props`).
"""
from __future__ import annotations

import math

from lfw.spec.properties import ELEMENT_TYPES, GLOBAL, Prop, shown_props


def enum_options(prop: Prop) -> list[list]:
    """``[[value, label], ...]`` for an enum, from its declared labels."""
    return [[int(prop.lo) + i, f"{int(prop.lo) + i} {label}"] for i, label in enumerate(prop.labels)]


def prop_json(name: str, prop: Prop) -> dict:
    """One property -> its JSON description (kind, default, bounds, unit, UI hints, doc)."""
    default = prop.default
    if prop.kind == "color":
        default = list(default[:3])
    elif prop.kind == "texture":
        default = default[0]
    out = {"name": name, "kind": prop.kind, "default": default, "lo": prop.lo, "hi": prop.hi, "doc": prop.doc,
           "unit": prop.unit, "needs": [[n, v] for n, v in prop.needs]}
    if prop.kind in ("float", "int"):
        lo, hi = prop.ui
        out["ui"] = [lo, hi]
        out["step"] = 1 if prop.kind == "int" else _step(hi - lo)
    if prop.kind == "enum":
        out["options"] = enum_options(prop)
    if prop.kind == "lens":
        from lfw.optics.lens import ALIASES, builtin_lenses
        out["options"] = sorted(ALIASES) + sorted(builtin_lenses())
    return out


def _step(span: float) -> float:
    return 10.0 ** math.floor(math.log10(max(span, 1e-6)) - 3)


def schema_json(renderable) -> dict:
    """Everything the page needs to build its controls."""
    from lfw.color.composite import MODES
    from lfw.textures import BUILTIN_TEXTURES
    return {
        "element_types": list(ELEMENT_TYPES),
        "renderable": [t for t in ELEMENT_TYPES if t in renderable],
        "elements": {t: [prop_json(n, p) for n, p in shown_props(t).items()] for t in ELEMENT_TYPES},
        "global": [prop_json(n, p) for n, p in GLOBAL.items()],
        "textures": list(BUILTIN_TEXTURES),
        "modes": list(MODES),
    }
