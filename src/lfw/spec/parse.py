"""Parse and validate spec JSON (the paper's legacy list or our object form).

Every problem is reported with a path that names the element index, its type
and the property, e.g. ``elements[2] (GHOSTS).ghosts_count: ...``.
"""
from __future__ import annotations

import math
import os
from pathlib import Path
from typing import Any

from lfw.spec.model import MAX_PROBLEMS_SHOWN, ElementTemplate, FlareTemplate, SpecError
from lfw.spec.properties import ELEMENT_TYPES, GLOBAL_KEYS, LABELS, MAX_ELEMENTS, Prop, element_props
from lfw.spec.values import HSV, RGB, Choice, RandInt, Uniform
from lfw.suggest import closest, did_you_mean

RANGE_KEYS = ("uniform", "randint", "choice", "hsv")
TINY = 1e-30  # floats smaller in magnitude read as 0
MAX_CHOICES = 1000  # options of one choice (textures included)
MAX_DEPTH = 32  # nesting of JSON lists/objects; a spec needs about 6 (a choice of ranges in an element)


#: Decoded pixels all the user textures of one spec may have together (each distinct file counted once).
TEXTURE_PIXEL_BUDGET = 100_000_000


class _Problems(list):
    def __init__(self):
        super().__init__()
        self.texture_pixels: dict[str, int] = {}  # user texture file -> its pixels (from the header)

    def add(self, path: str, message: str):
        self.append(f"{path}: {message}")


def parse_spec(data: Any, *, source: str | None = None, base_dir: Path | None = None,
               strict: bool = False) -> FlareTemplate:
    """JSON data (already decoded) -> validated :class:`FlareTemplate`.

    ``data`` is either the paper's legacy list of element dicts or an object
    with global settings and ``elements``. Raises :class:`SpecError` listing
    every problem (unknown properties, only ignored, ride along as its
    ``warnings``); unknown properties become one warning naming the closest
    known ones, or each an error if ``strict``.
    """
    problems = _Problems()
    unknown: list[tuple] = []  # (path, key, the known keys there)
    if exceeds_depth(data, MAX_DEPTH):
        raise SpecError([f"nested more than {MAX_DEPTH} levels deep (lists and objects inside each other)"], source)
    legacy = isinstance(data, list)
    if legacy:
        raw_elements, raw_globals = data, {}
    elif isinstance(data, dict):
        raw_elements = data.get("elements")
        raw_globals = {k: v for k, v in data.items() if k != "elements"}
        if raw_elements is None:
            problems.add("elements", "missing: a spec object needs an 'elements' list")
            raise SpecError(problems, source)
        if not isinstance(raw_elements, list):
            problems.add("elements", f"expected a list of elements, got {_show(raw_elements)}")
            raise SpecError(problems, source)
    else:
        raise SpecError([f"expected a list of elements or an object with 'elements', got {_show(data)}"], source)

    if len(raw_elements) > MAX_ELEMENTS:
        raise SpecError([f"elements: {len(raw_elements)} elements, at most {MAX_ELEMENTS} are allowed"], source)
    globals_, global_order = {}, []
    for key, raw in raw_globals.items():
        if key in ("format", "name", "description"):
            continue
        prop = GLOBAL_KEYS.get(key)
        if prop is None:
            unknown.append((key, key, GLOBAL_KEYS))
            continue
        value = parse_value(raw, prop, key, problems, base_dir)
        if value is not None:
            globals_[key] = value
            global_order.append(key)

    elements = []
    for index, raw in enumerate(raw_elements):
        element = _parse_element(raw, index, problems, unknown, base_dir)
        if element is not None:
            elements.append(element)

    if strict:  # unknown keys are errors, reported with the other problems
        problems.extend(f"{_cut(path)}: unknown property{_hint(key, known, i)} (strict: unknown properties "
                        "are errors)" for i, (path, key, known) in enumerate(unknown))
        unknown = []
    warnings = []
    if unknown:
        shown = ", ".join(_with_hint(*u) for u in unknown[:MAX_PROBLEMS_SHOWN])
        more = len(unknown) - MAX_PROBLEMS_SHOWN
        warnings.append("unknown properties ignored: " + shown + (f" ... and {more} more" if more > 0 else ""))
    if problems:
        raise SpecError(problems, source, warnings=warnings)
    warnings = [(f"{source}: " if source else "") + w for w in warnings]
    return FlareTemplate(elements=elements, globals=globals_, global_order=global_order,
                         source=source, base_dir=base_dir, legacy=legacy, warnings=warnings)


