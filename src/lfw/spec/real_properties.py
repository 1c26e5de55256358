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
    "VEILING_GLARE": {
        **_LAMP,
        "chromatic_spread": Prop("float", 0.1, 0.0, 0.9,
                                 "red tail wider, blue narrower: knee radius x (1 +/- spread)"),
    },
    "SCATTER_STREAK": {
        **_LAMP,
        "streak_count": Prop("int", 1, 1, 8, "streaks through the light"),
        "streak_angle_spread": Prop("float", 0.0, 0.0, 3.2,
                                    "random angle of the 2nd, 3rd.. streak around rotation, radians"),
        "streak_seed": Prop("int", 0, 0, None, "seed of the streaks' random angles"),
        "streak_knee": Prop("float", 0.05, 0.0, 1.0,
                            "the fade along the streak starts at this fraction of its half length"),
        "streak_balance": Prop("float", 0.0, -1.0, 1.0,
                               "the half towards rotation x (1 + b), the other half x (1 - b)"),
        "streak_widening": Prop("float", 1.0, 0.0, 20.0, "extra width near the light (1 = twice as wide)"),
        "streak_haze": Prop("float", 0.0, 0.0, 10.0,
                            "soft glow around the streak: brightness of a 5x wider profile (fraction)"),
        "spectral_spread": Prop("float", 0.0, 0.0, 2.0,
                                "red and blue images shifted across the streak, in streak widths"),
    },
}

# LIGHT_SOURCE: scale = radius of the source disc (units); light_falloff = power n of the bloom tail.
# VEILING_GLARE: scale = knee radius r0 (units); light_falloff = power n of the tail (real lenses 2-3).
# SCATTER_STREAK: scale_x = half length, scale_y = half width far from the light (units);
#   light_falloff = power of the fade along the streak; rotation = angle of the first streak.
REAL_DEFAULTS = {
    "LIGHT_SOURCE": {"scale_x": 0.03, "scale_y": 0.03, "intensity": 30.0, "light_falloff": 3.0},
    "VEILING_GLARE": {"scale_x": 0.2, "scale_y": 0.2, "intensity": 1.0, "light_falloff": 2.5},
    "SCATTER_STREAK": {"scale_x": 6.0, "scale_y": 0.015, "intensity": 1.0, "light_falloff": 1.0},
}
