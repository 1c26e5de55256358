"""Properties of the element types that model a real camera's flare
(LIGHT_SOURCE, VEILING_GLARE, SCATTER_STREAK).

Units as everywhere: lengths in frame units (frame width = 10 units), angles
in radians, temperatures in kelvin.
"""
from __future__ import annotations

from lfw.spec.properties import Prop

_LAMP = {
    "light_spectrum": Prop("enum", 0, 0, 4, "lamp colour: 0 white, 1 daylight D65, 2 tungsten, 3 sodium, 4 white LED"),
    "temperature": Prop("float", 0.0, 0.0, 40000.0, "blackbody temperature K; 0 = use light_spectrum"),
}

REAL_SPECIAL = {
    "LIGHT_SOURCE": {
        **_LAMP,
        "bloom": Prop("float", 1.0, 0.0, 100.0,
                      "brightness of the coloured bloom around the white core (fraction of the core's peak)"),
    },
}

# scale_x / scale_y: radius of the source disc in units; light_falloff: power n of the bloom tail.
REAL_DEFAULTS = {
    "LIGHT_SOURCE": {"scale_x": 0.03, "scale_y": 0.03, "intensity": 30.0, "light_falloff": 3.0},
}
