"""Realism benchmark: lfw's presets measured side by side with real flare photos.

    python benchmarks/realism.py PHOTOS_DIR [--preset smartphone_night,dashcam_windshield_night]
        [--seeds 8] [--angle-seeds 72] [--background black|scene] [--sensor spec|on|off]
        [--sheet /tmp/realism.png]

``PHOTOS_DIR`` holds photos and a ``lamps.json`` ``{"file.png": [x, y], ...}`` (lamp
centres, pixels). Each preset is rendered at every photo's size with the light at
its lamp, over ``--seeds`` seeds (``--angle-seeds`` for the angle histogram and
the ghost rate), on black or composited onto a drawn dark street (``scene``,
no photograph involved), through the preset's sensor model (``--sensor``: its
noise, as ``lfw gen`` adds it to a sample's image). One table is printed: a row per photo and per
preset x photo (medians over the seeds). Columns:

* ``core``: clipped-core area, px (connected pixels with every channel >= 250 at the lamp, or
  >= the lamp's peak - 4 where a photo's encoder stops short of 255);
* ``coreAR``: the clipped core's elongation (ratio of its principal axes; a spindle where a
  streak meets the core shows as a large one);
* ``L16 .. L128``: radial median luma (8-bit codes) on rings 16 / 32 / 64 / 128 px from the lamp;
* ``corner``: median luma (codes) of the 9 x 9 px at the frame corner farthest from the lamp;
* ``W40 .. W200``: streak width, px (FWHM across the streak, over its local floor) at that
  distance from the lamp, the narrower of the streak's two halves;
* ``sHue``: the streak's hue minus the lamp halo's hue, degrees (linear RGB of the
  streak's excess over its floor);
* ``rays``: short rays: prominent peaks of the angular profile 14-40 px from the lamp,
  away from the main streak;
* ``ghost%`` / ``gT`` / ``gOff`` / ``gHue`` / ``blue``: share of samples with a visible
  ghost (the reflective layer adds >= 3 codes to >= 20 px), its position on the line
  light -> image centre (0 the light, 1 the centre, 2 the mirrored point) and its
  distance off that line (px), its hue minus the lamp's (degrees), and how many ghosts
  of orange lamps (halo hue 10-50 degrees, saturation >= 0.8: sodium, not warm white) are bluer than red
  (lfw only: a photo has no separate layer);
* ``flat%``: share of the glare annulus (24-200 px) lying on flat 8-bit plateaus (5x5
  windows of one code, code >= 3): what shows as contour rings after an 8x gain;
* ``nVar`` / ``nAC1``: the noise's texture in the flattest lit 32 x 32 px windows (mean
  luma 15-200): the variance (codes squared) of luma minus its 6 px Gaussian blur, and that
  residual's correlation with its neighbour 1 px away (0: per-pixel noise; a phone's
  denoise leaves soft blotches); ``nRGB``: the mean correlation of the R, G, B residuals
  (0: coloured confetti; demosaicing and chroma denoise make them move together);
* ``angles``: the streak's angle (degrees, 0-180) for a photo; for a preset, how many
  of the twelve 15-degree bins the streak angle hits over ``--angle-seeds`` seeds.

``--sheet PATH`` writes one PNG per preset (``PATH`` with ``-<preset>`` before the
suffix): per photo, the photo | lfw (three seeds) | the photo x8 | lfw x8. The
photos' licence may forbid shipping them: write sheets outside the checkout.
"""
from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

import cv2
import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))
sys.path.insert(0, str(ROOT / "docs"))

from lfw.color.composite import composite  # noqa: E402
from lfw.color.encode import decode_srgb8, encode_srgb8  # noqa: E402
from lfw.io.images import read_rgb8, write_image  # noqa: E402
from lfw.render.renderer import render_flare_layers  # noqa: E402
from lfw.sensor import expose_images, sensor_from_values  # noqa: E402
from lfw.spec import load_spec, sample_spec  # noqa: E402
from lfw.spec.sample import sample_sensor_values  # noqa: E402

