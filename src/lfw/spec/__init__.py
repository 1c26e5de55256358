"""Flare specs: parse, validate, sample, load and save."""
from lfw.spec.io import dumps_spec, load_spec, loads_spec, save_spec, template_to_json
from lfw.spec.model import ElementTemplate, FlareSpec, FlareTemplate, SpecError
from lfw.spec.params import ElementParams, element_params, params_class
from lfw.spec.parse import parse_spec
from lfw.spec.properties import ELEMENT_TYPES, element_props
from lfw.spec.sample import resolve_paths, sample_seed, sample_spec


def concrete_from_json(data: dict) -> FlareSpec:
    """A concrete spec as logged (``FlareSpec.to_json``) -> :class:`FlareSpec`."""
    template = parse_spec(data)
    return sample_spec(template, 0)


__all__ = [
    "ELEMENT_TYPES", "ElementParams", "ElementTemplate", "FlareSpec", "FlareTemplate", "SpecError",
    "concrete_from_json", "dumps_spec", "element_params", "element_props", "load_spec", "loads_spec",
    "params_class", "parse_spec", "resolve_paths", "sample_seed", "sample_spec", "save_spec", "template_to_json",
]
