"""Every element type is a layout step (spec + context -> plain pixel numbers) and a pure kernel.

``module.layout(el, ctx)`` returns a frozen dataclass of numbers, tuples,
strings and small arrays (or None when the element adds no light), and
``module.draw(layout, canvas)`` draws from that layout alone.
"""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from lfw.render import render_flare
from lfw.render.canvas import Canvas
from lfw.render.context import FlareContext
from lfw.render.elements import ELEMENT_MODULES
from lfw.render.frame import Frame
from lfw.spec import parse_spec, sample_spec

W, H = 160, 96
LIGHT_PX = (112.0, 28.0)  # off-centre, inside the frame (no border fade)
GLOBAL_COLOUR = (1.0, 0.6, 0.3)
# per type: settings that make the element clearly visible at W x H
VISIBLE = {
    "GHOSTS": {"intensity": 1.0, "scale_x": 0.4, "scale_y": 0.4, "ghosts_chroma": 0.2},
    "IRIS": {"intensity": 1.0, "scale_x": 0.6, "scale_y": 0.6},
    "CAUSTIC": {"scale_x": 0.6, "scale_y": 0.6},
    "IMAGE": {"fade_distance": 0.4, "position": 0.5},
}
TYPES = list(ELEMENT_MODULES)
PLAIN = (bool, int, float, str, np.integer, np.floating)


def element(etype: str, **values) -> dict:
    template = parse_spec({"color": list(GLOBAL_COLOUR),
                           "elements": [{"type": etype, **VISIBLE.get(etype, {}), **values}]}, strict=True)
    return sample_spec(template, 0).elements[0]


def context(light_px=LIGHT_PX, w=W, h=H) -> FlareContext:
    return FlareContext(frame=Frame(w, h), light_px=light_px, color=GLOBAL_COLOUR, scale=1.0, intensity=1.0)


def drawn(etype: str, layout, w=W, h=H) -> np.ndarray:
    canvas = Canvas(Frame(w, h))
    ELEMENT_MODULES[etype].draw(layout, canvas)
    return canvas.result()


def plain_fields(value, where: str) -> None:
    """Numbers, strings, arrays of numbers, tuples of those, or nested frozen layouts (sprites)."""
    if dataclasses.is_dataclass(value):
        assert type(value).__dataclass_params__.frozen, f"{where}: {type(value).__name__} is not frozen"
        for field in dataclasses.fields(value):
            plain_fields(getattr(value, field.name), f"{where}.{field.name}")
    elif isinstance(value, tuple):
        for k, item in enumerate(value):
            plain_fields(item, f"{where}[{k}]")
    elif isinstance(value, np.ndarray):
        assert value.dtype.kind in "biuf" and value.size <= 4096, f"{where}: array {value.dtype} {value.shape}"
    else:
        assert isinstance(value, PLAIN), f"{where}: {type(value).__name__} is not a plain number or string"


@pytest.mark.parametrize("etype", TYPES)
def test_layout_is_a_frozen_dataclass_of_plain_numbers(etype):
    layout = ELEMENT_MODULES[etype].layout(element(etype), context())
    assert layout is not None, f"{etype} lays out nothing at its visible settings"
    assert dataclasses.is_dataclass(layout) and type(layout).__module__.startswith("lfw.render"), etype
    plain_fields(layout, etype)
    first = dataclasses.fields(layout)[0].name
    with pytest.raises(dataclasses.FrozenInstanceError):
        setattr(layout, first, None)


@pytest.mark.parametrize("etype", TYPES)
def test_draw_reads_only_the_layout_and_is_pure(etype):
    el = dict(element(etype))  # a plain, clearable copy of the sampled (frozen) parameters
    ctx = context()
    layout = ELEMENT_MODULES[etype].layout(el, ctx)
    kept = {f.name: np.copy(v) if isinstance(v := getattr(layout, f.name), np.ndarray) else v
            for f in dataclasses.fields(layout)}
    el.clear()  # the layout holds no reference to the spec
    first, second = drawn(etype, layout), drawn(etype, layout)
    assert first.max() > 0, f"{etype} draws no light"
    assert np.array_equal(first, second), f"{etype}: the same layout drew different pixels"
    for name, value in kept.items():  # drawing changes nothing in the layout
        assert np.array_equal(getattr(layout, name), value) if isinstance(value, np.ndarray) \
            else getattr(layout, name) == value, f"{etype}.{name} changed while drawing"


