"""Lens prescriptions and paraxial ray-transfer (ABCD) matrices.

Units: mm, nm.  A ray is the column vector (y, u): height (mm) and slope
dy/dz (radians, paraxial).  Radius sign: > 0 when the centre of curvature
lies after the surface; 0 = flat.  Reflected light is followed in the
unfolded frame (z axis reversed after each reflection, as in Lee &
Eisemann 2013, "Practical real-time lens-flare rendering").

JSON schema: {"name", "source", "focal_length_mm", "f_number",
"stop_surface" (index from 0 at the front), "surfaces": [{"radius",
"thickness" (to the next surface; the last one's is ignored), "n_d" and
"abbe" of the medium after the surface (1.0 / 0 = air), "semi_aperture"}]}.
"""

from __future__ import annotations

import functools
import json
import math
from dataclasses import dataclass
from dataclasses import field as dc_field
from importlib import resources
from pathlib import Path

import numpy as np

from lfw.errors import SpecError
from lfw.io.textfiles import read_text_file

D_LINE_NM = 587.6
F_LINE_NM = 486.1
C_LINE_NM = 656.3


@dataclass(frozen=True)
class Surface:
    """One refracting surface; n_d / abbe describe the medium after it."""

    radius: float
    thickness: float
    n_d: float
    abbe: float
    semi_aperture: float


@dataclass(frozen=True)
class Lens:
    """A lens prescription (hashable, usable as a cache key)."""

    name: str
    surfaces: tuple
    stop_surface: int
    focal_length_mm: float
    f_number: float
    source: str = ""
    path: str = dc_field(default="", compare=False)  # where it was loaded from


def refractive_index(n_d: float, abbe: float, wavelength_nm) -> np.ndarray:
    """Index at `wavelength_nm` from n_d and Abbe number (2-term Cauchy).

    n = A + B / lambda^2 with n(587.6) = n_d and n(486.1) - n(656.3) =
    (n_d - 1) / abbe; abbe = 0 means no dispersion (air).
    """
    wl = np.asarray(wavelength_nm, dtype=np.float64)
    if abbe == 0:
        return np.full(wl.shape, float(n_d))
    b = (n_d - 1.0) / abbe / (F_LINE_NM**-2 - C_LINE_NM**-2)
    return n_d + b * (wl**-2 - D_LINE_NM**-2)


def translation_matrix(distance_mm: float) -> np.ndarray:
    """Free propagation over `distance_mm`."""
    return np.array([[1.0, distance_mm], [0.0, 1.0]])


def refraction_matrix(radius_mm: float, n1: float, n2: float) -> np.ndarray:
    """Refraction from index n1 into n2 at a sphere of radius `radius_mm`."""
    power = 0.0 if radius_mm == 0 else (n1 - n2) / (n2 * radius_mm)
    return np.array([[1.0, 0.0], [power, n1 / n2]])


def reflection_matrix(radius_mm: float) -> np.ndarray:
    """Reflection at a mirror of radius `radius_mm` (as seen by the light)."""
    return np.array([[1.0, 0.0], [0.0 if radius_mm == 0 else 2.0 / radius_mm, 1.0]])


def indices(lens: Lens, wavelength_nm: float) -> np.ndarray:
    """Index before surface 0 (air) then after each surface, (n + 1,)."""
    n = [1.0] + [float(refractive_index(s.n_d, s.abbe, wavelength_nm)) for s in lens.surfaces]
    return np.array(n)


@functools.lru_cache(maxsize=256)
def _system_matrix(lens: Lens, wavelength_nm: float) -> np.ndarray:
    n = indices(lens, wavelength_nm)
    m = np.eye(2)
    for k, s in enumerate(lens.surfaces):
        if k:
            m = translation_matrix(lens.surfaces[k - 1].thickness) @ m
        m = refraction_matrix(s.radius, n[k], n[k + 1]) @ m
    m.setflags(write=False)
    return m


def system_matrix(lens: Lens, wavelength_nm: float = D_LINE_NM) -> np.ndarray:
    """2x2 matrix from the first surface's vertex to just after the last."""
    return _system_matrix(lens, float(wavelength_nm))


