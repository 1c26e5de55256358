"""The `lfw setup` editor's HTTP API (FastAPI TestClient, no browser)."""
from __future__ import annotations

import copy
import json
import math
import socket

import cv2
import numpy as np
import pytest

pytest.importorskip("fastapi")
try:
    from fastapi.testclient import TestClient
except RuntimeError as exc:  # starlette's test client needs httpx2 (pip install '.[test]')
    pytest.skip(str(exc), allow_module_level=True)

from lfw.cli.main import main  # noqa: E402
from lfw.editor.server import MAX_UPLOAD_BYTES, create_app  # noqa: E402
from lfw.presets import preset_path  # noqa: E402
from lfw.render.elements import ELEMENT_RENDERERS  # noqa: E402
from lfw.spec import ELEMENT_TYPES, load_spec, loads_spec  # noqa: E402
from lfw.spec.properties import shown_props  # noqa: E402

SMALL = {"format": "lfw-spec/1", "elements": [
    {"type": "GLOW", "scale_x": 0.6, "scale_y": 0.6, "intensity": 1.5},
    {"type": "STREAKS", "streaks_count": 3, "intensity": 0.5},
    {"type": "GHOSTS", "ghosts_count": 3, "image": "Poly_circle_smt1.png"},
]}
TRAVERSALS = ["../../etc/passwd", "/etc/passwd", "%2e%2e%2f%2e%2e%2fetc%2fpasswd", "..%2F..%2Fetc%2Fpasswd",
              "Glow.jpg/../../../etc/passwd"]

OCTETS = {"content-type": "application/octet-stream"}  # what the page sends with an upload


def png_bytes(w=16, h=16, value=200) -> bytes:
    ok, buf = cv2.imencode(".png", np.full((h, w, 3), value, np.uint8))
    return buf.tobytes()


@pytest.fixture
def env(tmp_path):
    save = tmp_path / "out" / "saved.json"
    save.parent.mkdir()
    uploads = tmp_path / "uploads"
    app = create_app(load_spec("default"), save_path=save, width=1920, height=1080, upload_dir=uploads)
    return TestClient(app, base_url="http://127.0.0.1:8765"), save, uploads


def decode(content: bytes) -> np.ndarray:
    img = cv2.imdecode(np.frombuffer(content, np.uint8), cv2.IMREAD_COLOR)
    assert img is not None, "not an image"
    return img


def test_preview_is_a_jpeg_at_most_960_wide(env):
    client, _, _ = env
    state = client.get("/api/state").json()
    r = client.post("/api/preview", json={"spec": state["spec"]})
    assert r.status_code == 200 and r.headers["content-type"] == "image/jpeg"
    assert r.content[:3] == b"\xff\xd8\xff"
    assert decode(r.content).shape == (540, 960, 3)
    small = client.post("/api/preview", json={"spec": state["spec"], "width": 320})
    assert decode(small.content).shape == (180, 320, 3)


def test_preview_over_reference_image_and_flare_only(tmp_path):
    red = np.zeros((150, 200, 3), np.uint8)
    red[..., 0] = 200
    client = TestClient(create_app(loads_spec(json.dumps(SMALL)), save_path=tmp_path / "s.json",
                                   background=red, upload_dir=tmp_path / "u"), base_url="http://127.0.0.1:8765")
    body = {"spec": SMALL, "light": [150, 40]}
    over = decode(client.post("/api/preview", json=body).content)
    alone = decode(client.post("/api/preview", json={**body, "flare_only": True}).content)
    assert over.shape == (150, 200, 3)
    corner_over, corner_alone = over[140, 5], alone[140, 5]  # BGR, far from the light
    assert corner_over[2] > 150 and corner_alone[2] < 60


