"""Spec data: templates (may hold ranges) and concrete specs (no ranges)."""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any


MAX_PROBLEMS_SHOWN = 20


class SpecError(ValueError):
    """A spec is invalid. ``problems`` lists every ``path: message`` found.

    ``problems`` may also be one message (a string). The text lists at most
    :data:`MAX_PROBLEMS_SHOWN` problems (a hostile file can hold millions).
    """

    def __init__(self, problems: list[str] | str, source: str | None = None, *, warnings=()):
        self.problems = [problems] if isinstance(problems, str) else list(problems)
        self.source = source
        self.warnings = list(warnings)  # what would only have been a warning, shown with the errors
        where = f"{source}: " if source else ""
        if len(self.problems) == 1:
            text = where + self.problems[0]
        else:
            shown = self.problems[:MAX_PROBLEMS_SHOWN]
            more = len(self.problems) - len(shown)
            text = where + f"{len(self.problems)} problems:\n  " + "\n  ".join(shown)
            if more:
                text += f"\n  ... and {more} more"
        text += "".join(f"\n  warning: {w}" for w in self.warnings[:MAX_PROBLEMS_SHOWN])
        super().__init__(text)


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
    border_distance. ``elements``: full property dicts including ``type``.
    Colours are linear RGB 3-tuples; textures are names or absolute paths.
    """

    globals: dict[str, Any]
    elements: list[dict[str, Any]]

    def to_json(self) -> dict:
        def conv(v):
            return list(v) if isinstance(v, tuple) else v
        out = {k: conv(v) for k, v in self.globals.items()}
        out["elements"] = [{k: conv(v) for k, v in e.items()} for e in self.elements]
        return out
