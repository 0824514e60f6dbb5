"""The routes of `graspga serve`'s JSON API: every URL and method, and the handler of each (a
function of the request, in the module of its resource); and the request handler that
dispatches to them. Outside /api, GET serves the viewer's files (routes_static).

API (JSON; errors are {"error": message} with a 4xx status, or 503 past HttpLimits)::

    GET  /api/runs                    Recorder.list_runs() rows, newest first
    GET  /api/runs/<id>               Recorder.run_record(id): graspga.run/1 plus id, status, message
    GET  /api/runs/<id>/points        {"count", "positions": [x, y, z, ...], "normals": [...] | null}
    GET  /api/runs/<id>/events        text/event-stream: `generation` and `status` events, ends
                                      once the run is no longer running
    GET  /api/server                  {"available", "domain", "action_name", "servers", "message"}:
                                      servers as `graspga ping --json` lists them
    GET  /api/schema                  {"objects", "fields"}: what POST /api/runs takes (graspga.schema)
    GET  /api/goals/<goal_id>         a run started here: {"goal_id", "running", "returncode",
                                      "stderr", "run_id"} (run_id null until it is recorded)
    GET  /api/runs/<id>/surface       {"kind": "mesh" | "points" | "unavailable", "vertex_count",
                                      "face_count", "vertices": [x, y, z, ...], "faces": [i, j, k, ...]}
    GET  /api/runs/<id>/export?format=json|csv|ply|yaml
                                      the bytes `graspga export --format F` prints, as a download
    GET  /api/hands/<name>            a bundled hand: {"name", "palm", "urdf", "joint_names", "fingers", "tips"}
    GET  /api/objects                 {"builtin", "uploaded": [entry, ...], "max_upload_bytes", "extensions"}
    POST /api/objects?name=FILE       the file's bytes -> 201 entry (200 if already there); 400 with the
                                      reader's message, 413 over the limit, 415 for an unknown type
    GET  /api/domain                  the servers on the DDS domain and every goal in flight
                                      (`graspga monitor --json`), the ones started here marked
    POST /api/runs                    {object, <request field>: value, ...} -> 202 {"goal_id"};
                                      object: a built-in name or upload:<id>
    POST /api/runs/<id>/cancel        SIGINT to the run's `graspga plan` -> 202, or 409
    POST /api/goals/<goal_id>/cancel  the same by goal id, for a goal started here -> 202, or 409
"""

from __future__ import annotations

import re
from http import HTTPStatus
from typing import Callable
from urllib.parse import parse_qs, urlsplit

from . import routes_domain, routes_hands, routes_objects, routes_runs, routes_schema, routes_static
from .common import RequestError
from .request import ApiRequestHandler

_RUN = r"/api/runs/([^/]+)"
#: (method, path pattern, handler): the first pattern that matches the whole path with the
#: request's method answers it; one that matches with another method makes a 405.
ROUTES: list[tuple[str, re.Pattern[str], Callable[..., None]]] = [
    ("GET", re.compile(r"/api/runs"), routes_runs.list_runs),
    ("POST", re.compile(r"/api/runs"), routes_runs.start_run),
    ("GET", re.compile(_RUN), routes_runs.run_record),
    ("GET", re.compile(_RUN + "/points"), routes_runs.run_points),
    ("GET", re.compile(_RUN + "/events"), routes_runs.run_events),
    ("GET", re.compile(_RUN + "/surface"), routes_runs.run_surface),
    ("GET", re.compile(_RUN + "/export"), routes_runs.run_export),
    ("POST", re.compile(_RUN + "/cancel"), routes_runs.cancel_run),
    ("GET", re.compile(r"/api/hands/([^/]+)"), routes_hands.hand),
    ("GET", re.compile(r"/api/objects"), routes_objects.list_objects),
    ("POST", re.compile(r"/api/objects"), routes_objects.upload_object),
    ("GET", re.compile(r"/api/server"), routes_domain.server_status),
    ("GET", re.compile(r"/api/domain"), routes_domain.domain),
    ("GET", re.compile(r"/api/schema"), routes_schema.schema),
    ("GET", re.compile(r"/api/goals/([^/]+)"), routes_runs.goal_status),
    ("POST", re.compile(r"/api/goals/([^/]+)/cancel"), routes_runs.cancel_goal),
]


class Handler(ApiRequestHandler):
    """The request handler of the server: /api by ROUTES, the viewer's files otherwise, and a
    refusal (RequestError) as {"error": message} with its status."""

    def do_GET(self) -> None:
        self._handle("GET")

    def do_POST(self) -> None:
        self._handle("POST")

    def _handle(self, method: str) -> None:
        self._body_read = False
        try:
            self.check_host()
            target = urlsplit(self.path)
            if not target.path.startswith("/"):
                raise RequestError(HTTPStatus.BAD_REQUEST, "the request path must start with '/'")
            if target.path == "/api" or target.path.startswith("/api/"):
                self.query = parse_qs(target.query, keep_blank_values=True)
                self._api(method, target.path)
            elif method == "GET":
                routes_static.static_file(self, target.path)
            else:
                raise RequestError(
                    HTTPStatus.METHOD_NOT_ALLOWED, f"{method} {target.path}: only " "GET is allowed outside /api"
                )
        except RequestError as error:
            if not self._body_read and self.headers.get("Content-Length", "0").strip() not in ("", "0"):
                self.close_connection = True  # its unread body must not be taken for the next request
            try:
                self.send_json({"error": error.message, **error.extra}, error.status)
            except (BrokenPipeError, ConnectionResetError, TimeoutError):
                self.close_connection = True  # the client left before the answer (an aborted upload)
        except (BrokenPipeError, ConnectionResetError, TimeoutError):
            self.close_connection = True

    def _api(self, method: str, path: str) -> None:
        allowed = []
        for route_method, pattern, handler in ROUTES:
            match = pattern.fullmatch(path)
            if match:
                if route_method == method:
                    handler(self, *match.groups())
                    return
                allowed.append(route_method)
        if allowed:
            raise RequestError(HTTPStatus.METHOD_NOT_ALLOWED, f"{method} {path}: use " f"{' or '.join(allowed)}")
        raise RequestError(HTTPStatus.NOT_FOUND, f"no API endpoint {method} {path}")
