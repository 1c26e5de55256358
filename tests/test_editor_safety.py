"""The editor under hostile requests: body limits on bytes read, Host allow-list, image bombs,
no 500 answers, a bounded render lock, temp folders removed, file modes kept (issue 9)."""
from __future__ import annotations

import json
import os
import re
import signal
import socket
import stat
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

import cv2
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

pytest.importorskip("fastapi")
try:
    from fastapi.testclient import TestClient
except RuntimeError as exc:  # starlette's test client needs httpx2 (pip install '.[test]')
    pytest.skip(str(exc), allow_module_level=True)

from lfw.cli.main import main  # noqa: E402
from lfw.editor.server import MAX_BODY_BYTES, MAX_UPLOAD_BYTES, create_app  # noqa: E402
from lfw.spec import ELEMENT_TYPES, element_props, load_spec  # noqa: E402
from tests.test_reliability_io import png_claiming  # noqa: E402

SRC = str(Path(__file__).resolve().parents[1] / "src")
BASE = "http://127.0.0.1:8765"
SMALL = {"elements": [{"type": "GLOW", "scale_x": 0.5, "scale_y": 0.5}]}

OCTETS = {"content-type": "application/octet-stream"}  # what the page sends with an upload


@pytest.fixture
def editor(tmp_path):
    save = tmp_path / "saved.json"
    app = create_app(load_spec("lf_spark"), save_path=save, width=320, height=180, upload_dir=tmp_path / "up")
    client = TestClient(app, base_url=BASE, raise_server_exceptions=False)
    yield client, app, save, tmp_path / "up"
    client.close()
    app.state.cleanup()


def _chunks(total: int, size: int = 1 << 20):
    sent = 0
    yield b'{"spec": {"elements": [], "pad": "'
    while sent < total:
        n = min(size, total - sent)
        yield b"x" * n
        sent += n
    yield b'"}}'


def test_chunked_bodies_are_limited_on_the_bytes_read(editor):
    client, _, save, uploads = editor
    r = client.post("/api/save", content=_chunks(MAX_BODY_BYTES + 1), headers={"content-type": "application/json"})
    assert r.status_code == 413 and "too large" in r.json()["problems"][0]["message"]
    assert not save.exists()
    r = client.post("/api/upload", content=_chunks(MAX_UPLOAD_BYTES + 1), headers=OCTETS)
    assert r.status_code == 413 and list(uploads.iterdir()) == []
    # a chunked body within the limit still works (it is buffered, then handed on unchanged)
    body = json.dumps({"spec": SMALL}).encode()
    r = client.post("/api/save", content=iter([body[:10], body[10:]]), headers={"content-type": "application/json"})
    assert r.status_code == 200 and json.loads(save.read_text())["elements"][0]["type"] == "GLOW"


def test_only_loopback_hosts_are_allowed_unless_the_factory_is_told_otherwise(tmp_path):
    save = tmp_path / "s.json"
    app = create_app(load_spec("lf_spark"), save_path=save, upload_dir=tmp_path / "u")
    for host in ("testserver", "evil.example", "127.0.0.1.evil.example", "localhost.evil"):
        client = TestClient(app, base_url=f"http://{host}:8765")
        r = client.post("/api/save", json={"spec": SMALL}, headers={"Origin": f"http://{host}:8765"})
        assert r.status_code == 403, host
    assert not save.exists()
    for host in ("127.0.0.1", "localhost", "[::1]"):
        assert TestClient(app, base_url=f"http://{host}:8765").get("/api/state").status_code == 200
    injected = create_app(load_spec("lf_spark"), save_path=save, upload_dir=tmp_path / "u",
                          allowed_hosts=("testserver",))
    assert TestClient(injected).post("/api/save", json={"spec": SMALL}).status_code == 200


