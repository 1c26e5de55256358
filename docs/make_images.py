"""Regenerate the README's pictures in docs/images/ (tests never write there).

    python docs/make_images.py              # all of them
    python docs/make_images.py editor sheet # some: editor, sheet, calibration, physical, photo, realistic

The editor screenshot needs Playwright and Chromium (/usr/bin/chromium, or CHROMIUM=path).
"""
from __future__ import annotations

import os
import socket
import subprocess
import sys
import tempfile
import time
import urllib.request
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
IMAGES = ROOT / "docs" / "images"
sys.path.insert(0, str(ROOT / "src"))  # this checkout's lfw, installed or not

from lfw.color.composite import composite  # noqa: E402
from lfw.color.encode import encode_srgb8  # noqa: E402
from lfw.io.images import read_rgb8, write_image  # noqa: E402
from lfw.render import render_flare  # noqa: E402
from lfw.spec import load_spec, sample_spec  # noqa: E402


def sheet(out: Path = IMAGES / "sheet-default.jpg") -> None:
    """`lfw preview -lf default -n 16`: 4 x 4 tiles of 320 x 180."""
    from lfw.preview import contact_sheet
    write_image(out, contact_sheet(load_spec("default"), 16, seed=0))


def calibration(out: Path = IMAGES / "calibration.jpg") -> None:
    """Flares Wizard's render of lf_basic (tests/data, MIT) beside lfw's, both 256 px, 4 px apart."""
    import cv2
    ref = read_rgb8(ROOT / "tests" / "data" / "lf_basic_512_light_358_154.jpg")
    ours = encode_srgb8(render_flare(sample_spec(load_spec("lf_basic"), 0), 512, 512, (358.4, 153.6)))
    half = [cv2.resize(im, (256, 256), interpolation=cv2.INTER_AREA) for im in (ref, ours)]
    write_image(out, np.concatenate([half[0], np.zeros((256, 4, 3), np.uint8), half[1]], axis=1))


def physical(out: Path = IMAGES / "physical.jpg") -> None:
    """The physically based presets side by side, 960 x 540 each."""
    tiles = [encode_srgb8(render_flare(sample_spec(load_spec(name), 0), 960, 540, (650.0, 150.0)))
             for name in ("physical_sun", "physical_night_lamp")]
    write_image(out, np.concatenate(tiles, axis=1))


def synthetic_photo(width: int = 960, height: int = 540, seed: int = 0) -> np.ndarray:
    """Sky over grass with a little noise: a photo we may ship (no licence questions)."""
    rng = np.random.default_rng(seed)
    y = np.linspace(0.0, 1.0, height)[:, None, None]
    sky = np.array([70, 140, 225]) * (1 - y / 0.65) + np.array([190, 200, 215]) * (y / 0.65)
    grass = np.array([62, 92, 50]) + (y - 0.65) * np.array([-20, -25, -15])
    img = np.where(y < 0.65, sky, grass).repeat(width, axis=1)
    return np.clip(img + rng.normal(0, 6, img.shape), 0, 255).astype(np.uint8)


def photo(out: Path = IMAGES / "lf_spark_on_photo.jpg") -> None:
    """lf_spark.json on the synthetic photo, light in the sky."""
    flare = render_flare(sample_spec(load_spec("lf_spark"), 0), 960, 540, (700.0, 120.0))
    write_image(out, composite(synthetic_photo(), flare, "linear"))


def editor(out: Path = IMAGES / "editor.png") -> None:
    """`lfw setup -lf lf_delta` in headless Chromium at 1600 x 950, a range set on the streaks' rotation."""
    from playwright.sync_api import sync_playwright
    chromium = os.environ.get("CHROMIUM", "/usr/bin/chromium")
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(ROOT / "src"), os.environ.get("PYTHONPATH", "")])}
    with tempfile.TemporaryDirectory(prefix="lfw-make-images-") as tmp:
        server = subprocess.Popen([sys.executable, "-m", "lfw.cli.main", "setup", "--no-browser", "--port", str(port),
                                   "--save", str(Path(tmp) / "flare.json"), "--res_x", "800", "--res_y", "450",
                                   "-lf", "lf_delta"], cwd=tmp, env=env,
                                  stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        url = f"http://127.0.0.1:{port}/"
        try:
            for _ in range(150):
                try:
                    urllib.request.urlopen(url + "api/state", timeout=1).read()
                    break
                except OSError:
                    time.sleep(0.2)
            idle = "() => window.lfwEditor && !window.lfwEditor.P.inFlight && !window.lfwEditor.P.pending"
            with sync_playwright() as p:
                browser = p.chromium.launch(executable_path=chromium, args=["--no-sandbox", "--disable-gpu"])
                page = browser.new_page(viewport={"width": 1600, "height": 950})
                page.goto(url)
                page.wait_for_selector("#preview[data-seq]")
                page.click('#element-props [data-prop="rotation"] button.rng')
                page.wait_for_function(idle)
                page.screenshot(path=str(out))
                browser.close()
        finally:
            server.terminate()
            server.wait(10)


def realistic(out: Path = IMAGES) -> None:
    """The realistic presets on black and on drawn night streets / a sunny day (docs/make_realistic_images.py)."""
    sys.path.insert(0, str(ROOT / "docs"))
    from make_realistic_images import write_all
    write_all(out)


MAKERS = {"sheet": sheet, "calibration": calibration, "physical": physical, "photo": photo, "editor": editor,
          "realistic": realistic}

if __name__ == "__main__":
    names = sys.argv[1:] or list(MAKERS)
    unknown = [n for n in names if n not in MAKERS]
    if unknown:
        sys.exit(f"unknown image {', '.join(unknown)}; choose from {', '.join(MAKERS)}")
    IMAGES.mkdir(parents=True, exist_ok=True)
    for name in names:
        MAKERS[name]()
        print(f"wrote {name}")
