"""The table of element types, built from one module per type.

Each module declares its type completely:

* ``layout(element: dict, ctx: FlareContext) -> <Type>Layout | None``: the
  element and the flare's context turned into plain numbers in pixels (a
  frozen dataclass: centre, extents, rotation, RGB gain, profile settings,
  the feature size that picks a canvas level); None when it adds no light;
* ``draw(layout, canvas: Canvas)``: the kernel, which adds the layout's
  linear light into the canvas and reads nothing but the layout (the canvas
  and ``_grid`` pick the level and region and accumulate);
* ``COMPONENT``: which part of a real flare it models, one of :data:`COMPONENTS` —
  ``source``: the light itself (its clipped core and bloom);
  ``scattering``: light scattered around the source (glare, streaks, starburst);
  ``reflective``: light reflected between lens surfaces (ghosts);
* ``PROPERTIES``: its own properties (:class:`lfw.render.elements._declare.Prop`);
* ``HONOURS``: the shared properties (:data:`lfw.spec.properties.COMMON`) it uses;
* optional ``DEFAULTS`` (its defaults for any of its properties) and ``NOTES``
  (per-type changes to a shared property's declaration: doc, ``needs``, ``ui``).

:mod:`lfw.spec.properties` builds the property table from these. Adding a
type is one new module and one line in :data:`ELEMENT_MODULES`; the protocol
they follow is :class:`lfw.render.protocol.ElementType` (mypy checks each module
against it), and ``layout`` receives the element's parameters
(:class:`lfw.spec.params.ElementParams`: a read-only mapping).
"""
from lfw.render.elements import (
    caustic,
    diffraction,
    ghosts,
    glow,
    hoop,
    image,
    iris,
    lens_dirt,
    lens_ghosts,
    light_source,
    ring,
    scatter_streak,
    shimmer,
    streaks,
    veiling_glare,
)
from lfw.render.protocol import ElementType

COMPONENTS = ("source", "scattering", "reflective")

ELEMENT_MODULES: dict[str, ElementType] = {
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


#: The types that render (editor, benchmarks): type -> module.
ELEMENT_RENDERERS: dict[str, ElementType] = dict(ELEMENT_MODULES)
ELEMENT_COMPONENTS = {name: module.COMPONENT for name, module in ELEMENT_MODULES.items()}
assert set(ELEMENT_COMPONENTS.values()) <= set(COMPONENTS), ELEMENT_COMPONENTS