LUMA = np.array([0.2126, 0.7152, 0.0722], np.float32)
RADII = (16, 32, 64, 128)
WIDTH_AT = (40, 80, 120, 160, 200)
CLIP = 250
GHOST_CODES, GHOST_PIXELS = 3, 20
COLUMNS = (["source", "core", "coreAR"] + [f"L{r}" for r in RADII] + [f"W{r}" for r in WIDTH_AT]
           + ["corner", "sHue", "rays", "ghost%", "gT", "gOff", "gHue", "blue", "flat%", "nVar", "nAC1", "nRGB", "angles"])


# --- measurements on one 8-bit RGB image (lamp at (x, y) pixels) ---------------------------------

def luma(img8: np.ndarray) -> np.ndarray:
    return img8.astype(np.float32) @ LUMA


def distances(shape, lamp) -> np.ndarray:
    ys, xs = np.mgrid[0:shape[0], 0:shape[1]]
    return np.hypot(xs + 0.5 - lamp[0], ys + 0.5 - lamp[1])


def clip_level(img8: np.ndarray, lamp) -> int:
    """CLIP, or 4 codes under the lamp's own peak where a photo's encoder stops short of 255."""
    d = distances(img8.shape, lamp)
    peak = int(img8.min(axis=2)[d <= 6].max())
    return min(CLIP, peak - 4)


def core_shape(img8: np.ndarray, lamp) -> tuple[int, float]:
    """(pixels, elongation) of the clipped component (every channel >= :func:`clip_level`) at,
    or nearest within 6 px of, the lamp; elongation: the ratio of its principal axes (1 round,
    a spindle where a streak meets the core several)."""
    clipped = (img8 >= clip_level(img8, lamp)).all(axis=2).astype(np.uint8)
    n, labels = cv2.connectedComponents(clipped, connectivity=8)
    if n <= 1:
        return 0, math.nan
    d = distances(img8.shape, lamp)
    near = (d <= 6) & (labels > 0)
    if not near.any():
        return 0, math.nan
    ys, xs = np.nonzero(labels == labels[near][np.argmin(d[near])])
    if len(xs) < 3:
        return len(xs), math.nan
    small, large = np.linalg.eigvalsh(np.cov(np.stack([xs, ys]).astype(np.float64)))
    return len(xs), float(math.sqrt(large / max(small, 1e-9)))


def core_area(img8: np.ndarray, lamp) -> int:
    return core_shape(img8, lamp)[0]


def far_corner(lum: np.ndarray, lamp) -> float:
    h, w = lum.shape
    ys = slice(0, 9) if lamp[1] > h / 2 else slice(h - 9, h)
    xs = slice(0, 9) if lamp[0] > w / 2 else slice(w - 9, w)
    return float(np.median(lum[ys, xs]))


def ring_medians(lum: np.ndarray, dist: np.ndarray) -> list[float]:
    out = []
    for r in RADII:
        ring = (dist >= r - 1.5) & (dist < r + 1.5)
        out.append(float(np.median(lum[ring])) if ring.any() else math.nan)
    return out


def circle(lum: np.ndarray, lamp, r: float, theta: np.ndarray) -> np.ndarray:
    """Bilinear samples at angles ``theta`` (radians, counter-clockwise, y up) on a circle; NaN outside."""
    h, w = lum.shape[:2]
    x = lamp[0] + r * np.cos(theta) - 0.5
    y = lamp[1] - r * np.sin(theta) - 0.5
    inside = (x >= 0) & (x <= w - 1) & (y >= 0) & (y <= h - 1)
    x, y = np.clip(x, 0, w - 1), np.clip(y, 0, h - 1)
    x0, y0 = np.floor(x).astype(int), np.floor(y).astype(int)
    x1, y1 = np.minimum(x0 + 1, w - 1), np.minimum(y0 + 1, h - 1)
    fx, fy = x - x0, y - y0
    if lum.ndim == 3:
        fx, fy = fx[:, None], fy[:, None]
    v = (lum[y0, x0] * (1 - fx) * (1 - fy) + lum[y0, x1] * fx * (1 - fy)
         + lum[y1, x0] * (1 - fx) * fy + lum[y1, x1] * fx * fy)
    v = v.astype(np.float64)
    v[~inside] = np.nan
    return v


