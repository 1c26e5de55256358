"""Regenerate docs/images/physical.jpg: the physically based presets, flare only.

    PYTHONPATH=src python docs/make_physical_image.py

Top row ``physical_sun``, bottom row ``physical_night_lamp``; two samples each
(seeds and light positions below), 960 x 540 tiles. Not a test: look at the
result before committing it.
"""
from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np

from lfw.color.srgb import linear_to_srgb
from lfw.presets import preset_path
from lfw.render import render_flare
from lfw.spec import load_spec, sample_spec

W, H = 960, 540
ROWS = {
    "physical_sun": [(10, (700, 170)), (12, (260, 140))],
    "physical_night_lamp": [(16, (640, 150)), (14, (250, 380))],
}
OUT = Path(__file__).resolve().parent / "images" / "physical.jpg"


def tile(name: str, seed: int, light) -> np.ndarray:
    img = render_flare(sample_spec(load_spec(preset_path(name)), seed), W, H, light)
    srgb = (linear_to_srgb(np.clip(img, 0.0, 1.0)) * 255 + 0.5).astype(np.uint8)
    return cv2.cvtColor(srgb, cv2.COLOR_RGB2BGR)


def main() -> None:
    rows = [np.hstack([tile(name, seed, light) for seed, light in samples]) for name, samples in ROWS.items()]
    OUT.parent.mkdir(parents=True, exist_ok=True)
    ok, buf = cv2.imencode(".jpg", np.vstack(rows), [cv2.IMWRITE_JPEG_QUALITY, 90])
    tmp = OUT.with_suffix(".tmp.jpg")
    tmp.write_bytes(buf.tobytes())
    tmp.replace(OUT)
    print(f"wrote {OUT}")


if __name__ == "__main__":
    main()