def test_preview_follows_edits_seed_and_light(env):
    client, _, _ = env
    spec = copy.deepcopy(SMALL)
    base = client.post("/api/preview", json={"spec": spec, "width": 320}).content
    spec["elements"][1]["intensity"] = 3.0
    brighter = client.post("/api/preview", json={"spec": spec, "width": 320}).content
    assert brighter != base
    spec["elements"][1]["rotation"] = {"uniform": [0.0, 3.0]}
    seed0 = client.post("/api/preview", json={"spec": spec, "seed": 0, "width": 320}).content
    assert client.post("/api/preview", json={"spec": spec, "seed": 0, "width": 320}).content == seed0
    assert client.post("/api/preview", json={"spec": spec, "seed": 1, "width": 320}).content != seed0
    moved = client.post("/api/preview", json={"spec": spec, "light": [100, 900], "width": 320}).content
    assert moved != seed0


def test_invalid_values_give_422_with_the_field_path(env):
    client, save, _ = env
    spec = copy.deepcopy(SMALL)
    spec["elements"][2]["ghosts_count"] = 0
    spec["intensity"] = -1
    for url in ("/api/preview", "/api/save", "/api/validate", "/api/contact_sheet", "/api/export"):
        r = client.post(url, json={"spec": spec})
        assert r.status_code == 422, url
        paths = {p["path"]: p["message"] for p in r.json()["problems"]}
        assert "must be >= 1" in paths["elements[2] (GHOSTS).ghosts_count"]
        assert "negative" in paths["intensity"]
    assert not save.exists()
    for bad in ({"elements": "x"}, [{"type": "NOPE"}], 42, {"elements": [{"type": "GLOW", "color": [1, 2]}]}):
        r = client.post("/api/preview", json={"spec": bad})
        assert r.status_code == 422 and r.json()["problems"], bad
    r = client.post("/api/preview", json={"spec": SMALL, "mode": "blend", "width": 5000, "seed": -1})
    assert r.status_code == 422
    assert {p["path"] for p in r.json()["problems"]} == {"mode", "width", "seed"}


def test_type_without_renderer_is_a_422_naming_the_element(env, monkeypatch):
    client, _, _ = env
    monkeypatch.delitem(ELEMENT_RENDERERS, "STREAKS")
    r = client.post("/api/preview", json={"spec": SMALL})
    assert r.status_code == 422
    assert r.json()["problems"][0]["path"] == "elements[1] (STREAKS).type"
    hidden = copy.deepcopy(SMALL)
    hidden["elements"][1]["hide"] = 1
    assert client.post("/api/preview", json={"spec": hidden}).status_code == 200
    assert "STREAKS" not in client.get("/api/schema").json()["renderable"]


def test_schema_is_the_property_table(env):
    schema = env[0].get("/api/schema").json()
    assert schema["renderable"] == [t for t in ELEMENT_TYPES if t in ELEMENT_RENDERERS]
    for etype in ELEMENT_TYPES:
        assert [p["name"] for p in schema["elements"][etype]] == list(shown_props(etype))
    ring = {p["name"]: p for p in schema["elements"]["STREAKS"]}
    assert ring["scale_x"]["default"] == 8.0 and ring["streaks_count"]["kind"] == "int"
    assert "Glow.jpg" in schema["textures"]


def test_schema_shows_only_what_an_element_honours(env):
    """Sliders that do nothing are not shown; slider ranges and enum labels come from the declarations."""
    elements = {t: {p["name"]: p for p in props} for t, props in env[0].get("/api/schema").json()["elements"].items()}
    for missing in ("position", "location_x", "lock_y", "track_target", "scale_y", "light_falloff", "interpolation"):
        assert missing not in elements["LENS_GHOSTS"], missing
    for etype in ("GHOSTS", "IMAGE", "DIFFRACTION"):
        assert "light_falloff" not in elements[etype] and "interpolation" not in elements[etype], etype
    assert "shimmer_speed" not in elements["SHIMMER"] and "scale_y" not in elements["SHIMMER"]
    assert "use_global_color" in elements["LENS_GHOSTS"] and "light_falloff" in elements["GLOW"]
    assert elements["GLOW"]["interpolation"]["options"] == [[0, "0 linear"], [1, "1 stepped"], [2, "2 smooth"],
                                                            [3, "3 smoother"]]
    assert elements["GLOW"]["rotation"]["ui"] == [-math.pi, math.pi] and elements["GLOW"]["rotation"]["unit"] == "rad"
    assert elements["DIFFRACTION"]["light_spectrum"]["options"][1] == [1, "1 daylight D65"]
    # a spec that sets a property its element ignores still loads and previews
    spec = {"elements": [{"type": "LENS_GHOSTS", "position": 0.5, "light_falloff": 3}]}
    assert env[0].post("/api/preview", json={"spec": spec}).status_code == 200


