"""SCATTER_STREAK: long thin straight streaks through the light, as thrown by
grease smudges and wipe marks on a phone's cover glass or a windshield.

Each streak runs through the element centre in both directions. Along it
(distance ``a`` from the light, units) the brightness falls as

    A(a) = 1 / (1 + (a / a0)^p) * taper(a),   a0 = streak_knee * length,

with p = ``light_falloff`` and ``taper`` a smooth fade over the last 30 % of
the half length ``scale_x``; across it the profile is a Gaussian of half
width ``scale_y`` x (1 + ``streak_widening`` x exp(-a / (0.25 length))) +
``streak_wedge`` x a: ``streak_widening`` makes the streak wider near the
light, ``streak_wedge`` (the tangent of a wedge's half angle, in Gaussian
half widths) wider away from it, as a real smudge streak is (the peak keeps
following A(a)).
``streak_irregularity`` varies each streak's brightness (and, by half as
much, its width) along its length with smooth noise from ``streak_seed``;
``streak_striation`` s modulates it across its width by 1 + s x n(v / width),
n smooth noise of a few fine lines per width: since the width grows with the
wedge, the lines fan out from the light, as the many fine rays of a real
wipe mark do. ``streak_haze`` adds a profile
HAZE_WIDTH times the far width with that fraction of the brightness (the
soft glow around a real streak); ``spectral_spread`` shifts the red and blue
images to either side (in streak widths); ``streak_balance`` b brightens the
half towards ``rotation`` by (1 + b) and dims the other by (1 - b). Streak 0
lies at ``rotation``, the others at ``rotation`` + a random angle up to
``streak_angle_spread`` (``streak_seed``).

Each streak is drawn into its own straight strip and mapped into the frame
with affine warps, one per band along the streak (see ``bands``), so its cost
follows its length, not its bounding box.
"""
from __future__ import annotations

COMPONENT = "scattering"  # light scattered around the source

import math
from dataclasses import dataclass

import numpy as np

from lfw.noise import cell_noise, wave_noise
from lfw.render.context import element_color, element_rotation, placement
from lfw.render.elements._declare import COLORED, GAIN, PLACED, SIZED, TURNED, integer, number, seed
from lfw.render.elements._lamp import LAMP, lamp_rgb
from lfw.render.protocol import Surface

PROPERTIES = {
    **LAMP,
    "streak_count": integer(1, 1, 8, "streaks through the light"),
    "streak_angle_spread": number(0.0, 0.0, 3.2, "random angle of the 2nd, 3rd.. streak around rotation",
                                  unit="rad", needs={"streak_count": 3}),
    "streak_seed": seed("seed of the streaks' random angles", needs={"streak_count": 3, "streak_angle_spread": 1.0}),
    "streak_knee": number(0.05, 0.0, 1.0, "the fade along the streak starts at this fraction of its half length"),
    "streak_balance": number(0.0, -1.0, 1.0, "the half towards rotation x (1 + b), the other half x (1 - b)"),
    "streak_widening": number(1.0, 0.0, 20.0, "extra width near the light (1 = twice as wide)", ui=(0.0, 5.0)),
    "streak_haze": number(0.0, 0.0, 10.0, "soft glow around the streak: brightness of a 5x wider profile "
                                          "(fraction)", ui=(0.0, 2.0)),
    "spectral_spread": number(0.0, 0.0, 2.0, "red and blue images shifted across the streak, in streak widths"),
    "streak_wedge": number(0.0, 0.0, 1.0, "the half width grows by this much per unit of distance from the light "
                                          "(a wedge)", ui=(0.0, 0.2)),
    "streak_irregularity": number(0.0, 0.0, 1.0, "random brightness variation along each streak (fraction; the "
                                                 "width varies half as much)"),
    "streak_striation": number(0.0, 0.0, 1.0, "fine rays across each streak's width that fan out from the light "
                                              "(brightness variation, fraction)"),
}
HONOURS = GAIN + COLORED + PLACED + TURNED + SIZED + ("light_falloff",)
DEFAULTS = {"scale_x": 6.0, "scale_y": 0.015, "intensity": 1.0, "light_falloff": 1.0}
NOTES = {"scale_x": {"doc": "half length of a streak"}, "scale_y": {"doc": "half width far from the light"},
         "light_falloff": {"doc": "power of the fade along the streak"},
         "rotation": {"doc": "angle of the first streak"}}

