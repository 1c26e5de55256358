"""Colour: sRGB curves and luminance (:mod:`.srgb`), the exact encode tables
(:mod:`.codes`), the encodes (:mod:`.encode`) and the composite (:mod:`.composite`),
each compiled half (``_*_nb``) beside its NumPy twin."""
