"""Cached textures (decoded, mips, ghost discs, feathered copies) share one budget in bytes."""
import cv2
import numpy as np
import pytest

from lfw.textures import cache
from lfw.textures.library import load_texture, texture_mip


@pytest.fixture
def small_budget():
    cache.clear()
    cache.set_budget(1.0)  # MiB
    yield
    cache.set_budget(None)
    cache.clear()


def _texture(path, side, value):
    cv2.imwrite(str(path), np.full((side, side, 3), (value, value + 30, value + 60), np.uint8))  # colour
    return str(path)


def test_the_texture_caches_never_hold_more_than_the_budget(tmp_path, small_budget):
    names = [_texture(tmp_path / f"t{i}.png", 160, 20 + i) for i in range(8)]  # 160*160*12 B = 300 kB each
    for name in names:
        load_texture(name)
        texture_mip(name, 1)
        assert cache.cached_bytes() <= 2 ** 20
    assert cache.cached_bytes() > 0
    last = load_texture(names[-1])
    assert load_texture(names[-1]) is last  # the most recent are kept (and handed out again)


def test_a_texture_larger_than_the_whole_budget_is_used_without_being_kept(tmp_path, small_budget):
    big = _texture(tmp_path / "big.png", 400, 90)  # 400*400*12 B = 1.9 MB
    tex = load_texture(big)
    assert tex.shape[:2] == (400, 400) and cache.cached_bytes() == 0
    assert np.array_equal(load_texture(big), tex)


def test_least_recently_used_go_first(tmp_path, small_budget):
    a, b, c, d = (_texture(tmp_path / f"{n}.png", 160, 40) for n in "abcd")
    first = load_texture(a)
    load_texture(b)
    load_texture(c)
    assert load_texture(a) is first  # used again: now the most recent
    load_texture(d)  # over the budget: b, the least recently used, goes
    assert load_texture(a) is first
