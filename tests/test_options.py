"""One options object for every front end: the same bad value, the same sentence."""
from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from lfw.cli.main import main
from lfw.options import FlareOptions, OptionError, parse_lights, parse_origin

BAD = [("lights", "3-1"), ("lights", "x"), ("lights", "65"), ("origin", "12"), ("origin", "5,-2e6"),
       ("origin", "middle"), ("outside_image", "-1"), ("outside_image", "2000")]


def library_messages(option, value) -> dict[str, str]:
    """The message each Python front end gives for ``option=value``."""
    from lfw.dataset import generate
    torch = pytest.importorskip("lfw.torch")
    albumentations = pytest.importorskip("lfw.albumentations")
    if option == "outside_image":
        value = float(value)
    fronts = {"generate": lambda: generate(1, "never_written", **{option: value}),
              "FlareDataset": lambda: torch.FlareDataset(1, size=8, **{option: value}),
              "LensFlare": lambda: albumentations.LensFlare(**{option: value}),
              "FlareOptions.parse": lambda: FlareOptions.parse(**{option: value})}
    out = {}
    for name, make in fronts.items():
        with pytest.raises(OptionError) as err:
            make()
        out[name] = str(err.value)
    return out


@pytest.mark.parametrize("option, value", BAD)
def test_a_bad_value_gives_the_same_message_from_every_front_end(option, value, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    messages = library_messages(option, value)
    assert len(set(messages.values())) == 1, messages
    message = messages["generate"]
    assert message.startswith(f"{option} must be") and value in message
    flag = f"--{option}"
    assert main(["gen", "-s", "1", "-o", str(tmp_path / "o"), flag, value]) == 2
    err = capsys.readouterr().err
    assert err == f"lfw gen: error: {flag}{message[len(option):]}\n"
    assert not (tmp_path / "o").exists() and not (tmp_path / "never_written").exists()


@pytest.mark.parametrize("value", ["blue", "Spec"])
def test_a_bad_color_or_mode_reads_the_same_in_every_library_front_end(value):
    for option in ("color", "mode"):
        messages = library_messages(option, value)
        assert set(messages.values()) == {f"{option} must be one of "
                                          f"{'spec, auto' if option == 'color' else 'linear, max, screen, add, alpha'}"
                                          f", got {value!r}"}, messages


def test_color_auto_without_origin_auto_is_refused_alike_everywhere(tmp_path, capsys):
    messages = library_messages("color", "auto")
    assert set(messages.values()) == {"color auto takes each flare's colour from the lamp it sits on; use it "
                                      "with origin auto (got origin random)"}
    assert main(["gen", "-s", "1", "-o", str(tmp_path / "o"), "--color", "auto"]) == 2
    assert capsys.readouterr().err == ("lfw gen: error: --color auto takes each flare's colour from the lamp it "
                                       "sits on; use it with --origin auto (got --origin random)\n")


def test_centre_is_center_in_every_front_end(tmp_path):
    torch = pytest.importorskip("lfw.torch")
    albumentations = pytest.importorskip("lfw.albumentations")
    assert FlareOptions.parse(origin="centre") == FlareOptions.parse(origin="center")
    assert FlareOptions.parse(origin="centre").origin_mode == "center"
    a = torch.FlareDataset(2, size=(24, 32), seed=3, origin="centre")[1]
    b = torch.FlareDataset(2, size=(24, 32), seed=3, origin="center")[1]
    assert all(np.array_equal(a[k].numpy(), b[k].numpy()) for k in a)
    img = np.full((24, 32, 3), 40, np.uint8)
    flared = [albumentations.LensFlare(origin=o, p=1.0).render(img, 5).image for o in ("centre", "center")]
    assert np.array_equal(*flared)
    for spelling in ("centre", "center"):
        assert main(["gen", "-s", "2", "-o", str(tmp_path / spelling), "-rx", "32", "-ry", "24", "--seed", "1",
                     "--origin", spelling, "--workers", "1"]) == 0
    assert all((tmp_path / "centre" / n).read_bytes() == (tmp_path / "center" / n).read_bytes()
               for n in ("lf_0000.jpg", "lf_0001.jpg", "metadata.jsonl"))


def test_a_fixed_origin_is_taken_by_the_library_front_ends_too():
    torch = pytest.importorskip("lfw.torch")
    albumentations = pytest.importorskip("lfw.albumentations")
    assert FlareOptions.parse(origin="30,12") == FlareOptions.parse(origin=(30, 12))
    item = torch.FlareDataset(1, size=(24, 32), origin=(30.0, 12.0), spec="lf_basic")[0]
    assert item["flare"][:, 12, 30].max() > item["flare"][:, 2, 2].max()
    out = albumentations.LensFlare(origin="30,12", spec="lf_basic", p=1.0).render(np.zeros((24, 32, 3), np.uint8), 1)
    assert out.sample.origins[0] == (30.0, 12.0)


@pytest.mark.parametrize("args, message", [
    (["--hdr"], "--hdr adds files to training pairs: use it with --pairs"),
    (["--layout", "flare7k", "--format", "jpg"], "--layout flare7k writes PNG files; drop --format jpg"),
    (["--png-level", "10"], "--png-level must be an integer from 0 (stored, fastest) to 9 (smallest), got '10'"),
    (["--quality", "0"], "--quality must be between 1 and 100, got 0"),
])
def test_layout_checks_read_the_same_from_the_cli_and_the_library(args, message, tmp_path, capsys):
    from lfw.dataset import generate
    assert main(["gen", "-s", "1", "-o", str(tmp_path / "o")] + args) == 2
    assert capsys.readouterr().err == f"lfw gen: error: {message}\n"
    kwargs = {"--hdr": {"hdr": True}, "--layout": {"layout": "flare7k", "fmt": "jpg"},
              "--png-level": {"png_level": "10"}, "--quality": {"quality": 0}}[args[0]]
    with pytest.raises(OptionError) as err:
        generate(1, tmp_path / "o", **kwargs)
    library = message.replace("--png-level", "png_level").replace("--format", "fmt").replace("--", "")
    assert str(err.value) == library
    assert not (tmp_path / "o").exists()


@settings(max_examples=200, deadline=None)
@given(st.one_of(st.text(max_size=12), st.integers(-5, 80), st.tuples(st.integers(-3, 70), st.integers(-3, 70))))
def test_any_lights_value_parses_or_is_an_option_error(value):
    try:
        lo, hi = parse_lights(value)
    except OptionError as exc:
        assert str(exc).startswith("lights must be")
    else:
        assert 1 <= lo <= hi <= 64


@settings(max_examples=200, deadline=None)
@given(st.one_of(st.text(max_size=24), st.tuples(st.floats(), st.floats())))
def test_any_origin_value_parses_or_is_an_option_error(value):
    try:
        mode, xy = parse_origin(value)
    except OptionError as exc:
        assert str(exc).startswith("origin must be")
    else:
        assert (mode == "fixed") == (xy is not None) and mode in ("random", "auto", "center", "fixed")
