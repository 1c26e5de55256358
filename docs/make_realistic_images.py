"""Regenerate the README's "Realistic flare" images (synthetic scenes, so the project may ship them).

    python docs/make_realistic_images.py [--out docs/images]     (or: python docs/make_images.py realistic)

Writes ``realistic-sheet.jpg`` (each realistic preset on black, three seeds) and
``realistic-on-photo.jpg`` (the presets on procedurally drawn night streets and a
daylight scene). Everything is drawn here: no photograph is read.
"""
from __future__ import annotations

import argparse
import sys
from dataclasses import replace
from pathlib import Path

import cv2
import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))  # this checkout's lfw, installed or not

from lfw.color.composite import composite  # noqa: E402
from lfw.color.encode import encode_srgb8  # noqa: E402
from lfw.io.images import write_image  # noqa: E402
from lfw.render import render_flares  # noqa: E402
from lfw.spec import load_spec, sample_spec  # noqa: E402

PRESETS = ("smartphone_night", "dashcam_windshield_night", "dslr_zoom_sun", "double_gauss_street")


def _blobs(rng, h, w, sigma, threshold):
    noise = cv2.GaussianBlur(rng.normal(0, 1, (h, w)).astype(np.float32), (0, 0), sigma)
    return noise / noise.std() > threshold


def _fractal(rng, h, w, sigmas=(40, 16, 6, 2)) -> np.ndarray:
    """Multi-scale noise, unit standard deviation: ragged silhouettes."""
    total = np.zeros((h, w), np.float32)
    for k, sigma in enumerate(sigmas):
        layer = cv2.GaussianBlur(rng.normal(0, 1, (h, w)).astype(np.float32), (0, 0), sigma)
        total += layer / layer.std() * 0.6 ** k
    return total / total.std()


def night_street(width=768, height=512, lamp=(300, 190), seed=0) -> np.ndarray:
    """A dark street at night: dusk-blue sky, tree silhouettes, a lamp post whose head is at ``lamp`` (px)."""
    rng = np.random.default_rng(seed)
    y = np.linspace(0, 1, height, dtype=np.float32)[:, None, None]
    top, horizon = np.array([6, 10, 32], np.float32), np.array([34, 48, 92], np.float32)
    img = np.broadcast_to(top * (1 - y) + horizon * y, (height, width, 3)).copy()
    ground = int(height * 0.74)
    # tree crowns: blobs whose top edge rises towards the sides
    xs = np.linspace(-1, 1, width, dtype=np.float32)[None, :]
    rows = np.arange(height, dtype=np.float32)[:, None] / height
    crown_top = 0.55 - 0.4 * np.abs(xs) ** 1.3
    leaves = rows - crown_top + 0.06 * _fractal(rng, height, width) > 0
    img[leaves] = np.array([7, 11, 8], np.float32) + 3 * _fractal(rng, height, width, (3, 1))[leaves][:, None]
    # road and pavement
    img[ground:] = np.array([13, 13, 15], np.float32)
    img[ground:ground + 4] = np.array([26, 26, 28], np.float32)
    # light pool under the lamp
    yy, xx = np.mgrid[ground:height, 0:width]
    pool = np.exp(-(((xx - lamp[0]) / (0.3 * width)) ** 2 + ((yy - ground) / (0.25 * height)) ** 2))
    img[ground:] += pool[..., None] * np.array([28, 29, 31], np.float32)
    # lamp post: pole, curved arm, head
    pole_x = int(lamp[0] + 0.08 * width)
    arm = int(pole_x - lamp[0])
    cv2.line(img, (pole_x, height), (pole_x, lamp[1] + arm), (24, 24, 28), 4, cv2.LINE_AA)
    cv2.ellipse(img, (lamp[0], lamp[1] + arm), (arm, arm), 0, 270, 360, (24, 24, 28), 3, cv2.LINE_AA)
    cv2.ellipse(img, (lamp[0] + 2, lamp[1] + 2), (10, 4), 0, 0, 360, (26, 26, 30), -1, cv2.LINE_AA)
    img += cv2.GaussianBlur(rng.normal(0, 3, img.shape).astype(np.float32), (0, 0), 0.8)
    return np.clip(img, 0, 255).astype(np.uint8)


