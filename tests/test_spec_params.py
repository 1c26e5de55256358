"""lfw.spec.params: a concrete element is a frozen, typed object of its type's declarations."""
import dataclasses
import json
import pickle

import pytest

from lfw.render.elements import ELEMENT_MODULES
from lfw.render.protocol import ElementType
from lfw.spec import ELEMENT_TYPES, element_props, load_spec, sample_spec
from lfw.spec.params import ElementParams, element_params, params_class


def test_every_type_has_a_frozen_dataclass_with_a_field_per_declared_property():
    for etype in ELEMENT_TYPES:
        cls = params_class(etype)
        assert dataclasses.is_dataclass(cls) and cls.__dataclass_params__.frozen
        names = [f.name for f in dataclasses.fields(cls)]
        assert names == ["type", "name", "ui_name", *element_props(etype)]
        assert cls.__name__.endswith("Params") and issubclass(cls, ElementParams)


def test_sampled_elements_are_typed_and_read_as_before():
    spec = sample_spec(load_spec("lf_spark"), 4)
    for element in spec.elements:
        assert isinstance(element, params_class(element["type"]))
        assert element == dict(element) and element.intensity == element["intensity"]
        assert list(element)[0] == "type" and len(element) == len(dict(element))
    assert json.loads(json.dumps(spec.to_json()))["elements"][0]["type"] == spec.elements[0].type


def test_a_misspelt_property_is_an_error_when_built_read_or_looked_up():
    element = sample_spec(load_spec("lf_spark"), 1).elements[0]
    with pytest.raises(KeyError, match=f"{element.type} has no property 'intensty'"):
        element["intensty"]
    with pytest.raises(KeyError, match="nor has any element type"):
        element.get("intensty")
    with pytest.raises(AttributeError):
        element.intensty  # noqa: B018
    with pytest.raises(KeyError, match="has no property 'intensty'"):
        element_params({**element, "intensty": 1.0})
    with pytest.raises(dataclasses.FrozenInstanceError):
        element.intensity = 2.0


def test_get_gives_the_default_for_a_property_of_another_type_and_an_absent_label():
    element = element_params({"type": "GLOW", **{n: p.default for n, p in element_props("GLOW").items()}})
    assert element.get("ghosts_count", "none") == "none" and element.get("name") is None
    assert "name" not in element and "name" not in dict(element)


def test_params_survive_pickling_for_worker_processes():
    element = sample_spec(load_spec("lf_spark"), 2).elements[-1]
    again = pickle.loads(pickle.dumps(element))
    assert type(again) is type(element) and again == element


def test_every_element_module_follows_the_element_protocol():
    for etype, module in ELEMENT_MODULES.items():
        assert isinstance(module, ElementType), etype

    class Incomplete:
        COMPONENT, PROPERTIES, HONOURS = "source", {}, ()

        @staticmethod
        def layout(element, ctx):
            return None

    assert not isinstance(Incomplete, ElementType)  # no draw
