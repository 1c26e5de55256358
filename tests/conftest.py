import json
import os
import shutil
import subprocess
from pathlib import Path

import cv2
import numpy as np
import pytest

DATA = Path(__file__).parent / "data"
PRESETS = Path(__file__).parent.parent / "src" / "lfw" / "presets"
CHECKOUT = Path(__file__).resolve().parents[1]


def _checkout_files() -> dict[str, tuple[int, int]] | None:
    """(mtime ns, size) of every tracked or untracked-not-ignored file of the checkout; None if not git."""
    if not shutil.which("git") or not (CHECKOUT / ".git").exists():
        return None
    run = subprocess.run(["git", "-C", str(CHECKOUT), "ls-files", "-z", "--cached", "--others",
                          "--exclude-standard"], capture_output=True, timeout=60)
    if run.returncode != 0:
        return None
    state = {}
    for name in filter(None, run.stdout.decode("utf-8", "surrogateescape").split("\0")):
        try:
            st = (CHECKOUT / name).stat()
            state[name] = (st.st_mtime_ns, st.st_size)
        except OSError:
            state[name] = (-1, -1)
    return state


def pytest_sessionstart(session):
    session.config._checkout_before = _checkout_files()


def pytest_sessionfinish(session, exitstatus):
    """Tests write only under tmp_path: a run that changed or added files in the checkout fails."""
    before = getattr(session.config, "_checkout_before", None)
    after = _checkout_files() if before is not None else None
    if after is None:
        return
    changed = sorted(n for n in before.keys() | after.keys() if before.get(n) != after.get(n))
    if changed:
        reporter = session.config.pluginmanager.get_plugin("terminalreporter")
        text = "tests changed files in the checkout (write under tmp_path instead): " + ", ".join(changed[:20])
        if reporter:
            reporter.write_line(text, red=True)
        session.exitstatus = pytest.ExitCode.TESTS_FAILED


@pytest.fixture
def paper_specs():
    """The three spec files saved by the original LFW scripts."""
    return {name: PRESETS / f"{name}.json" for name in ("lf_basic", "lf_delta", "lf_spark")}


def write_photo(path: Path, width=64, height=48, seed=0):
    """A small synthetic photo (gradient + noise) written as an image file."""
    rng = np.random.default_rng(seed)
    y = np.linspace(0, 1, height)[:, None, None]
    img = (np.array([60, 110, 190]) * (1 - y) + np.array([180, 170, 150]) * y).repeat(width, 1)
    img = np.clip(img + rng.normal(0, 8, img.shape), 0, 255).astype(np.uint8)
    ok, buf = cv2.imencode(path.suffix, img)
    assert ok
    path.write_bytes(buf.tobytes())
    return path


@pytest.fixture
def photo_folder(tmp_path):
    src = tmp_path / "photos"
    src.mkdir()
    write_photo(src / "a.jpg", 64, 48, 1)
    write_photo(src / "B.PNG", 80, 40, 2)
    write_photo(src / "c.jpeg", 50, 50, 3)
    (src / "notes.txt").write_text("not an image")
    return src


def write_json(path: Path, data) -> Path:
    path.write_text(json.dumps(data))
    return path


def lfw_env() -> dict:
    """Environment for a child ``python -m lfw...`` that imports this same lfw, whatever its cwd.

    (A relative ``PYTHONPATH=src`` would otherwise resolve against the child's folder.)
    """
    import lfw
    src = str(Path(lfw.__file__).resolve().parents[1])
    rest = [p for p in os.environ.get("PYTHONPATH", "").split(os.pathsep) if p]
    return {**os.environ, "PYTHONPATH": os.pathsep.join([src] + rest)}


# Hypothesis keeps its cache in the system's temp folder: the suite never writes into the checkout.
try:
    import tempfile

    from hypothesis.configuration import set_hypothesis_home_dir
    set_hypothesis_home_dir(Path(tempfile.gettempdir()) / "lfw-tests-hypothesis")
except ImportError:  # pragma: no cover - hypothesis is a test dependency
    pass


@pytest.fixture(params=["numba", "numpy"])
def path(request, monkeypatch):
    """Run a test on the compiled kernels and on their NumPy twins (``LFW_NO_NUMBA``)."""
    from lfw import jit
    if request.param == "numba":
        if not jit.available():
            pytest.skip("numba not importable")
    else:
        monkeypatch.setenv("LFW_NO_NUMBA", "1")
        assert not jit.available()
    return request.param


def random_canvas(rng, width: int, height: int, windows: tuple[int, int] = (1, 6), peak: float = 1.5):
    """A canvas with ``windows`` (low, high) random windows on random levels (1, 2, 4, 8:
    full-resolution patches among them), each filled with random light up to ``peak``."""
    from lfw.render.canvas import Canvas
    from lfw.render.frame import Frame
    canvas = Canvas(Frame(width, height))
    for _ in range(int(rng.integers(*windows))):
        factor = int(rng.choice([1, 2, 4, 8]))
        x0, y0 = rng.uniform(-20, width), rng.uniform(-20, height)
        region = canvas.region(factor, x0, y0, x0 + rng.uniform(1, width), y0 + rng.uniform(1, height))
        region.pixels += rng.random(region.pixels.shape, dtype=np.float32) * np.float32(rng.uniform(0, peak))
    return canvas
