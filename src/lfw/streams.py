"""Named random streams: every random draw of lfw comes from one of these.

A stream is a NumPy generator seeded by ``[key..., salt]``: the keys say whose
draw it is (a sample's seed, a light's seed, an aperture's seed, a texture's
number), the salt which draw. Two salted streams never share numbers, so
changing how many values one of them draws (``dust_count``, the number of
lights) moves nothing drawn from another. The two unsalted streams of earlier
releases (``aperture.dust``, ``dirt.texture``) are keyed by their keys alone.

The salts are the values of earlier releases, so outputs for a seed are
unchanged. Spec properties draw from :func:`property_stream`, one per
(seed, element slot, property name).
"""
from __future__ import annotations

import zlib

import numpy as np

_U64 = 0xFFFFFFFFFFFFFFFF

#: stream name -> salt appended to the keys (None: the keys alone, the stream
#: of releases before it was named)
STREAMS: dict[str, int | None] = {
    "light_count": 0x11A7,          # how many lights a sample has (key: sample seed)
    "origin": 0x0121,               # where a random light goes (key: light seed)
    "aperture.dust": None,          # dust specks on the aperture (key: DIFFRACTION seed)
    "aperture.scratches": 0x5C7A7C, # scratches on the aperture (key: DIFFRACTION seed)
    "coating.designs": 0x6C47,      # each lens surface's coating design (key: LENS_GHOSTS seed)
    "dirt.texture": None,           # a built-in dirt texture's orbs and specks (key: DIRT_KEY_BASE + n)
    "augment.gamma": 0xA6A1,        # a training sample's transfer exponent (key: sample seed)
    "augment.gain": 0xA6A2,         # its background's exposure gain (key: sample seed)
    "augment.crop": 0xA6A3,         # its background's crop window (key: sample seed)
    "augment.flip": 0xA6A4,         # its background's flips (key: sample seed)
    "epoch.order": 0xE90C,          # EpochSampler's order of an epoch (keys: seed, epoch)
    "demo.photo": 0xDE30,           # lfw demo's synthetic photos (key: photo number)
    "sensor.scene": 0x5E5C,         # sensor noise field of the scene, gt/ and input/ alike (key: sample seed)
    "sensor.flare": 0x5E5F,         # sensor noise field of the flare's own shot noise (key: sample seed)
}

#: key of built-in dirt texture ``dirt_<n>``: ``DIRT_KEY_BASE + n``
DIRT_KEY_BASE = 1000


def stream(name: str, *keys: int) -> np.random.Generator:
    """The generator of stream ``name`` (one of :data:`STREAMS`) for ``keys``.

    Keys are reduced to 64 bits; KeyError for a name that is not registered.
    """
    salt = STREAMS[name]
    entropy = [int(k) & _U64 for k in keys] + ([] if salt is None else [salt])
    return np.random.default_rng(entropy)


def property_stream(seed: int, slot: int, prop: str) -> np.random.Generator:
    """The stream a spec property draws from: element ``slot`` of the spec
    sampled with ``seed``, property ``prop`` (its name's CRC-32 is the salt)."""
    return np.random.default_rng([int(seed) & _U64, int(slot), zlib.crc32(prop.encode())])