@pytest.mark.parametrize("etype", TYPES)
def test_layout_then_draw_is_what_the_renderer_draws(etype):
    el = element(etype)
    spec = sample_spec(parse_spec({"color": list(GLOBAL_COLOUR),
                                   "elements": [{"type": etype, **VISIBLE.get(etype, {})}]}, strict=True), 0)
    layout = ELEMENT_MODULES[etype].layout(el, context())
    assert np.array_equal(drawn(etype, layout), render_flare(spec, W, H, LIGHT_PX))


@pytest.mark.parametrize("etype", TYPES)
def test_an_element_without_light_has_no_layout(etype):
    assert ELEMENT_MODULES[etype].layout(element(etype, intensity=0.0), context()) is None
    assert ELEMENT_MODULES[etype].layout(element(etype), FlareContext(
        frame=Frame(W, H), light_px=LIGHT_PX, color=GLOBAL_COLOUR, scale=1.0, intensity=0.0)) is None


@pytest.mark.parametrize("etype", [t for t in TYPES if t not in ("LENS_GHOSTS", "VEILING_GLARE")])
def test_an_element_far_off_the_frame_draws_no_light(etype):
    """Placed 40 units outside the frame (LENS_GHOSTS follow the optics; VEILING_GLARE has no edge)."""
    far = element(etype, location_x=40.0, location_y=-40.0, position=0.0)
    layout = ELEMENT_MODULES[etype].layout(far, context())
    assert layout is None or not drawn(etype, layout).any()


def draw_all(layouts, w, h) -> np.ndarray:
    canvas = Canvas(Frame(w, h))
    for etype, layout in layouts:
        if layout is not None:
            ELEMENT_MODULES[etype].draw(layout, canvas)
    return canvas.result()


@pytest.mark.parametrize("etype", TYPES)
def test_an_element_off_the_frame_changes_no_pixel_of_the_others(etype):
    """A wide glow (a coarse canvas level) and a thin ring (full resolution) render the
    same bytes with or without an element far outside the frame, which makes no level."""
    w, h = 480, 288  # large enough for every canvas level (1 .. 8)
    ctx = context(light_px=(336.0, 84.0), w=w, h=h)
    scene = [("GLOW", ELEMENT_MODULES["GLOW"].layout(element("GLOW", scale_x=2.0, scale_y=2.0), ctx)),
             ("RING", ELEMENT_MODULES["RING"].layout(element("RING", scale_x=0.5, scale_y=0.5,
                                                             ring_ray_length=0.05), ctx))]
    far = ELEMENT_MODULES[etype].layout(element(etype, location_x=40.0, location_y=-40.0, position=0.0), ctx)
    if far is not None and drawn(etype, far, w, h).any():
        pytest.skip(f"{etype} reaches the frame from anywhere")
    for where in (0, 1, 2):
        with_far = scene[:where] + [(etype, far)] + scene[where:]
        assert np.array_equal(draw_all(with_far, w, h), draw_all(scene, w, h))


# compact settings (the element stays well inside the frame, so a move crops nothing)
COMPACT = {
    "GLOW": {"scale_x": 0.6, "scale_y": 0.3, "rotation": 0.4},
    "RING": {"scale_x": 0.8, "scale_y": 0.6, "rotation": 0.3},
    "IRIS": {"scale_x": 0.8, "scale_y": 0.8, "rotation": 0.2, "iris_outline_opacity": 0.5,
             "iris_outline_thikness": 0.5},
    "CAUSTIC": {"scale_x": 0.8, "scale_y": 0.8, "use_spectrum": 1.0},
    "SHIMMER": {"scale_x": 1.0},
    "HOOP": {"scale_x": 0.8, "scale_y": 0.8},
    "IMAGE": {"scale_x": 0.6, "scale_y": 0.4, "rotation": 0.5},
}


@pytest.mark.parametrize("etype", list(COMPACT))
def test_a_layout_moved_by_whole_samples_draws_the_same_pixels_moved(etype):
    el = element(etype, position=0.0, **COMPACT[etype])
    layout = ELEMENT_MODULES[etype].layout(el, context(light_px=(64.0, 40.0)))
    dx, dy = 24, 16  # whole samples of every canvas level (1, 2, 4, 8)
    moved = dataclasses.replace(layout, center=(layout.center[0] + dx, layout.center[1] + dy))
    before, after = drawn(etype, layout), drawn(etype, moved)
    assert before.max() > 0 and not before[:, -dx:].any() and not before[-dy:, :].any(), "the element is cropped"
    np.testing.assert_allclose(after[dy:, dx:], before[:H - dy, :W - dx], rtol=1e-6, atol=1e-7)
    assert not after[:dy].any() and not after[:, :dx].any()
