"""Request body limit on the bytes actually received (ASGI middleware).

``Content-Length`` can be absent (chunked transfer) or wrong, so the body is
counted as it arrives: past ``limit`` bytes the request is answered 413 and
the application never sees it. Bodies within the limit are buffered and
replayed to the application unchanged (the editor's bodies are small JSON
or an upload of at most a few MB). The rest of a refused body is read and
discarded up to ``4 x limit`` so that the client, still sending, gets the
413 answer instead of a reset connection; past that the connection is closed.
"""
from __future__ import annotations

import json


class BodyLimit:
    """ASGI middleware: refuse HTTP requests whose body exceeds ``limit`` bytes (413)."""

    def __init__(self, app, limit: int):
        self.app = app
        self.limit = int(limit)

    async def __call__(self, scope, receive, send):
        if scope["type"] != "http":
            return await self.app(scope, receive, send)
        declared = dict(scope.get("headers") or []).get(b"content-length")
        if declared is not None and (not declared.isdigit() or int(declared) > self.limit):
            return await self._refuse(send)
        chunks, total = [], 0
        while True:
            message = await receive()
            if message["type"] == "http.disconnect":
                return None  # the client has gone: nothing to answer
            body = message.get("body", b"")
            total += len(body)
            if total > self.limit:
                await self._discard(receive, message, total)
                return await self._refuse(send)
            chunks.append(body)
            if not message.get("more_body", False):
                break
        body = b"".join(chunks)
        replayed = False

        async def replay():
            nonlocal replayed
            if not replayed:
                replayed = True
                return {"type": "http.request", "body": body, "more_body": False}
            return await receive()

        return await self.app(scope, replay, send)

    async def _discard(self, receive, message, total: int) -> None:
        """Read and drop what is left of a refused body, at most ``4 x limit`` in all."""
        while message.get("more_body", False) and total <= 4 * self.limit:
            message = await receive()
            if message["type"] == "http.disconnect":
                return
            total += len(message.get("body", b""))

    async def _refuse(self, send) -> None:
        text = f"request body too large (limit {self.limit // 2**20} MB)"
        payload = json.dumps({"problems": [{"path": "", "message": text}]}).encode("utf-8")
        await send({"type": "http.response.start", "status": 413,
                    "headers": [(b"content-type", b"application/json"),
                                (b"content-length", str(len(payload)).encode("ascii")),
                                (b"connection", b"close")]})
        await send({"type": "http.response.body", "body": payload})
