"""The property table: every Flares Wizard property, declared once.

Each property has a kind (``float``, ``int``, ``bool``, ``color``, ``texture``,
``enum``), the add-on's default, and hard bounds used by validation. Units
follow the add-on: lengths in frame units (frame width = 10 units), angles in
radians. A saved file holds only what the user changed; a missing key means
the default below.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any

# Finite bounds for every number, so no value can overflow a kernel (see the
# README's "Reliability" section). A property that declares no bound gets these.
FLOAT_LIMIT = 1.0e6          # |x| of any float property without declared bounds
POSITION_LIMIT = 1000.0      # |x| of positions and offsets, units (frame width = 10)
INT_MIN, INT_MAX = -(2 ** 63), 2 ** 63 - 1   # integers without declared bounds (int64)
SEED_MAX = 2 ** 63 - 1       # seeds lie in [0, 2**63)
MAX_ELEMENTS = 256           # elements in one spec

ELEMENT_TYPES = (
    "GLOW", "STREAKS", "GHOSTS", "RING", "SHIMMER",
    "HOOP", "IRIS", "CAUSTIC", "IMAGE", "LENS_DIRT",
)


@dataclass(frozen=True)
class Prop:
    """One property: kind, default and hard bounds.

    A float or int property that leaves ``lo`` / ``hi`` out gets the finite
    default bounds above (``FLOAT_LIMIT``, int64), so every number is bounded.
    """

    kind: str
    default: Any
    lo: float | None = None
    hi: float | None = None
    doc: str = ""

    def __post_init__(self):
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


def _f(default, lo=None, hi=None, doc=""):
    return Prop("float", float(default), lo, hi, doc)


def _i(default, lo=None, hi=None, doc=""):
    return Prop("int", int(default), lo, hi, doc)


def _seed(doc="seed of the cell noise"):
    return Prop("int", 0, 0, SEED_MAX, doc)


def _pos(default, doc=""):
    return Prop("float", float(default), -POSITION_LIMIT, POSITION_LIMIT, doc)


def _b(default, doc=""):
    return Prop("bool", int(default), 0, 1, doc)


WHITE = (1.0, 1.0, 1.0, 1.0)

COMMON = {
    "intensity": _f(1.0, 0.0, 10000.0, "brightness (linear light)"),
    "color": Prop("color", WHITE, doc="element colour, linear RGB(A) 0..1"),
    "use_global_color": _f(1.0, 0.0, 1.0, "mix factor towards the flare's global colour"),
    "light_falloff": _f(1.0, 0.0, 100.0, "power of the brightness decrease"),
    "interpolation": Prop("enum", 0, 0, 3, "falloff curve: 0 linear, 1 stepped, 2 smooth, 3 smoother"),
    "position": _pos(0.0, doc="along the light-centre axis: 0 light, 1 centre, 2 mirrored"),
    "location_x": _pos(0.0, doc="offset, units"),
    "location_y": _pos(0.0, doc="offset, units"),
    "lock_x": _f(0.0, 0.0, 1.0, "how much the element ignores axis movement in x"),
    "lock_y": _f(0.0, 0.0, 1.0, "how much the element ignores axis movement in y"),
    "rotation": _f(0.0, doc="radians, counter-clockwise"),
    "track_target": _b(0, "rotate with the light's angle around the centre"),
    "scale_x": _f(1.0, 0.0, 50.0, "size in units"),
    "scale_y": _f(1.0, 0.0, 50.0, "size in units"),
    "proximity_trigger": _b(0, "ramp intensity with the light's distance to the borders"),
    "proximity_intensity": _f(1.0, 0.0, 10000.0, "intensity with the light at the borders"),
    "hide": _b(0, "element disabled"),
}

_COMPLETION = {
    "circular_completion": _f(0.0, 0.0, 1.0, "fraction of the circle cut away"),
    "completion_feather": _f(0.0, 0.0, 1.0, "softness of the cut"),
}
_SPECTRUM = {
    "use_spectrum": _f(0.0, 0.0, 1.0, "blend towards a rainbow"),
    "spectrum_offset": _f(1.0, 0.0, 1000.0, "how often the spectrum repeats"),
    "spectrum_interpolation": Prop("enum", 0, 0, 3),
}
_RANDOM = {
    "random_rot": _f(0.0, doc="random rotation amount (x pi)"),
    "random_rot_seed": _seed(),
    "random_scale": _f(0.0, 0.0, 1.0, "random scale amount 0..1"),
    "random_scale_seed": _seed(),
}
_RING = {
    "ring_ray_count": _i(120, 0, 1000, "dashes around the ring; 0 = continuous"),
    "ring_ray_length": _f(0.4, 0.0, 1.0, "radial length of the dashes, fraction of the radius"),
    "ring_random_length": _f(0.0, 0.0, 1.0),
    "ring_length_seed": _seed(),
    "ring_ray_width": _f(1.0, 0.0, 1.0, "dash width, fraction of the spacing"),
    "ring_random_width": _f(0.5, 0.0, 1.0),
    "ring_width_seed": _seed(),
    "distortion": _f(0.0, 0.0, 10.0, "noise warp of the radius"),
    "noise_scale": _f(1.0, 0.0, 1000.0),
    **{**_SPECTRUM, "use_spectrum": _f(1.0, 0.0, 1.0, "blend towards a rainbow")},
    **_COMPLETION,
}
_TEXTURE = Prop("texture", ("Poly_circle_smt1.png",), doc="texture name or image path")

SPECIAL: dict[str, dict[str, Prop]] = {
    "GLOW": {},
    "STREAKS": {
        "streaks_count": _i(1, 1, 30, "bars through the light (2 rays each)"),
        **_RANDOM,
    },
    "GHOSTS": {
        "image": _TEXTURE,
        "ghosts_count": _i(10, 1, 30),
        "ghosts_distance": _pos(0.2, doc="spacing along the axis"),
        "ghosts_random_distance": _pos(0.0),
        "ghosts_random_x": _pos(0.0, doc="xy jitter, units"),
        "ghosts_random_y": _pos(0.0, doc="xy jitter, units"),
        "ghosts_random_loc_seed": _seed(),
        "ghosts_random_col_seed": _seed(),
        "ghosts_color_a": Prop("color", (0.02, 0.98, 0.115, 1.0), doc="colour ramp start"),
        "ghosts_color_b": Prop("color", (0.002, 0.192, 1.0, 1.0), doc="colour ramp end"),
        "ghosts_softness": _f(0.0, 0.0, 1.0, "edge feather, fraction of the ghost's radius; 0 = the texture's edge"),
        "ghosts_rim": _f(0.0, 0.0, 2.0, "extra brightness of a band inside the edge (built-in shapes; 1 doubles it)"),
        "ghosts_chroma": _f(0.0, 0.0, 0.5, "red / blue images shifted along the axis, fraction of the ghost's distance from the centre"),
        "ghosts_coating": Prop("enum", 0, 0, 2, "ghost colours, the residual of an MgF2 single layer or a multi-layer coating: 0 colour ramp, 1 single layer, 2 multi layer"),
        **_RANDOM,
    },
    "SHIMMER": {
        "shimmer_complexity": _i(16, 3, 1000, "rays per layer"),
        "shimmer_width": _f(1.0, 1.0, 100.0, "ray sharpness"),
        "shimmer_length": _f(0.5, 0.0, 1.0, "random ray length"),
        "shimmer_length_seed": _seed(),
        "shimmer_speed": _f(0.0, doc="animation only"),
        "interpolation2": Prop("enum", 0, 0, 3, "ray profile curve"),
        **_COMPLETION,
    },
    "RING": dict(_RING),
    "HOOP": dict(_RING),
    "IRIS": {
        "iris_count": _i(6, 3, 200, "sides"),
        "iris_roundness": _f(1.5, 0.5, 5.0, "0.5 sharp polygon .. 5 circle"),
        "iris_blades": _f(0.0, -0.5, 0.5, "edge curvature: > 0 bows edges out, < 0 in"),
        "iris_feather": _f(0.1, 0.0, 1.0, "soft edge width, fraction of the radius"),
        "iris_outline_thikness": _f(0.0, 0.0, 1.0, "outline width (1 = a quarter of the radius)"),
        "iris_outline_opacity": _f(0.0, 0.0, 1.0, "outline brightness added to the rim"),
        "iris_rings_count": _i(8, 0, 100, "concentric inner rings"),
        "iris_rings_opacity": _f(0.0, 0.0, 1.0, "brightness of the inner rings"),
        **_SPECTRUM,
        **_COMPLETION,
    },
    "CAUSTIC": {
        "caustic_shape": _f(0.5, 0.0, 1.0, "0 circle .. 1 X"),
        "caustic_thikness": _f(0.1, 0.0, 1.0, "outline width"),
        **_SPECTRUM,
    },
    "IMAGE": {
        "image": Prop("texture", ("Glow.jpg",)),
        "fade_distance": _f(0.0, 0.0, 100.0, "fade past the centre along the axis, units; 0 = off"),
        "feather": _f(1.0, 0.0, 100.0, "edge blur, percent of the texture width"),
    },
    "LENS_DIRT": {
        "image": Prop("texture", ("Lens_Dirt_1.png",)),
        "mask_size": _f(1.0, 0.0, 100.0, "radius of the fully lit area around the light, units"),
        "mask_feather": _f(5.0, 0.0, 100.0, "soft fade beyond mask_size, units"),
    },
}

# Defaults that differ per type when an element is added in the add-on.
TYPE_DEFAULTS: dict[str, dict[str, Any]] = {
    "STREAKS": {"scale_x": 8.0, "scale_y": 0.4, "light_falloff": 2.0},
    "GHOSTS": {"scale_x": 0.15, "scale_y": 0.15, "position": 1.25, "intensity": 0.1},
    "GLOW": {"light_falloff": 2.0},
    "CAUSTIC": {"scale_x": 0.05, "scale_y": 0.05, "position": 2.0},
    "RING": {"scale_x": 0.3, "scale_y": 0.3},
    "HOOP": {"scale_x": 2.0, "scale_y": 2.0, "position": 1.5, "rotation": 3.141592653589793,
             "circular_completion": 0.55, "completion_feather": 0.4, "ring_ray_length": 0.12},
    "IRIS": {"scale_x": 0.15, "scale_y": 0.15, "position": 1.3, "intensity": 0.1},
    "IMAGE": {"scale_x": 0.5, "scale_y": 0.5},
}

# The physically based types (diffraction starburst, lens ghosts) live in their own module.
from lfw.spec.physical_properties import PHYSICAL_DEFAULTS, PHYSICAL_SPECIAL  # noqa: E402

ELEMENT_TYPES = ELEMENT_TYPES + tuple(PHYSICAL_SPECIAL)
SPECIAL.update(PHYSICAL_SPECIAL)
TYPE_DEFAULTS.update(PHYSICAL_DEFAULTS)

# The types that model a real camera's flare (light source, veiling glare, smudge streaks).
from lfw.spec.real_properties import REAL_DEFAULTS, REAL_SPECIAL  # noqa: E402

ELEMENT_TYPES = ELEMENT_TYPES + tuple(REAL_SPECIAL)
SPECIAL.update(REAL_SPECIAL)
TYPE_DEFAULTS.update(REAL_DEFAULTS)

# Labels and add-on properties that the renderer accepts and ignores.
LABELS = ("name", "ui_name", "type", "flare")

GLOBAL = {
    "color": Prop("color", WHITE, doc="global flare colour"),
    "scale": _f(1.0, 0.0, 100.0, "global scale"),
    "intensity": _f(1.0, 0.0, 10000.0, "global intensity"),
    "detect_borders": _b(1, "fade the flare when the light leaves the frame"),
    "border_distance": _f(0.25, 0.0, 100.0, "units beyond the border where the flare reaches zero"),
}


def element_props(element_type: str) -> dict[str, Prop]:
    """All properties of one element type (common + special), with type defaults."""
    props = {**COMMON, **SPECIAL[element_type]}
    for name, value in TYPE_DEFAULTS.get(element_type, {}).items():
        p = props[name]
        props[name] = Prop(p.kind, value, p.lo, p.hi, p.doc)
    return props


ALL_ELEMENT_PROPERTY_NAMES = frozenset(
    n for t in ELEMENT_TYPES for n in element_props(t)
) | frozenset(LABELS)
