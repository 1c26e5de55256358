"""``flare7k``: a Flare7K++ flare library, 8-bit PNGs on black (sRGB, or with
``--transfer gamma2.2`` the 2.2 power law the Flare7K++ loader decodes with).

``Scattering_Flare/Compound_Flare/<name>`` (source + scattering),
``Scattering_Flare/Light_Source/<name>`` (source alone) and
``Reflective_Flare/<name>`` (reflective); compound + reflective, in linear
light, is the whole flare. 1440 x 1440 with the light near the center by
default, as the Flare7K++ loader expects (it crops around the light).
"""
from __future__ import annotations

from lfw.color.transfer import TRANSFERS, encode8
from lfw.dataset.layouts._base import Layout, image_payload
from lfw.pipeline import RenderRequest

#: Flare7K++ flare-library role -> folder
FLARE7K_FOLDERS = {"input": "Scattering_Flare/Compound_Flare", "light": "Scattering_Flare/Light_Source",
                   "reflect": "Reflective_Flare"}


class Flare7k(Layout):
    name = "flare7k"
    size = (1440, 1440)
    origin = "center"
    formats = ("png",)
    from_folder = False
    folders = tuple(FLARE7K_FOLDERS.values())
    transfers = TRANSFERS

    def layered(self, options):
        return True

    def request(self, options):
        return RenderRequest(mode=options.flare.mode, layers=True, image=False)

    def files(self, out_name, options, gt_suffix=".png"):
        return {role: f"{folder}/{out_name}" for role, folder in FLARE7K_FOLDERS.items()}

    def payloads(self, rendered, options, files):
        layers, level, curve = rendered.out.layers, options.png_level, options.transfer
        return {"input": image_payload(lambda: encode8(layers["source"] + layers["scattering"], curve), ".png",
                                       png_level=level),
                "light": image_payload(lambda: encode8(layers["source"], curve), ".png", png_level=level),
                "reflect": image_payload(lambda: encode8(layers["reflective"], curve), ".png", png_level=level)}

    def log_fields(self, options):
        return {} if options.transfer == self.transfers[0] else {"transfer": options.transfer}

    def fingerprint(self, options):
        return {"layout": self.name, "transfer": options.transfer}


LAYOUT = Flare7k()