TAPER = 0.3         # fraction of the half length over which the end fades
NEAR = 0.25         # widening decays over this fraction of the half length
SIGMAS = 4.0        # strip half height, in (widest) streak widths
MIN_WIDTH_PX = 0.7  # thinner streaks are drawn this wide (no aliasing)
HAZE_WIDTH = 5.0    # the haze profile is this many times wider than the streak
MAX_STRIP_SAMPLES = 2_000_000  # samples of one streak's strip (x 3 colours, float32: 24 MB)


def streak_angles(el: dict, rotation: float) -> np.ndarray:
    """Angles of the streaks, radians counter-clockwise; the first is ``rotation``."""
    n = int(el["streak_count"])
    i = np.arange(n)
    seed = int(el["streak_seed"]) % 2 ** 32  # the noise hashes modulo 2**32: same draws, no int64 overflow
    jitter = el["streak_angle_spread"] * cell_noise(seed * 31 + 7 * i + 1)
    return rotation + np.where(i == 0, 0.0, jitter)


def along(a: np.ndarray, length: float, falloff: float, knee: float = 0.05) -> np.ndarray:
    """Brightness along a streak at distance ``a`` from the light (same unit as ``length``);
    the fade starts at ``knee`` x ``length``."""
    a = np.abs(a)
    with np.errstate(over="ignore", divide="ignore"):  # steep falloffs overflow far out, where the streak is 0
        base = 1.0 / (1.0 + (a / (max(knee, 1e-6) * length)) ** falloff)
    t = np.clip((length - a) / (TAPER * length), 0.0, 1.0)
    return base * t * t * (3 - 2 * t)


IRREGULAR_WAVES = (0.11, 0.23, 0.47)  # wavelengths of the irregularity, fractions of the half length
STRIATION_WAVES = (0.29, 0.41, 0.67, 1.13)  # wavelengths of the striation, in streak half widths


def irregular(a: np.ndarray, length: float, seed: int) -> np.ndarray:
    """Smooth noise in -1..1 along a streak at distances ``a`` (same unit as ``length``), from ``seed``."""
    return wave_noise(a, [wave * length for wave in IRREGULAR_WAVES], seed, (7, 3))


def striation(z: np.ndarray, seed: int) -> np.ndarray:
    """Smooth noise in -1..1 across a streak at ``z`` (distance from its axis in half widths), from ``seed``."""
    return wave_noise(z, STRIATION_WAVES, seed, (11, 5))