@pytest.mark.parametrize("headers", [
    {"Host": "127.0.0.1:8765@evil.com"},  # a name the guard once cut at the last colon
    {"Host": "127.0.0.1:8765:80"},
    {"Origin": "https://127.0.0.1:8765"},  # the same host and port, another scheme
    {"Origin": "http://127.0.0.1:8766"},
    {"Origin": "null"},
    {"Content-Type": "text/plain"},  # a cross-site form or fetch: no Origin needed to refuse it
    {"Content-Type": "application/x-www-form-urlencoded"},
    {"Content-Type": "multipart/form-data; boundary=x"},
    {"Content-Type": ""},
    {"Sec-Fetch-Site": "cross-site"},
], ids=lambda h: next(iter(h.items()))[0] + "=" + next(iter(h.values())))
def test_cross_site_requests_are_refused_before_they_touch_anything(editor, headers):
    client, _, save, _ = editor
    body = json.dumps({"spec": SMALL}).encode()
    sent = {"content-type": "application/json", **{k.lower(): v for k, v in headers.items()}}
    r = client.post("/api/save", content=body, headers=sent)
    assert r.status_code == 403 and "not from this editor's page" in r.json()["problems"][0]["message"]
    assert not save.exists()
    assert client.post("/api/save", content=body, headers={"content-type": "application/json",
                                                           "origin": BASE}).status_code == 200


@pytest.mark.parametrize("raw, ctype", [(b"{", "application/json"), (b"\xff\xfe", "application/json"),
                                        (b"--x--", "application/json"), (b"", "application/json")])
def test_unparseable_bodies_answer_the_problems_list(editor, raw, ctype):
    client, _, _, _ = editor
    r = client.post("/api/save", content=raw, headers={"content-type": ctype})
    assert r.status_code in (400, 422)
    body = r.json()
    assert set(body) == {"problems"} and body["problems"][0]["message"], body
    r = client.get("/api/no-such-endpoint")
    assert r.status_code == 404 and set(r.json()) == {"problems"}


def test_upload_bombs_are_refused_from_the_header_without_decoding(editor, monkeypatch):
    client, _, _, uploads = editor
    decoded = []
    real = cv2.imdecode
    monkeypatch.setattr(cv2, "imdecode", lambda *a: decoded.append(1) or real(*a))
    for (w, h), needle in [((50000, 50000), "50000x50000"), ((9000, 10), "8192 px")]:
        r = client.post("/api/upload", content=png_claiming(w, h), headers=OCTETS)
        assert r.status_code == 422 and needle in r.json()["problems"][0]["message"]
    assert decoded == [] and list(uploads.iterdir()) == []
    for bad in (b"", b"\x89PNG\r\n\x1a\n", png_claiming(64, 64)):  # empty, header cut, no pixel data
        r = client.post("/api/upload", content=bad, headers=OCTETS)
        problem = r.json()["problems"][0]
        assert r.status_code == 422 and problem["path"] == "upload" and "image" in problem["message"]


def _stuck_renderer(service):
    """Occupy the render thread until the returned event is set."""
    import threading
    started, release = threading.Event(), threading.Event()
    service.submit(lambda: (started.set(), release.wait()))
    assert started.wait(10)
    return release


def test_a_full_render_queue_answers_busy_at_once_and_state_still_answers(editor):
    client, app, _, _ = editor
    service = app.state.service
    release = _stuck_renderer(service)  # a runaway render on the render thread
    try:
        queued = [service.submit(lambda: None) for _ in range(service.slots)]  # the queue full behind it
        r = client.post("/api/preview", json={"spec": SMALL, "width": 64})
        assert r.status_code == 503 and "busy" in r.json()["problems"][0]["message"]
        assert client.get("/api/state").status_code == 200  # answered while the renderer is stuck
        assert client.get("/api/schema").status_code == 200
    finally:
        release.set()
    for job in queued:  # the queue drains once the runaway render ends
        job.result(timeout=30)
    assert client.post("/api/preview", json={"spec": SMALL, "width": 64}).status_code == 200


def test_a_preview_that_waits_too_long_for_its_turn_answers_busy(editor):
    client, app, _, _ = editor
    service = app.state.service
    service.wait_s = 0.2
    release = _stuck_renderer(service)
    try:
        r = client.post("/api/preview", json={"spec": SMALL, "width": 64})
        assert r.status_code == 503 and "waited 0.2 s" in r.json()["problems"][0]["message"]
    finally:
        release.set()


