"""The registry: every element type is one self-describing module, and its properties are honest.

For every type and every property it declares (its own and the shared ones
it honours), rendering with the property changed changes the pixels, unless
the declaration says why not (``inert``); ``needs`` names the settings under
which a change shows (a seed needs its random amount > 0).
"""
from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import lfw.render.elements as elements_package
from lfw.color.srgb import linear_to_srgb
from lfw.optics.lens import ALIASES, builtin_lenses
from lfw.render import render_flare
from lfw.render.elements import COMPONENTS, ELEMENT_MODULES
from lfw.spec import load_spec, parse_spec, sample_spec, save_spec
from lfw.spec.properties import COMMON, ELEMENT_TYPES, HONOURS, SPECIAL, TYPE_DEFAULTS, element_props, honoured_props, shown_props
from lfw.textures import BUILTIN_TEXTURES

W, H = 96, 64
LIGHT_PX = (67.0, 22.0)  # off-centre, so position, locks and the proximity trigger show
GLOBALS = {"color": [1.0, 0.6, 0.3]}  # not white, so use_global_color shows
# per type: settings that make the default element cover a few pixels at W x H
VISIBLE = {
    "GHOSTS": {"intensity": 1.0, "scale_x": 0.4, "scale_y": 0.4},
    "IRIS": {"intensity": 1.0, "scale_x": 0.6, "scale_y": 0.6},
    "CAUSTIC": {"scale_x": 0.6, "scale_y": 0.6},
}


def render(etype: str, values: dict) -> np.ndarray:
    """The element on its own, as an 8-bit sRGB image would show it (0..255, float)."""
    template = parse_spec({**GLOBALS, "elements": [{"type": etype, **VISIBLE.get(etype, {}), **values}]}, strict=True)
    return linear_to_srgb(np.clip(render_flare(sample_spec(template, 0), W, H, LIGHT_PX), 0.0, 1.0)) * 255.0


def changed_value(name: str, prop, etype: str):
    """A value other than the default, chosen from the declaration (its slider range, labels, ...)."""
    d = prop.default
    if prop.probe is not None:
        return prop.probe
    if prop.kind in ("float", "int"):
        span = prop.ui[1] - prop.ui[0]
        step = 0.15 * span if prop.kind == "float" else max(1, round(0.15 * span))
        up = d + step
        return up if up <= min(prop.hi, prop.ui[1]) else d - step
    if prop.kind == "bool":
        return 1 - d
    if prop.kind == "enum":
        return d + 1 if d + 1 <= prop.hi else prop.lo
    if prop.kind == "color":
        return [0.2, 0.5, 1.0]
    if prop.kind == "texture":
        same_family = [t for t in BUILTIN_TEXTURES if t[:4] == d[0][:4] and t != d[0]]
        return (same_family or [t for t in BUILTIN_TEXTURES if t != d[0]])[0]
    if prop.kind == "lens":
        return next(n for n in sorted(builtin_lenses()) if n != ALIASES.get(d, d))
    raise AssertionError(f"{etype}.{name}: no rule for kind {prop.kind}")


CASES = [(t, n) for t in ELEMENT_TYPES for n in honoured_props(t)]


@pytest.mark.parametrize("etype,name", CASES, ids=[f"{t}.{n}" for t, n in CASES])
def test_every_declared_property_changes_the_pixels(etype, name):
    prop = element_props(etype)[name]
    if prop.inert:
        pytest.skip(f"{etype}.{name}: {prop.inert}")
    base = dict(prop.needs)
    before = render(etype, base)
    after = render(etype, {**base, name: changed_value(name, prop, etype)})
    assert max(before.max(), after.max()) >= 1, f"{etype} draws nothing at {base}"
    change = float(np.abs(after - before).max())
    assert change >= 1.0, (  # one level of an 8-bit image
        f"{etype}.{name} = {changed_value(name, prop, etype)!r} (default {prop.default!r}, with {base}) "
        f"changes no pixel: declare what it needs, or stop declaring it as honoured")


def test_every_module_is_in_the_table_and_declares_itself():
    assert ELEMENT_TYPES == tuple(ELEMENT_MODULES)
    folder = Path(elements_package.__file__).parent
    files = {p.stem for p in folder.glob("*.py") if not p.stem.startswith("_")}
    assert files == {m.__name__.rsplit(".", 1)[-1] for m in ELEMENT_MODULES.values()}, "a module not in the table"
    for etype, module in ELEMENT_MODULES.items():
        assert callable(module.layout) and callable(module.draw) and module.COMPONENT in COMPONENTS, etype
        assert SPECIAL[etype] == module.PROPERTIES, etype
        assert set(module.HONOURS) <= set(COMMON) and "hide" in HONOURS[etype], etype
        assert TYPE_DEFAULTS[etype] == getattr(module, "DEFAULTS", {}), etype


