"""Files to try lfw with: small synthetic photos (night streets with lamps), a flare
on black and a spec, made here (no downloads, nothing under another licence).

:func:`street_photo` is a pure function of its seed and size; :func:`write_demo`
writes the files the README's tour names.
"""
from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np

from lfw.streams import stream

#: the tour's files: photos/ (flared by ``lfw gen``), photo.jpg, flare_on_black.jpg, my_flare.json
PHOTOS = ("street.jpg", "square.jpg", "bridge.png")
PHOTO_SIZE = (480, 320)  # width, height px


def street_photo(seed: int, width: int = PHOTO_SIZE[0], height: int = PHOTO_SIZE[1]) -> np.ndarray:
    """A night street, uint8 RGB (height, width, 3): a dusk sky, dark buildings with lit
    windows, street lamps (small clipped cores with a glow, which ``--origin auto``
    finds) and sensor-like grain. Deterministic per ``seed`` (stream ``demo.photo``)."""
    rng = stream("demo.photo", seed)
    y = np.linspace(0.0, 1.0, height, dtype=np.float32)[:, None, None]
    sky = np.array([0.02, 0.03, 0.09], np.float32) * (1 - y) + np.array([0.10, 0.07, 0.06], np.float32) * y
    img = np.broadcast_to(sky, (height, width, 3)).copy()
    ground = int(height * 0.78)
    img[ground:] = (0.03, 0.03, 0.035)
    x = 0
    while x < width:  # buildings
        w = int(rng.integers(width // 12, width // 5))
        top = int(rng.integers(height // 5, ground - height // 8))
        img[top:ground, x:x + w] = rng.uniform(0.01, 0.04)
        for wy in range(top + 6, ground - 8, 14):
            for wx in range(x + 4, x + w - 6, 10):
                if rng.random() < 0.3:
                    img[wy:wy + 6, wx:wx + 4] = (0.35, 0.25, 0.10)
        x += w + int(rng.integers(2, 12))
    glow = np.zeros((height, width, 3), np.float32)
    for _ in range(int(rng.integers(2, 4))):  # street lamps: pole, clipped core, warm glow
        lx, ly = int(rng.integers(width // 10, width - width // 10)), int(rng.integers(height // 4, height // 2))
        img[ly:ground, lx - 1:lx + 1] = 0.02
        core = np.zeros((height, width), np.float32)
        cv2.circle(core, (lx, ly), 3, 1.0, -1)
        tint = np.array(rng.choice([(1.0, 0.55, 0.2), (0.85, 0.9, 1.0)]), np.float32)
        glow += cv2.GaussianBlur(core, (0, 0), 9)[:, :, None] * tint * 6.0 + core[:, :, None] * 20.0
    linear = img + glow + rng.normal(0.0, 0.004, img.shape).astype(np.float32)
    from lfw.color.encode import encode_srgb8
    return encode_srgb8(np.clip(linear, 0.0, None).astype(np.float32))


def write_demo(folder: Path) -> list[Path]:
    """Write the tour's files into ``folder`` (created if missing); -> the paths written.
    Files already there are left as they are."""
    from lfw.io.atomic import atomic_write_bytes
    from lfw.io.images import write_image
    from lfw.options import FlareOptions
    from lfw.pipeline import RenderRequest, draw_sample, render_sample, resolve_template
    from lfw.spec import dumps_spec, load_spec

    folder = Path(folder)
    (folder / "photos").mkdir(parents=True, exist_ok=True)
    written = []

    def write(path: Path, make) -> None:
        if not path.exists():
            make(path)
            written.append(path)

    for i, name in enumerate(PHOTOS):
        write(folder / "photos" / name, lambda p, i=i: write_image(p, street_photo(i)))
    write(folder / "photo.jpg", lambda p: write_image(p, street_photo(len(PHOTOS))))

    def flare_on_black(path: Path) -> None:
        w, h = PHOTO_SIZE
        template = resolve_template(load_spec("lf_spark"))
        sample = draw_sample(template, 1, w, h, FlareOptions(origin=(w * 0.7, h * 0.3)))
        write_image(path, render_sample(sample, None, RenderRequest(keep_flare=False)).image)
    write(folder / "flare_on_black.jpg", flare_on_black)
    write(folder / "my_flare.json", lambda p: atomic_write_bytes(p, dumps_spec(load_spec("smartphone_night")).encode()))
    return written
