"""Transfer functions of flare libraries: how 8-bit codes stand for linear light.

``srgb`` (lfw's default): the exact sRGB curve (:func:`lfw.color.encode.encode_srgb8`).
``gamma2.2``: a pure power law, code = round(255 * x ** (1 / 2.2)), the curve the
Flare7K++ loader decodes with (``x ** gamma``, gamma drawn in 1.8..2.2): a
library written so decodes there to the linear flare, to within one code.
"""
from __future__ import annotations

import numpy as np

from lfw.color.encode import encode_srgb8

TRANSFERS = ("srgb", "gamma2.2")
#: exponent of the ``gamma2.2`` transfer
GAMMA = 2.2


def encode8(linear: np.ndarray, transfer: str = "srgb") -> np.ndarray:
    """float32 linear RGB (H, W, 3) -> uint8 codes of ``transfer`` (clipped at 0 and 1)."""
    if transfer == "srgb":
        return encode_srgb8(linear)
    if transfer == "gamma2.2":
        x = np.clip(linear.astype(np.float64), 0.0, 1.0)
        return np.floor(255.0 * x ** (1.0 / GAMMA) + 0.5).astype(np.uint8)
    raise ValueError(f"transfer must be one of {', '.join(TRANSFERS)}, got {transfer!r}")


def decode8(codes: np.ndarray, transfer: str = "srgb") -> np.ndarray:
    """uint8 codes of ``transfer`` -> float32 linear light."""
    if transfer == "srgb":
        from lfw.color.encode import decode_srgb8
        return decode_srgb8(codes)
    if transfer == "gamma2.2":
        return ((codes.astype(np.float64) / 255.0) ** GAMMA).astype(np.float32)
    raise ValueError(f"transfer must be one of {', '.join(TRANSFERS)}, got {transfer!r}")
