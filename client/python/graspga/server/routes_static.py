"""The built viewer's static files: every GET outside /api, from the web root (web/dist)."""

from __future__ import annotations

import mimetypes
from http import HTTPStatus
from urllib.parse import unquote

from .common import RequestError
from .request import ApiRequestHandler

mimetypes.add_type("text/javascript", ".js")
mimetypes.add_type("text/javascript", ".mjs")
mimetypes.add_type("application/json", ".map")


def static_file(request: ApiRequestHandler, raw_path: str) -> None:
    """A file of the built viewer. Paths are decoded once; `..`, backslashes, NUL and a leading
    `//` are refused outright, and what is left must resolve (symlinks followed) inside the
    web root."""
    root = request.server.web_root
    try:
        path = unquote(raw_path, errors="strict")
    except UnicodeDecodeError:
        raise RequestError(HTTPStatus.BAD_REQUEST, "the path is not UTF-8") from None
    segments = path.split("/")
    if "\x00" in path or "\\" in path or ".." in segments or path.startswith("//"):
        raise RequestError(HTTPStatus.FORBIDDEN, "path outside the viewer refused")
    candidate = root.joinpath(*[s for s in segments if s])
    try:
        resolved = candidate.resolve()
    except (OSError, RuntimeError):
        raise RequestError(HTTPStatus.NOT_FOUND, f"no file {path}") from None
    if resolved != root and root not in resolved.parents:
        raise RequestError(HTTPStatus.FORBIDDEN, "path outside the viewer refused")
    if resolved == root or resolved.is_dir():
        resolved = resolved / "index.html"
    if not resolved.is_file():
        if resolved == root / "index.html":
            raise RequestError(
                HTTPStatus.NOT_FOUND, f"the viewer is not built in '{root}': " "cd web && npm ci && npm run build"
            )
        raise RequestError(HTTPStatus.NOT_FOUND, f"no file {path}")
    try:
        body = resolved.read_bytes()
    except OSError:
        raise RequestError(HTTPStatus.FORBIDDEN, f"cannot read {path}") from None
    content_type = mimetypes.guess_type(resolved.name)[0] or "application/octet-stream"
    if content_type.startswith("text/") or content_type == "application/json":
        content_type += "; charset=utf-8"
    request.send_response(HTTPStatus.OK)
    request.send_header("Content-Type", content_type)
    request.send_header("Content-Length", str(len(body)))
    request.send_header("Cache-Control", "no-cache")
    request.send_header("X-Content-Type-Options", "nosniff")
    request.end_headers()
    request.wfile.write(body)