def test_texture_paths_outside_builtins_and_uploads_are_refused(env, tmp_path):
    client, save, uploads = env
    outside = tmp_path / "outside.png"
    outside.write_bytes(png_bytes())
    names = TRAVERSALS + [str(outside), str(uploads / ".." / "outside.png"),
                          str(uploads / "upload-0123456789abcdef.png")]
    for name in names:
        r = client.get("/api/texture_thumb", params={"name": name})
        assert r.status_code == 422, name
        assert r.json()["problems"][0]["path"] == "name"
        spec = copy.deepcopy(SMALL)
        spec["elements"][2]["image"] = {"choice": ["Glow.jpg", name]}
        for url in ("/api/preview", "/api/save", "/api/contact_sheet"):
            r = client.post(url, json={"spec": spec})
            assert r.status_code == 422, (url, name)
            assert r.json()["problems"][0]["path"].startswith("elements[2] (GHOSTS).image")
        r = client.post("/api/open", json={"text": json.dumps([{"type": "IMAGE", "image": [name]}])})
        assert r.status_code == 422
    assert not save.exists()
    for raw in ("/api/texture_thumb?name=%2e%2e%2f%2e%2e%2fetc%2fpasswd", "/api/texture_thumb?name=%2Fetc%2Fpasswd"):
        r = client.get(raw)
        assert r.status_code == 422 and b"root:" not in r.content
    for raw in ("/static/../../etc/passwd", "/static/%2e%2e/%2e%2e/etc/passwd", "/static/..%2f..%2fetc%2fpasswd"):
        r = client.get(raw)
        assert r.status_code == 404 and b"root:" not in r.content


def test_thumbnails_of_builtin_textures(env):
    r = env[0].get("/api/texture_thumb", params={"name": "Poly_hexagon_smt1.png"})
    assert r.status_code == 200 and r.headers["content-type"] == "image/png"
    assert max(decode(r.content).shape[:2]) == 64


def test_upload_accepts_images_only(env):
    client, _, uploads = env
    assert client.post("/api/upload", content=b"#!/bin/sh\necho not an image\n", headers=OCTETS).status_code == 422
    assert client.post("/api/upload", content=b"\x89PNG\r\n\x1a\nbroken", headers=OCTETS).status_code == 422
    r = client.post("/api/upload", content=b"\0" * (MAX_UPLOAD_BYTES + 1), headers=OCTETS)
    assert r.status_code == 413
    assert list(uploads.iterdir()) == []
    r = client.post("/api/upload", content=png_bytes(), headers=OCTETS)
    assert r.status_code == 200
    name = r.json()["name"]
    assert [str(p) for p in uploads.iterdir()] == [name]
    assert client.get("/api/texture_thumb", params={"name": name}).status_code == 200
    spec = copy.deepcopy(SMALL)
    spec["elements"][2]["image"] = name
    assert client.post("/api/preview", json={"spec": spec}).status_code == 200
    assert client.get("/api/state").json()["uploads"] == [name]


def test_save_writes_exactly_the_configured_path(env):
    client, save, _ = env
    spec = copy.deepcopy(SMALL)
    spec["elements"][1]["rotation"] = {"uniform": [0.0, 1.0]}
    spec["path"] = "/tmp/elsewhere.json"  # a stray key: ignored, never a destination
    r = client.post("/api/save", json={"spec": spec, "path": "../evil.json"})
    assert r.status_code == 200 and r.json()["path"] == str(save.resolve())
    assert sorted(p.name for p in save.parent.iterdir()) == ["saved.json"]
    saved = load_spec(str(save))
    assert [e.type for e in saved.elements] == ["GLOW", "STREAKS", "GHOSTS"]
    assert json.loads(save.read_text())["elements"][1]["rotation"] == {"uniform": [0.0, 1.0]}
    export = client.post("/api/export", json={"spec": spec})
    assert export.content == save.read_bytes()


