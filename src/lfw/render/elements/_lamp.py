"""Colour of a lamp from its spectrum (``light_spectrum`` / ``temperature`` properties)."""
from __future__ import annotations

from functools import lru_cache

import numpy as np

from lfw.render.elements._declare import choice, number

LAMPS = ("white", "d65", "tungsten", "sodium", "led")
MIN_TEMPERATURE_K = 1000.0

LAMP = {
    "light_spectrum": choice(0, ("white", "daylight D65", "tungsten", "sodium", "white LED"), "lamp colour",
                             needs={"temperature": 0.0}),
    "temperature": number(0.0, 0.0, 40000.0, "blackbody temperature; 0 = use light_spectrum", unit="K",
                          ui=(0.0, 12000.0)),
}


@lru_cache(maxsize=64)
def _spectrum_rgb(lamp: str, temperature: float) -> tuple[float, float, float]:
    from lfw.optics.cie import band_colors, blackbody
    wl = np.arange(380.0, 781.0, 5.0)
    spectrum = lamp if temperature <= 0 else (lambda w: blackbody(w, temperature))
    rgb = band_colors(wl, spectrum).sum(axis=0).astype(np.float64)
    rgb = np.maximum(rgb, 0.0)
    return tuple(float(c) for c in rgb / max(float(rgb.max()), 1e-30))


def lamp_rgb(el: dict) -> np.ndarray:
    """Linear RGB of the element's lamp, brightest channel 1 (white balance: equal energy).

    ``temperature`` > 0 (K) gives a blackbody and overrides ``light_spectrum``
    (quantised to 50 K so datasets share a few cached colours; at least
    MIN_TEMPERATURE_K, below which nothing glows visibly).
    """
    lamp = LAMPS[int(el["light_spectrum"]) % len(LAMPS)]
    temperature = float(el["temperature"])
    if temperature > 0:
        temperature = round(max(temperature, MIN_TEMPERATURE_K) / 50.0) * 50.0
    return np.asarray(_spectrum_rgb(lamp, temperature), np.float32)


def through_coating(light: np.ndarray, residual: np.ndarray) -> np.ndarray:
    """Linear RGB of a ghost: a lamp of colour ``light`` reflected by a coating whose
    residual for white light is ``residual`` (RGB, any scale).

    RGB products stand in for the spectra: exact for a white lamp (``light * residual``),
    while a saturated, narrow-band lamp (low-pressure sodium) can only make ghosts of its
    own colour, the coating scaling it. Between the two the residual's colour is kept in
    proportion to the lamp's whiteness: ``residual^(1 - s) * mean^s`` with s = 1 - min/max
    of ``light`` and mean the residual weighted by the lamp's channels.
    """
    light = np.asarray(light)
    residual = np.asarray(residual)
    top = float(light.max())
    s = 1.0 - float(light.min()) / top if top > 0 else 0.0
    if s <= 0:
        return light * residual
    mean = float((residual * light).sum() / light.sum())
    kept = np.maximum(residual, 1e-12) ** (1.0 - s) * mean ** s
    return (light * kept).astype(np.result_type(light, residual))
