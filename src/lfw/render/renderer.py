"""The flare renderer: a pure function of spec, size and light position."""
from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace

import numpy as np

from lfw.errors import SpecError
from lfw.io.limits import check_output_size
from lfw.render.canvas import Canvas
from lfw.render.context import FlareContext, border_fade
from lfw.render.elements import COMPONENTS, ELEMENT_COMPONENTS, ELEMENT_RENDERERS
from lfw.render.frame import Frame
from lfw.render.protocol import ConcreteSpec
from lfw.workspace import Workspace


def render_flare(spec: ConcreteSpec, width: int, height: int, light_px: tuple[float, float], *,
                 workspace: Workspace | None = None) -> np.ndarray:
    """Render one flare.

    Parameters
    ----------
    spec : concrete :class:`FlareSpec` (no ranges; see ``sample_spec``).
    width, height : image size in pixels.
    light_px : light position, continuous pixels (column, row); may lie
        outside the frame.
    workspace : optional :class:`lfw.workspace.Workspace` for the work arrays
        of the last pass (a caller rendering many flares of one size keeps one
        and saves their page faults); the returned layer is always a fresh array.

    Returns
    -------
    float32 array (height, width, 3): linear-light HDR flare layer, >= 0.
    """
    return render_flares([(spec, light_px)], width, height, workspace=workspace)


def render_flares(flares: Sequence[tuple[ConcreteSpec, tuple[float, float]]], width: int, height: int, *,
                  workspace: Workspace | None = None) -> np.ndarray:
    """Several flares (each a concrete spec and its light position) added together
    (``workspace``: as for :func:`render_flare`)."""
    out = render_canvas(flares, width, height, workspace).result()
    if not np.isfinite(out).all():  # finite levels can still overflow when added
        raise SpecError([_non_finite_culprit(flares, Frame(int(width), int(height)))])
    return out


def render_canvas(flares: Sequence[tuple[ConcreteSpec, tuple[float, float]]], width: int, height: int,
                  workspace: Workspace | None = None) -> Canvas:
    """The flares drawn into a :class:`Canvas`, before the last pass: then
    ``result()`` (float32 layer), ``composite_onto(image)`` or ``encode_srgb8()``
    (their work arrays from ``workspace``, see :mod:`lfw.workspace`).
    SpecError (naming the element) when any level holds NaN or infinity."""
    if width <= 0 or height <= 0:
        raise ValueError(f"image size must be positive, got {width}x{height}")
    check_output_size(width, height)
    frame = Frame(int(width), int(height))
    canvas = Canvas(frame, workspace=workspace)
    for spec, light_px in flares:
        check_light(light_px)
        _render_into(canvas, spec, frame, light_px)
    if not canvas.finite():  # last line of defence: validation bounds every number so kernels stay finite
        raise SpecError([_non_finite_culprit(flares, frame)])
    return canvas


def check_light(light_px) -> None:
    """ValueError unless ``light_px`` is two finite pixel coordinates within
    +-:data:`~lfw.origins.MAX_ORIGIN_PX` (the bound ``--origin`` has: a light
    farther out casts nothing into any frame, and the kernels stay finite)."""
    from lfw.origins import MAX_ORIGIN_PX
    try:
        x, y = float(light_px[0]), float(light_px[1])
    except (TypeError, ValueError, IndexError, OverflowError):
        raise ValueError(f"light position must be two pixel coordinates (column, row), got {light_px!r}") from None
    if not (abs(x) <= MAX_ORIGIN_PX and abs(y) <= MAX_ORIGIN_PX):  # also refuses NaN and infinity
        raise ValueError(f"light position must be two finite pixel coordinates within +-{MAX_ORIGIN_PX:g}, "
                         f"got ({x!r}, {y!r})")


def _non_finite_culprit(flares, frame: Frame) -> str:
    """Which element rendered NaN or infinity (rendered again one by one; only on this failure path)."""
    for k, (spec, light_px) in enumerate(flares):
        for i, element in enumerate(spec.elements):
            canvas = Canvas(frame)
            _render_into(canvas, replace(spec, elements=[element]), frame, light_px)
            if not np.isfinite(canvas.result()).all():
                where = f"light {k}: " if len(flares) > 1 else ""
                return (f"{where}elements[{i}] ({element['type']}): the renderer produced NaN or infinite "
                        "values; this is a bug in lfw's bounds, please report the spec")
    return "the renderer produced NaN or infinite values (the sum overflowed); lower the intensities"