def streak_angle(lum: np.ndarray, lamp) -> float | None:
    """Direction of the main streak, degrees in [0, 180) (y up), from radii 60-200 px; None if none."""
    theta = np.radians(np.arange(720) * 0.5)
    score = np.zeros(360)
    count = np.zeros(360)
    for r in range(60, 201, 10):
        v = circle(lum, lamp, r, theta)
        if np.isnan(v).all():
            continue
        v = v / max(np.nanmedian(v), 1.0)
        for half in (v[:360], v[360:]):
            ok = ~np.isnan(half)
            score[ok] += half[ok]
            count[ok] += 1
    if not count.any():
        return None
    score = np.where(count > 0, score / np.maximum(count, 1), 0.0)
    score = np.convolve(np.concatenate([score[-4:], score, score[:4]]), np.ones(5) / 5, "same")[4:-4]
    best = int(np.argmax(score))
    if score[best] < 1.08 * np.median(score):
        return None
    return best * 0.5


def _fwhm(profile: np.ndarray, step: float) -> tuple[float, float] | None:
    """(FWHM in samples x step, contrast) of the peak near the middle of ``profile``, over its floor."""
    if np.isnan(profile).any():
        return None
    mid = len(profile) // 2
    span = max(1, len(profile) // 10)
    peak_i = mid - span + int(np.argmax(profile[mid - span:mid + span + 1]))
    floor = float(np.percentile(profile, 10))
    peak = float(profile[peak_i])
    if peak - floor < 3.0:
        return None
    half = floor + (peak - floor) / 2
    lo = peak_i
    while lo > 0 and profile[lo - 1] >= half:
        lo -= 1
    hi = peak_i
    while hi < len(profile) - 1 and profile[hi + 1] >= half:
        hi += 1
    if lo == 0 or hi == len(profile) - 1:
        return None
    # sub-sample crossings
    left = lo - (profile[lo] - half) / max(profile[lo] - profile[lo - 1], 1e-9)
    right = hi + (profile[hi] - half) / max(profile[hi] - profile[hi + 1], 1e-9)
    return float((right - left) * step), peak - floor


def streak_widths(lum: np.ndarray, lamp, angle: float | None) -> list[float]:
    """FWHM (px, across the streak) at each of WIDTH_AT: the cross profile averaged over
    radii r +/- 6 px, each half of the streak measured, the narrower half kept (a scene object
    beside one half widens it)."""
    out = []
    step_px = 0.25
    for r in WIDTH_AT:
        if angle is None:
            out.append(math.nan)
            continue
        got = []
        n = int(max(40.0, 0.35 * r) / step_px)  # the window: that many px of arc each side
        arc = np.arange(-n, n + 1) * step_px
        for base in (angle, angle + 180.0):
            rows = [circle(lum, lamp, rho, np.radians(base) + arc / rho) for rho in np.arange(r - 6, r + 7, 2.0)]
            w = _fwhm(np.mean(rows, axis=0), step_px)
            if w is not None:
                got.append(w[0])
        out.append(float(min(got)) if got else math.nan)
    return out


def hue_of(rgb) -> tuple[float, float]:
    """(hue degrees, saturation) of a linear RGB triple."""
    r, g, b = (float(c) for c in rgb)
    mx, mn = max(r, g, b), min(r, g, b)
    if mx <= 0:
        return math.nan, 0.0
    sat = (mx - mn) / mx
    if mx == mn:
        return math.nan, 0.0
    if mx == r:
        h = ((g - b) / (mx - mn)) % 6
    elif mx == g:
        h = (b - r) / (mx - mn) + 2
    else:
        h = (r - g) / (mx - mn) + 4
    return 60.0 * h, sat


def hue_diff(a: float, b: float) -> float:
    if math.isnan(a) or math.isnan(b):
        return math.nan
    return (a - b + 180.0) % 360.0 - 180.0


def lamp_colour(lin: np.ndarray, img8: np.ndarray, dist: np.ndarray, core: int) -> np.ndarray:
    """Median linear RGB of the unclipped halo just outside the core."""
    r0 = math.sqrt(max(core, 1) / math.pi)
    ring = (dist >= r0 + 3) & (dist < r0 + 9) & ~(img8 >= CLIP).any(axis=2)
    if not ring.any():
        ring = (dist >= r0 + 3) & (dist < r0 + 12)
    return np.median(lin[ring], axis=0)


def streak_hue(lin: np.ndarray, lamp, angle: float | None) -> float:
    """Hue of the streak's excess over its floor, 80-160 px out, both halves."""
    if angle is None:
        return math.nan
    total = np.zeros(3)
    for r in (80, 100, 120, 140, 160):
        for base in (angle, angle + 180.0):
            theta = np.radians(base) + np.linspace(-30, 30, 121) / r
            v = circle(lin, lamp, r, theta)
            if np.isnan(v).any():
                continue
            floor = np.percentile(v, 10, axis=0)
            peak = v[55:66].mean(axis=0)
            total += np.maximum(peak - floor, 0)
    return hue_of(total)[0] if total.max() > 0 else math.nan


def ray_count(lum: np.ndarray, lamp, angle: float | None, core: int) -> int:
    """Prominent peaks of the angular profile 14-40 px out (mean over radii), away from the main streak."""
    r0 = math.sqrt(max(core, 1) / math.pi)
    theta = np.radians(np.arange(360))
    total, n = np.zeros(360), 0
    for r in np.arange(max(14.0, r0 + 6), max(40.0, r0 + 30), 2.0):
        v = circle(lum, lamp, r, theta)
        if np.isnan(v).any():
            continue
        total += v / max(np.median(v), 1.0)
        n += 1
    if n == 0:
        return 0
    prof = total / n
    prof = np.convolve(np.concatenate([prof[-3:], prof, prof[:3]]), np.ones(3) / 3, "same")[3:-3]
    count = 0
    for i in range(360):
        if angle is not None and min(abs((i - angle + 90) % 180 - 90), 180) < 12:
            continue
        win = prof[np.arange(i - 12, i + 13) % 360]
        if prof[i] == win.max() and prof[i] >= 1.04 * np.median(win) and prof[i] >= 1.03:
            count += 1
    return count


def flat_share(img8: np.ndarray, dist: np.ndarray) -> float:
    """Share of the annulus 24-200 px on flat plateaus: 5x5 windows of one code in every channel, code >= 3."""
    flat = np.ones(img8.shape[:2], bool)
    for ch in range(3):
        c = img8[..., ch]
        flat &= cv2.erode(c, np.ones((5, 5), np.uint8)) == cv2.dilate(c, np.ones((5, 5), np.uint8))
    lit = luma(img8) >= 3
    annulus = (dist >= 24) & (dist <= 200) & lit
    return float(flat[annulus].mean()) if annulus.any() else math.nan


def noise_texture(img8: np.ndarray, windows: int = 12) -> tuple[float, float, float]:
    """(variance in codes squared, lag-1 correlation, R-G-B correlation) of the high-passed
    image in the ``windows`` flattest lit 32 x 32 px windows (medians; see ``nVar``)."""
    rgb = img8.astype(np.float32)
    g = rgb.mean(axis=2)
    residual = g - cv2.GaussianBlur(g, (0, 0), 6)
    channels = rgb - cv2.GaussianBlur(rgb, (0, 0), 6)
    found = []
    for y in range(0, g.shape[0] - 31, 16):
        for x in range(0, g.shape[1] - 31, 16):
            if 15 < g[y:y + 32, x:x + 32].mean() < 200:
                found.append((float(residual[y:y + 32, x:x + 32].var()), y, x))
    found.sort()
    variances, lags, rgbs = [], [], []
    for var, y, x in found[:windows]:
        w = residual[y:y + 32, x:x + 32] - residual[y:y + 32, x:x + 32].mean()
        per = channels[y:y + 32, x:x + 32].reshape(-1, 3)
        if w.var() <= 0 or (per.std(axis=0) <= 0).any():
            continue
        lags.append(float(((w[:, :-1] * w[:, 1:]).mean() + (w[:-1] * w[1:]).mean()) / 2 / w.var()))
        c = np.corrcoef(per.T)
        rgbs.append(float((c[0, 1] + c[0, 2] + c[1, 2]) / 3))
        variances.append(var)
    if not lags:
        return math.nan, math.nan, math.nan
    return float(np.median(variances)), float(np.median(lags)), float(np.median(rgbs))


def measure(img8: np.ndarray, lamp) -> dict:
    """Every column that one image gives (no ghost columns)."""
    lin = decode_srgb8(img8)
    lum = luma(img8)
    dist = distances(img8.shape, lamp)
    core, elongation = core_shape(img8, lamp)
    angle = streak_angle(lum, lamp)
    lamp_hue = hue_of(lamp_colour(lin, img8, dist, core))[0]
    return {"core": core, "coreAR": elongation, "L": ring_medians(lum, dist), "W": streak_widths(lum, lamp, angle),
            "corner": far_corner(lum, lamp),
            "sHue": hue_diff(streak_hue(lin, lamp, angle), lamp_hue), "rays": ray_count(lum, lamp, angle, core),
            "flat": flat_share(img8, dist), "noise": noise_texture(img8), "angle": angle,
            "lamp_rgb": lamp_colour(lin, img8, dist, core)}


def ghost(total: np.ndarray, reflective: np.ndarray, lamp, lamp_rgb) -> dict | None:
    """The visible ghost light: where the reflective layer adds >= GHOST_CODES to the 8-bit image."""
    with_g = encode_srgb8(total).astype(np.int16)
    without = encode_srgb8(np.maximum(total - reflective, 0)).astype(np.int16)
    delta = (with_g - without).max(axis=2)
    seen = delta >= GHOST_CODES
    if seen.sum() < GHOST_PIXELS:
        return None
    h, w = delta.shape
    ys, xs = np.nonzero(seen)
    wts = delta[seen].astype(np.float64)
    px, py = float((xs + 0.5) @ wts / wts.sum()), float((ys + 0.5) @ wts / wts.sum())
    lx, ly = lamp
    ax, ay = w / 2 - lx, h / 2 - ly
    norm = max(ax * ax + ay * ay, 1e-9)
    t = ((px - lx) * ax + (py - ly) * ay) / norm
    off = abs((px - lx) * ay - (py - ly) * ax) / math.sqrt(norm)
    rgb = reflective[seen].sum(axis=0)
    lh, ls = hue_of(lamp_rgb)
    orange = not math.isnan(lh) and 10 <= lh <= 50 and ls >= 0.8  # sodium-like, not warm white
    return {"t": t, "off": off, "hue": hue_diff(hue_of(rgb)[0], lh), "bluer": orange and rgb[2] > rgb[0]}


# --- rendering -------------------------------------------------------------------------------------

def background(kind: str, shape, lamp) -> np.ndarray | None:
    if kind == "black":
        return None
    from make_realistic_images import night_street
    return night_street(shape[1], shape[0], (int(lamp[0]), int(lamp[1])), seed=0)


def render(preset: str, seed: int, shape, lamp, scene, sensor: str = "spec") -> tuple[np.ndarray, np.ndarray,
                                                                                   np.ndarray]:
    """(8-bit image, linear flare, linear reflective layer) of one sample; ``sensor``
    "spec" (the preset's sensor setting), "on" or "off"."""
    template = load_spec(preset)
    spec = sample_spec(template, seed)
    layers = render_flare_layers(spec, shape[1], shape[0], (float(lamp[0]), float(lamp[1])))
    flare = layers["source"] + layers["scattering"] + layers["reflective"]
    values = sample_sensor_values(template, seed)
    if sensor != "spec":
        values["sensor"] = int(sensor == "on")
    model = sensor_from_values(values)
    if model is not None:
        return expose_images(model, seed, scene, flare)[1], flare, layers["reflective"]
    img8 = encode_srgb8(flare) if scene is None else composite(scene, flare, "linear")
    return img8, flare, layers["reflective"]


def gain8(img8: np.ndarray) -> np.ndarray:
    return np.clip(img8.astype(np.int32) * 8, 0, 255).astype(np.uint8)


def _median(values) -> float:
    values = [v for v in values if v is not None and not (isinstance(v, float) and math.isnan(v))]
    return float(np.median(values)) if values else math.nan


def fmt(v, digits=0) -> str:
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return "-"
    return f"{v:.{digits}f}"


def photo_row(name: str, m: dict) -> list[str]:
    return ([f"real {name}", fmt(m["core"]), fmt(m["coreAR"], 2)] + [fmt(v) for v in m["L"]] + [fmt(v, 1) for v in m["W"]]
            + [fmt(m["corner"]), fmt(m["sHue"]), fmt(m["rays"]), "-", "-", "-", "-", "-",
               fmt(100 * m["flat"], 1), fmt(m["noise"][0], 2), fmt(m["noise"][1], 2),
               fmt(m["noise"][2], 2), fmt(m["angle"])])


def preset_rows(preset: str, photos: dict, args, sheets: list) -> list[list[str]]:
    rows = []
    for name, (img, lamp) in photos.items():
        scene = background(args.background, img.shape, lamp)
        ms, ghosts, angles, shown = [], [], [], []
        for seed in range(max(args.seeds, args.angle_seeds)):
            img8, flare, refl = render(preset, seed, img.shape, lamp, scene, args.sensor)
            m = measure(img8, lamp)
            if seed < args.seeds:
                ms.append(m)
            if seed < 3:
                shown.append(img8)
            angles.append(m["angle"])
            ghosts.append(ghost(flare if scene is None else decode_srgb8(img8), refl, lamp, m["lamp_rgb"]))
        seen = [g for g in ghosts if g is not None]
        bins = {int(a // 15) for a in angles if a is not None}
        rows.append([f"{preset} @ {name}", fmt(_median(m["core"] for m in ms)),
                     fmt(_median(m["coreAR"] for m in ms), 2)]
                    + [fmt(_median(m["L"][i] for m in ms)) for i in range(len(RADII))]
                    + [fmt(_median(m["W"][i] for m in ms), 1) for i in range(len(WIDTH_AT))]
                    + [fmt(_median(m["corner"] for m in ms)), fmt(_median(m["sHue"] for m in ms)),
                       fmt(_median(m["rays"] for m in ms)),
                       fmt(100 * len(seen) / len(ghosts)), fmt(_median(g["t"] for g in seen), 2),
                       fmt(_median(g["off"] for g in seen)), fmt(_median(g["hue"] for g in seen)),
                       str(sum(g["bluer"] for g in seen)), fmt(100 * _median(m["flat"] for m in ms), 1),
                       fmt(_median(m["noise"][0] for m in ms), 2), fmt(_median(m["noise"][1] for m in ms), 2),
                       fmt(_median(m["noise"][2] for m in ms), 2),
                       f"{len(bins)}/12"])
        sheets.append((img, shown))
    return rows


def write_sheet(path: Path, preset: str, sheets: list) -> None:
    rows = []
    for img, shown in sheets:
        tiles = [img] + shown + [gain8(img), gain8(shown[0])]
        rows.append(np.concatenate(tiles, axis=1))
    out = path.with_name(f"{path.stem}-{preset}{path.suffix or '.png'}")
    out.parent.mkdir(parents=True, exist_ok=True)
    write_image(out, np.concatenate(rows, axis=0))
    print(f"sheet: {out}", file=sys.stderr)


def print_table(rows: list[list[str]]) -> None:
    widths = [max(len(r[i]) for r in [COLUMNS] + rows) for i in range(len(COLUMNS))]
    for r in [COLUMNS] + rows:
        print(" | ".join(c.ljust(w) if i == 0 else c.rjust(w) for i, (c, w) in enumerate(zip(r, widths))))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("photos", type=Path, help="folder with photos and lamps.json")
    ap.add_argument("--preset", default="smartphone_night", help="comma-separated preset names")
    ap.add_argument("--seeds", type=int, default=8)
    ap.add_argument("--angle-seeds", type=int, default=72)
    ap.add_argument("--background", choices=("black", "scene"), default="black")
    ap.add_argument("--sensor", choices=("spec", "on", "off"), default="spec",
                    help="sensor noise as the preset says, or on / off for every preset")
    ap.add_argument("--sheet", type=Path, help="write PNG sheets here (one per preset); never into the checkout")
    args = ap.parse_args(argv)
    lamps_file = args.photos / "lamps.json"
    try:
        lamps = json.loads(lamps_file.read_text())
    except (OSError, ValueError) as exc:
        print(f"error: {lamps_file}: {exc}", file=sys.stderr)
        return 2
    photos = {}
    for name, (x, y) in sorted(lamps.items()):
        photos[Path(name).stem] = (read_rgb8(args.photos / name), (float(x), float(y)))
    rows = [photo_row(name, measure(img, lamp)) for name, (img, lamp) in photos.items()]
    for preset in args.preset.split(","):
        sheets: list = []
        rows += preset_rows(preset.strip(), photos, args, sheets)
        if args.sheet:
            write_sheet(args.sheet, preset.strip(), sheets)
    print_table(rows)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
