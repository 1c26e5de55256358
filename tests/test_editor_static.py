"""End to end: `lfw setup` in headless Chromium - edit, range, new sample, save, render."""
from __future__ import annotations

import json
import os
import socket
import subprocess
import sys
import time
import urllib.request

import pytest

from tests.conftest import lfw_env

CHROMIUM = "/usr/bin/chromium"
pytestmark = pytest.mark.skipif(not os.path.exists(CHROMIUM),
                                reason=f"{CHROMIUM} is missing (apt-get install chromium); "
                                       "the browser test needs it")
ARGS = ["--no-sandbox", "--disable-gpu", "--disable-background-networking", "--disable-component-update",
        "--disable-sync", "--no-first-run"]
IMAGE_DIGEST = """async () => {
  const r = await fetch(document.getElementById('preview').src);
  const b = new Uint8Array(await r.arrayBuffer());
  let h = 0; for (const x of b) h = (h * 31 + x) >>> 0;
  return b.length + ':' + h;
}"""
IDLE = "() => window.lfwEditor && !window.lfwEditor.P.inFlight && !window.lfwEditor.P.pending"


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture
def server(tmp_path):
    yield from _serve(tmp_path, "lf_delta")


def _serve(tmp_path, spec: str):
    port = _free_port()
    save = tmp_path / "saved.json"
    proc = subprocess.Popen([sys.executable, "-m", "lfw.cli.main", "setup", "--no-browser", "--port", str(port),
                             "--save", str(save), "--res_x", "800", "--res_y", "450", "-lf", spec],
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, cwd=tmp_path, env=lfw_env())
    url = f"http://127.0.0.1:{port}/"
    deadline = time.time() + 30
    while True:
        try:
            urllib.request.urlopen(url + "api/state", timeout=1).read()
            break
        except OSError:
            if proc.poll() is not None or time.time() > deadline:
                proc.kill()
                pytest.fail("lfw setup did not start: " + proc.stdout.read().decode(errors="replace"))
            time.sleep(0.2)
    try:
        yield url, save
    finally:
        proc.terminate()
        try:
            proc.wait(10)
        except subprocess.TimeoutExpired:
            proc.kill()


def test_edit_range_sample_save_and_render(server, tmp_path):
    sync_api = pytest.importorskip("playwright.sync_api")
    url, save = server
    errors = []
    with sync_api.sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=ARGS)
        page = browser.new_page(viewport={"width": 1600, "height": 950})
        page.on("pageerror", lambda e: errors.append(str(e)))
        page.goto(url)
        page.wait_for_selector("#preview[data-seq]")

        def new_preview(action):
            before = page.evaluate(IMAGE_DIGEST)
            seq = int(page.get_attribute("#preview", "data-seq"))
            action()
            page.wait_for_function(f"() => +document.getElementById('preview').dataset.seq > {seq}")
            page.wait_for_function(IDLE)
            return before, page.evaluate(IMAGE_DIGEST)

        count = page.locator("#element-list li").count()
        page.select_option("#add-type", "STREAKS")
        page.click("#add-btn")
        assert page.locator("#element-list li").count() == count + 1
        assert page.inner_text("#element-head .badge") == "STREAKS"
        page.wait_for_function(IDLE)
        row = f'[data-key="e{count}.'

        slider = page.locator(row + 'intensity"] input[type=range]')
        box = slider.bounding_box()
        before, after = new_preview(lambda: page.mouse.click(box["x"] + box["width"] * 0.5, box["y"] + box["height"] / 2))
        assert before != after, "moving the intensity slider did not change the preview"

        page.click(row + 'rotation"] button.rng')
        page.fill(row + 'rotation"] .slider.max input.num', "3")
        page.wait_for_function(IDLE)
        before, after = new_preview(lambda: page.click("#new-sample"))
        assert before != after, "a new sample of the rotation range did not change the preview"
        assert page.inner_text("#seed-label") == "seed 1"

        stage = page.locator("#preview").bounding_box()
        before, after = new_preview(lambda: page.mouse.click(stage["x"] + stage["width"] * 0.3,
                                                             stage["y"] + stage["height"] * 0.6))
        assert before != after, "moving the light did not change the preview"

        page.keyboard.press("Control+z")
        undone = page.evaluate("() => JSON.stringify(window.lfwEditor.S.spec)")
        page.keyboard.press("Control+y")
        redone = page.evaluate("() => window.lfwEditor.S.spec")
        assert json.loads(undone) != redone and redone["elements"][count]["rotation"]["uniform"][1] == 3

        page.wait_for_function(IDLE)
        page.screenshot(path=str(tmp_path / "editor.png"))  # README's picture: python docs/make_images.py editor

        page.click("#save-btn")
        page.wait_for_selector("#status.ok")
        browser.close()
    assert not errors, errors

    saved = json.loads(save.read_text())
    streaks = saved["elements"][-1]
    assert streaks["type"] == "STREAKS" and streaks["rotation"] == {"uniform": [streaks["rotation"]["uniform"][0], 3.0]}
    out = tmp_path / "render.png"
    r = subprocess.run([sys.executable, "-m", "lfw.cli.main", "render", "-lf", str(save), "-o", str(out),
                        "--res_x", "320", "--res_y", "180"], capture_output=True, text=True, timeout=120,
                       env=lfw_env())
    assert r.returncode == 0, r.stderr
    assert out.stat().st_size > 0


