"""The editor's FastAPI app: page, property table, preview, save/open, uploads.

Every spec from the browser is validated like the CLI's (``parse_spec``) and
its textures are checked against the allow-list (:mod:`lfw.editor.safety`).
Invalid input gives HTTP 422 ``{"problems": [{"path", "message"}]}``. The
server writes only the save path it was started with, and files in its
upload folder.
"""
from __future__ import annotations

import errno
import hashlib
import json
import math
import re
from pathlib import Path
from typing import Any, Literal

import cv2
import numpy as np
from fastapi import FastAPI, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import FileResponse, JSONResponse, Response
from fastapi.staticfiles import StaticFiles
from pydantic import BaseModel, Field
from starlette.exceptions import HTTPException as StarletteHTTPException

from lfw.color.composite import MODES
from lfw.editor.limits import BodyLimit
from lfw.editor.render_service import PREVIEW_MAX_WIDTH, RenderBusy, RenderService, texture_thumbnail
from lfw.editor.safety import TexturePolicy, split_problem, trusted_textures, validate_browser_spec
from lfw.editor.schema import schema_json
from lfw.io.images import ImageReadError, atomic_write_bytes, decode_image
from lfw.io.limits import check_image_bytes
from lfw.spec import FlareTemplate, SpecError, template_to_json
from lfw.spec.io import decode_json
from lfw.tempdirs import make_temp_dir, remove_temp_dir

STATIC = Path(__file__).parent / "static"
MAX_UPLOAD_BYTES = 8 * 1024 * 1024
MAX_BODY_BYTES = 16 * 1024 * 1024
MAX_TEXTURE_SIDE = 8192
LOOPBACK_HOSTS = ("127.0.0.1", "localhost", "[::1]")

class ViewRequest(BaseModel):
    spec: Any
    seed: int = Field(0, ge=0, le=2**63 - 1)
    light: tuple[float, float] | None = None
    mode: Literal[MODES] = "linear"  # type: ignore[valid-type]
    flare_only: bool = False
    width: int = Field(PREVIEW_MAX_WIDTH, ge=16, le=PREVIEW_MAX_WIDTH)


class SheetRequest(ViewRequest):
    count: int = Field(9, ge=1, le=36)


class SpecRequest(BaseModel):
    spec: Any


class OpenRequest(BaseModel):
    text: str = Field(max_length=4 * 1024 * 1024)


def problems_response(problems: list[str], status: int = 422) -> JSONResponse:
    return JSONResponse({"problems": [split_problem(p) for p in problems]}, status_code=status)


def write_problem(what: str, exc: OSError) -> JSONResponse:
    """A file the server must write cannot be written: 507 when the disk is full, else 409."""
    full = exc.errno in (errno.ENOSPC, getattr(errno, "EDQUOT", errno.ENOSPC))
    return problems_response([f"{what}: {exc}"], 507 if full else 409)


