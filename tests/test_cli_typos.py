"""Misspellings get one line naming the closest spelling; `lfw validate` shows every problem at once."""
from __future__ import annotations

import subprocess
import sys

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from lfw.cli.main import build_parser, main
from lfw.cli.typos import find_typo
from lfw.spec import SpecError, parse_spec
from lfw.suggest import closest
from tests.conftest import lfw_env, write_json


@pytest.mark.parametrize("args, message", [
    (["gen", "--sourse", "8", "-o", "x"], "lfw gen: error: unknown option --sourse; did you mean --source?"),
    (["gen", "-s", "8", "-o", "x", "--seeed", "3"], "lfw gen: error: unknown option --seeed; did you mean --seed?"),
    (["gen", "-s", "8", "-o", "x", "--seeed=3"], "lfw gen: error: unknown option --seeed; did you mean --seed?"),
    (["render", "-lf", "default", "-o", "x.png", "--ref_imgae", "a.png"], "did you mean --ref_image?"),
    (["preview", "--tile-widht", "64", "-o", "x.png"], "unknown option --tile-widht; did you mean --tile-width?"),
    (["--verison"], "lfw: error: unknown option --verison; did you mean --version?"),
    (["gne", "-s", "3"], "lfw: error: unknown command 'gne'; did you mean gen?"),
    (["gen", "-s", "8", "-o", "x", "--zzzzzz"], "lfw gen: error: unknown option --zzzzzz (see lfw gen --help)"),
    (["render", "-lf", "default", "-o", "x.png", "--composite", "lineer"],
     "lfw render: error: argument --composite: invalid choice 'lineer'; did you mean linear?"),
    (["gen", "-s", "8", "-o", "x", "--format=jepg"], "invalid choice 'jepg'; did you mean jpg? (choose from jpg, png)"),
    (["presets", "shw", "default"], "lfw presets: error: unknown action 'shw'; did you mean show? (choose from list, show)"),
])
def test_misspelt_options_and_commands_name_the_closest_spelling(args, message, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(args) == 2
    err = capsys.readouterr().err
    assert err.strip() == err.strip().splitlines()[0], f"more than one line: {err!r}"
    assert message in err
    assert not list(tmp_path.iterdir()), "a rejected command wrote files"


def test_typo_through_the_real_entry_point_is_one_line_without_traceback(tmp_path):
    run = subprocess.run([sys.executable, "-m", "lfw.cli.main", "gen", "--sourse", "8", "-o", "x"],
                         capture_output=True, text=True, cwd=tmp_path, env=lfw_env(), timeout=120)
    assert run.returncode == 2
    assert run.stderr == "lfw gen: error: unknown option --sourse; did you mean --source?\n"


@pytest.mark.parametrize("args", [
    ["gen", "--out", "o", "--so", "3"],               # argparse abbreviations
    ["gen", "-s3", "-o", "o"],                        # value glued to a short option
    ["render", "-lf", "default", "-o", "x.png", "--origin=-5,3"],
    ["composite", "a.png", "b.png", "-o", "c.png", "--", "--not-an-option"],
    ["render", "-lf", "default", "-o", "x.png", "--seed", "-3"],
    ["presets", "show", "default"],
    ["presets"],
    ["composite", "a.png", "b.png", "-o", "c.png", "--mode", "max"],
])
def test_valid_spellings_are_not_typos(args):
    assert find_typo(build_parser(), args) is None


@settings(max_examples=200, deadline=None, derandomize=True)
@given(st.lists(st.text(min_size=1, max_size=12), max_size=6))
def test_typo_check_never_crashes(words):
    result = find_typo(build_parser(), ["gen"] + words)
    assert result is None or isinstance(result[1], str)


@pytest.mark.parametrize("args, message", [
    (["render", "-lf", "smartfone", "-o", "x.png"], "did you mean smartphone?"),
    (["render", "-lf", "vintage", "-o", "x.png"], "did you mean vintage_lens?"),
    (["presets", "show", "smartfone"], "no preset named 'smartfone'; did you mean smartphone?"),
])
def test_misspelt_preset_names(args, message, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(args) == 2
    assert message in capsys.readouterr().err


def test_misspelt_spec_file_next_to_the_real_one(capsys, tmp_path):
    write_json(tmp_path / "my_flare.json", [{"type": "GLOW"}])
    write_json(tmp_path / "abc.json", [{"type": "GLOW"}])
    assert main(["validate", "-lf", str(tmp_path / "my_flaer.json")]) == 2
    assert f"did you mean {tmp_path / 'my_flare.json'}?" in capsys.readouterr().err
    assert main(["validate", "-lf", str(tmp_path / "xyz.json")]) == 2  # nothing alike: no guess
    assert "did you mean" not in capsys.readouterr().err


def test_misspelt_element_type_and_property_names():
    with pytest.raises(SpecError) as info:
        parse_spec([{"type": "STREAK"}], source="f.json")
    assert "elements[0].type: unknown element type 'STREAK'; did you mean STREAKS?" in str(info.value)
    with pytest.raises(SpecError) as info:
        parse_spec([{"type": "glwo"}])
    assert "did you mean GLOW?" in str(info.value)
    t = parse_spec({"colour": [1, 1, 1], "elements": [{"type": "GLOW", "intensty": 2, "zzzz": 1}]})
    assert t.warnings == ["unknown properties ignored: colour (did you mean color?), "
                          "elements[0] (GLOW).intensty (did you mean intensity?), elements[0] (GLOW).zzzz"]
    assert closest("SPARKLE", ["GLOW", "RING"]) is None


BAD = [{"type": "GLOW", "intensty": 2, "scale_x": -1}, {"type": "STREAK"}]


def test_validate_shows_unknown_keys_with_the_errors(tmp_path, capsys):
    spec = write_json(tmp_path / "bad.json", BAD)
    assert main(["validate", "-lf", str(spec)]) == 2
    err = capsys.readouterr().err
    assert "bad.json: 2 problems:" in err
    assert "elements[0] (GLOW).scale_x: must not be negative" in err
    assert "elements[1].type: unknown element type 'STREAK'; did you mean STREAKS?" in err
    assert "warning: unknown properties ignored: elements[0] (GLOW).intensty (did you mean intensity?)" in err


def test_validate_strict_counts_unknown_keys_as_errors_without_saying_ignored(tmp_path, capsys):
    spec = write_json(tmp_path / "bad.json", BAD)
    assert main(["validate", "-lf", str(spec), "--strict"]) == 2
    err = capsys.readouterr().err
    assert "bad.json: 3 problems:" in err
    assert "elements[0] (GLOW).intensty: unknown property; did you mean intensity?" in err
    assert "ignored" not in err
    only_unknown = write_json(tmp_path / "typo.json", [{"type": "GLOW", "intensty": 2}])
    assert main(["validate", "-lf", str(only_unknown), "--strict"]) == 2
    err = capsys.readouterr().err
    assert "elements[0] (GLOW).intensty: unknown property; did you mean intensity?" in err
    assert "ignored" not in err
    assert main(["validate", "-lf", str(only_unknown)]) == 0
    captured = capsys.readouterr()
    assert "unknown properties ignored: elements[0] (GLOW).intensty" in captured.err
    assert "OK, 1 warning (1 element: GLOW" in captured.out


def test_every_command_help_opens_with_its_one_line_description(capsys):
    from lfw.cli.typos import subcommands
    parser = build_parser()
    listed = {a.dest: a.help for a in parser._subparsers._group_actions[0]._choices_actions}
    for name in subcommands(parser):
        with pytest.raises(SystemExit):
            main([name, "--help"])
        out = capsys.readouterr().out
        first = listed.get(name, listed.get("setup"))  # `editor` is setup's alias
        assert first.split(" (")[0] in " ".join(out.split()), name


def test_lfw_editor_is_lfw_setup(capsys):
    with pytest.raises(SystemExit) as done:
        main(["editor", "--help"])
    assert done.value.code == 0
    assert "compose a flare in the browser editor" in capsys.readouterr().out
