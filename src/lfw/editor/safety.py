"""Validation of specs coming from the browser, and the texture allow-list.

A spec from the browser goes through the same ``parse_spec`` as the CLI, but
first every texture reference is checked: only built-in names, files in the
server's upload folder, or the user textures named in the spec given on the
command line are allowed. No other path is ever touched (not even a stat).
"""
from __future__ import annotations

import os
import re
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from lfw.spec import FlareTemplate, SpecError, parse_spec
from lfw.spec.properties import ELEMENT_TYPES, element_props
from lfw.spec.values import Choice
from lfw.textures import is_builtin_texture

UPLOAD_NAME = re.compile(r"^upload-[0-9a-f]{16}\.png$")
_PATH = re.compile(r"^[A-Za-z_][\w\[\]().]*(?: \([A-Z_]+\)[\w\[\]().]*)?(?: \([a-z, ]+\))?$")


def split_problem(text: str) -> dict:
    """``"path: message"`` -> ``{"path", "message"}`` (path "" when there is none)."""
    head, sep, tail = text.partition(": ")
    if sep and _PATH.match(head):
        return {"path": head, "message": tail}
    return {"path": "", "message": text}


class TexturePolicy:
    """Which texture references a browser spec may use."""

    def __init__(self, upload_dir: Path, trusted: dict[str, Path] | None = None):
        self.upload_dir = Path(os.path.realpath(upload_dir))
        self.trusted = dict(trusted or {})

    def upload_path(self, digest: str) -> Path:
        return self.upload_dir / f"upload-{digest}.png"

    def uploads(self) -> list[str]:
        """Server paths of the uploaded textures, oldest first."""
        files = [p for p in self.upload_dir.iterdir() if UPLOAD_NAME.match(p.name) and p.is_file()]
        return [str(p) for p in sorted(files, key=lambda p: p.stat().st_mtime)]

    def problem(self, name: Any) -> str | None:
        """Why ``name`` is refused, or None if it is allowed."""
        if not isinstance(name, str):
            return None  # parse_spec reports the wrong type
        if is_builtin_texture(name) or name in self.trusted:
            return None
        if "\x00" not in name and os.path.isabs(name):
            base = os.path.basename(name)
            if (UPLOAD_NAME.match(base) and name == str(self.upload_dir / base)
                    and os.path.realpath(name) == name and os.path.isfile(name)):
                return None
        return (f"texture {name!r} is not allowed here: use a built-in texture or upload the image "
                "(the editor reads no other files)")

    def resolve(self, name: str) -> str | None:
        """A texture name usable with ``load_texture``, or None if refused."""
        if self.problem(name) is not None:
            return None
        if name in self.trusted:
            return str(self.trusted[name])
        return name


def trusted_textures(template: FlareTemplate) -> dict[str, Path]:
    """User texture names of the command-line spec -> their resolved files."""
    from lfw.spec.parse import resolve_texture_path
    out = {}
    for element in template.elements:
        for key, prop in element_props(element.type).items():
            if prop.kind != "texture" or key not in element.values:
                continue
            for name in _names(element.values[key]):
                if not is_builtin_texture(name):
                    path = resolve_texture_path(name, template.base_dir)
                    if path is not None:
                        out[name] = path
    return out


def is_builtin_lens(name: str) -> bool:
    """A built-in lens name or alias (never a path)."""
    from lfw.optics.lens import ALIASES, builtin_lenses
    return name in builtin_lenses() or name.lower() in ALIASES


def _names(value) -> Iterator[str]:
    if isinstance(value, str):
        yield value
    elif isinstance(value, (tuple, list)):
        for v in value:
            yield from _names(v)
    elif isinstance(value, Choice):
        yield from _names(value.options)
    elif isinstance(value, dict) and set(value) == {"choice"}:
        yield from _names(value["choice"])


def texture_problems(data: Any, policy: TexturePolicy) -> list[str]:
    """Problems (``path: message``) for every refused texture in raw spec JSON."""
    elements = data if isinstance(data, list) else data.get("elements") if isinstance(data, dict) else None
    if not isinstance(elements, list):
        return []
    problems = []
    for index, raw in enumerate(elements):
        etype = raw.get("type") if isinstance(raw, dict) else None
        if not isinstance(etype, str) or etype.upper() not in ELEMENT_TYPES:
            continue
        etype = etype.upper()
        for key, prop in element_props(etype).items():
            if prop.kind == "texture" and key in raw:
                for name in _names(raw[key]):
                    why = policy.problem(name)
                    if why:
                        problems.append(f"elements[{index}] ({etype}).{key}: {why}")
            if prop.kind == "lens" and key in raw:
                for name in _names(raw[key]):
                    if isinstance(name, str) and not is_builtin_lens(name):
                        problems.append(f"elements[{index}] ({etype}).{key}: lens {name!r} is not allowed here: "
                                        "use a built-in lens (the editor reads no other files)")
    return problems


def validate_browser_spec(data: Any, policy: TexturePolicy, base_dir: Path | None = None) -> FlareTemplate:
    """Raw spec JSON from the browser -> template; :class:`SpecError` if invalid or unsafe."""
    problems = texture_problems(data, policy)
    if problems:
        raise SpecError(problems, "spec")
    return parse_spec(data, source=None, base_dir=base_dir)
