"""The property table as JSON for the page, with slider ranges for the UI.

Controls are generated from this, so a property or element type added to
``lfw.spec.properties`` appears in the editor without touching the page.
Slider ranges (``ui``) are only a convenience: the numeric field accepts any
value inside the hard bounds (``lo``/``hi``).
"""
from __future__ import annotations

import math
import re

from lfw.spec.properties import ELEMENT_TYPES, GLOBAL, Prop, element_props

# Slider ranges where the hard bounds are missing or far too wide to drag.
UI_RANGES = {
    "intensity": (0.0, 5.0), "proximity_intensity": (0.0, 5.0), "light_falloff": (0.0, 10.0),
    "position": (-1.0, 3.0), "location_x": (-5.0, 5.0), "location_y": (-5.0, 5.0),
    "rotation": (-math.pi, math.pi), "scale_x": (0.0, 10.0), "scale_y": (0.0, 10.0),
    "scale": (0.0, 5.0), "border_distance": (0.0, 2.0),
    "random_rot": (0.0, 1.0), "random_scale": (0.0, 1.0),
    "ghosts_distance": (-1.0, 1.0), "ghosts_random_distance": (0.0, 2.0),
    "ghosts_random_x": (0.0, 2.0), "ghosts_random_y": (0.0, 2.0),
    "shimmer_speed": (0.0, 10.0), "noise_scale": (0.0, 20.0), "spectrum_offset": (0.0, 10.0),
    "fade_distance": (0.0, 10.0), "feather": (0.0, 10.0), "mask_size": (0.0, 10.0),
    "mask_feather": (0.0, 20.0), "distortion": (0.0, 2.0),
    "ghost_max_radius": (0.0, 10.0), "source_size": (0.0, 1.0),
    "temperature": (0.0, 12000.0), "bloom": (0.0, 5.0),
}
_ENUM_LABEL = re.compile(r"(\d+)\s+([A-Za-z][A-Za-z ]*?)\s*(?:,|$)")


def _ui_range(name: str, prop: Prop) -> tuple[float, float]:
    if name in UI_RANGES:
        return UI_RANGES[name]
    if name.endswith("_seed"):
        return 0.0, 999.0
    lo, hi = prop.lo, prop.hi
    if lo is not None and hi is not None and hi - lo <= 1000:
        return float(lo), float(hi)
    d = abs(float(prop.default)) if prop.kind in ("float", "int") else 1.0
    span = max(1.0, 2 * d)
    lo = float(lo) if lo is not None else -span
    return lo, max(lo + 1.0, float(prop.default) + span)


def enum_options(prop: Prop) -> list[list]:
    """``[[value, label], ...]`` for an enum; labels come from the doc text."""
    labels = {int(v): t for v, t in _ENUM_LABEL.findall(prop.doc.split(":", 1)[-1])}
    lo, hi = int(prop.lo or 0), int(prop.hi if prop.hi is not None else 3)
    return [[v, f"{v} {labels[v]}" if v in labels else str(v)] for v in range(lo, hi + 1)]


def prop_json(name: str, prop: Prop) -> dict:
    """One property -> its JSON description (kind, default, bounds, UI hints, doc)."""
    default = prop.default
    if prop.kind == "color":
        default = list(default[:3])
    elif prop.kind == "texture":
        default = default[0]
    out = {"name": name, "kind": prop.kind, "default": default, "lo": prop.lo, "hi": prop.hi, "doc": prop.doc}
    if prop.kind in ("float", "int"):
        lo, hi = _ui_range(name, prop)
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
    from lfw.composite import MODES
    from lfw.textures import BUILTIN_TEXTURES
    return {
        "element_types": list(ELEMENT_TYPES),
        "renderable": [t for t in ELEMENT_TYPES if t in renderable],
        "elements": {t: [prop_json(n, p) for n, p in element_props(t).items()] for t in ELEMENT_TYPES},
        "global": [prop_json(n, p) for n, p in GLOBAL.items()],
        "textures": list(BUILTIN_TEXTURES),
        "modes": list(MODES),
    }