@pytest.mark.parametrize("etype", ELEMENT_TYPES)
def test_every_property_has_doc_bounds_and_an_editor_range(etype):
    for name, prop in element_props(etype).items():
        where = f"{etype}.{name}"
        assert prop.doc, f"{where}: no doc"
        if prop.kind in ("float", "int", "bool", "enum"):
            assert math.isfinite(prop.lo) and math.isfinite(prop.hi) and prop.lo <= prop.default <= prop.hi, where
        if prop.kind in ("float", "int"):
            assert prop.ui is not None and prop.lo <= prop.ui[0] < prop.ui[1] <= prop.hi, f"{where}: ui {prop.ui}"
        if prop.kind == "enum":
            assert len(prop.labels) == prop.hi - prop.lo + 1 and all(prop.labels), f"{where}: labels {prop.labels}"
        for needed, _value in prop.needs:
            assert needed in element_props(etype), f"{where} needs an unknown {needed}"


def test_a_spec_that_sets_properties_an_element_ignores_still_loads():
    """The paper's files set every shared key on every element: accepted, not shown."""
    template = parse_spec([{"type": "LENS_GHOSTS", "position": 0.7, "light_falloff": 2.0, "interpolation": 2},
                           {"type": "SHIMMER", "shimmer_speed": 3.0, "scale_y": 2.0}], strict=True)
    assert template.elements[0].values["position"] == 0.7
    assert "position" not in shown_props("LENS_GHOSTS") and "shimmer_speed" not in shown_props("SHIMMER")
    assert "scale_y" not in shown_props("SHIMMER")


NUMERIC = [(t, n) for t in ELEMENT_TYPES for n, p in shown_props(t).items() if p.kind in ("float", "int")]


def _slider_render(etype: str, name: str, where: float) -> np.ndarray:
    """The element with one property at ``where`` (0..1) along its slider, 48 x 32."""
    prop = element_props(etype)[name]
    value = prop.ui[0] + where * (prop.ui[1] - prop.ui[0])
    value = round(value) if prop.kind == "int" else value
    template = parse_spec({"elements": [{"type": etype, name: value}]}, strict=True)
    return render_flare(sample_spec(template, 0), 48, 32, (LIGHT_PX[0] / 2, LIGHT_PX[1] / 2))


@pytest.mark.parametrize("etype", ELEMENT_TYPES)
def test_both_ends_and_the_middle_of_every_slider_render_finite_light(etype):
    """Found DIFFRACTION's source_size leaving values of -1e-16 (a DFT filter's rounding)."""
    for name in [n for t, n in NUMERIC if t == etype]:
        for where in (0.0, 0.5, 1.0):
            flare = _slider_render(etype, name, where)
            assert np.isfinite(flare).all() and flare.min() >= 0, f"{etype}.{name} at {where} of its slider"


@settings(max_examples=60, deadline=None, derandomize=True)
@given(case=st.sampled_from(NUMERIC), where=st.floats(0.0, 1.0))
def test_any_value_on_a_slider_loads_and_renders_finite_light(case, where):
    """Whatever a slider can be set to is a valid spec and renders finite, non-negative light."""
    flare = _slider_render(*case, where)
    assert np.isfinite(flare).all() and flare.min() >= 0


def _changed_everything(etype: str) -> dict:
    """Every honoured property of a type at its changed value, with what they need."""
    values = {}
    for name, prop in honoured_props(etype).items():
        if name == "hide" or prop.inert:
            continue
        values.update(dict(prop.needs))
    for name, prop in honoured_props(etype).items():
        if name not in values and name != "hide" and not prop.inert:
            values[name] = changed_value(name, prop, etype)
    return values


@pytest.mark.parametrize("legacy", [False, True], ids=["object", "legacy"])
def test_save_and_reload_renders_identical_pixels(tmp_path, legacy):
    """``lfw convert``'s path: load a file, save it, load the copy: the same pixels."""
    source = tmp_path / "source.json"
    elements = [{"type": t, **_changed_everything(t), "intensity": 0.2} for t in ELEMENT_TYPES]
    source.write_text(json.dumps(elements if legacy else {**GLOBALS, "elements": elements}))
    template = load_spec(source, strict=True)
    copy = tmp_path / "copy.json"
    save_spec(template, copy, legacy=legacy)
    reloaded = load_spec(copy, strict=True)
    a = render_flare(sample_spec(template, 0), W, H, LIGHT_PX)
    b = render_flare(sample_spec(reloaded, 0), W, H, LIGHT_PX)
    assert a.max() > 0
    np.testing.assert_array_equal(a, b)
