"""Typed parameters of a concrete element: one frozen dataclass per element type.

Each class (``GlowParams``, ``LightSourceParams``, ...) is built from the type's
declarations (:func:`lfw.spec.properties.element_props`): a field per property,
in declaration order, after ``type`` and the optional labels ``name`` and
``ui_name``. An instance is what :func:`lfw.spec.sample_spec` puts in
:attr:`lfw.spec.FlareSpec.elements`: read ``params.size`` or, as element code
does, ``params["size"]`` (it is a read-only mapping too, equal to the dict of
its values). A misspelt name is an error everywhere: building with it
(``TypeError``), reading it as an attribute (``AttributeError``), as a key or
with ``get`` (``KeyError`` naming the type), and no value can be changed.
"""
from __future__ import annotations

from collections.abc import Iterator, Mapping
from dataclasses import field, fields, make_dataclass
from typing import Any

from lfw.spec.properties import ELEMENT_TYPES, element_props

#: The optional labels a concrete element keeps from its file.
LABELS = ("name", "ui_name")
_KIND_TYPES = {"float": float, "int": int, "bool": int, "enum": int, "color": tuple, "texture": str, "lens": str}


class ElementParams(Mapping):
    """Base of the per-type classes: the mapping view of the dataclass fields
    (labels that were not given are left out)."""

    __slots__ = ()
    type: str

    def __getitem__(self, key: str) -> Any:
        if key in _field_names(type(self)):
            value = getattr(self, key)
            if not (key in LABELS and value is None):
                return value
        raise KeyError(f"{self.type} has no property {key!r}")

    def __iter__(self) -> Iterator[str]:
        for name in _field_names(type(self)):
            if not (name in LABELS and getattr(self, name) is None):
                yield name

    def __len__(self) -> int:
        return sum(1 for _ in self)

    def get(self, key: str, default: Any = None) -> Any:
        """The value of ``key``, or ``default`` for a label not given or a property
        of another type; a name no element type has raises ``KeyError``."""
        if key in self:
            return self[key]
        if key not in _ANY_NAME:
            raise KeyError(f"{self.type} has no property {key!r} (nor has any element type)")
        return default

    def __repr__(self) -> str:
        return f"{type(self).__name__}({dict(self)!r})"


def _field_names(cls) -> tuple[str, ...]:
    names = _FIELDS.get(cls)
    if names is None:
        names = _FIELDS[cls] = tuple(f.name for f in fields(cls))
    return names


_FIELDS: dict[type, tuple[str, ...]] = {}
_CLASSES: dict[str, type] = {}


def class_name(element_type: str) -> str:
    """``LIGHT_SOURCE`` -> ``LightSourceParams``."""
    return "".join(part.capitalize() for part in element_type.split("_")) + "Params"


def params_class(element_type: str) -> type:
    """The frozen dataclass of ``element_type``'s parameters (built once)."""
    cls = _CLASSES.get(element_type)
    if cls is None:
        props = element_props(element_type)
        spec: list[tuple[str, Any, Any]] = [("type", str, field(default=element_type))]
        spec += [(label, "str | None", field(default=None)) for label in LABELS]
        spec += [(name, _KIND_TYPES.get(prop.kind, Any), field(default=None)) for name, prop in props.items()]
        cls = make_dataclass(class_name(element_type), spec, bases=(ElementParams,), frozen=True, eq=False,
                             namespace={"__module__": __name__})
        cls.__doc__ = f"The parameters of a concrete {element_type} element (one field per property)."
        _CLASSES[element_type] = cls
    return cls


def element_params(values: Mapping[str, Any]) -> ElementParams:
    """``values`` (``type``, labels, every property) as its type's parameters."""
    cls = params_class(values["type"])
    try:
        return cls(**values)
    except TypeError:
        unknown = sorted(set(values) - set(_field_names(cls)))
        raise KeyError(f"{values['type']} has no propert{'y' if len(unknown) == 1 else 'ies'} "
                       f"{', '.join(map(repr, unknown))}") from None


def __getattr__(name: str):
    """The classes by name (``lfw.spec.params.GlowParams``: pickling finds them here)."""
    for element_type in ELEMENT_TYPES:
        if class_name(element_type) == name:
            return params_class(element_type)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


_ANY_NAME = frozenset({"type", *LABELS}.union(*(element_props(t) for t in ELEMENT_TYPES)))
