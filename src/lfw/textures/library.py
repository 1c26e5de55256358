"""Texture lookup by name: built-in procedural textures or user image files."""
from __future__ import annotations

from functools import lru_cache
from pathlib import Path

import cv2
import numpy as np

from lfw.errors import SpecError
from lfw.textures import dirt, procedural
from lfw.textures.cache import texture_cache
from lfw.textures.procedural import poly_parts

BUILTIN_TEXTURES = tuple(
    [f"Poly_{shape}_smt{k}.png" for shape in procedural.POLYGON_SIDES for k in range(3)]
    + ["Glow.jpg"] + [f"Lens_Dirt_{n}.png" for n in range(1, dirt.DIRT_VARIANTS + 1)]
)


class TextureError(SpecError):
    """A texture could not be found or read (a spec problem: the spec names it)."""


def is_builtin_texture(name: str) -> bool:
    """True for the add-on texture names we generate procedurally."""
    return poly_parts(name) is not None or name.lower() == "glow.jpg" or dirt.is_dirt_name(name)


@texture_cache
def load_texture(name: str) -> np.ndarray:
    """Texture -> float32 linear-light array, (H, W) grey or (H, W, 3) colour.

    Built-in names are generated; anything else is read as an image file
    (PNG/JPEG..., grey or colour, alpha multiplies the colour).
    """
    poly = poly_parts(name)
    if poly is not None:
        return procedural.polygon_disc(*poly)
    if name.lower() == "glow.jpg":
        return procedural.glow_disc()
    if dirt.is_dirt_name(name):
        return dirt.dirt_texture(name)
    return _read_user_texture(name)


def _read_user_texture(path: str) -> np.ndarray:
    from lfw.io.images import ImageReadError, read_image
    try:
        img = read_image(path, cv2.IMREAD_UNCHANGED, what=f"texture {_short(path)}")
    except ImageReadError as exc:
        raise TextureError(str(exc)) from None
    return texture_from_decoded(img)


@lru_cache(maxsize=2)
def _srgb_lut(levels: int) -> np.ndarray:
    """Integer code -> linear light, float32, for ``levels`` codes (256 or 65536)."""
    from lfw.color.srgb import srgb_to_linear
    return srgb_to_linear(np.arange(levels, dtype=np.float32) / float(levels - 1))


def texture_from_decoded(img: np.ndarray) -> np.ndarray:
    """A decoded image (OpenCV order: grey, BGR or BGRA; 8 or 16 bit) -> float32
    linear light, (H, W) when all colour channels are equal, else (H, W, 3);
    alpha multiplies the colour.

    Integer codes go through a lookup table (the same values as
    ``srgb_to_linear(code / max)``) and channels are swapped before the
    conversion, so an 8192 x 8192 texture costs about 1 GB at peak, not 3.4.
    """
    if img.ndim == 3 and img.shape[2] == 1:
        img = img[..., 0]
    if img.dtype not in (np.uint8, np.uint16) or (img.ndim == 3 and img.shape[2] not in (3, 4)):
        return _texture_from_float(img)
    lut = _srgb_lut(256 if img.dtype == np.uint8 else 65536)
    if img.ndim == 2:
        return _lookup(lut, img)
    rgb = _lookup(lut, cv2.cvtColor(img, cv2.COLOR_BGRA2RGB if img.shape[2] == 4 else cv2.COLOR_BGR2RGB))
    if img.shape[2] == 4:
        rgb *= img[..., 3:4].astype(np.float32) / (255.0 if img.dtype == np.uint8 else 65535.0)
    if np.array_equal(rgb[..., 0], rgb[..., 1]) and np.array_equal(rgb[..., 1], rgb[..., 2]):
        return np.ascontiguousarray(rgb[..., 0])
    return rgb


def _lookup(lut: np.ndarray, codes: np.ndarray) -> np.ndarray:
    """``lut[codes]`` as float32 without an int64 copy of the codes (row blocks for 16 bit)."""
    if codes.dtype == np.uint8:
        return cv2.LUT(np.ascontiguousarray(codes), lut)
    out = np.empty(codes.shape, np.float32)
    step = max(1, (1 << 22) // max(1, codes[0].size))
    for r in range(0, codes.shape[0], step):
        np.take(lut, codes[r:r + step], out=out[r:r + step])
    return out


def _texture_from_float(img: np.ndarray) -> np.ndarray:
    """Other decoded images (float TIFF, odd channel counts): the general formula."""
    from lfw.color.srgb import srgb_to_linear
    scale = 255.0 if img.dtype == np.uint8 else 65535.0
    img = img.astype(np.float32) / scale
    if img.ndim == 2:
        return srgb_to_linear(img)
    rgb = srgb_to_linear(img[..., 2::-1])
    if img.shape[2] == 4:
        rgb = rgb * img[..., 3:4]
    if np.allclose(rgb[..., 0], rgb[..., 1]) and np.allclose(rgb[..., 1], rgb[..., 2]):
        return np.ascontiguousarray(rgb[..., 0])
    return np.ascontiguousarray(rgb, dtype=np.float32)


def _short(name: str, limit: int = 200) -> str:
    return repr(name) if len(name) <= limit else repr(name[:limit - 3] + "...")


def texture_file_problem(path: str | Path, name: str | None = None) -> str | None:
    """Why the user texture file ``path`` cannot be used (not a regular file,
    no image header, over the pixel limit), or None; reads the header only.
    Messages name the texture as ``name`` (default: the path)."""
    from lfw.io.limits import ImageReadError, check_image_bytes, regular_file_problem
    what = f"texture {_short(str(path) if name is None else name)}"
    problem = regular_file_problem(path)
    if problem:
        return f"{what}: {problem}"
    try:
        with open(path, "rb") as f:
            head = f.read(1 << 16)
        if not head:
            return f"{what}: empty file, not an image"
        check_image_bytes(head, what)
    except ImageReadError as exc:
        return str(exc)
    except OSError as exc:
        return f"{what}: cannot read ({exc.strerror or exc})"
    return None


@texture_cache
def texture_mip(name: str, level: int) -> np.ndarray:
    """Texture downsampled by 2**level (area filter), for small sprites."""
    tex = load_texture(name)
    if level <= 0:
        return tex
    h, w = tex.shape[:2]
    f = 2 ** level
    return cv2.resize(tex, (max(1, w // f), max(1, h // f)), interpolation=cv2.INTER_AREA)


@texture_cache
def ghost_texture(name: str, softness: float, rim: float) -> tuple[np.ndarray, float]:
    """(texture, extent) of a ghost with a soft edge and a bright rim.

    Built-in polygons are regenerated from their signed distance
    (:func:`procedural.ghost_disc`); other textures are blurred by a
    Gaussian of ``softness / 4`` of their radius (``rim`` needs a built-in
    polygon: an image has no outline to brighten). ``extent``: half-size of
    the texture in ghost radii (a soft edge reaches past the radius).
    """
    poly = poly_parts(name)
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


@texture_cache
def ghost_texture_mip(name: str, softness: float, rim: float, level: int) -> np.ndarray:
    """:func:`ghost_texture` downsampled by 2**level (area filter), cached."""
    tex = ghost_texture(name, softness, rim)[0]
    if level <= 0:
        return tex
    h, w = tex.shape[:2]
    return cv2.resize(tex, (max(1, w >> level), max(1, h >> level)), interpolation=cv2.INTER_AREA)