def create_app(template: FlareTemplate, *, save_path: str | Path, background: np.ndarray | None = None,
               width: int = 1920, height: int = 1080, upload_dir: str | Path | None = None,
               light_px: tuple[float, float] | None = None, check_host: bool = True,
               allowed_hosts: tuple[str, ...] = LOOPBACK_HOSTS) -> FastAPI:
    """The editor app for ``template`` (the spec to start from).

    ``save_path``: the only file the app writes specs to. ``background``: the
    reference image (uint8 RGB; its size overrides ``width``/``height``).
    ``upload_dir``: where uploaded textures go (None: a new temp folder,
    removed at exit, on SIGTERM/SIGINT, or by ``app.state.cleanup()``).
    Cross-site requests (an Origin other than the page's) are refused;
    ``check_host`` also refuses a Host name not in ``allowed_hosts``
    (loopback names: a DNS-rebinding guard; turn it off when binding a
    public address). Request bodies are limited to :data:`MAX_BODY_BYTES`
    counted as they are read (not from Content-Length).
    """
    from lfw.render.elements import ELEMENT_RENDERERS
    from lfw.render.frame import Frame

    if background is not None:
        height, width = background.shape[:2]
    save_path = Path(save_path).resolve()
    if upload_dir is None:
        upload = make_temp_dir("lfw-setup-uploads-")
        cleanup = lambda: remove_temp_dir(upload)  # noqa: E731
    else:
        upload = Path(upload_dir)
        upload.mkdir(parents=True, exist_ok=True)
        cleanup = lambda: None  # noqa: E731
    policy = TexturePolicy(upload, trusted_textures(template))
    base_dir = template.base_dir
    service = RenderService(width, height, background)
    default_light = light_px or Frame(width, height).to_px(2.0, 2.0)

    app = FastAPI(title="lfw setup", docs_url=None, redoc_url=None, openapi_url=None)
    app.state.service, app.state.policy, app.state.save_path = service, policy, save_path
    def close():
        service.close()
        cleanup()

    app.state.cleanup = close
    hosts = tuple(allowed_hosts)

    @app.exception_handler(RequestValidationError)
    async def _bad_request(request, exc: RequestValidationError):
        items = []
        for err in exc.errors():
            loc = [str(x) for x in err.get("loc", ()) if x != "body"]
            items.append({"path": ".".join(loc), "message": err.get("msg", "invalid")})
        return JSONResponse({"problems": items}, status_code=422)

    @app.exception_handler(SpecError)
    async def _bad_spec(request, exc: SpecError):
        return problems_response(exc.problems)

    @app.exception_handler(StarletteHTTPException)
    async def _http_error(request, exc: StarletteHTTPException):  # unparseable bodies, 404, 405: a problems list
        return problems_response([f"request: {exc.detail}"], exc.status_code)

    @app.exception_handler(RenderBusy)
    async def _busy(request, exc: RenderBusy):
        return problems_response([str(exc)], 503)

    @app.exception_handler(Exception)
    async def _bug(request, exc: Exception):  # a bug, not bad input: still JSON, never an HTML page
        return JSONResponse({"problems": [{"path": "", "message": f"internal error: {exc!r}"}]}, status_code=500)

    app.add_middleware(BodyLimit, limit=MAX_BODY_BYTES)  # inside the guard: refused requests are not read

    @app.middleware("http")
    async def _guard(request: Request, call_next):
        if not _same_site(request, hosts if check_host else None):
            return problems_response(["request refused: not from this editor's page"], 403)
        return await call_next(request)

    def validated(spec) -> FlareTemplate:
        """The browser's spec as a template; any failure is the spec's problem (422), never a 500."""
        try:
            return validate_browser_spec(spec, policy, base_dir)
        except SpecError:
            raise
        except RecursionError:
            raise SpecError(["spec: nested too deeply"]) from None
        except Exception as exc:  # noqa: BLE001 - a loader bug on odd input: still the input's answer
            raise SpecError([f"spec: cannot be read ({type(exc).__name__}: {exc})"]) from None

    def light_of(req: ViewRequest):
        light = req.light or default_light
        if not all(math.isfinite(v) and abs(v) < 1e6 for v in light):
            raise SpecError(["light: must be two finite pixel coordinates"])
        return light

    def render_problem(exc: Exception) -> JSONResponse:
        from lfw.textures import TextureError
        if isinstance(exc, SpecError):
            return problems_response(exc.problems)
        if isinstance(exc, (TextureError, OSError)):
            return problems_response([f"texture: {exc}"])
        if isinstance(exc, ValueError):
            return problems_response([f"render: {exc}"])
        return problems_response([f"render: this spec cannot be rendered ({type(exc).__name__}: {exc})"])

    @app.get("/")
    def index():
        return FileResponse(STATIC / "index.html", headers={"Cache-Control": "no-store"})

    app.mount("/static", StaticFiles(directory=STATIC), name="static")

    # state and schema are async: answered on the event loop at once, whatever the render queue holds
    @app.get("/api/schema")
    async def schema():
        return schema_json(ELEMENT_RENDERERS)

    @app.get("/api/state")
    async def state():
        return {"spec": template_to_json(template), "save_path": str(save_path), "width": width,
                "height": height, "light": list(default_light), "has_ref": background is not None,
                "preview": list(service.size_for(PREVIEW_MAX_WIDTH)), "uploads": policy.uploads(),
                "source": template.source or "", "warnings": template.warnings}

    def preview_job(req: ViewRequest) -> Response:
        """On the render thread: validate (texture decoding included), render, encode."""
        try:
            t = validated(req.spec)
            data = service.preview_jpeg(t, req.seed, light_of(req), req.mode, req.flare_only, req.width)
        except Exception as exc:  # noqa: BLE001 - spec and texture problems become 422
            return render_problem(exc)
        return Response(data, media_type="image/jpeg", headers={"Cache-Control": "no-store"})

    def sheet_job(req: SheetRequest) -> Response:
        try:
            t = validated(req.spec)
            data = service.contact_sheet(t, req.seed, req.count, light_of(req), req.mode, req.flare_only,
                                         min(req.width, 320))
        except Exception as exc:  # noqa: BLE001
            return render_problem(exc)
        return Response(data, media_type="image/jpeg", headers={"Cache-Control": "no-store"})

    @app.post("/api/preview")
    async def preview(req: ViewRequest):
        return await service.run(preview_job, req)  # RenderBusy (503) when the queue is full

    @app.post("/api/contact_sheet")
    async def contact_sheet(req: SheetRequest):
        return await service.run(sheet_job, req)

    @app.post("/api/validate")
    def validate(req: SpecRequest):
        t = validated(req.spec)
        return {"spec": template_to_json(t), "warnings": t.warnings}

    @app.post("/api/open")
    def open_spec(req: OpenRequest):
        t = validated(decode_json(req.text))  # malformed, too deep, 5000-digit numbers: a SpecError
        return {"spec": template_to_json(t), "warnings": t.warnings, "legacy": t.legacy}

    @app.post("/api/export")
    def export(req: SpecRequest):
        t = validated(req.spec)
        return Response(_spec_text(t), media_type="application/json",
                        headers={"Content-Disposition": f'attachment; filename="{save_path.name}"'})

    @app.post("/api/save")
    def save(req: SpecRequest):
        t = validated(req.spec)
        try:
            atomic_write_bytes(save_path, _spec_text(t).encode("utf-8"))
        except OSError as exc:
            return write_problem("save", exc)
        notes = list(t.warnings)
        if str(policy.upload_dir) in json.dumps(template_to_json(t)):
            notes.append(f"this spec uses uploaded textures stored in {policy.upload_dir}; "
                         "copy them somewhere permanent if you keep the spec")
        return {"path": str(save_path), "warnings": notes}

    @app.post("/api/upload")
    async def upload_texture(request: Request):
        data = bytearray()
        async for chunk in request.stream():
            data += chunk
            if len(data) > MAX_UPLOAD_BYTES:
                return problems_response([f"upload: file larger than {MAX_UPLOAD_BYTES // 2**20} MB"], 413)
        data = bytes(data)
        try:
            if not data:
                raise ImageReadError("upload: empty file, not an image")
            w, h = check_image_bytes(data, "upload")  # header only: refuse a bomb before decoding
            if max(w, h) > MAX_TEXTURE_SIDE:
                return problems_response([f"upload: image is {w}x{h}, larger than {MAX_TEXTURE_SIDE} px on a side"])
            image = decode_image(data, "upload", cv2.IMREAD_UNCHANGED)
        except ImageReadError as exc:
            return problems_response([str(exc)])
        if image.ndim not in (2, 3) or min(image.shape[:2]) < 1 or image.dtype not in (np.uint8, np.uint16):
            return problems_response(["upload: not an 8- or 16-bit image (PNG, JPEG, BMP, TIFF or WebP expected)"])
        try:
            png = _encode_png(image)
        except (OSError, cv2.error):
            return problems_response(["upload: this image cannot be stored as PNG (grey, RGB or RGBA expected)"])
        path = policy.upload_path(hashlib.sha256(png).hexdigest()[:16])
        if not path.exists():
            try:
                atomic_write_bytes(path, png)
            except OSError as exc:
                return write_problem("upload", exc)
        return {"name": str(path)}

    @app.get("/api/texture_thumb")
    def texture_thumb(name: str, size: int = 64):
        resolved = policy.resolve(name)
        if resolved is None:
            return problems_response([f"name: {policy.problem(name)}"])
        try:
            data = texture_thumbnail(resolved, max(16, min(int(size), 128)))
        except Exception as exc:  # noqa: BLE001
            return render_problem(exc)
        return Response(data, media_type="image/png")

    return app