def test_open_accepts_the_papers_list_form(env):
    client, _, _ = env
    text = preset_path("lf_spark").read_text()
    r = client.post("/api/open", json={"text": text})
    assert r.status_code == 200 and r.json()["legacy"] is True
    spec = r.json()["spec"]
    assert spec["format"] == "lfw-spec/1" and spec["elements"][0]["type"] == "STREAKS"
    assert client.post("/api/preview", json={"spec": spec, "width": 160}).status_code == 200
    bad = client.post("/api/open", json={"text": '[{"type": "GLOW",]'})
    assert bad.status_code == 422 and "line 1, column" in bad.json()["problems"][0]["message"]


def test_cross_site_requests_are_refused(env):
    client, save, _ = env
    r = client.post("/api/save", json={"spec": SMALL}, headers={"Origin": "http://evil.example"})
    assert r.status_code == 403
    r = client.post("/api/save", json={"spec": SMALL}, headers={"Host": "evil.example:8765"})
    assert r.status_code == 403
    assert not save.exists()


def test_contact_sheet_is_one_grid_image(env):
    client, _, _ = env
    one = decode(client.post("/api/contact_sheet", json={"spec": SMALL, "count": 1, "width": 160}).content)
    four = decode(client.post("/api/contact_sheet", json={"spec": SMALL, "count": 4, "width": 160}).content)
    assert four.shape[1] > 1.9 * one.shape[1] and four.shape[0] > 1.9 * one.shape[0]


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_cli_errors_are_one_line(tmp_path, capsys):
    assert main(["setup", "--no-browser", "--ref_image", str(tmp_path / "missing.png")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("lfw setup: error:") and "Traceback" not in err
    assert main(["setup", "--no-browser", "--save", str(tmp_path / "no" / "such" / "f.json")]) == 2
    assert "does not exist" in capsys.readouterr().err


def test_cli_defaults_save_to_the_spec_file_and_warns_on_public_host(tmp_path, capsys, monkeypatch):
    import uvicorn
    monkeypatch.setattr(uvicorn.Server, "run", lambda self: None)
    spec = tmp_path / "mine.json"
    spec.write_text(json.dumps(SMALL))
    port = str(_free_port())
    assert main(["setup", "--no-browser", "--port", port, "-lf", str(spec)]) == 0
    out = capsys.readouterr()
    assert f"Save writes {spec.resolve()}" in out.err and f"http://127.0.0.1:{port}/" in out.out
    assert "warning" not in out.err
    monkeypatch.chdir(tmp_path)
    assert main(["setup", "--no-browser", "--port", port, "--host", "0.0.0.0", "-lf", "lf_spark"]) == 0
    out = capsys.readouterr()
    assert "warning" in out.err and f"Save writes {tmp_path / 'flare.json'}" in out.err


def test_lens_paths_from_the_browser_are_refused_and_builtin_lenses_render(env):
    client, _, _ = env
    for lens in ("/etc/passwd", "../../secret.json", "%2e%2e/lens.json"):
        spec = {"elements": [{"type": "LENS_GHOSTS", "lens": lens}]}
        r = client.post("/api/preview", json={"spec": spec, "width": 320})
        assert r.status_code == 422
        problem = r.json()["problems"][0]
        assert problem["path"] == "elements[0] (LENS_GHOSTS).lens" and "not allowed" in problem["message"]
    ok = {"elements": [{"type": "LENS_GHOSTS", "lens": "double-gauss", "f_number": 2.8, "aperture_blades": 6}]}
    r = client.post("/api/preview", json={"spec": ok, "width": 320})
    assert r.status_code == 200 and r.content[:2] == b"\xff\xd8"


def test_the_editor_script_parses(tmp_path):
    """app.js is valid JavaScript (node --check), where node is installed."""
    import shutil
    import subprocess
    from pathlib import Path
    node = shutil.which("node")
    if node is None:
        pytest.skip("node is not installed")
    script = Path(__file__).resolve().parents[1] / "src" / "lfw" / "editor" / "static" / "app.js"
    run = subprocess.run([node, "--check", str(script)], capture_output=True, text=True, timeout=60)
    assert run.returncode == 0, run.stderr
