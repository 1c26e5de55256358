"""The table of output layouts, one module each (see :class:`Layout` for the protocol).

Adding a layout is one module in this package and one line in :data:`LAYOUTS`.
"""
from __future__ import annotations

from lfw.dataset.layouts import flare7k, pairs, paper, webdataset
from lfw.dataset.layouts._base import EXTRAS, Layout, Payload, image_payload
from lfw.options import parse_choice

__all__ = ["ALL_FOLDERS", "DEFAULT_LAYOUT", "EXTRAS", "LAYOUTS", "Layout", "Payload", "get_layout", "image_payload"]

#: ``--layout`` name -> layout, the first the default
LAYOUTS: dict[str, Layout] = {
    "paper": paper.LAYOUT,
    "pairs": pairs.LAYOUT,
    "flare7k": flare7k.LAYOUT,
    "webdataset": webdataset.LAYOUT,
}
assert all(name == layout.name for name, layout in LAYOUTS.items()), LAYOUTS
DEFAULT_LAYOUT = next(iter(LAYOUTS))

#: every folder any layout writes (where killed writes may have left temp files)
ALL_FOLDERS = tuple(dict.fromkeys(f for layout in LAYOUTS.values() for f in layout.folders))


def get_layout(name: str) -> Layout:
    """The layout called ``name``; :class:`~lfw.options.OptionError` naming the choices if none is."""
    return LAYOUTS[parse_choice("layout", name, tuple(LAYOUTS))]