LAYOUT_PROBLEMS = """(panel) => {
  const box = document.querySelector(panel);
  const p = box.getBoundingClientRect(), right = p.left + box.clientLeft + box.clientWidth;
  const name = (e) => e.tagName.toLowerCase() + (e.type ? "[" + e.type + "]" : "") + (e.className ? "." + e.className : "")
    + (e.textContent.trim() ? " '" + e.textContent.trim() + "'" : "");
  const out = [];
  for (const row of box.querySelectorAll(".prop")) {
    const key = row.dataset.prop, label = row.querySelector(":scope > label");
    if (label.scrollWidth > label.clientWidth) out.push(`${key}: label cut (${label.scrollWidth} > ${label.clientWidth} px)`);
    for (const num of row.querySelectorAll("input.num")) {
      if (num.scrollWidth > num.clientWidth)
        out.push(`${key}: number ${num.value} cut (${num.scrollWidth} > ${num.clientWidth} px)`);
    }
    const parts = [label, ...row.querySelectorAll("input, select, button, textarea")]
      .map((e) => [e, e.getBoundingClientRect()]).filter(([e, r]) => r.width > 0 && r.height > 0);
    for (const [e, r] of parts) {
      if (r.left < p.left - 0.5 || r.right > right + 0.5) out.push(`${key}: ${name(e)} outside the panel`);
    }
    for (let i = 0; i < parts.length; i++) {
      for (let j = i + 1; j < parts.length; j++) {
        const [a, ra] = parts[i], [b, rb] = parts[j];
        const w = Math.min(ra.right, rb.right) - Math.max(ra.left, rb.left);
        const h = Math.min(ra.bottom, rb.bottom) - Math.max(ra.top, rb.top);
        if (w > 0.5 && h > 0.5) out.push(`${key}: ${name(a)} overlaps ${name(b)} (${w.toFixed(1)} x ${h.toFixed(1)} px)`);
      }
    }
  }
  return out;
}"""


@pytest.mark.parametrize("width", [1400, 1920])
def test_property_rows_do_not_overlap_or_cut_their_labels(server, tmp_path, width):
    """Label, sliders, number boxes and buttons of every row stay apart and inside their panel."""
    sync_api = pytest.importorskip("playwright.sync_api")
    url, _ = server
    with sync_api.sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=ARGS)
        page = browser.new_page(viewport={"width": width, "height": 1000})
        page.goto(url)
        page.wait_for_selector("#preview[data-seq]")
        page.wait_for_function(IDLE)
        states = {"fixed RGB colour": lambda: None}
        colour = '#global-props [data-prop="color"]'

        def hsv_range():  # the hue range has four boxes beside the range button
            page.select_option(colour + " select", "hsv")
            page.click(colour + " button.rng")
        states["HSV colour range"] = hsv_range
        problems = []
        for state, action in states.items():
            action()
            page.wait_for_function(IDLE)
            assert page.locator(colour + " input.num").count() == (6 if "range" in state else 3)
            problems += [f"{state}: global settings: {m}" for m in page.evaluate(LAYOUT_PROBLEMS, "#global-props")]
        present = set(page.locator("#element-list li small").all_inner_texts())
        for kind in page.locator("#add-type option").all_inner_texts():  # one of each type, with its labels
            if kind not in present:
                page.select_option("#add-type", kind)
                page.click("#add-btn")
        page.click('#element-props [data-prop="rotation"] button.rng')  # a float range: -0.3142 .. 0.3142
        page.wait_for_function(IDLE)
        assert page.input_value('#element-props [data-prop="rotation"] .slider.min input.num') == "-0.3142"
        schema = json.loads(urllib.request.urlopen(url + "api/schema", timeout=5).read())
        for i in range(page.locator("#element-list li").count()):  # every element's panel
            page.click(f'#element-list li[data-index="{i}"] .name')
            kind = page.inner_text("#element-head .badge")
            problems += [f"{kind} element: {m}" for m in page.evaluate(LAYOUT_PROBLEMS, "#element-props")]
            rows = page.locator("#element-props .prop").evaluate_all("rs => rs.map((r) => r.dataset.prop)")
            assert rows == [p["name"] for p in schema["elements"][kind]], kind  # only what the element honours
        assert len({k.upper() for k in page.locator("#element-list li small").all_inner_texts()}) >= 10
        page.screenshot(path=str(tmp_path / f"layout-{width}.png"))
        browser.close()
    assert not problems, "\n".join(problems)


