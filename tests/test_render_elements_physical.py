"""DIFFRACTION and LENS_GHOSTS as spec elements: placement, motion, energy, validation."""

import numpy as np
import pytest

from lfw.render import render_flare
from lfw.render.elements.lens_ghosts import lens_layout
from lfw.render.frame import Frame
from lfw.spec import SpecError, load_spec, parse_spec, sample_spec


def render(elements, w=200, h=120, light=(140, 40), seed=0):
    return render_flare(sample_spec(parse_spec(elements), seed), w, h, light)


def test_diffraction_core_sits_on_the_light_with_spikes_along_the_blades():
    img = render([{"type": "DIFFRACTION", "aperture_blades": 6, "scale_x": 2.0, "scale_y": 2.0}], 240, 240, (120, 120))
    lum = img.sum(axis=2)
    y, x = np.unravel_index(np.argmax(lum), lum.shape)
    assert abs(x - 120) <= 1 and abs(y - 120) <= 1
    # 6 straight blades -> 6 spikes: sample a ring and count the peaks
    angles = np.linspace(0, 2 * np.pi, 720, endpoint=False)
    ring = sum(lum[(120 - r * np.sin(angles)).astype(int), (120 + r * np.cos(angles)).astype(int)]
               for r in range(25, 60, 5))
    ring = np.convolve(np.concatenate([ring[-10:], ring, ring[:10]]), np.ones(21) / 21, "same")[10:-10]
    peaks = np.sum((ring > np.roll(ring, 1)) & (ring >= np.roll(ring, -1)) & (ring > 3 * np.median(ring)))
    assert peaks == 6


def test_diffraction_grows_with_the_f_number():
    def spread(n):
        img = render([{"type": "DIFFRACTION", "aperture_blades": 0, "f_number": n, "scale_x": 2, "scale_y": 2}],
                     240, 240, (120, 120))
        lum = img.sum(axis=2)
        yy, xx = np.mgrid[:240, :240]
        return (lum * np.hypot(xx - 120, yy - 120)).sum() / lum.sum()
    assert spread(16) > 1.5 * spread(8)


def test_lens_ghosts_lie_on_the_axis_and_move_linearly_with_the_light():
    frame = Frame(1920, 1080)
    el = sample_spec(parse_spec([{"type": "LENS_GHOSTS", "lens": "double-gauss"}]), 0).elements[0]
    _, on_axis, _ = lens_layout(el, frame, (960, 540))
    assert np.allclose(on_axis, [960, 540], atol=1e-3)  # light on the axis: every ghost on the centre
    _, c1, _ = lens_layout(el, frame, (960 + 100, 540 - 50))
    _, c2, _ = lens_layout(el, frame, (960 + 200, 540 - 100))
    d1, d2 = c1 - [960, 540], c2 - [960, 540]
    cross = d1[..., 0] * (-50) - d1[..., 1] * 100  # each ghost on the line through the centre and the light
    assert np.abs(cross).max() / 112 < 0.5
    np.testing.assert_allclose(d2, 2 * d1, rtol=0.02, atol=0.5)  # paraxial: twice the offset
    side = np.sign(d1[..., 0])
    assert (side > 0).any() and (side < 0).any()  # some on the light's side, some mirrored


def test_lens_ghost_energy_does_not_depend_on_size():
    base = {"type": "LENS_GHOSTS", "lens": "heliar", "f_number": 8.0}
    small = render([{**base, "scale_x": 0.05}], 400, 400, (200, 200)).sum()
    big = render([{**base, "scale_x": 0.1}], 400, 400, (200, 200)).sum()
    assert big == pytest.approx(small, rel=0.08)


def test_bad_lens_and_bad_aperture_are_reported():
    with pytest.raises(SpecError, match=r"elements\[0\] \(LENS_GHOSTS\).lens: lens 'zeiss-otus'"):
        parse_spec([{"type": "LENS_GHOSTS", "lens": "zeiss-otus"}])
    with pytest.raises(SpecError, match=r"elements\[0\] \(DIFFRACTION\).aperture_blades: must not be negative"):
        parse_spec([{"type": "DIFFRACTION", "aperture_blades": -3}])


def test_user_lens_file(tmp_path):
    import json
    import shutil

    from lfw.optics import builtin_lenses
    src = builtin_lenses()["heliar-105mm-f3.5"]
    shutil.copy(src, tmp_path / "my_lens.json")
    (tmp_path / "spec.json").write_text(json.dumps([{"type": "LENS_GHOSTS", "lens": "my_lens.json"}]))
    img = render_flare(sample_spec(load_spec(tmp_path / "spec.json"), 0), 120, 80, (90, 20))
    assert img.max() > 0


@pytest.mark.parametrize("name", ["physical_sun", "physical_night_lamp"])
def test_physical_presets_render(name):
    img = render_flare(sample_spec(load_spec(name), 1), 240, 135, (180, 40))
    lum = img.sum(axis=2)
    assert lum[40, 180] > 1.0 and np.isfinite(img).all()
    assert lum[40, 180] > 10 * np.median(lum)