def strip(length_px: float, width_px: float, widening: float, falloff: float, spread: float,
          step_u: float, step_v: float, haze: float = 0.0, knee: float = 0.05,
          balance: float = 0.0, max_half: float = math.inf, wedge: float = 0.0,
          irregularity: float = 0.0, seed: int = 0, striated: float = 0.0) -> tuple[np.ndarray, float, float]:
    """One streak in its own frame: (rows across, cols along, 3) float32, and its half extents (px).

    ``max_half`` (px) cuts both extents to what can reach the frame, so a huge streak costs
    no more than one that spans the frame.
    """
    half_u = min(length_px, max_half)
    widest = max(1 + widening, 1 + wedge * half_u / width_px) * (1 + 0.5 * irregularity)  # in far widths
    half_v = min(SIGMAS * width_px * max(widest * (1 + spread), HAZE_WIDTH if haze > 0 else 0.0), max_half)
    nv = min(max(2, int(math.ceil(2 * half_v / step_v))), MAX_STRIP_SAMPLES // 2)
    # along the streak every feature scales with its length: a long one is sampled more coarsely (bounded cost)
    nu = min(max(2, int(math.ceil(2 * half_u / step_u))), max(2, MAX_STRIP_SAMPLES // nv))
    a = (np.arange(nu, dtype=np.float32) + 0.5) * (2 * half_u / nu) - half_u
    v = (np.arange(nv, dtype=np.float32) + 0.5) * (2 * half_v / nv) - half_v
    width = width_px * (1 + widening * np.exp(-np.abs(a) / (NEAR * length_px)))
    amp = along(a, length_px, falloff, knee) * (1.0 + np.float32(balance) * np.sign(a))
    if wedge > 0:
        width = width + np.float32(wedge) * np.abs(a)
    if irregularity > 0:
        amp = amp * np.maximum(1.0 + np.float32(irregularity) * irregular(a, length_px, seed), 0.0)
        width = width * (1.0 + np.float32(0.5 * irregularity) * irregular(a, length_px, seed + 1))
    out = np.empty((nv, nu, 3), np.float32)
    inv_width = (1.0 / width)[None, :]
    lines = None
    if striated > 0:  # constant along v / width: lines that fan out with the wedge
        lines = np.maximum(1.0 + np.float32(striated) * striation(v[:, None] * inv_width, seed + 7919), 0.0)
    for ch, shift in enumerate((spread, 0.0, -spread)):
        if ch and spread == 0:
            out[..., ch] = out[..., 0]
            continue
        z = (v[:, None] - shift * width[None, :]) * inv_width
        out[..., ch] = amp[None, :] * np.exp(-0.5 * z * z)
        if lines is not None:
            out[..., ch] *= lines
    if haze > 0:
        z = v[:, None] / np.float32(HAZE_WIDTH * width_px)  # the haze does not widen near the light
        out += (np.float32(haze) * amp[None, :] * np.exp(-0.5 * z * z))[..., None]
    return out, half_u, half_v


def bands(cx: float, cy: float, angle: float, half_u: float, half_v: float, factor: int) -> list[tuple]:
    """Pixel boxes that cover the streak's strip without overlapping.

    A diagonal streak's own bounding box is most of the frame; cut along its
    main screen axis into bands (edges on the level's sample grid, so no
    sample falls in two bands) whose boxes only cover the strip.
    """
    c, s = math.cos(angle), math.sin(angle)
    horizontal = abs(c) >= abs(s)
    along_c, across_s = (c, s) if horizontal else (s, c)
    slope = across_s / along_c  # screen offset across per pixel along the main axis
    thick = half_v / abs(along_c)  # the strip's half thickness measured across the main axis
    center_main, center_cross = (cx, cy) if horizontal else (cy, cx)
    reach = half_u * abs(along_c) + half_v * abs(across_s)
    lo = math.floor((center_main - reach) / factor) * factor
    hi = math.ceil((center_main + reach) / factor) * factor
    step = max(factor, int(math.ceil(max(64.0, 4 * half_v) / factor)) * factor)
    boxes = []
    for m0 in range(int(lo), int(hi), step):
        m1 = min(m0 + step, int(hi))
        # direction (c, -s) on screen: the cross coordinate moves by -slope per unit along
        k0, k1 = center_cross - (m0 - center_main) * slope, center_cross - (m1 - center_main) * slope
        q0, q1 = min(k0, k1) - thick - factor, max(k0, k1) + thick + factor
        boxes.append((m0, q0, m1, q1) if horizontal else (q0, m0, q1, m1))
    return boxes


def _frame_reach(frame, cx: float, cy: float) -> float:
    """Farthest distance (px) from (cx, cy) to any point of the frame, plus a margin."""
    return math.hypot(abs(cx - frame.width / 2) + frame.width / 2, abs(cy - frame.height / 2) + frame.height / 2) + 4.0


SAMPLES = 2.5  # canvas samples across a streak's width


@dataclass(frozen=True)
class ScatterStreakLayout:
    """The streaks in pixel numbers: all :func:`draw` reads."""

    center: tuple[float, float]  # px (column, row)
    length_px: float             # half length of a streak, px
    width_px: float              # half width far from the light, px (>= MIN_WIDTH_PX; picks the canvas level)
    max_half_px: float           # px: what can reach the frame (cuts the strip)
    angles: np.ndarray           # radians counter-clockwise, one per streak, float64 (n,)
    widening: float              # extra width near the light
    falloff: float               # power of the fade along the streak
    spread: float                # red / blue images shifted across, in streak widths
    haze: float                  # brightness of the wide haze profile
    knee: float                  # the fade starts at this fraction of the half length
    balance: float               # one half x (1 + b), the other x (1 - b)
    wedge: float                 # the half width grows by this many px per px from the light
    irregularity: float          # brightness variation along each streak (fraction)
    striation: float             # fine rays across each streak (fraction)
    seed: int                    # seed of the irregularity (streak i uses seed + 2 i)
    rgb: np.ndarray              # linear gain x colour x lamp, float32 (3,)


def layout(el: dict, ctx) -> ScatterStreakLayout | None:
    placed = placement(el, ctx)
    if placed is None:
        return None
    gain, sx, sy, unit, center = placed
    length_px = sx * unit
    if length_px < 1.0:
        return None  # shorter than a pixel: no streak
    cx, cy = center
    return ScatterStreakLayout(
        center=center, length_px=length_px, width_px=max(sy * unit, MIN_WIDTH_PX),
        max_half_px=_frame_reach(ctx.frame, cx, cy), angles=streak_angles(el, element_rotation(el, ctx)),
        widening=float(el["streak_widening"]), falloff=float(el["light_falloff"]),
        spread=float(el["spectral_spread"]), haze=float(el["streak_haze"]), knee=float(el["streak_knee"]),
        balance=float(el["streak_balance"]), wedge=float(el["streak_wedge"]),
        irregularity=float(el["streak_irregularity"]), striation=float(el["streak_striation"]),
        seed=int(el["streak_seed"]) % 2 ** 31,
        rgb=(element_color(el, ctx) * lamp_rgb(el) * np.float32(gain)))


def draw(lay: ScatterStreakLayout, canvas: Surface) -> None:
    factor = canvas.level_for(lay.width_px, SAMPLES)
    cx, cy = lay.center
    reach, frame = lay.length_px, canvas.frame
    if cx + reach <= 0 or cy + reach <= 0 or cx - reach >= frame.width or cy - reach >= frame.height:
        return  # the streaks' square misses the frame
    rgb = lay.rgb.astype(np.float32)
    f = float(factor)
    step_v = min(f, lay.width_px / 3)
    image = None
    for i, angle in enumerate(lay.angles):
        if image is None or lay.irregularity > 0 or lay.striation > 0:  # an irregular streak is each its own
            image, half_u, half_v = strip(lay.length_px, lay.width_px, lay.widening, lay.falloff, lay.spread,
                                          step_u=f, step_v=step_v, haze=lay.haze, knee=lay.knee,
                                          balance=lay.balance, max_half=lay.max_half_px, wedge=lay.wedge,
                                          irregularity=lay.irregularity, seed=lay.seed + 2 * i,
                                          striated=lay.striation)
            nv, nu = image.shape[:2]
        c, s = math.cos(angle), math.sin(angle)
        for box in bands(cx, cy, angle, half_u, half_v, factor):
            region = canvas.region(factor, *box)
            if region.empty:
                continue
            h, w = region.pixels.shape[:2]
            # region sample (j, i) -> pixel (x0 + j f, y0 + i f); a along (c, -s) on screen, v along (-s, -c)
            px, py = float(region.xs[0]) - cx, float(region.ys[0]) - cy
            a_row = np.array([c * f, -s * f, px * c - py * s])
            v_row = np.array([-s * f, -c * f, -px * s - py * c])
            m = np.vstack([(a_row + np.array([0, 0, half_u])) * (nu / (2 * half_u)) - np.array([0, 0, 0.5]),
                           (v_row + np.array([0, 0, half_v])) * (nv / (2 * half_v)) - np.array([0, 0, 0.5])])
            warped = canvas.backend.warp(image, m, w, h, inverse=True)
            region.pixels += warped * rgb
