"""Blender-style integer cell noise, so a seed gives the add-on's layout, and smooth wave noise built on it."""
from __future__ import annotations

import numpy as np


def cell_noise(n) -> np.ndarray | float:
    """Deterministic hash of integer(s) ``n`` -> value(s) in -1..1.

    ``n ^= n << 13``; ``U = (n*(n*n*15731 + 789221) + 1376312589) / 2**32``
    in uint32 arithmetic; returns ``2U - 1``.
    """
    arr = _as_uint32(n)
    with np.errstate(over="ignore"):
        x = arr ^ (arr << np.uint32(13))
        x = x * (x * x * np.uint32(15731) + np.uint32(789221)) + np.uint32(1376312589)
    u = x.astype(np.float64) / 4294967296.0
    out = 2.0 * u - 1.0
    if np.ndim(n) == 0:
        return float(out)
    return out


def wave_noise(x: np.ndarray, periods, seed: int, salt: tuple[int, int]) -> np.ndarray:
    """Smooth noise in -1..1 at ``x``: the mean of sines of the given ``periods`` (units of
    ``x``), each with a phase from ``cell_noise(seed * salt[0] + k + salt[1])`` (k: the sine's
    index; the salt keeps one seed's noises apart)."""
    out = np.zeros_like(x)
    for k, period in enumerate(periods):
        phase = np.pi * cell_noise((seed * salt[0] + k + salt[1]) % 2 ** 32)
        out += np.sin(x * np.float32(2 * np.pi / period) + np.float32(phase)).astype(out.dtype)
    return out / np.float32(len(periods))


def _as_uint32(n) -> np.ndarray:
    """Integer(s) modulo 2**32 as uint32 (any size: seeds reach 2**63 and beyond when offset)."""
    if isinstance(n, (int, np.integer)):
        return np.asarray(int(n) % 2 ** 32, dtype=np.uint32)
    arr = np.asarray(n)
    if arr.dtype == object:  # Python ints beyond int64
        return np.array([int(v) % 2 ** 32 for v in arr.ravel()], dtype=np.uint32).reshape(arr.shape)
    return arr.astype(np.int64).astype(np.uint32)
