"""Sampling: template + seed -> concrete spec (no ranges left).

Each property draws from its own stream, keyed by (seed, element index,
property name), so adding a range to one property, or an element after
another, never changes the draws of the rest.
"""
from __future__ import annotations

import zlib
from collections.abc import Mapping
from typing import Any

import numpy as np

from lfw.spec.model import FlareSpec, FlareTemplate
from lfw.spec.params import element_params
from lfw.spec.parse import resolve_texture_path
from lfw.spec.properties import GLOBAL, SENSOR, element_props
from lfw.spec.values import HSV, RGB, Choice, is_random, sample_value
from lfw.streams import property_stream

_GLOBAL_SLOT = 1 << 20
_SENSOR_SLOT = (1 << 20) + 1


def _concrete(value, seed, slot, name):
    if is_random(value):
        return sample_value(value, property_stream(seed, slot, name))
    if isinstance(value, RGB):
        return tuple(float(c) for c in value.components[:3])
    if isinstance(value, HSV):  # a fixed HSV colour: converted, no draws
        return sample_value(value, None)
    return value


def _default(prop):
    if prop.kind == "color":
        return tuple(float(c) for c in prop.default[:3])
    if prop.kind == "texture":
        return prop.default[0]
    return prop.default


def sample_spec(template: FlareTemplate, seed: int) -> FlareSpec:
    """Draw one concrete :class:`FlareSpec` from ``template`` with ``seed``.

    Same template and seed -> identical spec. Textures become built-in names
    or absolute paths of user images (looked up once per template, see
    :func:`resolve_paths`).
    """
    seed = int(seed)
    paths = _path_table(template)
    g = {}
    for name, prop in GLOBAL.items():
        value = template.globals.get(name)
        g[name] = _default(prop) if value is None else _concrete(value, seed, _GLOBAL_SLOT, name)
    elements: list[Mapping[str, Any]] = []
    for index, element in enumerate(template.elements):
        props = element_props(element.type)
        out = {"type": element.type}
        for label in ("name", "ui_name"):
            if label in element.extras:
                out[label] = element.extras[label]
        for name, prop in props.items():
            value = element.values.get(name)
            v = _default(prop) if value is None else _concrete(value, seed, index, name)
            if prop.kind == "texture" and isinstance(v, tuple):
                v = v[0]
            if prop.kind in ("texture", "lens") and isinstance(v, str):
                v = _resolved(paths, (prop.kind, v), template.base_dir) or v
            if prop.kind == "float":
                v = float(v)
            out[name] = v
        elements.append(element_params(out))
    return FlareSpec(globals=g, elements=elements)


def sample_sensor_values(template: FlareTemplate, seed: int) -> dict:
    """The sensor settings (:data:`lfw.spec.properties.SENSOR`) of a sample drawn with ``seed``
    (its sample seed: one sensor per sample, whatever its number of lights); each range
    draws from its own property stream. :func:`lfw.sensor.sensor_from_values` makes the model."""
    seed = int(seed)
    out = {}
    for name, prop in SENSOR.items():
        value = template.globals.get(name)
        v = _default(prop) if value is None else _concrete(value, seed, _SENSOR_SLOT, name)
        out[name] = float(v) if prop.kind == "float" else v
    return out


_PATHS_ATTR = "_resolved_paths"


def resolve_paths(template: FlareTemplate) -> dict:
    """(kind, path as written) -> absolute path (None: not found, kept as written) for every
    user texture and lens file the template can draw (choices included): looked up on disk
    once and kept on the template, so drawing samples reads no folder. A value added to
    the template later is looked up when first drawn."""
    table = _path_table(template)
    for key in _path_values(template):
        _resolved(table, key, template.base_dir)
    return table


def _path_table(template: FlareTemplate) -> dict:
    table = template.__dict__.get(_PATHS_ATTR)
    if table is None:
        table = template.__dict__[_PATHS_ATTR] = {}
    return table


def _resolved(table: dict, key: tuple, base_dir) -> str | None:
    if key not in table:
        from lfw.textures import is_builtin_texture
        kind, raw = key
        builtin = kind == "texture" and is_builtin_texture(raw)
        found = None if builtin or (kind == "lens" and base_dir is None) else resolve_texture_path(raw, base_dir)
        table[key] = str(found) if found else None
    return table[key]


def _path_values(template: FlareTemplate) -> set[tuple[str, str]]:
    """(kind, string) of every texture / lens value an element of ``template`` may take."""
    out: set[tuple[str, str]] = set()
    for element in template.elements:
        props = element_props(element.type)
        for name, value in element.values.items():
            prop = props.get(name)
            if prop is not None and prop.kind in ("texture", "lens"):
                out.update((prop.kind, v) for v in _strings(value))
    return out


def _strings(value):
    if isinstance(value, str):
        yield value
    elif isinstance(value, tuple) and value and isinstance(value[0], str):
        yield value[0]
    elif isinstance(value, Choice):
        for option in value.options:
            yield from _strings(option)


def sample_seed(root_seed: int, key) -> int:
    """Per-sample seed from the run's root seed and a sample key (int or str)."""
    if isinstance(key, str):
        key = zlib.crc32(key.encode("utf-8"))
    state = np.random.SeedSequence([int(root_seed) & 0xFFFFFFFFFFFFFFFF, int(key)]).generate_state(2, np.uint32)
    return int(state[0]) << 32 | int(state[1])
