"""Contact sheets: a grid of samples of one spec, to see its variety at a glance.

Tile i is the :mod:`lfw.pipeline` sample of seed ``seed + i`` (its spec's
ranges and its light position, uniform over the frame enlarged by
``outside_percent``), labelled ``seed <seed + i>``: ``lfw render -lf SPEC
--seed <that>`` draws the same spec. :func:`tile_sheet` lays out any tiles
(the editor's contact sheets too).
"""
from __future__ import annotations

import math
from collections.abc import Iterable

import cv2
import numpy as np

from lfw.io.limits import check_output_size
from lfw.options import FlareOptions
from lfw.pipeline import RenderRequest, draw_sample, render_sample, resolve_template
from lfw.spec import FlareTemplate

GAP = 2  # pixels of dark grey between tiles
GAP_COLOR = (40, 40, 40)


def sheet_layout(n: int, cols: int | None, tile_w: int, tile_h: int) -> tuple[int, int, int, int]:
    """(cols, rows, sheet width px, sheet height px) of a sheet of ``n`` tiles."""
    if n <= 0:
        raise ValueError(f"number of samples must be positive, got {n}")
    if tile_w <= 0 or tile_h <= 0:
        raise ValueError(f"tile size must be positive, got {tile_w}x{tile_h}")
    cols = int(cols) if cols else math.ceil(math.sqrt(n))
    if cols <= 0:
        raise ValueError(f"number of columns must be positive, got {cols}")
    cols = min(cols, n)
    rows = math.ceil(n / cols)
    return cols, rows, cols * tile_w + (cols - 1) * GAP, rows * tile_h + (rows - 1) * GAP


def render_tile(template: FlareTemplate, seed: int, tile_w: int, tile_h: int, *,
                background: np.ndarray | None = None, outside_percent: float = 20.0,
                label: bool = True) -> np.ndarray:
    """One tile, the pipeline's sample of ``seed``: uint8 sRGB (tile_h, tile_w, 3), labelled."""
    sample = draw_sample(template, seed, tile_w, tile_h, FlareOptions(outside_image=outside_percent))
    tile = render_sample(sample, background, RenderRequest(keep_flare=False)).image
    if label:
        label_tile(tile, f"seed {seed}")
    return tile


def tile_sheet(tiles: Iterable[np.ndarray], n: int, cols: int | None = None) -> np.ndarray:
    """Same-size uint8 RGB tiles (any iterable, drawn one at a time) -> one sheet of
    ``n`` cells, ``cols`` per row (default about sqrt(n)), :data:`GAP` px of
    :data:`GAP_COLOR` between them; cells without a tile stay black."""
    tiles = iter(tiles)
    first = next(tiles)
    tile_h, tile_w = first.shape[:2]
    cols, rows, sheet_w, sheet_h = sheet_layout(n, cols, tile_w, tile_h)
    sheet = np.empty((sheet_h, sheet_w, 3), np.uint8)
    sheet[:] = GAP_COLOR
    for i in range(rows * cols):
        r, c = divmod(i, cols)
        y0, x0 = r * (tile_h + GAP), c * (tile_w + GAP)
        tile = first if i == 0 else next(tiles, None) if i < n else None
        sheet[y0:y0 + tile_h, x0:x0 + tile_w] = 0 if tile is None else tile
    return sheet


def contact_sheet(template: FlareTemplate, n: int = 16, *, seed: int = 0, cols: int | None = None,
                  tile_width: int = 320, tile_height: int | None = None,
                  background: np.ndarray | None = None, outside_percent: float = 20.0) -> np.ndarray:
    """A grid of ``n`` samples of ``template`` -> uint8 sRGB RGB sheet.

    Parameters
    ----------
    template : the spec (may hold ranges).
    n : number of tiles (> 0); tile i uses seed ``seed + i``.
    cols : columns (default ceil(sqrt(n))).
    tile_width : tile width in pixels; ``tile_height`` defaults to the
        background's aspect, else 16:9.
    background : optional uint8 RGB image, resized to the tile and flared in
        linear light (``lfw.color.composite``, mode ``linear``).
    outside_percent : how far the light may go outside the tile (percent of
        its size, as ``lfw gen --outside_image``).

    Returns
    -------
    uint8 array (rows*tile_h + gaps, cols*tile_w + gaps, 3).
    """
    if tile_height is None:
        aspect = background.shape[0] / background.shape[1] if background is not None else 9 / 16
        tile_height = max(1, int(round(tile_width * aspect)))
    _, _, sheet_w, sheet_h = sheet_layout(n, cols, tile_width, tile_height)
    check_output_size(sheet_w, sheet_h, "the contact sheet")
    bg = None
    if background is not None:
        bg = cv2.resize(background, (tile_width, tile_height), interpolation=cv2.INTER_AREA)
    template = resolve_template(template)
    tiles = (render_tile(template, seed + i, tile_width, tile_height, background=bg,
                         outside_percent=outside_percent) for i in range(n))
    return tile_sheet(tiles, n, cols)


def label_tile(tile: np.ndarray, text: str) -> None:
    """Draw ``text`` in the tile's top-left corner, with a dark outline so it reads on bright flares."""
    scale = max(0.3, min(0.6, tile.shape[1] / 640))
    org = (4, 4 + int(round(22 * scale)))
    cv2.putText(tile, text, org, cv2.FONT_HERSHEY_SIMPLEX, scale, (0, 0, 0), 3, cv2.LINE_AA)
    cv2.putText(tile, text, org, cv2.FONT_HERSHEY_SIMPLEX, scale, (255, 255, 140), 1, cv2.LINE_AA)