def effective_focal_length(lens: Lens, wavelength_nm: float = D_LINE_NM) -> float:
    """Paraxial effective focal length (mm), -1 / C (air on both sides)."""
    return -1.0 / system_matrix(lens, wavelength_nm)[1, 0]


def back_focal_distance(lens: Lens, wavelength_nm: float = D_LINE_NM) -> float:
    """Distance (mm) from the last vertex to the paraxial focus, -A / C."""
    m = system_matrix(lens, wavelength_nm)
    return -m[0, 0] / m[1, 0]


# ---------------------------------------------------------------- loading

_FIELDS = ("radius", "thickness", "n_d", "abbe", "semi_aperture")
MAX_MAGNITUDE = 1.0e6  # mm (or index, Abbe number): keeps the ray-transfer matrices finite
MIN_RADIUS = 1.0e-3  # mm, a curved surface's smallest radius (a microscope lens's are ~1 mm)
MAX_SURFACES = 32  # a 32-surface lens has 378 ghost pairs; bounds LENS_GHOSTS cost


class LensError(SpecError):
    """A lens prescription is missing or invalid (a spec problem: the spec names the lens)."""

    def __init__(self, message: str):
        super().__init__([message])


def _shown(value) -> str:
    """A value for a message: a huge integer as its size, anything else as ``repr`` cut to 60 characters."""
    if isinstance(value, int) and not isinstance(value, bool) and abs(value) > 10 ** 30:
        return f"an integer of {len(str(abs(value)))} digits" if abs(value) < 10 ** 4000 else "a huge integer"
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def _number(where: str, field: str, value, *, minimum=None, strict=False) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise LensError(f"{where}: field '{field}' must be a number, got {_shown(value)}")
    try:
        number = float(value)
    except OverflowError:  # an integer beyond float range
        number = math.inf
    if math.isnan(number) or (math.isinf(number) and isinstance(value, float)):
        raise LensError(f"{where}: field '{field}' must be finite, got {_shown(value)}")
    if abs(number) > MAX_MAGNITUDE:
        raise LensError(f"{where}: field '{field}' must be within +-{MAX_MAGNITUDE:g}, got {_shown(value)}")
    value = number
    if minimum is not None and (value <= minimum if strict else value < minimum):
        op = ">" if strict else ">="
        raise LensError(f"{where}: field '{field}' must be {op} {minimum}, got {_shown(value)}")
    return value


def _radius(where: str, value) -> float:
    """A surface radius: 0 (flat) or at least :data:`MIN_RADIUS` mm in size."""
    radius = _number(where, "radius", value)
    if radius != 0.0 and abs(radius) < MIN_RADIUS:
        raise LensError(f"{where}: field 'radius' must be 0 (flat) or at least {MIN_RADIUS:g} mm in size, "
                        f"got {_shown(value)}")
    return radius


def parse_lens(data, origin: str = "<dict>") -> Lens:
    """Validate a decoded prescription; errors name `origin`, surface, field."""
    if not isinstance(data, dict):
        raise LensError(f"{origin}: top level must be a JSON object")
    for field in ("surfaces", "stop_surface", "focal_length_mm", "f_number"):
        if field not in data:
            raise LensError(f"{origin}: missing field '{field}'")
    raw = data["surfaces"]
    if not isinstance(raw, list) or not 2 <= len(raw) <= MAX_SURFACES:
        raise LensError(f"{origin}: field 'surfaces' must be a list of 2 to {MAX_SURFACES} surfaces")
    surfaces = []
    for i, s in enumerate(raw):
        where = f"{origin}: surface {i}"
        if not isinstance(s, dict):
            raise LensError(f"{where}: must be a JSON object")
        for field in _FIELDS:
            if field not in s:
                raise LensError(f"{where}: missing field '{field}'")
        surfaces.append(Surface(
            radius=_radius(where, s["radius"]),
            thickness=_number(where, "thickness", s["thickness"], minimum=0.0),
            n_d=_number(where, "n_d", s["n_d"], minimum=1.0),
            abbe=_number(where, "abbe", s["abbe"], minimum=0.0),
            semi_aperture=_number(where, "semi_aperture", s["semi_aperture"], minimum=0.0,
                                  strict=True),
        ))
    if surfaces[-1].n_d != 1.0:
        raise LensError(f"{origin}: surface {len(surfaces) - 1}: field 'n_d' must be 1.0 "
                         "(the last surface must exit into air)")
    stop = data["stop_surface"]
    if isinstance(stop, bool) or not isinstance(stop, int) or not 0 <= stop < len(surfaces):
        raise LensError(f"{origin}: field 'stop_surface' must be a surface index "
                         f"0..{len(surfaces) - 1}, got {_shown(stop)}")
    lens = Lens(
        name=str(data.get("name", Path(origin).stem)),
        surfaces=tuple(surfaces),
        stop_surface=stop,
        focal_length_mm=_number(origin, "focal_length_mm", data["focal_length_mm"],
                                minimum=0.0, strict=True),
        f_number=_number(origin, "f_number", data["f_number"], minimum=0.0, strict=True),
        source=str(data.get("source", "")),
        path=origin,
    )
    _check_matrices(lens, origin)
    return lens