def test_save_keeps_the_mode_of_an_existing_file_and_honours_the_umask(editor):
    client, _, save, _ = editor
    before = os.umask(0o022)
    try:
        assert client.post("/api/save", json={"spec": SMALL}).status_code == 200
        assert stat.S_IMODE(save.stat().st_mode) == 0o644
        os.chmod(save, 0o640)
        assert client.post("/api/save", json={"spec": SMALL}).status_code == 200
        assert stat.S_IMODE(save.stat().st_mode) == 0o640
    finally:
        os.umask(before)


# --- no request answers 500 ----------------------------------------------------------------

JSON_LEAF = st.one_of(st.none(), st.booleans(), st.integers(-2**70, 2**70),
                      st.sampled_from([0.0, -1.0, 0.5, 1e308, -1e308, 1e-320, float("nan"), float("inf")]),
                      st.text(max_size=12), st.sampled_from(["Glow.jpg", "../../etc/passwd", "/dev/zero", "\x00"]))
KEYS = st.one_of(st.sampled_from(["uniform", "randint", "choice", "hsv", "elements", "type"]), st.text(max_size=8))
JSON = st.recursive(JSON_LEAF, lambda kids: st.one_of(st.lists(kids, max_size=4),
                                                     st.dictionaries(KEYS, kids, max_size=3)),
                    max_leaves=12)


@st.composite
def elements(draw):
    """An element of a real type with a few of its properties set to arbitrary JSON."""
    etype = draw(st.sampled_from(sorted(ELEMENT_TYPES)))
    props = sorted(element_props(etype))
    el = {"type": draw(st.sampled_from([etype, etype.lower(), 5, None]))} if draw(st.booleans()) else {"type": etype}
    for key in draw(st.lists(st.sampled_from(props), max_size=3)):
        el[key] = draw(JSON)
    return el


SPECS = st.one_of(JSON, st.lists(elements(), max_size=3),
                  st.builds(lambda els, extra: {"elements": els, **extra}, st.lists(elements(), max_size=3),
                            st.dictionaries(st.sampled_from(["format", "color", "scale", "intensity", "seed"]),
                                            JSON, max_size=2)))
VIEW_FIELDS = st.dictionaries(st.sampled_from(["seed", "light", "mode", "flare_only", "width", "count"]), JSON,
                              max_size=3)
ENDPOINTS = ["/api/preview", "/api/contact_sheet", "/api/validate", "/api/export", "/api/save", "/api/open"]


@pytest.fixture(scope="module")
def fuzz_client(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("fuzz")
    app = create_app(load_spec("lf_spark"), save_path=tmp / "s.json", width=64, height=36, upload_dir=tmp / "up")
    client = TestClient(app, base_url=BASE, raise_server_exceptions=False)
    yield client
    client.close()


@settings(max_examples=250, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture,
                                 HealthCheck.data_too_large])
@given(path=st.sampled_from(ENDPOINTS), spec=SPECS, fields=VIEW_FIELDS, whole=st.one_of(st.none(), JSON))
def test_no_json_request_answers_500(fuzz_client, path, spec, fields, whole):
    body = whole if whole is not None else {"spec": spec, "text": json.dumps(spec, allow_nan=True), **fields}
    if isinstance(body, dict) and path in ("/api/preview", "/api/contact_sheet"):
        body.setdefault("width", 16)  # keep renders small: this test is about answers, not pixels
        body.setdefault("count", 2)
    r = fuzz_client.post(path, content=json.dumps(body, allow_nan=True), headers={"content-type": "application/json"})
    assert r.status_code < 500, (path, body, r.text[:300])
    if r.status_code >= 400:
        assert r.json()  # a message, as JSON


