"""``webdataset``: the ``pairs`` files in tar shards of a fixed sample count.

Each sample is one key (its file stem) with the members ``<key>.input.png``,
``<key>.gt.png|.jpg``, ``<key>.flare.png``, ``<key>.mask.png`` and, with
``--hdr`` / ``--components``, ``<key>.flare.exr`` / ``<key>.light.png`` ...,
plus ``<key>.json`` (its log record). Rendering and encoding are the pairs
layout's; the shards are written by :mod:`lfw.dataset.shards`. PNGs default
to level 1 (compressed: a shard is read whole).
"""
from __future__ import annotations

from lfw.dataset.layouts.pairs import Pairs

#: samples per shard when ``shard_size`` is not given
SHARD_SIZE = 100


class WebDataset(Pairs):
    name = "webdataset"
    png_level = 1
    folders = ()
    sharded = True

    def fingerprint(self, options):
        return {"layout": self.name, "gt_format": "source"}


LAYOUT = WebDataset()