def exceeds_depth(data: Any, limit: int) -> bool:
    """True if lists/objects nest deeper than ``limit`` (checked without recursion)."""
    stack = [(data, 1)] if isinstance(data, (dict, list)) else []
    while stack:
        value, depth = stack.pop()
        if depth > limit:
            return True
        children = value.values() if isinstance(value, dict) else value
        stack.extend((c, depth + 1) for c in children if isinstance(c, (dict, list)))
    return False


def _with_hint(path: str, key: str, known) -> str:
    """``path (did you mean NAME?)`` with the closest known key, or ``path`` alone."""
    match = closest(key, known) if len(key) <= 100 else None
    return f"{_cut(path)} (did you mean {match}?)" if match else _cut(path)


def _hint(key: str, known, index: int) -> str:
    """A did-you-mean hint for the first few unknown keys (a hostile file can hold a million)."""
    return did_you_mean(key, known) if index < MAX_PROBLEMS_SHOWN and len(key) <= 100 else ""


def _cut(text: str, limit: int = 200) -> str:
    return text if len(text) <= limit else text[:limit - 3] + "..."


def _parse_element(raw, index, problems: _Problems, unknown: list, base_dir):
    if not isinstance(raw, dict):
        problems.add(f"elements[{index}]", f"expected an object with a 'type', got {_show(raw)}")
        return None
    etype = raw.get("type")
    if etype is None:
        problems.add(f"elements[{index}].type", "missing; one of " + ", ".join(ELEMENT_TYPES))
        return None
    if not isinstance(etype, str) or etype.upper() not in ELEMENT_TYPES:
        hint = did_you_mean(etype, ELEMENT_TYPES) if isinstance(etype, str) and len(etype) <= 100 else ""
        problems.add(f"elements[{index}].type",
                     f"unknown element type {_cut(repr(etype), 80)}{hint} (expected one of {', '.join(ELEMENT_TYPES)})")
        return None
    etype = etype.upper()
    props = element_props(etype)
    element = ElementTemplate(type=etype, order=list(raw.keys()))
    for key, value in raw.items():
        if key in LABELS:
            element.extras[key] = value
            continue
        path = f"elements[{index}] ({etype}).{key}"
        prop = props.get(key)
        if prop is None:
            element.extras[key] = value
            if key != "interpolation2":
                unknown.append((path, key, props))
            continue
        parsed = parse_value(value, prop, path, problems, base_dir)
        if parsed is not None:
            element.values[key] = parsed
    return element


def parse_value(raw, prop: Prop, path: str, problems: _Problems, base_dir=None):
    """One raw JSON value -> template value for ``prop`` (None if invalid)."""
    kind = prop.kind
    if kind == "color":
        return _parse_color(raw, path, problems)
    if kind == "texture":
        return _parse_texture(raw, path, problems, base_dir)
    if kind == "lens":
        return _parse_lens(raw, path, problems, base_dir)
    if isinstance(raw, dict):
        return _parse_range_object(raw, prop, path, problems, base_dir)
    if isinstance(raw, list):
        if len(raw) == 2 and all(_is_number(v) for v in raw):
            lo = _number(raw[0], prop, path + "[0]", problems)
            hi = _number(raw[1], prop, path + "[1]", problems)
            return _make_range(lo, hi, prop, path, problems)
        problems.add(path, f"expected a number or a range [min, max], got {_show(raw)}")
        return None
    return _number(raw, prop, path, problems)


def _parse_range_object(raw: dict, prop, path, problems, base_dir):
    keys = [k for k in raw if k in RANGE_KEYS]
    if len(keys) != 1 or len(raw) != 1:
        problems.add(path, f"expected a number, [min, max], {{\"uniform\": [min, max]}} or "
                           f"{{\"choice\": [...]}}, got {_show(raw)}")
        return None
    key = keys[0]
    body = raw[key]
    if key == "choice":
        if not isinstance(body, list) or not body:
            problems.add(path + ".choice", f"expected a non-empty list of options, got {_show(body)}")
            return None
        if _too_many(body, path, problems):
            return None
        options = [parse_value(v, prop, f"{path}.choice[{i}]", problems, base_dir) for i, v in enumerate(body)]
        if any(o is None for o in options):
            return None
        return Choice(tuple(options))
    if key == "hsv":
        problems.add(path, "an HSV colour is only allowed for colour properties")
        return None
    if not (isinstance(body, list) and len(body) == 2 and all(_is_number(v) for v in body)):
        problems.add(f"{path}.{key}", f"expected [min, max] numbers, got {_show(body)}")
        return None
    lo = _number(body[0], prop, f"{path}.{key}[0]", problems)
    hi = _number(body[1], prop, f"{path}.{key}[1]", problems)
    return _make_range(lo, hi, prop, path, problems)


def _make_range(lo, hi, prop, path, problems):
    if lo is None or hi is None:
        return None
    if lo > hi:
        problems.add(path, f"range min {lo} is greater than max {hi}")
        return None
    if prop.kind == "float":
        return Uniform(float(lo), float(hi))
    return RandInt(int(lo), int(hi))


