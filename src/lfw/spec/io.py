"""Load and save spec files (legacy list or canonical object form)."""
from __future__ import annotations

import json
import os
from itertools import islice
from pathlib import Path
from typing import Any

from lfw.io.textfiles import read_text_file
from lfw.spec.model import ElementTemplate, FlareTemplate, SpecError
from lfw.spec.parse import MAX_DEPTH, parse_spec
from lfw.spec.values import HSV, RGB, Choice, RandInt, Uniform, to_json

FORMAT_TAG = "lfw-spec/1"


def load_spec(name_or_path: str | os.PathLike, *, strict: bool = False) -> FlareTemplate:
    """A spec file path, or a built-in preset name -> :class:`FlareTemplate`.

    Only regular files of at most 16 MB are read (see :mod:`lfw.spec.files`).
    """
    from lfw.presets import preset_path
    path = Path(name_or_path)
    if not _exists(path):
        preset = preset_path(str(name_or_path)) if _plain_name(str(name_or_path)) else None
        if preset is None:
            raise SpecError([_not_found_message(path)], _short(str(name_or_path)))
        path = preset
    text = read_text_file(path, what="spec")
    return loads_spec(text, source=str(path), base_dir=path.resolve().parent, strict=strict)


def _exists(path: Path) -> bool:
    try:
        return os.path.lexists(path)
    except (OSError, ValueError):  # a name too long or with a NUL byte
        return False


def _plain_name(name: str) -> bool:
    return 0 < len(name) <= 100 and "\0" not in name


def _short(name: str, limit: int = 200) -> str:
    return name if len(name) <= limit else name[:limit - 3] + "..."


def _not_found_message(path: Path) -> str:
    """'no such file' with the closest preset or sibling spec file, and the preset list."""
    from lfw.presets import preset_names
    from lfw.suggest import closest
    names = preset_names()
    if not _plain_name(path.name):  # a hostile name: no hints (and no file-system look-ups with it)
        return f"no such file, and not a preset name (presets: {', '.join(names)})"
    siblings = []
    try:
        if path.parent.is_dir():  # a misspelt file name next to real ones (first 1000 looked at)
            siblings = [p.stem for p in islice(path.parent.glob("*.json"), 1000)]
    except (OSError, ValueError):
        pass
    stem = path.name[:-5] if path.name.endswith(".json") else path.name
    sibling = closest(stem, siblings)
    match = str(path.parent / f"{sibling}.json") if sibling else closest(stem, names)
    hint = f"; did you mean {match}?" if match else ""
    return f"no such file, and not a preset name{hint} (presets: {', '.join(names)})"


def loads_spec(text: str, *, source: str | None = None, base_dir: Path | None = None,
               strict: bool = False) -> FlareTemplate:
    """Spec JSON text -> template; malformed JSON names line and column."""
    return parse_spec(decode_json(text, source), source=source, base_dir=base_dir, strict=strict)


def decode_json(text: str, source: str | None = None):
    """JSON text -> data; any failure (malformed, nested too deeply, a 5000-digit number) is a SpecError."""
    try:
        return json.loads(text)
    except json.JSONDecodeError as exc:
        raise SpecError([f"malformed JSON at line {exc.lineno}, column {exc.colno}: {exc.msg}"], source) from None
    except RecursionError:
        raise SpecError([f"nested too deeply (lists and objects inside each other; at most {MAX_DEPTH} levels)"],
                        source) from None
    except ValueError as exc:  # e.g. an integer literal of more than 4300 digits
        raise SpecError([f"malformed JSON: {exc}"], source) from None


def template_to_json(template: FlareTemplate, *, legacy: bool = False):
    """Template -> JSON data: canonical object form, or the paper's list form."""
    elements = [_element_json(e, legacy, i) for i, e in enumerate(template.elements)]
    if legacy:
        if template.globals:
            raise SpecError([f"global settings ({', '.join(template.globals)}) cannot be written "
                             "in the legacy list form; save the object form instead"], template.source)
        return elements
    out: dict[str, Any] = {"format": FORMAT_TAG}
    for key in template.global_order or list(template.globals):
        out[key] = to_json(template.globals[key])
    out["elements"] = elements
    return out


def _element_json(element: ElementTemplate, legacy: bool, index: int = 0) -> dict:
    out = {}
    keys = list(element.order) + [k for k in element.values if k not in element.order]
    if "type" not in keys:
        keys.insert(0, "type")
    for key in keys:
        if key == "type":
            out["type"] = element.extras.get("type", element.type)
        elif key in element.values:
            path = f"elements[{index}] ({element.type}).{key}"
            out[key] = _legacy_value(element.values[key], key, path) if legacy else to_json(element.values[key])
        elif key in element.extras:
            out[key] = element.extras[key]
    return out


def _legacy_value(value, key, path):
    if isinstance(value, (Uniform, RandInt)):
        return [value.lo, value.hi]
    if isinstance(value, Choice):
        if all(isinstance(o, str) for o in value.options):
            return list(value.options)
        raise SpecError([f"{path}: a choice of {value.options!r} has no legacy spelling; save the object form"])
    if isinstance(value, RGB):
        return [[c.lo, c.hi] if isinstance(c, Uniform) else c for c in value.components]
    if isinstance(value, HSV):
        raise SpecError([f"{path}: HSV colours have no legacy spelling; save the object form"])
    if isinstance(value, str):
        return [value] if key == "image" else value
    return to_json(value)


def dumps_spec(template: FlareTemplate, *, legacy: bool = False, short: bool = False) -> str:
    """The spec file's text, every number exactly as loaded (a reload renders the same
    bytes); ``short``: numbers stored as float32 (the add-on's files) in their shortest
    spelling, ``0.4`` for ``0.4000000059604645`` (:func:`short_floats`; the values then
    differ from the loaded ones below float32's precision, and so may the pixels)."""
    data = template_to_json(template, legacy=legacy)
    return json.dumps(short_floats(data) if short else data, indent=2) + "\n"


def short_floats(data):
    """``data`` (JSON values) with each float that is a float32 number written as the
    shortest decimal that gives that float32 back (the add-on stores float32);
    other numbers as they are."""
    if isinstance(data, float):
        import numpy as np
        single = np.float32(data)
        if np.isfinite(single) and float(single) == data:
            short = float(str(single))  # NumPy prints the shortest round-trip of a float32
            if np.float32(short) == single and len(repr(short)) < len(repr(data)):
                return short
        return data
    if isinstance(data, list):
        return [short_floats(v) for v in data]
    if isinstance(data, dict):
        return {k: short_floats(v) for k, v in data.items()}
    return data


def save_spec(template: FlareTemplate, path: str | os.PathLike, *, legacy: bool = False,
              short: bool = False) -> None:
    """Write a spec atomically (temporary file, then rename)."""
    from lfw.io.images import atomic_write_bytes
    atomic_write_bytes(Path(path), dumps_spec(template, legacy=legacy, short=short).encode("utf-8"))
