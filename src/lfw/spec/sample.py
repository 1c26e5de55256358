"""Sampling: template + seed -> concrete spec (no ranges left).

Each property draws from its own stream, keyed by (seed, element index,
property name), so adding a range to one property, or an element after
another, never changes the draws of the rest.
"""
from __future__ import annotations

import zlib

import numpy as np

from lfw.spec.model import FlareSpec, FlareTemplate
from lfw.spec.parse import resolve_texture_path
from lfw.spec.properties import GLOBAL, element_props
from lfw.spec.values import HSV, RGB, is_random, sample_value

_GLOBAL_SLOT = 1 << 20


def _stream(seed: int, slot: int, name: str) -> np.random.Generator:
    return np.random.default_rng([seed & 0xFFFFFFFFFFFFFFFF, slot, zlib.crc32(name.encode())])


def _concrete(value, seed, slot, name):
    if is_random(value):
        return sample_value(value, _stream(seed, slot, name))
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
    or absolute paths of user images.
    """
    from lfw.textures import is_builtin_texture

    seed = int(seed)
    g = {}
    for name, prop in GLOBAL.items():
        value = template.globals.get(name)
        g[name] = _default(prop) if value is None else _concrete(value, seed, _GLOBAL_SLOT, name)
    elements = []
    for index, element in enumerate(template.elements):
        props = element_props(element.type)
        out = {"type": element.type}
        for label in ("name", "ui_name"):
            if label in element.extras:
                out[label] = element.extras[label]
        for name, prop in props.items():
            value = element.values.get(name)
            v = _default(prop) if value is None else _concrete(value, seed, index, name)
            if prop.kind == "texture":
                if isinstance(v, tuple):
                    v = v[0]
                if not is_builtin_texture(v):
                    resolved = resolve_texture_path(v, template.base_dir)
                    v = str(resolved) if resolved else v
            if prop.kind == "lens":
                resolved = resolve_texture_path(v, template.base_dir) if template.base_dir else None
                v = str(resolved) if resolved else v
            if prop.kind == "float":
                v = float(v)
            out[name] = v
        elements.append(out)
    return FlareSpec(globals=g, elements=elements)


def sample_seed(root_seed: int, key) -> int:
    """Per-sample seed from the run's root seed and a sample key (int or str)."""
    if isinstance(key, str):
        key = zlib.crc32(key.encode("utf-8"))
    state = np.random.SeedSequence([int(root_seed) & 0xFFFFFFFFFFFFFFFF, int(key)]).generate_state(2, np.uint32)
    return int(state[0]) << 32 | int(state[1])