def _number(raw, prop, path, problems):
    kind = prop.kind
    if isinstance(raw, bool):
        raw = int(raw)
    if not _is_number(raw):
        what = "an integer" if kind in ("int", "bool", "enum") else "a number"
        problems.add(path, f"expected {what}, got {_show(raw)}")
        return None
    if isinstance(raw, float) and not math.isfinite(raw):
        problems.add(path, f"must be a finite number, got {raw}")
        return None
    if isinstance(raw, int) and abs(raw) > 2 ** 64:  # an integer literal beyond any bound (float() overflows)
        problems.add(path, f"out of range: an integer of {len(str(abs(raw)))} digits")
        return None
    value: int | float
    if kind in ("int", "bool", "enum"):
        if isinstance(raw, float) and not raw.is_integer():
            problems.add(path, f"expected an integer, got {raw}")
            return None
        value = int(raw)
    else:
        value = float(raw)
        if abs(value) < TINY:  # below float32's range: read as 0 so no kernel divides by a zero it did not expect
            value = 0.0
    if prop.lo is not None and value < prop.lo:
        if prop.lo == 0:
            problems.add(path, f"must not be negative, got {value}")
        else:
            problems.add(path, f"must be >= {_bound(prop.lo)}, got {value}")
        return None
    if prop.hi is not None and value > prop.hi:
        problems.add(path, f"must be <= {_bound(prop.hi)}, got {value}")
        return None
    return value


def _bound(b) -> str:
    """A bound as written in a message: ``2**63 - 1`` rather than 19 digits."""
    if isinstance(b, int) and abs(b) >= 2 ** 62:
        return "2**63 - 1" if b > 0 else "-2**63"
    return f"{b:g}" if isinstance(b, float) and abs(b) >= 1e5 else str(b)


_COMPONENT = Prop("float", 0.0, 0.0, 1000.0)
_HUE = Prop("float", 0.0, 0.0, 360.0)
_UNIT = Prop("float", 0.0, 0.0, 1.0)


def _parse_color(raw, path, problems):
    if isinstance(raw, dict) and set(raw) == {"choice"}:
        body = raw["choice"]
        if not isinstance(body, list) or not body:
            problems.add(path + ".choice", f"expected a non-empty list of colours, got {_show(body)}")
            return None
        if _too_many(body, path, problems):
            return None
        options = [_parse_color(v, f"{path}.choice[{i}]", problems) for i, v in enumerate(body)]
        return None if any(o is None for o in options) else Choice(tuple(options))
    if isinstance(raw, dict) and set(raw) == {"hsv"}:
        body = raw["hsv"]
        if not isinstance(body, list) or len(body) != 3:
            problems.add(path + ".hsv", f"expected [hue, saturation, value], got {_show(body)}")
            return None
        h = _component(body[0], _HUE, path + ".hsv[0] (hue, degrees)", problems, wrap=True)
        s = _component(body[1], _UNIT, path + ".hsv[1] (saturation)", problems)
        v = _component(body[2], _UNIT, path + ".hsv[2] (value)", problems)
        return None if None in (h, s, v) else HSV(h, s, v)
    if not isinstance(raw, list) or len(raw) not in (3, 4):
        problems.add(path, f"expected a colour [r, g, b] or [r, g, b, a] in linear light, "
                           f"or {{\"hsv\": [h, s, v]}}, got {_show(raw)}")
        return None
    comps = [_component(c, _COMPONENT, f"{path}[{i}]", problems) for i, c in enumerate(raw)]
    return None if any(c is None for c in comps) else RGB(tuple(comps))


def _component(raw, prop, path, problems, wrap=False):
    if isinstance(raw, dict) and set(raw) == {"uniform"}:
        raw = raw["uniform"]
    if isinstance(raw, list):
        if len(raw) != 2 or not all(_is_number(v) for v in raw):
            problems.add(path, f"expected a number or a range [min, max], got {_show(raw)}")
            return None
        lo = _number(raw[0], prop, path + "[0]", problems)
        hi = _number(raw[1], prop, path + "[1]", problems)
        if lo is None or hi is None:
            return None
        if lo > hi and not wrap:
            problems.add(path, f"range min {lo} is greater than max {hi}")
            return None
        return Uniform(lo, hi)
    return _number(raw, prop, path, problems)