def _check_matrices(lens: Lens, origin: str) -> None:
    """LensError unless the system's ray-transfer matrix (every wavelength) is finite and
    the lens has a focus (each ghost path's: :func:`lfw.optics.ghosts.checked_lens`)."""
    with np.errstate(all="ignore"):
        system = system_matrix(lens)
    if not np.isfinite(system).all():
        raise LensError(beyond_float_range(origin))
    if system[1, 0] == 0.0 or not math.isfinite(-1.0 / system[1, 0]):
        raise LensError(f"{origin}: lens is afocal (no focal length)")


def beyond_float_range(origin: str) -> str:
    """The message for a prescription whose paraxial rays overflow."""
    return (f"{origin}: the surfaces' radii, thicknesses and indices send paraxial rays beyond "
            "float range (radii too small or indices too large for this many surfaces)")


def load_lens_file(path) -> Lens:
    """Read and validate a prescription JSON file (str, Path or Traversable)."""
    origin = str(path)
    if isinstance(path, (str, Path)):
        text = read_text_file(path, what="lens", error=lambda problems, name: LensError(f"{name}: {problems[0]}"))
    else:
        try:
            text = path.read_text(encoding="utf-8")
        except OSError as exc:
            raise LensError(f"{origin}: cannot read lens file ({exc})") from exc
    try:
        data = json.loads(text)
    except (ValueError, RecursionError) as exc:  # JSONDecodeError is a ValueError
        raise LensError(f"{origin}: invalid JSON ({exc})") from None
    return parse_lens(data, origin)


ALIASES = {
    "double-gauss": "kodak-100mm-f3.8",
    "kodak": "kodak-100mm-f3.8",
    "leica-35": "leica-35mm-f1.4",
    "leica": "leica-35mm-f1.4",
    "heliar": "heliar-105mm-f3.5",
}


def builtin_lenses() -> dict:
    """Built-in prescriptions: name (file stem) -> path (Traversable)."""
    folder = resources.files("lfw") / "data" / "lenses"
    return {p.name[:-5]: p for p in sorted(folder.iterdir(), key=lambda p: p.name)
            if p.name.endswith(".json")}


@functools.lru_cache(maxsize=32)
def _load_builtin(name: str) -> Lens:
    return load_lens_file(builtin_lenses()[name])


def load_lens(name_or_path) -> Lens:
    """Load a built-in lens by name or alias, or a JSON file by path."""
    if isinstance(name_or_path, Lens):
        return name_or_path
    key = str(name_or_path)
    key = ALIASES.get(key.lower(), key)
    if key in builtin_lenses():
        return _load_builtin(key)
    if _is_file(key):
        return load_lens_file(key)
    names = sorted(builtin_lenses()) + sorted(ALIASES)
    raise LensError(f"{name_or_path!r}: no such lens file or built-in lens ({', '.join(names)})")


def _is_file(name: str) -> bool:
    try:
        return Path(name).is_file()
    except (OSError, ValueError):  # a name too long or with a NUL byte
        return False
