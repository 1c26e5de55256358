"""Spec data: templates (may hold ranges) and concrete specs (no ranges)."""
from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from lfw.errors import MAX_PROBLEMS_SHOWN, SpecError  # noqa: F401 - the spec's error, re-exported


@dataclass
class ElementTemplate:
    """One element as written: its type, parsed values, and kept labels.

    ``values`` holds only the properties the file set (template values);
    ``extras`` holds labels and unknown keys verbatim; ``order`` the file's
    key order, so saving writes the element back as it was.
    """

    type: str
    values: dict[str, Any] = field(default_factory=dict)
    extras: dict[str, Any] = field(default_factory=dict)
    order: list[str] = field(default_factory=list)


@dataclass
class FlareTemplate:
    """A flare spec as loaded: global settings and elements, ranges allowed."""

    elements: list[ElementTemplate]
    globals: dict[str, Any] = field(default_factory=dict)
    global_order: list[str] = field(default_factory=list)
    source: str | None = None
    base_dir: Path | None = None
    legacy: bool = False
    warnings: list[str] = field(default_factory=list)

    @property
    def is_random(self) -> bool:
        from lfw.spec.values import is_random
        return any(is_random(v) for v in self.globals.values()) or any(
            is_random(v) for e in self.elements for v in e.values.values())


@dataclass
class FlareSpec:
    """A concrete flare: every property of every element has one value.

    ``globals``: color (linear RGB tuple), scale, intensity, detect_borders,
    border_distance. ``elements``: every property of each, with ``type``:
    :class:`lfw.spec.params.ElementParams` (frozen, typed, a read-only mapping) from
    :func:`lfw.spec.sample_spec`, or plain dicts.
    Colours are linear RGB 3-tuples; textures are names or absolute paths.
    """

    globals: dict[str, Any]
    elements: list[Mapping[str, Any]]

    def to_json(self) -> dict:
        def conv(v):
            return list(v) if isinstance(v, tuple) else v
        out = {k: conv(v) for k, v in self.globals.items()}
        out["elements"] = [{k: conv(v) for k, v in e.items()} for e in self.elements]
        return out
