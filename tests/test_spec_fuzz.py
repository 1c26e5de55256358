"""Fuzzing the spec loader and the renderer with hostile specs (issue 9's "done when").

Property-aware generation: real element types and property names (taken
from the registry, so new types are covered once they are declared) with
values from edge cases — bounds and just past them, huge, tiny, negative,
NaN and infinity literals, integers beyond float range, wrong types, nested
ranges and choices, HSV colours; one spec in five has every number at its upper bound
(cost and memory bombs) — plus raw malformed bytes. Every spec goes
through ``load_spec -> sample_spec -> render_flare`` (48x32) and must either
be rejected with :class:`lfw.SpecError` or render finite, non-negative light.
Hypothesis' per-example ``deadline`` (2 s) is the time bound. A few specs go
through the ``lfw`` CLI too: exit status 0 or 2, never a traceback.
"""
from __future__ import annotations

import json
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from lfw import SpecError, load_spec, render_flare, sample_spec
from lfw.spec import ELEMENT_TYPES, element_props
from lfw.spec.properties import GLOBAL
from lfw.textures import BUILTIN_TEXTURES

FUZZ = settings(derandomize=True, database=None, deadline=2000,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large,
                                       HealthCheck.function_scoped_fixture])

NOT_AN_IMAGE = str(Path(__file__).resolve())  # a readable file that no decoder accepts
EDGE_NUMBERS = [
    0, 0.0, -0.0, 1, -1, 0.5, 2, 3, 7, 1e-300, 5e-324, 0.1, 999.9, 1000, 1000.5, -1000.5, 1e6, 1e6 + 1,
    -1e6 - 1, 3.4e38, 3.5e38, 1e308, -1e308, 2 ** 31, 2 ** 53 + 1, 2 ** 63 - 1, 2 ** 63, -(2 ** 63),
    -(2 ** 63) - 1, 2 ** 64, 10 ** 30, 10 ** 400, math.nan, math.inf, -math.inf,
]
HOSTILE = [
    None, True, False, "", "NaN", "inf", "-Infinity", "1e400", "\x00", "a" * 5000, "~nobody-here/x.png",
    "../../../etc/passwd", "/dev/zero", [], {}, [1], [1, 2, 3], {"uniform": [1]}, {"uniform": "x"},
    {"randint": [5, 1]}, {"choice": []}, {"hsv": [1, 2, 3]}, {"foo": 1}, {"uniform": [0, 1], "choice": [1]},
]
TEXTURES = list(BUILTIN_TEXTURES[:6]) + ["Glow.jpg", "poly_circle_smt9.png", "", "a" * 5000, "\x00x",
                                         "~nobody-here/t.png", NOT_AN_IMAGE, "/dev/zero", "/"]
LENSES = ["double-gauss", "kodak", "leica", "heliar", "no-such-lens", "", "a" * 5000, NOT_AN_IMAGE, "/dev/zero"]
SIZES = [(48, 32)] * 6 + [(9, 5), (1, 1)]
LIGHTS = [(24.0, 16.0), (0.0, 0.0), (47.9, 31.9), (-30.0, 50.0), (1e4, -1e4), (1e6, 3.0)]  # 1e6: the bound


def _numbers(prop) -> st.SearchStrategy:
    lo, hi = prop.lo, prop.hi
    near = [v for v in (lo, hi, prop.default if prop.kind in ("float", "int", "enum", "bool") else None)
            if isinstance(v, (int, float))]
    near += [v + d for v in near[:2] for d in (-1, 1, -1e-9, 1e-9)]
    if len(near) >= 2:
        near.append((near[0] + near[1]) / 2)
    return st.one_of(
        st.sampled_from(near or [0]),
        st.sampled_from(EDGE_NUMBERS),
        st.floats(allow_nan=True, allow_infinity=True),
        st.integers(min_value=-(2 ** 70), max_value=2 ** 70),
        st.floats(min_value=-2.0 if lo is None else float(lo), max_value=2.0 if hi is None else float(hi))
        if lo is not None and hi is not None and abs(lo) < 1e300 and abs(hi) < 1e300 and lo <= hi
        else st.just(0.0),
    )


COMPONENTS = st.one_of(st.sampled_from([0, 0.25, 1, 1000, 1000.5, -1, math.nan, math.inf, 1e308, "1"]),
                       st.floats(0, 2), st.lists(st.floats(0, 1), min_size=2, max_size=2))


