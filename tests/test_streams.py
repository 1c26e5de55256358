"""Named random streams (lfw.streams): independent by name, stable for a seed."""
from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

from lfw.streams import STREAMS, property_stream, stream

SRC = Path(__file__).resolve().parent.parent / "src" / "lfw"


def test_every_salted_stream_draws_its_own_numbers():
    salted = [name for name, salt in STREAMS.items() if salt is not None]
    draws = {name: tuple(stream(name, 12345).integers(0, 2**62, 4)) for name in salted}
    assert len(salted) >= 4 and len(set(draws.values())) == len(salted)


def test_unsalted_streams_keep_the_values_of_earlier_releases():
    assert np.array_equal(stream("aperture.dust", 99).random(3), np.random.default_rng(99).random(3))


def test_a_stream_repeats_for_the_same_keys_and_differs_for_others():
    a = stream("origin", 7).random(8)
    assert np.array_equal(a, stream("origin", 7).random(8))
    assert not np.array_equal(a, stream("origin", 8).random(8))


def test_keys_beyond_64_bits_and_negative_keys_are_reduced_not_refused():
    assert np.array_equal(stream("origin", -1).random(3), stream("origin", 2**64 - 1).random(3))


def test_unknown_stream_name_is_refused():
    with pytest.raises(KeyError):
        stream("no_such_stream", 1)


def test_property_streams_differ_by_slot_and_name():
    a = property_stream(5, 0, "intensity").random()
    assert a != property_stream(5, 1, "intensity").random()
    assert a != property_stream(5, 0, "scale_x").random()


def test_no_module_makes_its_own_generator():
    """Every random draw in the package goes through lfw.streams (so it has a name)."""
    offenders = []
    pattern = re.compile(r"default_rng\(|RandomState\(|np\.random\.(rand|normal|uniform|seed)\b|^import random")
    for path in SRC.rglob("*.py"):
        if path.name == "streams.py":
            continue
        for i, line in enumerate(path.read_text().splitlines(), 1):
            if pattern.search(line):
                offenders.append(f"{path.relative_to(SRC)}:{i}: {line.strip()}")
    assert offenders == []