@settings(max_examples=120, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(path=st.sampled_from(ENDPOINTS + ["/api/upload"]),
       raw=st.one_of(st.binary(max_size=64), st.sampled_from([b"{", b"[" * 5000, b'{"spec": ' + b"[" * 50000,
                                                            b"\xff\xfe\x00", b"null", b'"x"', b"1e400"])),
       ctype=st.sampled_from(["application/json", "text/plain", "multipart/form-data", ""]))
def test_no_raw_body_answers_500(fuzz_client, path, raw, ctype):
    r = fuzz_client.post(path, content=raw, headers={"content-type": ctype} if ctype else {})
    assert r.status_code < 500, (path, raw[:80], r.text[:300])


@settings(max_examples=80, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(name=st.one_of(st.text(max_size=40), st.sampled_from(["Glow.jpg", "a" * 5000, "/proc/self/mem", "%00"])),
       size=st.one_of(st.integers(-2**70, 2**70), st.text(max_size=5)))
def test_no_texture_thumbnail_request_answers_500(fuzz_client, name, size):
    r = fuzz_client.get("/api/texture_thumb", params={"name": name, "size": size})
    assert r.status_code < 500, (name, size, r.text[:300])


def test_deeply_nested_json_is_a_422_not_a_500(editor):
    client, _, _, _ = editor
    r = client.post("/api/open", json={"text": "[" * 100000})
    assert r.status_code == 422 and "nested too deeply" in r.json()["problems"][0]["message"]
    deep = 1
    for _ in range(400):
        deep = {"choice": [deep]}
    r = client.post("/api/validate", json={"spec": [{"type": "GLOW", "intensity": deep}]})
    assert r.status_code == 422 and r.json()["problems"]


# --- temp folders --------------------------------------------------------------------------

def _upload_folder(err: str) -> Path:
    return Path(re.search(r"uploaded textures go to (\S+)", err).group(1))


def test_setup_removes_its_upload_folder_when_it_returns(tmp_path, capsys, monkeypatch):
    import uvicorn
    monkeypatch.setattr(uvicorn.Server, "run", lambda self: None)
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    assert main(["setup", "--no-browser", "--port", str(port), "--save", str(tmp_path / "f.json")]) == 0
    folder = _upload_folder(capsys.readouterr().err)
    assert folder.name.startswith("lfw-setup-uploads-") and not folder.exists()


def test_setup_removes_its_upload_folder_on_sigterm(tmp_path):
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    cmd = [sys.executable, "-m", "lfw.cli.main", "setup", "--no-browser", "--port", str(port),
           "--save", str(tmp_path / "f.json"), "-rx", "320", "-ry", "180"]
    with subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, cwd=tmp_path,
                          env={**os.environ, "PYTHONPATH": SRC}) as proc:
        try:
            folder = None
            for line in proc.stderr:
                if "uploaded textures go to" in line:
                    folder = _upload_folder(line)
                    break
            assert folder is not None and folder.is_dir()
            deadline = time.monotonic() + 60
            while True:  # wait until it serves (signal handlers in place)
                try:
                    urllib.request.urlopen(f"http://127.0.0.1:{port}/api/state", timeout=1).read()
                    break
                except OSError:
                    assert proc.poll() is None and time.monotonic() < deadline
                    time.sleep(0.1)
            proc.send_signal(signal.SIGTERM)
            proc.wait(30)
        finally:
            if proc.poll() is None:
                proc.kill()
    assert not folder.exists()


def test_a_full_disk_or_unwritable_save_path_is_not_a_500(editor, monkeypatch):
    import errno

    import lfw.io.atomic as atomicio
    client, _, save, _ = editor

    def full(f, data, path):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(atomicio, "fill", full)
    r = client.post("/api/save", json={"spec": SMALL})
    assert r.status_code == 507 and "No space left on device" in r.json()["problems"][0]["message"]
    assert not save.exists() and list(save.parent.glob(".*.tmp")) == []
    monkeypatch.undo()
    save.mkdir()  # the save path is now a folder: cannot be replaced by a file
    r = client.post("/api/save", json={"spec": SMALL})
    assert r.status_code == 409 and str(save) in r.json()["problems"][0]["message"]