def _parse_texture(raw, path, problems, base_dir):
    from lfw.textures import is_builtin_texture
    from lfw.textures.library import texture_file_problem
    if isinstance(raw, dict) and set(raw) == {"choice"}:
        raw = raw["choice"]
        as_choice = True
    else:
        as_choice = False
    names = [raw] if isinstance(raw, str) else raw
    if not isinstance(names, list) or not names or not all(isinstance(n, str) for n in names):
        problems.add(path, f"expected a texture name or a list of names, got {_show(raw)}")
        return None
    if _too_many(names, path, problems):
        return None
    ok = True
    for i, name in enumerate(names):
        if is_builtin_texture(name):
            continue
        resolved = resolve_texture_path(name, base_dir)
        sub = f"{path}[{i}]" if len(names) > 1 else path
        if resolved is None:
            problems.add(sub, f"texture {_short(name)} is neither a built-in texture nor a readable image file")
            ok = False
            continue
        # the header first (no decoding past the pixel limit or the spec's budget), then a decode:
        # render cannot fail on it
        problem = (texture_file_problem(resolved, name) or _texture_budget_problem(resolved, name, problems)
                   or _texture_problem(str(resolved)))
        if problem:
            problems.add(sub, problem)
            ok = False
    if not ok:
        return None
    if len(names) == 1 and not as_choice:
        return (names[0],) if isinstance(raw, list) else names[0]
    return Choice(tuple(names))


def _texture_budget_problem(path, name: str, problems) -> str | None:
    """Why adding texture ``path`` would take the spec's user textures past
    :data:`TEXTURE_PIXEL_BUDGET` decoded pixels (from its header), or None."""
    from lfw.io.limits import image_size
    key = os.path.realpath(path)
    if key not in problems.texture_pixels:
        try:
            with open(path, "rb") as f:
                size = image_size(f.read(1 << 16))
        except OSError:
            size = None
        problems.texture_pixels[key] = size[0] * size[1] if size else 0
    total = sum(problems.texture_pixels.values())
    if total <= TEXTURE_PIXEL_BUDGET:
        return None
    return (f"texture {_short(name)}: the spec's user textures would decode to {total / 1e6:.0f} million pixels "
            f"in all, over the budget of {TEXTURE_PIXEL_BUDGET / 1e6:.0f} million per spec "
            f"({len(problems.texture_pixels)} files); use smaller or fewer textures")


def _texture_problem(path: str) -> str | None:
    """Why a user texture file cannot be used (decoded here, so render cannot fail on it), or None."""
    from lfw.textures import load_texture
    try:
        load_texture(path)
    except SpecError as exc:
        return str(exc)
    except Exception as exc:  # noqa: BLE001 - any failure to read a user's file is a spec problem
        return f"texture {_short(path)} cannot be read: {exc}"
    return None


def _parse_lens(raw, path, problems, base_dir):
    """A lens: built-in name/alias or prescription file; ``{"choice": [...]}`` for several."""
    from lfw.optics import checked_lens
    names = raw["choice"] if isinstance(raw, dict) and set(raw) == {"choice"} else [raw]
    if not isinstance(names, list) or not names or not all(isinstance(n, str) for n in names):
        problems.add(path, f"expected a lens name or file, got {_show(raw)}")
        return None
    if _too_many(names, path, problems):
        return None
    for name in names:
        candidate = resolve_texture_path(name, base_dir) if base_dir is not None else None
        try:
            checked_lens(str(candidate) if candidate else name)
        except (ValueError, OSError, RecursionError) as exc:
            problems.add(path, f"lens {_short(name)}: {exc}")
            return None
    return Choice(tuple(names)) if isinstance(raw, dict) else raw


def resolve_texture_path(name: str, base_dir: Path | None) -> Path | None:
    """A user texture path, tried as given, then next to the spec file."""
    try:
        candidates = [Path(name).expanduser()]
    except RuntimeError:  # "~user" with no such user
        candidates = [Path(name)]
    if base_dir is not None and not os.path.isabs(name):
        candidates.insert(0, Path(base_dir) / name)
    for c in candidates:
        try:
            if c.is_file() and os.access(c, os.R_OK):
                return c.resolve()
        except (OSError, ValueError):  # a name too long, with a NUL byte, or not encodable
            continue
    return None


def _too_many(options: list, path: str, problems) -> bool:
    """True (and a problem) if a choice has more than ``MAX_CHOICES`` options."""
    if len(options) <= MAX_CHOICES:
        return False
    problems.add(path + ".choice", f"{len(options)} options; a choice may have at most {MAX_CHOICES}")
    return True


def _short(name: str, limit: int = 80) -> str:
    """A file or texture name for a message: quoted, cut to ``limit`` characters."""
    text = repr(name)
    return text if len(text) <= limit else text[:limit - 4] + "...'"


def _is_number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) or isinstance(v, bool)


def _show(v) -> str:
    text = repr(v)
    text = text if len(text) <= 60 else text[:57] + "..."
    return f"{type(v).__name__} {text}" if not isinstance(v, (dict, list)) else text
