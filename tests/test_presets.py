"""Built-in presets: load, render a visible flare near the light, vary with the seed, listed by the CLI."""
from __future__ import annotations

import json

import numpy as np
import pytest

from lfw.cli.main import main
from lfw.presets import preset_description, preset_names, preset_path
from lfw.render import render_flare
from lfw.render.frame import Frame
from lfw.spec import load_spec, sample_spec

PAPER = {"lf_basic", "lf_delta", "lf_spark"}
OURS = [n for n in preset_names() if n not in PAPER]
W, H = 160, 90


def test_at_least_twelve_presets_besides_default_and_the_papers():
    assert len([n for n in OURS if n != "default"]) >= 12


@pytest.mark.parametrize("name", OURS)
def test_preset_file_form(name):
    data = json.loads(preset_path(name).read_text(encoding="utf-8"))
    assert data["format"] == "lfw-spec/1"
    assert isinstance(data["description"], str) and data["description"] and "\n" not in data["description"]
    assert data.get("border_distance", 0) >= 0.5, "presets should fade gracefully outside the frame"
    load_spec(name, strict=True)


@pytest.mark.parametrize("name", preset_names())
def test_preset_renders_a_visible_flare_near_the_light(name):
    template = load_spec(name)
    light = Frame(W, H).to_px(1.5, 0.8)
    img = render_flare(sample_spec(template, 1), W, H, light)
    assert img.dtype == np.float32 and img.shape == (H, W, 3)
    assert np.all(np.isfinite(img)) and img.min() >= 0
    col, row = int(light[0]), int(light[1])
    assert img[row - 3:row + 4, col - 3:col + 4].max() > 0.5


@pytest.mark.parametrize("name", OURS)
def test_preset_varies_with_the_seed(name):
    template = load_spec(name)
    assert template.is_random
    light = Frame(W, H).to_px(1.5, 0.8)
    a = render_flare(sample_spec(template, 1), W, H, light)
    b = render_flare(sample_spec(template, 2), W, H, light)
    assert np.abs(a - b).max() > 0.01


def test_cli_lists_every_preset_with_its_description(capsys):
    assert main(["presets"]) == 0
    out = capsys.readouterr().out
    for name in preset_names():
        line = next(row for row in out.splitlines() if row.split()[0] == name)
        assert preset_description(name) in line