def test_properties_an_element_ignores_are_kept_and_named_not_shown(tmp_path):
    """A file that sets shared keys LENS_GHOSTS ignores: no slider for them, a note names them, saving keeps them."""
    sync_api = pytest.importorskip("playwright.sync_api")
    spec = tmp_path / "ghosts.json"
    spec.write_text(json.dumps({"elements": [{"type": "LENS_GHOSTS", "position": 0.5, "light_falloff": 3}]}))
    for url, save in _serve(tmp_path, str(spec)):
        with sync_api.sync_playwright() as p:
            browser = p.chromium.launch(executable_path=CHROMIUM, args=ARGS)
            page = browser.new_page(viewport={"width": 1400, "height": 900})
            page.goto(url)
            page.wait_for_selector("#preview[data-seq]")
            rows = page.locator("#element-props .prop").evaluate_all("rs => rs.map((r) => r.dataset.prop)")
            assert "position" not in rows and "light_falloff" not in rows and "use_global_color" in rows
            assert page.inner_text("#element-props .ignored").endswith("LENS_GHOSTS: position, light_falloff")
            page.wait_for_function(IDLE)
            page.click("#save-btn")
            page.wait_for_selector("#status.ok")
            browser.close()
        saved = json.loads(save.read_text())
        element = (saved if isinstance(saved, list) else saved["elements"])[0]
        assert element["position"] == 0.5 and element["light_falloff"] == 3


def test_a_set_of_choices_is_edited_as_a_list(tmp_path):
    """{"choice": [...]} of a number shows one row per value (not JSON text): add, edit, remove, save."""
    sync_api = pytest.importorskip("playwright.sync_api")
    spec = tmp_path / "choices.json"
    spec.write_text(json.dumps({"elements": [{"type": "STREAKS", "streaks_count": {"choice": [4, 6, 8]}}]}))
    for url, save in _serve(tmp_path, str(spec)):
        with sync_api.sync_playwright() as p:
            browser = p.chromium.launch(executable_path=CHROMIUM, args=ARGS)
            page = browser.new_page(viewport={"width": 1400, "height": 900})
            errors = []
            page.on("pageerror", lambda e, errors=errors: errors.append(str(e)))
            page.goto(url)
            page.wait_for_selector("#preview[data-seq]")
            row = '[data-key="e0.streaks_count"]'
            assert page.locator(row + " textarea").count() == 0
            assert page.locator(row + " .choice-row").count() == 3
            page.click(row + " .add-choice")
            assert page.locator(row + " .choice-row").count() == 4
            page.locator(row + " .choice-row input.num").nth(3).fill("12")
            page.locator(row + " .choice-row button").nth(0).click()
            assert page.evaluate("() => window.lfwEditor.S.spec.elements[0].streaks_count") == {"choice": [6, 8, 12]}
            page.wait_for_function(IDLE)
            page.click("#save-btn")
            page.wait_for_selector("#status.ok")
            browser.close()
        assert not errors, errors
        saved = json.loads(save.read_text())
        assert saved["elements"][0]["streaks_count"] == {"choice": [6, 8, 12]}