def _colours() -> st.SearchStrategy:
    rgb = st.lists(COMPONENTS, min_size=1, max_size=5)
    hue = st.one_of(st.sampled_from([0, 30, 359.9, 360, 361, -1, math.nan, [330, 30], [0, 360]]), st.floats(-10, 400))
    unit = st.one_of(st.sampled_from([0, 0.5, 1, 1.5, -0.1, [0.2, 0.8], {"uniform": [0, 1]}, [1, 0]]), st.floats(0, 1))
    hsv = st.builds(lambda h, s, v: {"hsv": [h, s, v]}, hue, unit, unit)
    bad_hsv = st.sampled_from([{"hsv": [30, 0.5]}, {"hsv": "red"}, {"hsv": [30, 0.5, 1, 1]}, {"hsv": None}])
    one = st.one_of(rgb, hsv, hsv, bad_hsv, st.sampled_from(HOSTILE))
    return st.one_of(one, st.lists(one, min_size=1, max_size=3).map(lambda o: {"choice": o}))


def _textures() -> st.SearchStrategy:
    name = st.sampled_from(TEXTURES)
    return st.one_of(name, name, st.lists(name, min_size=0, max_size=3),
                     st.lists(name, min_size=1, max_size=3).map(lambda o: {"choice": o}), st.sampled_from(HOSTILE))


def _lenses() -> st.SearchStrategy:
    name = st.sampled_from(LENSES)
    return st.one_of(name, name, st.lists(name, min_size=1, max_size=2).map(lambda o: {"choice": o}),
                     st.sampled_from(HOSTILE))


def _value(prop) -> st.SearchStrategy:
    if prop.kind == "color":
        return _colours()
    if prop.kind == "texture":
        return _textures()
    if prop.kind == "lens":
        return _lenses()
    num = _numbers(prop)
    plain = st.one_of(num, num, num, st.sampled_from(HOSTILE))
    return st.recursive(plain, lambda inner: st.one_of(
        st.lists(num, min_size=2, max_size=2),
        st.builds(lambda a, b: {"uniform": [a, b]}, num, num),
        st.builds(lambda a, b: {"randint": [a, b]}, num, num),
        st.lists(inner, min_size=1, max_size=3).map(lambda o: {"choice": o}),
    ), max_leaves=4)


def _valid_value(prop) -> st.SearchStrategy:
    """Values inside the declared bounds (ranges and choices too): specs that should render."""
    if prop.kind == "color":
        comp = st.floats(0, 4)
        hsv = st.builds(lambda h, s, v: {"hsv": [h, s, v]}, st.one_of(st.floats(0, 360), st.just([330, 30])),
                        st.floats(0, 1), st.one_of(st.floats(0, 1), st.just([0.2, 0.9])))
        return st.one_of(st.lists(comp, min_size=3, max_size=4), hsv,
                         st.lists(hsv, min_size=1, max_size=2).map(lambda o: {"choice": o}))
    if prop.kind == "texture":
        return st.sampled_from(list(BUILTIN_TEXTURES))
    if prop.kind == "lens":
        return st.sampled_from(LENSES[:4])
    lo = prop.lo if prop.lo is not None else (-1e6 if prop.kind == "float" else 0)
    hi = prop.hi if prop.hi is not None else (1e6 if prop.kind == "float" else 2 ** 31)
    if prop.kind == "float":
        near_zero = st.floats(min(max(lo, -3), hi), max(min(hi, 3), lo))
        num = st.one_of(st.sampled_from([lo, hi, prop.default]), st.floats(lo, hi), near_zero)
    else:
        num = st.one_of(st.sampled_from([lo, hi, prop.default]), st.integers(lo, hi))
    pair = st.lists(num, min_size=2, max_size=2).map(sorted)
    return st.one_of(num, num, num, pair, pair.map(lambda p: {"uniform": p} if prop.kind == "float" else {"randint": p}),
                     st.lists(num, min_size=1, max_size=3).map(lambda o: {"choice": o}))


_VALUES: dict = {}


def _value_for(etype: str | None, name: str, prop, gentle: bool = False) -> st.SearchStrategy:
    """Hostile values, or (``gentle``) mostly valid ones with a few hostile among them."""
    key = (etype, name, gentle)
    if key not in _VALUES:
        _VALUES[key] = st.one_of(*[_valid_value(prop)] * 12, _value(prop)) if gentle else _value(prop)
    return _VALUES[key]


