"""``paper``: one flared image per sample, as the paper's script (the default layout).

``<stem>_lf.<fmt>`` for a folder's sources, ``lf_0000.<fmt>`` ... on black,
in the output folder; JPEG unless ``--format png``.
"""
from __future__ import annotations

from lfw.dataset.layouts._base import Layout, image_payload, suffix_of


class Paper(Layout):
    name = "paper"
    unnamed = True  # the first layout: its records and fingerprints predate --layout

    def files(self, out_name, options, gt_suffix=".png"):
        return {"input": out_name}

    def payloads(self, rendered, options, files):
        return {"input": image_payload(lambda: rendered.out.image, suffix_of(files["input"]), options.quality,
                                       options.png_level)}


LAYOUT = Paper()
