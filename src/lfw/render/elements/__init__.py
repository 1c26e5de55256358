"""The table of element types, built from one module per type.

Each module defines ``render(element: dict, ctx: FlareContext, canvas: Canvas)``,
which adds the element's linear light into the canvas, and ``COMPONENT``: which
part of a real flare it models, one of :data:`COMPONENTS` —

* ``source``: the light itself (its clipped core and bloom);
* ``scattering``: light scattered around the source (glare, streaks, starburst);
* ``reflective``: light reflected between lens surfaces (ghosts).

Adding a type is one new module and one line in :data:`ELEMENT_MODULES`.
"""
from lfw.render.elements import (
    caustic, diffraction, ghosts, glow, hoop, image, iris, lens_dirt, lens_ghosts, light_source, ring, scatter_streak,
    shimmer, streaks, veiling_glare,
)

COMPONENTS = ("source", "scattering", "reflective")

ELEMENT_MODULES = {
    "GLOW": glow,
    "STREAKS": streaks,
    "GHOSTS": ghosts,
    "RING": ring,
    "SHIMMER": shimmer,
    "HOOP": hoop,
    "IRIS": iris,
    "CAUSTIC": caustic,
    "IMAGE": image,
    "LENS_DIRT": lens_dirt,
    # physically based
    "DIFFRACTION": diffraction,
    "LENS_GHOSTS": lens_ghosts,
    # a real camera's flare
    "LIGHT_SOURCE": light_source,
    "VEILING_GLARE": veiling_glare,
    "SCATTER_STREAK": scatter_streak,
}

ELEMENT_RENDERERS = {name: module.render for name, module in ELEMENT_MODULES.items()}
ELEMENT_COMPONENTS = {name: module.COMPONENT for name, module in ELEMENT_MODULES.items()}
assert set(ELEMENT_COMPONENTS.values()) <= set(COMPONENTS), ELEMENT_COMPONENTS