@st.composite
def elements(draw, gentle=False):
    etype = draw(st.sampled_from(ELEMENT_TYPES))
    props = element_props(etype)
    el = {"type": draw(st.sampled_from([etype] * (40 if gentle else 8) + [etype.lower(), "NOPE", 7, None]))}
    for name in draw(st.lists(st.sampled_from(sorted(props)), max_size=6, unique=True)):
        el[name] = draw(_value_for(etype, name, props[name], gentle))
    if draw(st.integers(0, 9)) == 0:
        el[draw(st.sampled_from(["unknown_prop", "name", "interpolation2", ""]))] = draw(st.sampled_from(HOSTILE))
    if draw(st.integers(0, 19)) == 0 and not gentle:
        el.pop("type")
    return el


@st.composite
def extreme_element(draw):
    """Every number of an element at its upper bound (or its default): catches cost and memory bombs."""
    etype = draw(st.sampled_from(ELEMENT_TYPES))
    el = {"type": etype}
    for name, prop in element_props(etype).items():
        if prop.kind in ("float", "int", "enum") and name != "hide":
            el[name] = draw(st.sampled_from([prop.hi, prop.hi, prop.hi, prop.default]))
    return el


@st.composite
def spec_data(draw):
    if draw(st.integers(0, 4)) == 0:  # one spec in five: everything at its bounds, global scale too
        scale = draw(st.sampled_from([1.0, GLOBAL["scale"].hi]))
        return {"scale": scale, "detect_borders": 0, "elements": draw(st.lists(extreme_element(), min_size=1, max_size=2))}
    gentle = draw(st.booleans())  # half the specs valid-ish, half hostile
    els = draw(st.lists(elements(gentle), min_size=0, max_size=4))
    form = draw(st.integers(0, 9 if not gentle else 8))
    if form < 4:
        return els  # the paper's list form
    if form == 9:
        return draw(st.sampled_from([1, "x", None, {"elements": 5}, {}, {"elements": [1, [], "GLOW"]}]))
    data = {}
    for name in draw(st.lists(st.sampled_from(sorted(GLOBAL)), max_size=3, unique=True)):
        data[name] = draw(_value_for(None, name, GLOBAL[name], gentle))
    data["elements"] = els
    return data


def _dumps(data) -> bytes:
    return json.dumps(data, allow_nan=True).encode("utf-8")  # NaN and Infinity literals on purpose


def _deep(n: int) -> bytes:
    return ("[" * n + "]" * n).encode()


malformed = st.one_of(
    st.binary(max_size=200),
    st.text(max_size=200).map(lambda t: t.encode("utf-8")),
    spec_data().map(_dumps).flatmap(lambda b: st.integers(0, len(b)).map(lambda k: b[:k])),  # truncated
    st.integers(1, 20000).map(_deep),
    st.integers(300, 6000).map(lambda n: b'[{"type": "GLOW", "intensity": 1' + b"0" * n + b"}]"),
    st.integers(1, 500).map(lambda n: b'[{"type": "GLOW", "intensity": ' + b'{"choice": [' * n + b"1" + b"]}" * n + b"}]"),
    st.sampled_from([b"\xef\xbb\xbf[]", b"\xff\xfe[\x00]\x00", b"[" + b'{"type": "GLOW"},' * 300 + b"{}]", b"NaN", b"[1e400]"]),
)


@pytest.fixture(scope="module")
def spec_dir(tmp_path_factory):
    return tmp_path_factory.mktemp("fuzz")


def _count(path: Path) -> Path:
    n = int(path.read_text()) + 1 if path.exists() else 1
    path.write_text(str(n))
    return path


def load_sample_render(text: bytes, seed: int, light, size, folder: Path) -> str:
    """Runs one spec through the library; returns "rejected" or "rendered" (asserts on anything else)."""
    path = folder / "spec.json"
    path.write_bytes(text)
    try:
        template = load_spec(path)
    except SpecError as exc:
        assert str(exc), "a SpecError says what is wrong"
        return "rejected"
    spec = sample_spec(template, seed)  # validated: sampling and rendering must not fail
    w, h = size
    image = render_flare(spec, w, h, light)
    assert image.shape == (h, w, 3) and image.dtype == np.float32
    assert np.isfinite(image).all(), "the flare holds NaN or infinity"
    assert image.min() >= 0.0, "the flare holds negative light"
    return "rendered"


@pytest.mark.slow
@settings(FUZZ, max_examples=1600)
@given(data=spec_data(), seed=st.integers(-(2 ** 64), 2 ** 64), light=st.sampled_from(LIGHTS),
       size=st.sampled_from(SIZES))
