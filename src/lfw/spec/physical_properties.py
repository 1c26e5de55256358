"""Properties of the physically based element types (DIFFRACTION, LENS_GHOSTS).

Units: f-number, millimetres for lens and sensor, nanometres, radians.
"""
from __future__ import annotations

from lfw.spec.properties import Prop

_APERTURE = {
    "aperture_blades": Prop("int", 6, 0, 32, "diaphragm blades; 0 (or 1, 2: no polygon) = circular aperture"),
    "aperture_roundness": Prop("float", 0.0, 0.0, 1.0, "0 straight blades .. 1 round"),
    "f_number": Prop("float", 8.0, 0.0, 64.0, "f-number; diffraction grows with it (LENS_GHOSTS: 0 = the lens's)"),
}

PHYSICAL_SPECIAL = {
    "DIFFRACTION": {
        **_APERTURE,
        "dust_count": Prop("int", 0, 0, 1000, "dust specks on the pupil (scattering flare)"),
        "dust_size": Prop("float", 0.04, 0.0, 0.5, "largest speck radius, fraction of the pupil radius"),
        "dust_opacity": Prop("float", 0.8, 0.0, 1.0, "largest speck opacity"),
        "scratch_count": Prop("int", 0, 0, 200, "scratch lines on the pupil"),
        "scratch_width": Prop("float", 0.01, 0.0, 0.2, "scratch width, fraction of the pupil radius"),
        "scratch_opacity": Prop("float", 0.5, 0.0, 1.0),
        "defocus": Prop("float", 0.0, 0.0, 20.0, "defocus, waves at the pupil edge"),
        "aperture_seed": Prop("int", 0, 0, 2 ** 63 - 1, "seed of the dust and scratches"),
        "light_spectrum": Prop("enum", 0, 0, 4, "0 white, 1 daylight D65, 2 tungsten, 3 sodium, 4 white LED"),
        "temperature": Prop("float", 0.0, 0.0, 40000.0, "blackbody temperature K; 0 = use light_spectrum"),
        "source_size": Prop("float", 0.0, 0.0, 5.0, "diameter of the light's disc, units; washes out Airy rings and speckle (0 = a point)"),
    },
    "LENS_GHOSTS": {
        **_APERTURE,
        "f_number": Prop("float", 0.0, 0.0, 64.0, "f-number; 0 = the lens's own"),
        "lens": Prop("lens", "double-gauss", doc="built-in lens name or a prescription JSON file"),
        "focal_length_mm": Prop("float", 0.0, 0.0, 2000.0, "maps pixels to field angles; 0 = the lens's"),
        "sensor_width_mm": Prop("float", 36.0, 1.0, 100.0, "sensor width, mm (maps to the image width)"),
        "coating_index": Prop("float", 1.38, 0.0, 3.0, "anti-reflection coating index (MgF2 1.38); <= 1: none"),
        "coating_design_nm": Prop("float", 550.0, 300.0, 1000.0, "quarter-wave design wavelength, nm"),
        "coating_layers": Prop("enum", 0, 0, 1, "anti-reflection coating: 0 single layer, 1 multi layer"),
        "coating_spread_nm": Prop("float", 0.0, 0.0, 200.0, "spread of each surface's design wavelength, nm (colours vary between ghosts)"),
        "coating_seed": Prop("int", 0, 0, None, "seed of the per-surface design wavelengths (with coating_spread_nm > 0)"),
        "edge_softness": Prop("float", 0.0, 0.0, 1.0, "edge feather of a 1-unit ghost, fraction of its radius; grows with the ghost's size"),
        "ghost_max_radius": Prop("float", 40.0, 0.0, 100.0, "ghosts fade out from half this radius to it, units"),
    },
}

PHYSICAL_DEFAULTS = {
    "DIFFRACTION": {"scale_x": 4.0, "scale_y": 4.0, "intensity": 400.0},
    "LENS_GHOSTS": {"intensity": 1.0, "use_global_color": 1.0},
}