def _encode_png(image: np.ndarray) -> bytes:
    ok, buf = cv2.imencode(".png", image)  # re-encoded as decoded: grey, BGR or BGRA
    if not ok:
        raise OSError("could not encode the uploaded image")
    return buf.tobytes()


def _spec_text(template: FlareTemplate) -> str:
    return json.dumps(template_to_json(template), indent=2) + "\n"


_HOST = re.compile(r"^(?P<name>\[[0-9A-Fa-f:.]+\]|[A-Za-z0-9.-]+)(?::(?P<port>[0-9]{1,5}))?$")
#: Content types a cross-site page can send without a CORS preflight (which this server never grants).
_SIMPLE_TYPES = ("", "text/plain", "application/x-www-form-urlencoded", "multipart/form-data")


def _same_site(request: Request, hosts: tuple[str, ...] | None) -> bool:
    """A request from the editor's own page.

    The Host header is a plain ``name[:port]`` (``127.0.0.1:8765@evil.com``
    is not), its name in ``hosts`` if given; an Origin, when sent, is this
    scheme, host and port exactly; and a POST has a content type that no
    other site can send without a CORS preflight (the page's ``fetch`` sends
    ``application/json``, uploads ``application/octet-stream``), so a
    cross-site form or ``fetch`` is refused even when no Origin is sent.
    """
    host = request.headers.get("host", "")
    match = _HOST.match(host)
    if match is None:
        return False
    if hosts is not None and match.group("name").lower() not in hosts:
        return False
    origin = request.headers.get("origin")
    if origin is not None and origin != f"{request.url.scheme}://{host}":
        return False
    if request.method not in ("GET", "HEAD", "OPTIONS"):
        kind = request.headers.get("content-type", "").split(";", 1)[0].strip().lower()
        if kind in _SIMPLE_TYPES:
            return False
        if request.headers.get("sec-fetch-site", "same-origin") not in ("same-origin", "none"):
            return False
    return True