def test_fuzzed_specs_are_rejected_or_render_finite(data, seed, light, size, spec_dir):
    outcome = load_sample_render(_dumps(data), seed, light, size, spec_dir)
    _count(spec_dir / outcome)


@settings(FUZZ, max_examples=450)
@given(text=malformed)
def test_malformed_spec_files_are_rejected_or_render_finite(text, spec_dir):
    outcome = load_sample_render(text, 0, (24.0, 16.0), (48, 32), spec_dir)
    _count(spec_dir / ("malformed_" + outcome))


@pytest.mark.slow  # reads what the slow fuzz test above counted
def test_the_fuzz_both_renders_and_rejects(spec_dir):
    """The generator is not vacuous: many specs render, many are rejected (needs the tests above first)."""
    counts = {p.name: int(p.read_text()) for p in spec_dir.iterdir() if p.suffix != ".json"}
    if "rendered" not in counts and "rejected" not in counts:
        pytest.skip("run with the fuzz tests above")
    assert counts.get("rendered", 0) >= 300 and counts.get("rejected", 0) >= 300, counts
    assert sum(counts.values()) >= 2000, counts  # every fuzz test in this module counts its cases


def _lfw(*args, cwd) -> subprocess.CompletedProcess:
    env = {**os.environ, "PYTHONPATH": str(Path(__file__).resolve().parent.parent / "src")}
    return subprocess.run([sys.executable, "-m", "lfw.cli.main", *args], cwd=cwd, env=env,
                          capture_output=True, text=True, timeout=120)