def day_scene(width=768, height=512, seed=0) -> np.ndarray:
    """A sunny day: blue sky, hazy horizon, a tree line, green fields."""
    rng = np.random.default_rng(seed)
    y = np.linspace(0, 1, height, dtype=np.float32)[:, None, None]
    sky = np.array([62, 118, 200], np.float32) * (1 - y) + np.array([175, 195, 215], np.float32) * y
    img = np.broadcast_to(sky, (height, width, 3)).copy()
    horizon = 0.68
    rows = np.arange(height, dtype=np.float32)[:, None] / height
    trees = rows - (horizon - 0.05) + 0.035 * _fractal(rng, height, width, (30, 10, 3)) > 0
    img[trees] = np.array([38, 58, 34], np.float32)
    field = rows > horizon + 0.01 * np.sin(np.arange(width)[None, :] / 90.0)
    shade = (rows - horizon) / (1 - horizon)
    img[field] = (np.array([88, 118, 60], np.float32) * (1 - 0.35 * shade[..., None]) + 0 * img)[field]
    img += 3 * _fractal(rng, height, width, (8, 2))[..., None]
    return np.clip(img, 0, 255).astype(np.uint8)


def lamp_spec(name, seed, color=None, intensity=None):
    spec = sample_spec(load_spec(name), seed)
    g = dict(spec.globals)
    if color is not None:
        g["color"] = color
    if intensity is not None:
        g["intensity"] = intensity
    return replace(spec, globals=g)


def label(img, text):
    cv2.putText(img, text, (8, 22), cv2.FONT_HERSHEY_SIMPLEX, 0.55, (0, 0, 0), 3, cv2.LINE_AA)
    cv2.putText(img, text, (8, 22), cv2.FONT_HERSHEY_SIMPLEX, 0.55, (255, 255, 160), 1, cv2.LINE_AA)
    return img


def on_photo(name, seed, w=768, h=512) -> np.ndarray:
    sodium = (1.0, 0.42, 0.08)
    if name == "dslr_zoom_sun":
        flares = [(lamp_spec(name, seed), (0.68 * w, 0.2 * h))]
        return label(composite(day_scene(w, h, seed), render_flares(flares, w, h), "linear"), name)
    lamp = (int(0.39 * w), int(0.37 * h))
    flares = [(lamp_spec(name, seed), lamp)]
    if name != "double_gauss_street":  # a second, far sodium lamp down the street
        flares.append((lamp_spec(name, seed + 100, color=sodium, intensity=0.08), (0.2 * w, 0.6 * h)))
    return label(composite(night_street(w, h, lamp, seed), render_flares(flares, w, h), "linear"), name)


def sheet_row(name, seeds=(0, 1, 2), w=400, h=300, gap=4) -> np.ndarray:
    tiles = []
    for i, seed in enumerate(seeds):
        origin = ((0.3 + 0.2 * i) * w, (0.35 + 0.1 * (i % 2)) * h)
        tile = encode_srgb8(render_flares([(lamp_spec(name, seed), origin)], w, h))
        tiles.append(label(tile, f"{name}  seed {seed}") if i == 0 else label(tile, f"seed {seed}"))
        tiles.append(np.full((h, gap, 3), 40, np.uint8))
    return np.hstack(tiles[:-1])


def write_all(out: Path = ROOT / "docs" / "images") -> None:
    """Write realistic-sheet.jpg and realistic-on-photo.jpg into ``out``."""
    out.mkdir(parents=True, exist_ok=True)
    rows = [sheet_row(name) for name in PRESETS]
    gap = np.full((4, rows[0].shape[1], 3), 40, np.uint8)
    sheet = np.vstack([x for row in rows for x in (row, gap)][:-1])
    photos = [on_photo(name, seed) for name, seed in zip(PRESETS, (0, 1, 0, 1))]
    vgap, hgap = np.full((512, 4, 3), 40, np.uint8), np.full((4, 768 * 2 + 4, 3), 40, np.uint8)
    grid = np.vstack([np.hstack([photos[0], vgap, photos[1]]), hgap, np.hstack([photos[2], vgap, photos[3]])])
    for file, img in (("realistic-sheet.jpg", sheet), ("realistic-on-photo.jpg", grid)):
        write_image(out / file, img)
        print(f"wrote {out / file} ({img.shape[1]}x{img.shape[0]})")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", type=Path, default=ROOT / "docs" / "images")
    write_all(parser.parse_args().out)


if __name__ == "__main__":
    main()
