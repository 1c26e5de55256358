"""Anti-reflection coatings: residual reflectance of thin-film stacks (normal incidence).

A stack is a tuple of layers (index, optical thickness in design
wavelengths), listed from the air side; a quarter-wave layer has 0.25.
The reflectance follows from the characteristic (transfer) matrices of the
layers.  Its residual colour is what tints a lens's ghosts: a single MgF2
layer tuned to green reflects least green, so its ghosts are violet or
magenta; multi-layer stacks leave green, amber or violet residuals
depending on their design wavelength.
"""
from __future__ import annotations

import numpy as np

MGF2_INDEX = 1.38
SINGLE_LAYER = ((MGF2_INDEX, 0.25),)
# quarter MgF2 / half high-index (ZrO2-like, 2.0) / quarter medium-index (1.7): the classic
# three-layer broadband coating; 0.2-0.5 % mean residual over 420-680 nm on glass of index 1.5-1.8
MULTI_LAYER = ((MGF2_INDEX, 0.25), (2.0, 0.5), (1.7, 0.25))
STACKS = {"single": SINGLE_LAYER, "multi": MULTI_LAYER}


def stack_reflectance(layers, substrate_index, wavelength_nm, design_nm: float = 550.0) -> np.ndarray:
    """Reflectance (0..1) of a thin-film stack on a substrate, seen from air.

    ``layers``: ((index, optical thickness in design wavelengths), ...) from
    the air side; ``substrate_index`` and ``wavelength_nm`` broadcast.
    """
    ns, wl = np.broadcast_arrays(np.asarray(substrate_index, np.float64),
                                 np.asarray(wavelength_nm, np.float64))
    m = np.broadcast_to(np.eye(2, dtype=np.complex128), wl.shape + (2, 2)).copy()
    for n, q in layers:
        delta = 2.0 * np.pi * q * design_nm / wl
        c, s = np.cos(delta), np.sin(delta)
        layer = np.empty(wl.shape + (2, 2), np.complex128)
        layer[..., 0, 0] = c
        layer[..., 0, 1] = 1j * s / n
        layer[..., 1, 0] = 1j * n * s
        layer[..., 1, 1] = c
        m = m @ layer
    b = m[..., 0, 0] + m[..., 0, 1] * ns
    cc = m[..., 1, 0] + m[..., 1, 1] * ns
    return np.abs((b - cc) / (b + cc)) ** 2


def ghost_tint(coating: str, designs_nm, glass_indices) -> np.ndarray:
    """Colour (3,) of a two-reflection ghost, linear RGB, max channel 1.

    The product of the residual reflectances of two coated air/glass
    surfaces (``designs_nm`` and ``glass_indices``: two values each),
    integrated over 400-700 nm with the colour matching functions, then its
    square root: the ghost keeps the hue of the pair but the saturation of
    one surface's residual (two saturated residuals multiplied look more
    saturated than ghosts do).
    """
    from lfw.optics.cie import rgb_cmf
    wl = np.linspace(400.0, 700.0, 61)
    r = np.ones_like(wl)
    for design, glass in zip(designs_nm, glass_indices):
        r = r * stack_reflectance(STACKS[coating], glass, wl, float(design))
    cmf = np.clip(rgb_cmf(wl), 0.0, None)
    rgb = np.sqrt((r[:, None] * cmf).sum(0) / cmf.sum(0))
    return (rgb / max(float(rgb.max()), 1e-30)).astype(np.float32)
