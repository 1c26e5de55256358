"""Memory and time of a render bounded per spec: the canvas folds its patches, validate estimates and refuses."""
import json
import subprocess
import sys

import numpy as np
import pytest

from lfw import SpecError, sample_spec
from lfw.cli.main import main
from lfw.render import canvas as canvas_module
from lfw.render.renderer import render_canvas
from lfw.spec import parse_spec
from lfw.spec.budget import MEMORY_BUDGET_BYTES, TIME_BUDGET_S, estimate
from tests.conftest import lfw_env
from tests.test_reliability_io import png_claiming

#: Peak RSS any spec that ``lfw validate`` accepts stays under at 1920x1080 (docs/reliability.md).
STATED_BOUND_MB = 1024
SCATTER = {"type": "SCATTER_STREAK", "streak_count": 8, "streak_angle_spread": 3.2, "scale_x": 50,
           "scale_y": 0.0001, "streak_haze": 10, "streak_widening": 20, "spectral_spread": 2,
           "light_falloff": 0, "streak_knee": 1}


def _scatter_spec(n: int) -> dict:
    return {"scale": 100, "detect_borders": 0, "elements": [dict(SCATTER, streak_seed=k) for k in range(n)]}


def test_the_256_scatter_streak_spec_is_refused_by_validate_with_its_estimate(tmp_path, capsys):
    spec = tmp_path / "s256.json"
    spec.write_text(json.dumps(_scatter_spec(256)))
    assert main(["validate", "-lf", str(spec)]) == 2
    err = capsys.readouterr().err
    assert "the spec would take up to 256 s of CPU a render at 1920x1080" in err
    assert f"over the budget of {TIME_BUDGET_S:g} s" in err and "Traceback" not in err
    for command in (["render", "-o", str(tmp_path / "o.png")], ["gen", "-s", "1", "-o", str(tmp_path / "g")]):
        assert main([command[0], "-lf", str(spec)] + command[1:]) == 2
        assert "over the budget" in capsys.readouterr().err
    assert not (tmp_path / "o.png").exists() and not (tmp_path / "g").exists()


def test_validate_prints_the_estimate_at_the_requested_size(tmp_path, capsys):
    spec = tmp_path / "s8.json"
    spec.write_text(json.dumps(_scatter_spec(8)))
    assert main(["validate", "-lf", str(spec)]) == 0
    assert "estimated at 1920x1080: peak memory" in capsys.readouterr().out
    assert main(["validate", "-lf", str(spec), "-rx", "7680", "-ry", "4320"]) == 2
    assert f"over the budget of {MEMORY_BUDGET_BYTES / 2 ** 30:g} GB" in capsys.readouterr().err


def test_the_memory_estimate_stops_growing_with_the_element_count_and_time_does_not():
    few, many = (estimate(parse_spec(_scatter_spec(n)), 1920, 1080) for n in (8, 200))
    assert many.peak_bytes == few.peak_bytes  # the canvas keeps at most its budget plus one frame
    assert many.seconds == pytest.approx(few.seconds * 25)
    big = estimate(parse_spec(_scatter_spec(8)), 3840, 2160)
    assert big.peak_bytes > few.peak_bytes and big.seconds == pytest.approx(4 * few.seconds)


def test_a_spec_over_the_texture_budget_is_refused_from_the_headers(tmp_path):
    for i in range(2):
        (tmp_path / f"t{i}.png").write_bytes(png_claiming(8000, 8000))  # 64 million pixels each, claimed
    spec = {"elements": [{"type": "IMAGE", "image": str(tmp_path / f"t{i}.png")} for i in range(2)]}
    with pytest.raises(SpecError) as exc:
        parse_spec(spec)
    budget = [p for p in exc.value.problems if "budget" in p]
    assert budget and budget[0].startswith("elements[1] (IMAGE).image:") and "128 million pixels" in budget[0]


def _full_frame_lights(n: int) -> list:
    spec = {"detect_borders": 0, "elements": [{"type": "LIGHT_SOURCE", "scale_x": 20, "scale_y": 20}] * n}
    return [(sample_spec(parse_spec(spec), 0), (100.0, 60.0))]


def test_the_canvas_keeps_at_most_its_budget_plus_one_frame_whatever_the_element_count(monkeypatch):
    w, h = 320, 200
    frame = w * h * 12
    monkeypatch.setattr(canvas_module, "PATCH_BUDGET_BYTES", 2 * frame)
    one = render_canvas(_full_frame_lights(1), w, h)
    assert one.patch_bytes() > 0.5 * frame  # each element leaves about a frame of full-resolution light
    many = render_canvas(_full_frame_lights(12), w, h)
    assert many.patch_bytes() <= 3 * frame + one.patch_bytes()
    monkeypatch.setattr(canvas_module, "PATCH_BUDGET_BYTES", 1 << 62)
    kept = render_canvas(_full_frame_lights(12), w, h)
    assert kept.patch_bytes() >= 12 * one.patch_bytes() - 1
    assert np.allclose(many.result(), kept.result(), rtol=1e-6, atol=0)  # folded: same light, up to rounding


def test_trimming_patches_keeps_the_bytes(monkeypatch):
    from lfw.presets import preset_names
    from lfw.spec import load_spec
    for name in sorted(preset_names())[:8]:
        flares = [(sample_spec(load_spec(name), 3), (150.0, 60.0))]
        monkeypatch.setattr(canvas_module, "PATCH_BUDGET_BYTES", 1 << 62)
        ref = render_canvas(flares, 192, 128).result()
        monkeypatch.setattr(canvas_module, "PATCH_BUDGET_BYTES", 0)  # trim every element's patches
        monkeypatch.setattr(canvas_module.Canvas, "_fold", lambda self: None)
        assert render_canvas(flares, 192, 128).result().tobytes() == ref.tobytes(), name
        monkeypatch.undo()


CHILD = """
import json, resource, sys
from lfw import sample_spec, render_flare
from lfw.spec.budget import check
from lfw.spec import parse_spec
template = parse_spec(json.loads(sys.argv[1]))
print(check(template, 1920, 1080).peak_bytes)
render_flare(sample_spec(template, 0), 64, 48, (30.0, 20.0))  # load (or compile) the kernels first
try:  # then reset the peak (Linux): a cold cache's compiler memory is not the render's
    with open("/proc/self/clear_refs", "w") as f:
        f.write("5")
    def peak_kb():
        return int(open("/proc/self/status").read().split("VmHWM:")[1].split()[0])
except OSError:
    def peak_kb():
        return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
render_flare(sample_spec(template, 0), 1920, 1080, (700.0, 400.0))
print(peak_kb())
"""


@pytest.mark.slow
def test_the_worst_accepted_spec_renders_at_1080p_within_its_estimate_and_the_stated_bound():
    spec = _scatter_spec(8)  # the element with the largest footprint, as many as the time budget allows quickly
    run = subprocess.run([sys.executable, "-c", CHILD, json.dumps(spec)], capture_output=True, text=True,
                         env=lfw_env(), timeout=900)
    assert run.returncode == 0, run.stderr
    estimated, peak_kb = (int(v) for v in run.stdout.split())
    assert peak_kb * 1024 <= estimated <= STATED_BOUND_MB * 2 ** 20, (peak_kb // 1024, estimated // 2 ** 20)
