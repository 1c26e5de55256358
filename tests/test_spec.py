"""The spec: the paper's JSON unmodified, ranges, validation messages, round trips."""
import json

import numpy as np
import pytest

from lfw.spec import SpecError, dumps_spec, load_spec, loads_spec, parse_spec, sample_spec, template_to_json
from lfw.spec.values import Choice, RandInt, Uniform


def test_paper_files_load_unmodified(paper_specs):
    for name, path in paper_specs.items():
        t = load_spec(path)
        assert t.legacy and t.elements, name
        assert t.warnings == [], name  # hide, flare, interpolation2... are accepted silently


def test_legacy_ranges_and_choices(paper_specs):
    t = load_spec(paper_specs["lf_delta"])
    ghosts = t.elements[1]
    assert ghosts.type == "GHOSTS"
    assert ghosts.values["intensity"] == Uniform(0.03, 0.22)
    assert ghosts.values["ghosts_count"] == RandInt(1, 4)
    assert isinstance(ghosts.values["image"], Choice) and len(ghosts.values["image"].options) == 5
    shimmer = t.elements[2]
    comps = shimmer.values["color"].components
    assert comps[1] == Uniform(0.1, 0.8) and comps[2] == Uniform(0.0, 1.0)


def test_sampling_draws_within_ranges_and_is_deterministic(paper_specs):
    t = load_spec(paper_specs["lf_delta"])
    counts, colours = set(), []
    for seed in range(40):
        s = sample_spec(t, seed)
        g = s.elements[1]
        assert 0.03 <= g["intensity"] <= 0.22
        assert g["ghosts_count"] in (1, 2, 3, 4)
        assert g["image"] in t.elements[1].values["image"].options
        counts.add(g["ghosts_count"])
        colours.append(s.elements[2]["color"][1])
        assert sample_spec(t, seed).to_json() == s.to_json()
    assert counts == {1, 2, 3, 4}  # ints inclusive
    assert min(colours) >= 0.1 and max(colours) <= 0.8 and len(set(colours)) > 30
    assert sample_spec(t, 1).to_json() != sample_spec(t, 2).to_json()


def test_missing_properties_take_addon_defaults(paper_specs):
    s = sample_spec(load_spec(paper_specs["lf_basic"]), 0)
    streak = s.elements[0]
    assert streak["streaks_count"] == 4 and streak["rotation"] == 0.0 and streak["position"] == 0.0
    assert s.globals["color"] == (1.0, 1.0, 1.0) and s.globals["scale"] == 1.0


def test_adding_an_element_does_not_change_earlier_draws(paper_specs):
    data = json.loads(paper_specs["lf_delta"].read_text())
    a = sample_spec(parse_spec(data), 5)
    b = sample_spec(parse_spec(data + [{"type": "GLOW", "intensity": [0.1, 0.9]}]), 5)
    assert b.elements[:len(a.elements)] == a.elements


def test_legacy_to_canonical_is_lossless(paper_specs):
    for path in paper_specs.values():
        raw = json.loads(path.read_text())
        t = load_spec(path)
        canonical = template_to_json(t)
        assert canonical["elements"][0]["type"] == raw[0]["type"]
        back = template_to_json(parse_spec(canonical), legacy=True)
        assert back == raw
        assert template_to_json(parse_spec(json.loads(dumps_spec(t)))) == canonical


def test_canonical_ranges_are_explicit_objects(paper_specs):
    canonical = template_to_json(load_spec(paper_specs["lf_delta"]))
    ghosts = canonical["elements"][1]
    assert ghosts["intensity"] == {"uniform": [0.03, 0.22]}
    assert ghosts["ghosts_count"] == {"randint": [1, 4]}
    assert set(ghosts["image"]) == {"choice"}


def test_object_form_with_globals_and_legacy_spelling_inside():
    t = parse_spec({"color": [1.0, 0.5, 0.2], "scale": [0.5, 1.5], "intensity": 2,
                    "elements": [{"type": "GLOW", "intensity": [0.2, 0.4]}]})
    s = sample_spec(t, 3)
    assert s.globals["color"] == (1.0, 0.5, 0.2) and 0.5 <= s.globals["scale"] <= 1.5
    assert s.globals["intensity"] == 2.0 and 0.2 <= s.elements[0]["intensity"] <= 0.4


def test_hsv_colours_stay_in_their_hue_interval():
    import colorsys

    from lfw.color.srgb import linear_to_srgb
    for hue, ok in (([100, 140], lambda h: 100 <= h <= 140), ([330, 30], lambda h: h >= 330 or h <= 30)):
        t = parse_spec({"elements": [{"type": "GLOW", "color": {"hsv": [hue, 1.0, [0.5, 1.0]]}}]})
        for seed in range(50):
            rgb = linear_to_srgb(np.array(sample_spec(t, seed).elements[0]["color"]))
            h = colorsys.rgb_to_hsv(*rgb)[0] * 360
            assert ok(round(h, 3) % 360), (hue, h)