def _context(spec: ConcreteSpec, frame: Frame, light_px) -> FlareContext:
    g = spec.globals
    return FlareContext(frame=frame, light_px=(float(light_px[0]), float(light_px[1])),
                        color=tuple(g["color"][:3]), scale=g["scale"], intensity=g["intensity"])


def light_fade(spec: ConcreteSpec, width: int, height: int, light_px: tuple[float, float]) -> float:
    """Brightness factor of a flare from its light's place: 1 inside the frame, falling
    to 0 ``border_distance`` units outside it (the add-on's border fade, ``detect_borders``)."""
    g = spec.globals
    ctx = _context(spec, Frame(int(width), int(height)), light_px)
    return border_fade(ctx, bool(g["detect_borders"]), g["border_distance"])


def render_flare_layers(spec: ConcreteSpec, width: int, height: int,
                        light_px: tuple[float, float]) -> dict[str, np.ndarray]:
    """One flare split by component: ``{"source", "scattering", "reflective"}`` ->
    float32 (height, width, 3) linear-light HDR layers, >= 0, whose sum is
    :func:`render_flare` (to float rounding). A component no element has is black."""
    return render_flares_layers([(spec, light_px)], width, height)


def render_flares_layers(flares: Sequence[tuple[ConcreteSpec, tuple[float, float]]], width: int,
                         height: int) -> dict[str, np.ndarray]:
    """Several flares added together, split by component (see :func:`render_flare_layers`).

    Each element draws into the canvas of its module's ``COMPONENT``: one
    render gives every layer, and the flare is their sum.
    """
    if width <= 0 or height <= 0:
        raise ValueError(f"image size must be positive, got {width}x{height}")
    frame = Frame(int(width), int(height))
    canvases = _ComponentCanvases(frame)
    for spec, light_px in flares:
        check_light(light_px)
        _render_into(canvases, spec, frame, light_px)
    return {name: canvases[name].result() if name in canvases.made else
            np.zeros((frame.height, frame.width, 3), np.float32) for name in COMPONENTS}


class _ComponentCanvases(dict):
    """Component -> Canvas, each made when an element first draws into it."""

    def __init__(self, frame: Frame):
        super().__init__()
        self.frame, self.made = frame, set()

    def __missing__(self, name: str) -> Canvas:
        self.made.add(name)
        canvas = self[name] = Canvas(self.frame)
        return canvas


def sum_layers(layers: dict[str, np.ndarray]) -> np.ndarray:
    """The whole flare from its layers: source + scattering + reflective, in that order."""
    total = np.add(layers[COMPONENTS[0]], layers[COMPONENTS[1]])
    for name in COMPONENTS[2:]:
        total += layers[name]
    return total


def _render_into(canvas, spec: ConcreteSpec, frame: Frame, light_px) -> None:
    """Add one flare's elements into ``canvas`` (one Canvas, or a dict component -> Canvas)."""
    g = spec.globals
    ctx = _context(spec, frame, light_px)
    fade = border_fade(ctx, bool(g["detect_borders"]), g["border_distance"])
    if fade <= 0:
        return
    if fade < 1:
        ctx = FlareContext(frame=frame, light_px=ctx.light_px, color=ctx.color,
                           scale=ctx.scale, intensity=ctx.intensity * fade)
    for element in spec.elements:
        if element.get("hide"):
            continue
        module = ELEMENT_RENDERERS.get(element["type"])
        if module is None:
            raise NotImplementedError(f"element type {element['type']} has no renderer yet")
        layout = module.layout(element, ctx)  # spec + context -> plain numbers in pixels
        if layout is not None:  # None: the element adds no light
            target = canvas[ELEMENT_COMPONENTS[element["type"]]] if isinstance(canvas, dict) else canvas
            module.draw(layout, target)  # the kernel: pixel numbers -> light in the canvas
            target.element_done()  # its patches may now be trimmed or folded: memory stays bounded
