"""The base of the API's request handler: what every resource's handlers use to read a request
and answer it (JSON bodies and errors, the body limit, the Host and Origin checks).
graspga.server.router's Handler adds the dispatch to them."""

from __future__ import annotations

from http import HTTPStatus
from http.server import BaseHTTPRequestHandler
from typing import Any
from urllib.parse import unquote, urlsplit

from .app import GraspgaHTTPServer
from .common import RequestError, dumps, is_loopback
from .limits import RETRY_AFTER_S


class ApiRequestHandler(BaseHTTPRequestHandler):
    """One request (a thread per connection). ``query`` is the parsed query string of an API
    request; handlers raise :class:`RequestError` to refuse one."""

    server: GraspgaHTTPServer
    server_version = "graspga-serve"
    query: dict[str, list[str]]

    def setup(self) -> None:
        self.timeout = self.server.limits.request_timeout_s  # the socket's, for every read and write
        super().setup()

    def parse_request(self) -> bool:
        if not super().parse_request():
            return False
        if self.request_version == "HTTP/0.9":  # no status line or headers could answer it
            self.send_error(HTTPStatus.BAD_REQUEST, "HTTP/0.9 requests are not served; use HTTP/1.0 or HTTP/1.1")
            return False
        return True

    def send_error(self, code: int, message: str | None = None, explain: str | None = None) -> None:
        """The standard library's own refusals (a bad request line or headers, an unknown method)
        as the API's: a status line, even for a request that named no HTTP/1.x, and JSON."""
        if not self.request_version.startswith("HTTP/1."):
            self.request_version = "HTTP/1.0"
        self.close_connection = True
        short = self.responses.get(code, ("error", ""))[0]
        body = dumps({"error": message or short}).encode()
        self.send_response(code, short)
        self.send_header("Content-Type", "application/json; charset=utf-8")
        self.send_header("Content-Length", str(len(body)))
        self.send_header("Connection", "close")
        self.end_headers()
        if self.command != "HEAD" and code >= 200 and code not in (204, 304):
            self.wfile.write(body)

    def check_host(self) -> None:
        """On loopback, refuse other host names: a page from elsewhere that rebinds its DNS name to
        127.0.0.1 must not read runs or start them."""
        if not self.server.loopback:
            return
        host = (self.headers.get("Host") or "").strip()
        name = urlsplit("//" + host).hostname or ""
        if name != "localhost" and not is_loopback(name):
            raise RequestError(
                HTTPStatus.FORBIDDEN, f"unexpected Host '{host}': this server " "answers on loopback names only"
            )

    def check_origin(self) -> None:
        """Browsers send Origin on cross-site POSTs: only this server's own page may start runs."""
        origin = self.headers.get("Origin")
        if origin is not None and urlsplit(origin).netloc != self.headers.get("Host", ""):
            raise RequestError(HTTPStatus.FORBIDDEN, f"POST from origin '{origin}' refused")

    @staticmethod
    def parse_run_id(text: str) -> int:
        if not text.isascii() or not text.isdigit():
            raise RequestError(HTTPStatus.NOT_FOUND, f"no run {unquote(text)}")
        return int(text)

    def query_value(self, name: str, default: str) -> str:
        values = self.query.get(name, [])
        if len(values) > 1:
            raise RequestError(HTTPStatus.BAD_REQUEST, f"{name}: given {len(values)} times", field=name)
        return values[0] if values else default

    def read_body(self, limit: int, what: str, limit_name: str = "") -> bytes:
        """The request body, at most ``limit`` bytes (413 past it, before reading any)."""
        length = self.headers.get("Content-Length", "")
        if not length.isascii() or not length.isdigit():
            raise RequestError(HTTPStatus.LENGTH_REQUIRED, "Content-Length is required")
        size = int(length)
        if size > limit:
            self.close_connection = True  # the body is not read
            raise RequestError(
                HTTPStatus.REQUEST_ENTITY_TOO_LARGE,
                f"{what} of {size} bytes is over {limit_name}{limit} bytes",
            )
        data = self.rfile.read(size)
        self._body_read = True
        if len(data) < size:
            raise RequestError(HTTPStatus.BAD_REQUEST, f"the request body ended after {len(data)} of its {size} bytes")
        return data

    def send_json(self, data: Any, status: HTTPStatus = HTTPStatus.OK) -> None:
        body = dumps(data).encode()
        self.send_response(status)
        self.send_header("Content-Type", "application/json; charset=utf-8")
        self.send_header("Content-Length", str(len(body)))
        self.send_header("Cache-Control", "no-store")
        self.send_header("X-Content-Type-Options", "nosniff")
        if status == HTTPStatus.SERVICE_UNAVAILABLE:
            self.send_header("Retry-After", str(RETRY_AFTER_S))
        self.end_headers()
        self.wfile.write(body)

    def log_request(self, code: int | str = "-", size: int | str = "-") -> None:
        if isinstance(code, int) and code >= 400:  # the page polls: log only what went wrong
            super().log_request(code, size)