@pytest.mark.slow
@settings(derandomize=True, database=None, deadline=None, max_examples=3,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(data=spec_data())
def test_fuzzed_specs_through_the_cli(data, tmp_path):
    spec = tmp_path / "fuzz.json"
    spec.write_bytes(_dumps(data))
    checked = _lfw("validate", "-lf", str(spec), cwd=tmp_path)
    rendered = _lfw("render", "-lf", str(spec), "-o", str(tmp_path / "out.png"), "-rx", "48", "-ry", "32",
                    cwd=tmp_path)
    for run in (checked, rendered):
        assert run.returncode in (0, 2), run.stderr
        assert "Traceback" not in run.stderr, run.stderr
    # validate accepting a spec means render does not fail on it
    assert (checked.returncode == 0) == (rendered.returncode == 0), (checked.stderr, rendered.stderr)
    if checked.returncode == 2:
        assert len(checked.stderr.strip().splitlines()[0]) > 10


# --- lens files ------------------------------------------------------------------------------

LENS_NUMBERS = [0, 1, -1, 1.5, 50, -50, 1e-300, -1e-300, 5e-324, 1e-3, 1e6, -1e6, 1e6 + 1, 10 ** 400,
                -(10 ** 400), 2 ** 63, math.nan, math.inf, "1", None]


def _lens_number(lo=-1e6, hi=1e6):
    return st.one_of(st.sampled_from(LENS_NUMBERS), st.floats(lo, hi), st.floats(allow_nan=True))


BUILTIN_LENS = json.loads((Path(__file__).resolve().parents[1] / "src/lfw/data/lenses/heliar-105mm-f3.5.json")
                          .read_text())


@st.composite
def lens_files(draw):
    """Lens prescriptions: a real one with one or two fields nudged by up to 20 % (these should
    render), a real one with up to three fields made hostile (huge integers, tiny radii, values at
    the bounds), or one made up from hostile numbers."""
    kind = draw(st.sampled_from(["nudged", "hostile", "made-up"]))
    if kind == "nudged":
        data = json.loads(json.dumps(BUILTIN_LENS))
        for _ in range(draw(st.integers(1, 2))):
            surface = data["surfaces"][draw(st.integers(0, len(data["surfaces"]) - 1))]
            field = draw(st.sampled_from(["radius", "thickness", "semi_aperture"]))
            surface[field] = surface[field] * draw(st.floats(0.8, 1.2))
        return data
    if kind == "hostile":
        data = json.loads(json.dumps(BUILTIN_LENS))
        for _ in range(draw(st.integers(0, 3))):
            surface = data["surfaces"][draw(st.integers(0, len(data["surfaces"]) - 1))]
            field = draw(st.sampled_from(sorted(surface)))
            surface[field] = draw(st.one_of(_lens_number(), st.floats(-100, 100)))
        return data
    count = draw(st.integers(1, 8))
    surfaces = []
    for i in range(count):
        s = {"radius": draw(_lens_number()), "thickness": draw(st.one_of(st.floats(0, 100), _lens_number())),
             "n_d": draw(st.one_of(st.just(1.0), st.floats(1, 2), _lens_number())),
             "abbe": draw(st.one_of(st.floats(0, 90), _lens_number())),
             "semi_aperture": draw(st.one_of(st.floats(0.1, 30), _lens_number()))}
        if i == count - 1 and draw(st.booleans()):
            s["n_d"] = 1.0
        surfaces.append(s)
    data = {"surfaces": surfaces, "stop_surface": draw(st.one_of(st.integers(-1, 8), st.sampled_from([10 ** 400, 1.0]))),
            "focal_length_mm": draw(st.one_of(st.floats(1, 500), _lens_number())),
            "f_number": draw(st.one_of(st.floats(0.7, 32), _lens_number()))}
    if draw(st.integers(0, 9)) == 0:
        data.pop(draw(st.sampled_from(sorted(data))))
    return data


@settings(FUZZ, max_examples=300)
@given(lens=lens_files(), light=st.sampled_from(LIGHTS))
def test_fuzzed_lens_files_are_rejected_or_render_finite_without_warnings(lens, light, spec_dir):
    import warnings
    lens_path = spec_dir / "lens.json"
    lens_path.write_bytes(_dumps(lens))
    spec = _dumps({"elements": [{"type": "LENS_GHOSTS", "lens": str(lens_path)}]})
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no NumPy overflow warnings either
        outcome = load_sample_render(spec, 0, light, (48, 32), spec_dir)
    _count(spec_dir / ("lens_" + outcome))


def test_the_lens_fuzz_both_renders_and_rejects(spec_dir):
    counts = {p.name: int(p.read_text()) for p in spec_dir.iterdir() if p.name.startswith("lens_")}
    if not counts:
        pytest.skip("run with the lens fuzz test above")
    assert counts.get("lens_rendered", 0) >= 30 and counts.get("lens_rejected", 0) >= 30, counts


@pytest.mark.parametrize("field, value", [("radius", 10 ** 400), ("thickness", -(10 ** 400)),
                                          ("radius", 1e-300), ("n_d", 10 ** 400)],
                         ids=["400-digit-radius", "400-digit-thickness", "radius-1e-300", "400-digit-index"])
def test_a_hostile_lens_number_is_one_line_naming_file_surface_and_field(tmp_path, field, value):
    data = json.loads(json.dumps(BUILTIN_LENS))
    data["surfaces"][1][field] = value
    lens = tmp_path / "lens.json"
    lens.write_text(json.dumps(data))
    spec = tmp_path / "spec.json"
    spec.write_text(json.dumps({"elements": [{"type": "LENS_GHOSTS", "lens": str(lens)}]}))
    for args in (["validate", "-lf", str(spec)],
                 ["render", "-lf", str(spec), "-o", str(tmp_path / "o.png"), "-rx", "48", "-ry", "32"]):
        run = _lfw(*args, cwd=tmp_path)
        assert run.returncode == 2, run.stderr
        assert "Traceback" not in run.stderr and "Warning" not in run.stderr, run.stderr
        first = run.stderr.strip().splitlines()[0]
        assert "lens.json" in first and "surface 1" in first and field in first, first
        assert len(first) < 400, first


# --- the library API's light position ----------------------------------------------------------

COORDS = st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.sampled_from(
    [0.0, -1.0, 47.9, 1e6, -1e6, 1e6 + 1, 1e39, -1e39, 3.5e38, 1e308, 5e-324, math.nan, math.inf]),
    st.integers(-(2 ** 70), 2 ** 70))


@settings(FUZZ, max_examples=200)
@given(x=COORDS, y=COORDS, preset=st.sampled_from(["default", "smartphone", "lf_spark", "dusty_backlight"]),
       glare=st.booleans())
def test_any_api_light_position_renders_finite_or_is_a_clear_value_error(x, y, preset, glare):
    template = load_spec(preset)
    spec = sample_spec(template, 1)
    if glare:  # the element that once turned (1e39, 0) into NaN
        from lfw.spec import parse_spec
        spec = sample_spec(parse_spec({"elements": [{"type": "VEILING_GLARE"}]}), 1)
    try:
        image = render_flare(spec, 48, 32, (x, y))
    except ValueError as exc:
        assert "light position" in str(exc)
        assert not (abs(float(x)) <= 1e6 and abs(float(y)) <= 1e6), (x, y)
        return
    assert np.isfinite(image).all() and image.min() >= 0.0
