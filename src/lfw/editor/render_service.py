"""Rendering for the editor: previews, contact sheets and texture thumbnails.

Previews are rendered at most 960 px wide: the frame is 10 units wide at any
resolution, so a smaller render with the light scaled is the same flare.

Renders run on one thread of their own, fed by a bounded queue
(:meth:`RenderService.run`): a request waiting for its preview holds no
server thread, so every other endpoint answers at once however many
previews are pending; a preview that finds :data:`QUEUE_SLOTS` others
waiting is answered 503 (busy) at once, and one that waits longer than
:data:`RENDER_WAIT_S` for its turn is answered 503 too.
"""
from __future__ import annotations

import asyncio
import queue
import threading
from concurrent.futures import Future
from functools import lru_cache

import cv2
import numpy as np

from lfw.color.encode import encode_srgb8
from lfw.io.images import encode_image
from lfw.options import FlareOptions
from lfw.pipeline import RenderRequest, draw_sample, render_sample, resolve_template
from lfw.preview import label_tile, tile_sheet
from lfw.spec import FlareTemplate, SpecError

PREVIEW_MAX_WIDTH = 960
JPEG_QUALITY = 85
#: Seconds a request waits for its render before answering "busy" (503).
RENDER_WAIT_S = 10.0
#: Renders that may wait behind the one running; one more is answered "busy" (503) at once.
QUEUE_SLOTS = 4


class RenderBusy(RuntimeError):
    """The render queue is full, or a request waited longer than :data:`RENDER_WAIT_S`."""


class RenderService:
    """Renders views of a template over the reference image (or black), one at a time,
    on a thread of its own (:meth:`run`)."""

    def __init__(self, width: int, height: int, background: np.ndarray | None = None,
                 wait_s: float = RENDER_WAIT_S, slots: int = QUEUE_SLOTS):
        self.width, self.height = int(width), int(height)
        self.wait_s = float(wait_s)
        self.background = background
        self.slots = int(slots)
        self._jobs: queue.Queue = queue.Queue(maxsize=self.slots)
        self._thread: threading.Thread | None = None
        self._start = threading.Lock()
        self._backgrounds: dict[tuple[int, int], np.ndarray] = {}

    def submit(self, fn, *args) -> Future:
        """Queue ``fn(*args)`` for the render thread; RenderBusy at once when the queue is full."""
        with self._start:
            if self._thread is None or not self._thread.is_alive():
                self._thread = threading.Thread(target=self._serve, name="lfw-editor-render", daemon=True)
                self._thread.start()
        job: Future = Future()
        try:
            self._jobs.put_nowait((job, fn, args))
        except queue.Full:
            raise RenderBusy(f"the renderer is busy ({self.slots} previews are waiting); try again") from None
        return job

    async def run(self, fn, *args):
        """``fn(*args)`` on the render thread, awaited without holding a server thread;
        RenderBusy when the queue is full or the result takes over ``wait_s`` seconds."""
        job = self.submit(fn, *args)
        try:
            return await asyncio.wait_for(asyncio.wrap_future(job), self.wait_s)
        except asyncio.TimeoutError:
            job.cancel()  # dropped if it has not started
            raise RenderBusy(f"the renderer is busy with other previews (waited {self.wait_s:g} s); "
                             "try again") from None

    def close(self) -> None:
        """Stop the render thread once the jobs queued before have run."""
        if self._thread is not None and self._thread.is_alive():
            self._jobs.put((None, None, None))

    def _serve(self) -> None:
        while True:
            job, fn, args = self._jobs.get()
            if job is None:
                return
            if not job.set_running_or_notify_cancel():
                continue  # its request gave up waiting
            try:
                job.set_result(fn(*args))
            except BaseException as exc:  # noqa: BLE001 - handed to the waiting request
                job.set_exception(exc)

    def size_for(self, max_width: int) -> tuple[int, int]:
        """Render size for a view at most ``max_width`` wide, keeping the aspect ratio."""
        w = max(1, min(self.width, int(max_width), PREVIEW_MAX_WIDTH))
        h = max(1, round(self.height * w / self.width))
        return w, h

    def background_at(self, w: int, h: int) -> np.ndarray:
        """The reference image scaled to ``w`` x ``h`` (black without one); cached."""
        key = (w, h)
        if key not in self._backgrounds:
            if self.background is None:
                img = np.zeros((h, w, 3), np.uint8)
            elif (w, h) == (self.background.shape[1], self.background.shape[0]):
                img = self.background
            else:
                img = cv2.resize(self.background, (w, h), interpolation=cv2.INTER_AREA)
            if len(self._backgrounds) > 8:
                self._backgrounds.clear()
            self._backgrounds[key] = img
        return self._backgrounds[key]

    def render_view(self, template: FlareTemplate, seed: int, light_px, mode: str = "linear",
                    flare_only: bool = False, max_width: int = PREVIEW_MAX_WIDTH) -> np.ndarray:
        """One sample of ``template`` as 8-bit sRGB RGB, light in full-resolution pixels."""
        w, h = self.size_for(max_width)
        f = w / self.width
        sample = draw_sample(resolve_template(template), seed, w, h,
                             FlareOptions(origin_mode="fixed", origin=(light_px[0] * f, light_px[1] * f)))
        try:
            return render_sample(sample, None if flare_only else self.background_at(w, h),
                                 RenderRequest(mode=mode, keep_flare=False)).image
        except NotImplementedError as exc:
            raise SpecError([_no_renderer_problem(template, str(exc))]) from None

    def preview_jpeg(self, template, seed, light_px, mode="linear", flare_only=False,
                     max_width=PREVIEW_MAX_WIDTH) -> bytes:
        image = self.render_view(template, seed, light_px, mode, flare_only, max_width)
        return encode_image(image, ".jpg", JPEG_QUALITY)

    def contact_sheet(self, template, seed: int, count: int, light_px, mode="linear",
                      flare_only=False, thumb_width: int = 240) -> bytes:
        """``count`` samples (seeds ``seed``, ``seed+1``, ...) in one JPEG grid."""
        def tiles():
            for i in range(count):
                tile = self.render_view(template, seed + i, light_px, mode, flare_only, thumb_width)
                label_tile(tile, f"seed {seed + i}")
                yield tile
        return encode_image(tile_sheet(tiles(), count), ".jpg", JPEG_QUALITY)


def _no_renderer_problem(template: FlareTemplate, message: str) -> str:
    for i, e in enumerate(template.elements):
        if e.type in message:
            return f"elements[{i}] ({e.type}).type: {message}; hide or remove this element"
    return message


@lru_cache(maxsize=128)
def texture_thumbnail(name: str, size: int = 64) -> bytes:
    """A small PNG of a texture (scaled to fit ``size``, brightest pixel white)."""
    from lfw.textures import load_texture
    tex = load_texture(name)
    h, w = tex.shape[:2]
    f = size / max(h, w)
    small = cv2.resize(tex, (max(1, round(w * f)), max(1, round(h * f))), interpolation=cv2.INTER_AREA)
    if small.ndim == 2:
        small = np.repeat(small[..., None], 3, axis=2)
    peak = float(small.max())
    if peak > 0:
        small = small / peak
    return encode_image(encode_srgb8(small.astype(np.float32)), ".png")
