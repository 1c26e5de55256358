"""The rainbow tint of RING, HOOP, IRIS and CAUSTIC (``use_spectrum`` and friends)."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lfw.render.context import shape_curve, spectrum
from lfw.render.elements._declare import CURVES, choice, number

SPECTRUM_GAIN = 2.2  # keeps a rainbow element about as bright as a white one

_ON = {"use_spectrum": 1.0}
SPECTRUM = {
    "use_spectrum": number(0.0, 0.0, 1.0, "blend towards a rainbow"),
    "spectrum_offset": number(1.0, 0.0, 1000.0, "how often the rainbow repeats across the element (above 1)",
                              ui=(0.0, 10.0), needs=_ON),
    "spectrum_interpolation": choice(0, CURVES, "hue curve across the rainbow", needs=_ON),
}


@dataclass(frozen=True)
class Tinted:
    """The colour fields of a layout with a rainbow tint (RING, HOOP, IRIS, CAUSTIC)."""

    rgb: np.ndarray                     # linear gain x colour, float32 (3,)
    spectrum: tuple[float, float, int]  # rainbow tint (see spectrum_tint)


def spectrum_tint(el: dict) -> tuple[float, float, int]:
    """The element's rainbow settings as plain numbers: (use_spectrum, spectrum_offset,
    spectrum_interpolation), what :func:`add_tinted` reads."""
    return float(el["use_spectrum"]), float(el["spectrum_offset"]), int(el["spectrum_interpolation"])


def add_tinted(region, value: np.ndarray, rgb: np.ndarray, tint: tuple[float, float, int], across) -> None:
    """``region += value * rgb``, blended by ``use_spectrum`` towards a rainbow.

    ``tint`` is :func:`spectrum_tint`'s (amount 0..1, repeats, hue curve);
    ``across()`` gives the place (0..1, red .. violet reversed) of every
    sample across the element; it is only evaluated with an amount > 0.
    """
    rgb = rgb.astype(np.float32)
    s, repeats, curve = tint
    if s <= 0:
        region.pixels += value[..., None] * rgb
        return
    t = np.clip(across(), 0.0, 1.0)
    if repeats > 1:
        t = (t * np.float32(repeats)) % 1.0
    t = shape_curve(t, curve)
    tint = (1 - s) + s * (spectrum(1.0 - t) * np.float32(SPECTRUM_GAIN))
    region.pixels += (value[..., None] * tint) * rgb
