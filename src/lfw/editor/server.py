"""The editor's FastAPI app: page, property table, preview, save/open, uploads.

Every spec from the browser is validated like the CLI's (``parse_spec``) and
its textures are checked against the allow-list (:mod:`lfw.editor.safety`).
Invalid input gives HTTP 422 ``{"problems": [{"path", "message"}]}``. The
server writes only the save path it was started with, and files in its
upload folder.
"""
from __future__ import annotations

import hashlib
import json
import math
import tempfile
from pathlib import Path
from typing import Any, Literal, Optional

import cv2
import numpy as np
from fastapi import FastAPI, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import FileResponse, JSONResponse, Response
from fastapi.staticfiles import StaticFiles
from pydantic import BaseModel, Field

from lfw.composite import MODES
from lfw.editor.render_service import PREVIEW_MAX_WIDTH, RenderService, texture_thumbnail
from lfw.editor.safety import TexturePolicy, split_problem, trusted_textures, validate_browser_spec
from lfw.editor.schema import schema_json
from lfw.imageio import atomic_write_bytes
from lfw.spec import FlareTemplate, SpecError, template_to_json
from lfw.spec.io import decode_json

STATIC = Path(__file__).parent / "static"
MAX_UPLOAD_BYTES = 8 * 1024 * 1024
MAX_BODY_BYTES = 16 * 1024 * 1024
MAX_TEXTURE_SIDE = 8192
_LOOPBACK_HOSTS = ("127.0.0.1", "localhost", "[::1]", "testserver")

class ViewRequest(BaseModel):
    spec: Any
    seed: int = Field(0, ge=0, le=2**63 - 1)
    light: Optional[tuple[float, float]] = None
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


def create_app(template: FlareTemplate, *, save_path: str | Path, background: np.ndarray | None = None,
               width: int = 1920, height: int = 1080, upload_dir: str | Path | None = None,
               light_px: tuple[float, float] | None = None, check_host: bool = True) -> FastAPI:
    """The editor app for ``template`` (the spec to start from).

    ``save_path``: the only file the app writes specs to. ``background``: the
    reference image (uint8 RGB; its size overrides ``width``/``height``).
    ``upload_dir``: where uploaded textures go (a new temp folder if None).
    Cross-site requests (an Origin other than the page's) are refused;
    ``check_host`` also refuses a Host that is not loopback (a DNS-rebinding
    guard; turn it off when binding a public address).
    """
    from lfw.render.elements import ELEMENT_RENDERERS
    from lfw.render.frame import Frame

    if background is not None:
        height, width = background.shape[:2]
    save_path = Path(save_path).resolve()
    upload = Path(upload_dir) if upload_dir is not None else Path(tempfile.mkdtemp(prefix="lfw-setup-uploads-"))
    upload.mkdir(parents=True, exist_ok=True)
    policy = TexturePolicy(upload, trusted_textures(template))
    base_dir = template.base_dir
    service = RenderService(width, height, background)
    default_light = light_px or Frame(width, height).to_px(2.0, 2.0)

    app = FastAPI(title="lfw setup", docs_url=None, redoc_url=None, openapi_url=None)
    app.state.service, app.state.policy, app.state.save_path = service, policy, save_path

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

    @app.exception_handler(Exception)
    async def _bug(request, exc: Exception):  # a bug, not bad input: still JSON, never an HTML page
        return JSONResponse({"problems": [{"path": "", "message": f"internal error: {exc!r}"}]}, status_code=500)

    @app.middleware("http")
    async def _guard(request: Request, call_next):
        if not _same_site(request, check_host):
            return problems_response(["request refused: not from this editor's page"], 403)
        size = request.headers.get("content-length")
        if size is not None and (not size.isdigit() or int(size) > MAX_BODY_BYTES):
            return problems_response([f"request body too large (limit {MAX_BODY_BYTES // 2**20} MB)"], 413)
        return await call_next(request)

    def validated(spec) -> FlareTemplate:
        return validate_browser_spec(spec, policy, base_dir)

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
        raise exc

    @app.get("/")
    def index():
        return FileResponse(STATIC / "index.html", headers={"Cache-Control": "no-store"})

    app.mount("/static", StaticFiles(directory=STATIC), name="static")

    @app.get("/api/schema")
    def schema():
        return schema_json(ELEMENT_RENDERERS)

    @app.get("/api/state")
    def state():
        return {"spec": template_to_json(template), "save_path": str(save_path), "width": width,
                "height": height, "light": list(default_light), "has_ref": background is not None,
                "preview": list(service.size_for(PREVIEW_MAX_WIDTH)), "uploads": policy.uploads(),
                "source": template.source or "", "warnings": template.warnings}

    @app.post("/api/preview")
    def preview(req: ViewRequest):
        t = validated(req.spec)
        try:
            data = service.preview_jpeg(t, req.seed, light_of(req), req.mode, req.flare_only, req.width)
        except Exception as exc:  # noqa: BLE001 - texture read failures become 422
            return render_problem(exc)
        return Response(data, media_type="image/jpeg", headers={"Cache-Control": "no-store"})

    @app.post("/api/contact_sheet")
    def contact_sheet(req: SheetRequest):
        t = validated(req.spec)
        try:
            data = service.contact_sheet(t, req.seed, req.count, light_of(req), req.mode, req.flare_only,
                                         min(req.width, 320))
        except Exception as exc:  # noqa: BLE001
            return render_problem(exc)
        return Response(data, media_type="image/jpeg", headers={"Cache-Control": "no-store"})

    @app.post("/api/validate")
    def validate(req: SpecRequest):
        t = validated(req.spec)
        return {"spec": template_to_json(t), "warnings": t.warnings}

    @app.post("/api/open")
    def open_spec(req: OpenRequest):
        t = validated(decode_json(req.text))
        return {"spec": template_to_json(t), "warnings": t.warnings, "legacy": t.legacy}

    @app.post("/api/export")
    def export(req: SpecRequest):
        t = validated(req.spec)
        return Response(_spec_text(t), media_type="application/json",
                        headers={"Content-Disposition": f'attachment; filename="{save_path.name}"'})

    @app.post("/api/save")
    def save(req: SpecRequest):
        t = validated(req.spec)
        atomic_write_bytes(save_path, _spec_text(t).encode("utf-8"))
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
        image = cv2.imdecode(np.frombuffer(bytes(data), np.uint8), cv2.IMREAD_UNCHANGED) if data else None
        if image is None or image.ndim not in (2, 3) or min(image.shape[:2]) < 1:
            return problems_response(["upload: not an image (PNG, JPEG, BMP, TIFF or WebP expected)"])
        if max(image.shape[:2]) > MAX_TEXTURE_SIDE:
            return problems_response([f"upload: image larger than {MAX_TEXTURE_SIDE} px on a side"])
        png = _encode_png(image)
        path = policy.upload_path(hashlib.sha256(png).hexdigest()[:16])
        if not path.exists():
            atomic_write_bytes(path, png)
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


def _same_site(request: Request, loopback_only: bool) -> bool:
    """Any Origin is this same host (port included); the Host is loopback if asked."""
    host = request.headers.get("host", "")
    name = host.rsplit(":", 1)[0] if not host.startswith("[") else host.split("]")[0] + "]"
    if loopback_only and name not in _LOOPBACK_HOSTS:
        return False
    origin = request.headers.get("origin")
    if origin is None:
        return True
    return origin != "null" and origin.split("://", 1)[-1] == host