def test_hide_disables_an_element():
    from lfw.render import render_flare
    shown = sample_spec(parse_spec([{"type": "GLOW", "hide": 0}]), 0)
    hidden = sample_spec(parse_spec([{"type": "GLOW", "hide": 1}]), 0)
    assert render_flare(shown, 40, 30, (20, 15)).max() > 0.5
    assert render_flare(hidden, 40, 30, (20, 15)).max() == 0


def test_unknown_properties_warn_once_and_strict_refuses():
    data = [{"type": "GLOW", "sparkle": 1, "glitter": 2}, {"type": "STREAKS", "ghosts_count": 3}]
    t = parse_spec(data, source="my.json")
    assert len(t.warnings) == 1
    w = t.warnings[0]
    assert "my.json" in w and "elements[0] (GLOW).sparkle" in w and "elements[0] (GLOW).glitter" in w
    assert "elements[1] (STREAKS).ghosts_count" in w
    with pytest.raises(SpecError, match="sparkle"):
        parse_spec(data, strict=True)


@pytest.mark.parametrize("element, expected", [
    ({"type": "SPARKLE"}, "elements[0].type: unknown element type 'SPARKLE'"),
    ({"intensity": 1}, "elements[0].type: missing"),
    ({"type": "GHOSTS", "ghosts_count": "many"}, "elements[0] (GHOSTS).ghosts_count: expected an integer, got str 'many'"),
    ({"type": "GLOW", "intensity": [0.9, 0.1]}, "elements[0] (GLOW).intensity: range min 0.9 is greater than max 0.1"),
    ({"type": "GLOW", "scale_x": -1}, "elements[0] (GLOW).scale_x: must not be negative, got -1.0"),
    ({"type": "GLOW", "intensity": float("nan")}, "elements[0] (GLOW).intensity: must be a finite number"),
    ({"type": "GHOSTS", "image": ["No_such_texture.png"]},
     "elements[0] (GHOSTS).image: texture 'No_such_texture.png' is neither a built-in texture nor a readable image file"),
    ({"type": "GLOW", "color": [1, 0]}, "elements[0] (GLOW).color: expected a colour"),
    ({"type": "STREAKS", "streaks_count": 2.5}, "elements[0] (STREAKS).streaks_count: expected an integer, got 2.5"),
])
def test_validation_messages_name_element_type_and_property(element, expected):
    with pytest.raises(SpecError) as info:
        parse_spec([{"type": "GLOW"}, element][1:], source="bad.json")
    assert expected in str(info.value)
    assert str(info.value).startswith("bad.json: ")


def test_all_problems_are_reported_at_once():
    with pytest.raises(SpecError) as info:
        parse_spec([{"type": "GLOW", "scale_x": -1}, {"type": "RING", "ring_ray_count": [5, 2]}])
    assert len(info.value.problems) == 2
    assert "elements[1] (RING).ring_ray_count" in str(info.value)


def test_malformed_json_names_line_and_column(tmp_path):
    bad = tmp_path / "broken.json"
    bad.write_text('[\n  {"type": "GLOW",\n   "intensity": 1,,\n  }\n]')
    with pytest.raises(SpecError) as info:
        load_spec(bad)
    assert str(bad) in str(info.value) and "line 3, column" in str(info.value)


def test_user_texture_path_relative_to_spec(tmp_path):
    import cv2
    tex = tmp_path / "tex" / "my_ghost.png"
    tex.parent.mkdir()
    cv2.imwrite(str(tex), np.full((32, 32), 200, np.uint8))
    spec_file = tmp_path / "spec.json"
    spec_file.write_text(json.dumps([{"type": "GHOSTS", "image": ["tex/my_ghost.png"], "ghosts_count": 1}]))
    s = sample_spec(load_spec(spec_file), 0)
    assert s.elements[0]["image"] == str(tex.resolve())


def test_not_a_spec_at_all():
    with pytest.raises(SpecError, match="expected a list of elements"):
        loads_spec('"hello"')
    with pytest.raises(SpecError, match="no such file, and not a preset name"):
        load_spec("no_such_preset_or_file")


def test_legacy_save_refuses_what_it_cannot_spell_naming_the_property():
    t = parse_spec({"elements": [{"type": "GLOW"}, {"type": "GLOW", "color": {"hsv": [[100, 140], 1, 1]}}]})
    with pytest.raises(SpecError, match=r"elements\[1\] \(GLOW\).color: HSV colours have no legacy spelling"):
        template_to_json(t, legacy=True)
    with pytest.raises(SpecError, match="cannot be written in the legacy list form"):
        template_to_json(parse_spec({"scale": 2, "elements": [{"type": "GLOW"}]}), legacy=True)
