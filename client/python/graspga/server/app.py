"""The HTTP server of `graspga serve` and the state every request shares: the run database,
the viewer's root, the runs started here, the planning service's availability, the uploaded
objects, the surfaces and the live domain; and the connection slots of :class:`HttpLimits`."""

from __future__ import annotations

import threading
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path
from typing import Any

from .children import Availability, DomainWatch, Launcher
from .common import dumps, is_loopback
from .limits import BUSY_REPLY_TIMEOUT_S, PING_SERVER_TIMEOUT_S, RETRY_AFTER_S, HttpLimits
from .objects import ObjectStore, default_data_dir
from .store import Store, Surfaces


class GraspgaHTTPServer(ThreadingHTTPServer):
    """The HTTP server with its database, viewer root, launcher and availability cache.
    ``handler_class`` answers each request (graspga.server.router.Handler)."""

    daemon_threads = True

    def __init__(
        self,
        address: tuple[str, int],
        db_path: Path,
        web_root: Path,
        domain: int,
        action_name: str,
        plan_command: list[str],
        security_args: list[str],
        limits: HttpLimits = HttpLimits(),
        data_dir: Path | None = None,
        *,
        handler_class: type[BaseHTTPRequestHandler],
    ):
        self.limits = limits
        self.connection_slots = threading.BoundedSemaphore(limits.max_connections)
        self.stream_slots = threading.BoundedSemaphore(min(limits.max_event_streams, limits.max_connections - 1))
        self.store = Store(db_path)
        try:
            super().__init__(address, handler_class)
        except BaseException:
            self.store.close()
            raise
        self.web_root = web_root.resolve()
        self.launcher = Launcher(plan_command, db_path, domain, action_name, security_args)
        self.availability = Availability(
            [
                *plan_command,
                "ping",
                "--json",
                "--domain",
                str(domain),
                "--action-name",
                action_name,
                "--server-timeout",
                str(PING_SERVER_TIMEOUT_S),
                *security_args,
            ],
            domain,
            action_name,
        )
        self.objects = ObjectStore(data_dir if data_dir is not None else default_data_dir(db_path))
        self.surfaces = Surfaces()
        dds = ["--domain", str(domain), "--action-name", action_name, *security_args]
        self.domain_watch = DomainWatch([*plan_command, "monitor", "--json", *dds], domain, action_name)
        self.closing = threading.Event()
        self.loopback = is_loopback(address[0])

    def process_request(self, request: Any, client_address: Any) -> None:
        """A thread for the connection if a slot is free; else a 503 from this thread."""
        if not self.connection_slots.acquire(blocking=False):
            try:
                request.settimeout(BUSY_REPLY_TIMEOUT_S)
                body = dumps({"error": f"too many connections (at most {self.limits.max_connections}); retry"})
                request.sendall(
                    (
                        "HTTP/1.0 503 Service Unavailable\r\nContent-Type: application/json\r\n"
                        f"Retry-After: {RETRY_AFTER_S}\r\nContent-Length: {len(body)}\r\n"
                        f"Connection: close\r\n\r\n{body}"
                    ).encode()
                )
            except OSError:
                pass
            self.shutdown_request(request)
            return
        try:
            super().process_request(request, client_address)
        except BaseException:
            self.connection_slots.release()
            raise

    def process_request_thread(self, request: Any, client_address: Any) -> None:
        try:
            super().process_request_thread(request, client_address)
        finally:
            self.connection_slots.release()

    def server_close(self) -> None:
        self.closing.set()
        super().server_close()
        self.launcher.close()
        self.domain_watch.close()
        self.store.close()
