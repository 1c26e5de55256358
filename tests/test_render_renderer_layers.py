"""Per-component rendering: the light source, scattering and reflective layers of a flare."""
import numpy as np

from lfw.presets import preset_names, preset_path
from lfw.render import render_flare, render_flare_layers, render_flares, render_flares_layers, sum_layers
from lfw.render.elements import COMPONENTS, ELEMENT_COMPONENTS
from lfw.spec import load_spec, parse_spec, sample_spec


def spec(elements, seed=0):
    return sample_spec(parse_spec(elements), seed)


def test_every_preset_layers_sum_to_the_flare():
    for name in preset_names():
        s = sample_spec(load_spec(preset_path(name)), 3)
        layers = render_flare_layers(s, 120, 80, (84.5, 22.0))
        assert set(layers) == set(COMPONENTS)
        for img in layers.values():
            assert img.shape == (80, 120, 3) and img.dtype == np.float32 and img.min() >= 0
        whole = render_flare(s, 120, 80, (84.5, 22.0))
        assert np.allclose(sum_layers(layers), whole, rtol=1e-5, atol=1e-6), name


def test_each_element_lands_in_its_own_component_only():
    s = spec([{"type": "STREAKS"}, {"type": "GHOSTS"}])
    layers = render_flare_layers(s, 96, 64, (70, 20))
    assert ELEMENT_COMPONENTS["STREAKS"] == "scattering" and ELEMENT_COMPONENTS["GHOSTS"] == "reflective"
    streaks = render_flare(spec([{"type": "STREAKS"}]), 96, 64, (70, 20))
    ghosts = render_flare(spec([{"type": "GHOSTS"}]), 96, 64, (70, 20))
    assert streaks.max() > 0 and ghosts.max() > 0
    assert np.allclose(layers["scattering"], streaks, atol=1e-6)
    assert np.allclose(layers["reflective"], ghosts, atol=1e-6)
    assert layers["source"].max() == 0  # no LIGHT_SOURCE element: a black source layer


def test_several_flares_add_per_layer():
    a, b = spec([{"type": "GLOW"}, {"type": "GHOSTS"}], 1), spec([{"type": "RING"}, {"type": "HOOP"}], 2)
    both = render_flares_layers([(a, (20, 20)), (b, (70, 40))], 96, 64)
    one, two = render_flare_layers(a, 96, 64, (20, 20)), render_flare_layers(b, 96, 64, (70, 40))
    for name in COMPONENTS:
        assert np.allclose(both[name], one[name] + two[name], atol=1e-6)
    assert np.allclose(sum_layers(both), render_flares([(a, (20, 20)), (b, (70, 40))], 96, 64), atol=1e-5)


def test_light_source_is_the_source_layer():
    s = spec([{"type": "LIGHT_SOURCE"}, {"type": "STREAKS"}, {"type": "GHOSTS"}])
    layers = render_flare_layers(s, 128, 96, (40.5, 30.5))
    alone = render_flare(spec([{"type": "LIGHT_SOURCE"}]), 128, 96, (40.5, 30.5))
    assert ELEMENT_COMPONENTS["LIGHT_SOURCE"] == "source"
    assert layers["source"].max() > 1  # the core clips: HDR, not clipped here
    assert np.allclose(layers["source"], alone, atol=1e-6)
    assert np.unravel_index(np.argmax(layers["source"].sum(axis=2)), (96, 128)) == (30, 40)
