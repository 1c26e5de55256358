"""Texture lookup by name: built-in procedural textures or user image files."""
from __future__ import annotations

import re
from functools import lru_cache
from pathlib import Path

import cv2
import numpy as np

from lfw.textures import dirt, procedural

_POLY = re.compile(r"^poly_([a-z]+)_smt(\d)\.png$", re.IGNORECASE)

BUILTIN_TEXTURES = tuple(
    [f"Poly_{shape}_smt{k}.png" for shape in procedural.POLYGON_SIDES for k in range(3)]
    + ["Glow.jpg"] + [f"Lens_Dirt_{n}.png" for n in range(1, dirt.DIRT_VARIANTS + 1)]
)


class TextureError(ValueError):
    """A texture could not be found or read."""


def _poly_parts(name: str):
    m = _POLY.match(name)
    if m and m.group(1).lower() in procedural.POLYGON_SIDES and int(m.group(2)) in procedural.SOFTNESS:
        return procedural.POLYGON_SIDES[m.group(1).lower()], int(m.group(2))
    return None


def is_builtin_texture(name: str) -> bool:
    """True for the add-on texture names we generate procedurally."""
    return _poly_parts(name) is not None or name.lower() == "glow.jpg" or dirt.is_dirt_name(name)


@lru_cache(maxsize=64)
def load_texture(name: str) -> np.ndarray:
    """Texture -> float32 linear-light array, (H, W) grey or (H, W, 3) colour.

    Built-in names are generated; anything else is read as an image file
    (PNG/JPEG..., grey or colour, alpha multiplies the colour).
    """
    poly = _poly_parts(name)
    if poly is not None:
        return procedural.polygon_disc(*poly)
    if name.lower() == "glow.jpg":
        return procedural.glow_disc()
    if dirt.is_dirt_name(name):
        return dirt.dirt_texture(name)
    return _read_user_texture(name)


def _read_user_texture(path: str) -> np.ndarray:
    from lfw.colorspace import srgb_to_linear
    p = Path(path)
    if not p.is_file():
        raise TextureError(f"texture {path!r} is neither a built-in texture nor a readable image file")
    img = cv2.imdecode(np.fromfile(str(p), dtype=np.uint8), cv2.IMREAD_UNCHANGED)
    if img is None:
        raise TextureError(f"texture {path!r} is not an image OpenCV can read")
    scale = 255.0 if img.dtype == np.uint8 else 65535.0
    img = img.astype(np.float32) / scale
    if img.ndim == 2:
        return srgb_to_linear(img)
    if img.shape[2] == 1:
        return srgb_to_linear(img[..., 0])
    rgb = srgb_to_linear(img[..., 2::-1])
    if img.shape[2] == 4:
        rgb = rgb * img[..., 3:4]
    if np.allclose(rgb[..., 0], rgb[..., 1]) and np.allclose(rgb[..., 1], rgb[..., 2]):
        return np.ascontiguousarray(rgb[..., 0])
    return np.ascontiguousarray(rgb, dtype=np.float32)


@lru_cache(maxsize=256)
def texture_mip(name: str, level: int) -> np.ndarray:
    """Texture downsampled by 2**level (area filter), for small sprites."""
    tex = load_texture(name)
    if level <= 0:
        return tex
    h, w = tex.shape[:2]
    f = 2 ** level
    return cv2.resize(tex, (max(1, w // f), max(1, h // f)), interpolation=cv2.INTER_AREA)


@lru_cache(maxsize=128)
def ghost_texture(name: str, softness: float, rim: float) -> tuple[np.ndarray, float]:
    """(texture, extent) of a ghost with a soft edge and a bright rim.

    Built-in polygons are regenerated from their signed distance
    (:func:`procedural.ghost_disc`); other textures are blurred by a
    Gaussian of ``softness / 4`` of their radius (``rim`` needs a built-in
    polygon: an image has no outline to brighten). ``extent``: half-size of
    the texture in ghost radii (a soft edge reaches past the radius).
    """
    poly = _poly_parts(name)
    if poly is not None:
        return procedural.ghost_disc(poly[0], poly[1], softness, rim), procedural.ghost_extent(poly[1], softness)
    tex = load_texture(name)
    if softness <= 0:
        return tex, 1.0
    extent = 1.0 + softness / 2
    h, w = tex.shape[:2]
    pad_y, pad_x = int(round(h * (extent - 1) / 2)), int(round(w * (extent - 1) / 2))
    padded = cv2.copyMakeBorder(tex, pad_y, pad_y, pad_x, pad_x, cv2.BORDER_CONSTANT, value=0)
    sigma = softness / 4 * min(h, w) / 2
    return cv2.GaussianBlur(padded, (0, 0), sigma), extent


@lru_cache(maxsize=256)
def ghost_texture_mip(name: str, softness: float, rim: float, level: int) -> np.ndarray:
    """:func:`ghost_texture` downsampled by 2**level (area filter), cached."""
    tex = ghost_texture(name, softness, rim)[0]
    if level <= 0:
        return tex
    h, w = tex.shape[:2]
    return cv2.resize(tex, (max(1, w >> level), max(1, h >> level)), interpolation=cv2.INTER_AREA)
