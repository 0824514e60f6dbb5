"""`graspga serve`: the web viewer's static files and a JSON API over the run database.

Standard library only (ThreadingHTTPServer), one thread per request. Reads go through one shared
Recorder connection behind a lock (SQLite in WAL mode: writers in other processes never wait for
it). Runs are started by spawning the `graspga plan` command line, so the server holds no DDS
entities itself; availability of a planning service is asked of `graspga ping`.

This module builds the server (app.GraspgaHTTPServer) with the API's request handler
(router.Handler); the API's URLs are listed in graspga.server.router, one module per resource
answers them (routes_runs, routes_objects, routes_domain, routes_schema, routes_static), and
every limit is in graspga.server.limits. The names this module had before that split are still
exported from it.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import threading
from pathlib import Path
from typing import Any

from .. import _native
from .app import GraspgaHTTPServer
from .children import PACKAGE_PARENT, child_env
from .common import RequestError
from .limits import (
    CANCEL_GRACE_S,
    DOMAIN_IDLE_S,
    DOMAIN_RETRY_S,
    KEEPALIVE_S,
    MAX_BODY_BYTES,
    MAX_RUNNING_LAUNCHES,
    MAX_SURFACE_FACES,
    MAX_UPLOAD_BYTES,
    PING_CACHE_S,
    PING_TIMEOUT_S,
    POLL_INTERVAL_S,
    RESUME_LIST_LIMIT,
    SURFACE_CACHE,
    HttpLimits,
)
from .router import Handler
from .routes_schema import OBJECTS, plan_schema, validate_plan_request

__all__ = [
    "make_server",
    "serve",
    "GraspgaHTTPServer",
    "HttpLimits",
    "RequestError",
    "plan_schema",
    "validate_plan_request",
    "DEFAULT_WEB_ROOT",
    "DEFAULT_ACTION_NAME",
    "OBJECTS",
    "PACKAGE_PARENT",
    "POLL_INTERVAL_S",
    "KEEPALIVE_S",
    "PING_CACHE_S",
    "PING_TIMEOUT_S",
    "MAX_RUNNING_LAUNCHES",
    "MAX_BODY_BYTES",
    "MAX_UPLOAD_BYTES",
    "MAX_SURFACE_FACES",
    "SURFACE_CACHE",
    "DOMAIN_IDLE_S",
    "DOMAIN_RETRY_S",
    "CANCEL_GRACE_S",
]


def _source_web_root() -> Path:
    """web/dist of the source tree this file is in or was staged from (`npm run build` in web/)."""
    for parent in Path(__file__).resolve().parents:
        if (parent / "web" / "package.json").is_file():
            return parent / "web" / "dist"
    return Path("web") / "dist"


#: The viewer served unless make_server is told otherwise; GRASPGA_WEB_ROOT overrides it.
DEFAULT_WEB_ROOT = Path(os.environ.get("GRASPGA_WEB_ROOT") or _source_web_root())

DEFAULT_ACTION_NAME = _native.DEFAULT_ACTION_NAME


def make_server(
    db_path: str | os.PathLike[str],
    host: str = "127.0.0.1",
    port: int = 8000,
    web_root: str | os.PathLike[str] | None = None,
    domain: int = 0,
    action_name: str = DEFAULT_ACTION_NAME,
    plan_command: list[str] | None = None,
    security: str = "",
    limits: HttpLimits = HttpLimits(),
    data_dir: str | os.PathLike[str] | None = None,
) -> tuple[GraspgaHTTPServer, str]:
    """The server, bound but not yet serving, and its URL. Port 0 picks a free port.

    ``plan_command`` is the `graspga` command line the server runs as ``plan_command + ["plan",
    ...]`` and ``+ ["ping", ...]`` (default: this interpreter's ``-m graspga``); at once, it also
    runs ``+ ["runs", "--resume", ...]`` in the background, so runs left ``interrupted`` whose
    results a server still holds are recorded complete. ``security``: the DDS-Security directory
    those commands get (``--security``; docs/security.md). ``limits``: what one client can take.
    ``data_dir``: where uploaded objects are stored (default: ``<db stem>.objects/`` beside the
    database). It also runs ``+ ["monitor", "--json", ...]`` while the page shows the domain.

    :raises RecorderError: if the database cannot be opened.
    :raises OSError: if the address cannot be bound.
    """
    db = Path(db_path).resolve()
    root = Path(web_root if web_root is not None else DEFAULT_WEB_ROOT)
    command = list(plan_command) if plan_command is not None else [sys.executable, "-m", "graspga"]
    security_args = ["--security", str(security)] if security else []
    objects = Path(data_dir) if data_dir is not None else None
    httpd = GraspgaHTTPServer(
        (host, port), db, root, domain, action_name, command, security_args, limits, objects, handler_class=Handler
    )
    _resume_in_background(httpd, db, domain, action_name)
    bound_host, bound_port = httpd.server_address[:2]
    shown = f"[{bound_host}]" if ":" in str(bound_host) else bound_host
    return httpd, f"http://{shown}:{bound_port}/"


def _resume_in_background(httpd: GraspgaHTTPServer, db_path: Any, domain: int, action_name: str) -> None:
    """Runs left `interrupted` whose results a server still holds are recorded complete, as
    `graspga runs --resume` does, by a child process (this one keeps no DDS entities)."""
    command = [
        *httpd.launcher.plan_command,
        "runs",
        "--resume",
        "--limit",
        str(RESUME_LIST_LIMIT),
        "--db",
        str(db_path),
    ]
    command += ["--domain", str(domain), "--action-name", action_name, *httpd.launcher.security_args]
    try:
        child = subprocess.Popen(
            command, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=child_env()
        )
        threading.Thread(target=child.wait, daemon=True).start()  # reaped when it ends
    except OSError as error:
        print(f"graspga serve: cannot resume interrupted runs: {error}", file=sys.stderr)


def serve(
    db_path: str | os.PathLike[str],
    host: str = "127.0.0.1",
    port: int = 8000,
    web_root: str | os.PathLike[str] | None = None,
    domain: int = 0,
    action_name: str = DEFAULT_ACTION_NAME,
    plan_command: list[str] | None = None,
    security: str = "",
    data_dir: str | os.PathLike[str] | None = None,
) -> None:
    """Serves until Ctrl-C (or SIGTERM); then cancels the runs it started and returns."""
    httpd, url = make_server(
        db_path, host, port, web_root, domain, action_name, plan_command, security, data_dir=data_dir
    )
    if not (httpd.web_root / "index.html").is_file():
        print(
            f"graspga serve: the viewer is not built in '{httpd.web_root}' (cd web && npm ci && "
            "npm run build); serving the API only",
            file=sys.stderr,
        )
    print(
        f"graspga serve: {url} (database {Path(db_path).resolve()}, uploads in {httpd.objects.data_dir}); "
        "Ctrl-C stops",
        flush=True,
    )

    def on_sigterm(*_: object) -> None:
        raise KeyboardInterrupt

    main_thread = threading.current_thread() is threading.main_thread()
    previous = signal.signal(signal.SIGTERM, on_sigterm) if main_thread else None
    try:
        httpd.serve_forever()
    except KeyboardInterrupt:
        pass
    finally:
        if main_thread:
            signal.signal(signal.SIGTERM, previous)
        httpd.server_close()
