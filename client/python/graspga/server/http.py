"""`graspga serve`: the web viewer's static files and a JSON API over the run database.

Standard library only (ThreadingHTTPServer), one thread per request. Reads go through one shared
Recorder connection behind a lock (SQLite in WAL mode: writers in other processes never wait for
it). Runs are started by spawning the `graspga plan` command line, so the server holds no DDS
entities itself; availability of a planning service is asked of `graspga ping`.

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

import collections
import dataclasses
import ipaddress
import json
import mimetypes
import os
import re
import signal
import subprocess
import sys
import threading
import time
import uuid
from http import HTTPStatus
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path
from typing import Any, Callable, Mapping
from urllib.parse import parse_qs, unquote, urlsplit

from .. import _native, fields
from ..export import FORMATS as EXPORT_FORMATS
from ..export import ExportError, export
from ..recorder import Recorder, RecorderError
from .objects import EXTENSIONS, REFERENCE_PREFIX, ObjectStore, UploadError, default_data_dir
from .objects import extension_of as objects_extension


def _package_parent() -> Path:
    """Where `graspga` was imported from (the staged build/python, an install, ...): the
    `graspga plan` processes this server spawns import it from there too."""
    package = sys.modules.get(__name__.split(".")[0])
    file = getattr(package, "__file__", None)
    return Path(file).parent.parent if file else Path(__file__).parents[2]


def _source_web_root() -> Path:
    """web/dist of the source tree this file is in or was staged from (`npm run build` in web/)."""
    for parent in Path(__file__).resolve().parents:
        if (parent / "web" / "package.json").is_file():
            return parent / "web" / "dist"
    return Path("web") / "dist"


PACKAGE_PARENT = _package_parent()

#: The viewer served unless make_server is told otherwise; GRASPGA_WEB_ROOT overrides it.
DEFAULT_WEB_ROOT = Path(os.environ.get("GRASPGA_WEB_ROOT") or _source_web_root())

DEFAULT_ACTION_NAME = _native.DEFAULT_ACTION_NAME
OBJECTS = tuple(_native.builtin_objects())
POLL_INTERVAL_S = 0.2  # how often an event stream looks at the database
KEEPALIVE_S = 15.0  # comment lines on a quiet event stream, to notice gone clients
PING_CACHE_S = 2.0  # /api/server runs `graspga ping` at most this often
PING_TIMEOUT_S = 15.0
MAX_RUNNING_LAUNCHES = 4  # concurrent `graspga plan` children (the machine has few cores)
MAX_BODY_BYTES = 64 * 1024
MAX_UPLOAD_BYTES = 64 * 1024 * 1024
MAX_SURFACE_FACES = 2_000_000  # GET .../surface draws no bigger mesh
SURFACE_CACHE = 8  # surfaces kept in memory, by object source
DOMAIN_IDLE_S = 60.0  # the domain watcher stops when /api/domain is not asked for this long
DOMAIN_RETRY_S = 5.0  # and is restarted no sooner than this after it failed


@dataclasses.dataclass(frozen=True)
class HttpLimits:
    """What one client can take of the server. Past them: 413 for a body, the connection closed
    for a stalled request, 503 (with Retry-After) for a connection or an event stream too many."""

    max_body_bytes: int = MAX_BODY_BYTES
    #: An uploaded object file (POST /api/objects).
    max_upload_bytes: int = MAX_UPLOAD_BYTES
    #: A request's line, headers and body must each arrive within this (a socket timeout); a
    #: response no one reads fails after it too.
    request_timeout_s: float = 10.0
    #: Connections served at once (a thread each); more are answered 503 at once, by the
    #: accepting thread, without a thread of their own.
    max_connections: int = 64
    #: Open event streams, each a connection for the life of a run; they never take the last
    #: connections, so reads and starts keep working.
    max_event_streams: int = 16


CANCEL_GRACE_S = 5.0  # on shutdown: SIGINT to children, then SIGKILL after this

mimetypes.add_type("text/javascript", ".js")
mimetypes.add_type("text/javascript", ".mjs")
mimetypes.add_type("application/json", ".map")


class RequestError(Exception):
    """A request the API refuses; becomes {"error": message} with ``status``."""

    def __init__(self, status: HTTPStatus, message: str, **extra: Any):
        super().__init__(message)
        self.status, self.message, self.extra = status, message, extra


# -- POST /api/runs validation --------------------------------------------------------------
def plan_schema() -> dict[str, Any]:
    """GET /api/schema: the built-in objects and every field POST /api/runs takes, from the
    request-field table (graspga.schema), with types, defaults, ranges, units and help."""
    return {"objects": list(OBJECTS), "fields": fields.service_fields()}


def validate_plan_request(body: Any, resolve_upload: Callable[[str], str] | None = None) -> dict[str, Any]:
    """The parameters of a run to start: ``object`` and the given request fields by their names
    (aliases accepted), checked by the table. ``resolve_upload`` turns ``upload:<id>`` into the
    stored file's path (raising LookupError naming the problem); without it only built-in objects
    are taken. :raises RequestError: (400) naming the first bad field."""
    if not isinstance(body, dict):
        raise RequestError(HTTPStatus.BAD_REQUEST, "the request body must be a JSON object")
    if "object" not in body:
        raise RequestError(HTTPStatus.BAD_REQUEST, "object: required", field="object")
    name = body["object"]
    if isinstance(name, str) and resolve_upload is not None and name.startswith(REFERENCE_PREFIX):
        try:
            params: dict[str, Any] = {"object": resolve_upload(name)}
        except LookupError as error:
            raise RequestError(HTTPStatus.BAD_REQUEST, f"object: {error.args[0]}", field="object") from None
    elif isinstance(name, str) and name.lower() in OBJECTS:
        params = {"object": name.lower()}
    else:
        uploads = f" or {REFERENCE_PREFIX}<id> (GET /api/objects)" if resolve_upload is not None else ""
        raise RequestError(
            HTTPStatus.BAD_REQUEST,
            f"object: expected one of {', '.join(OBJECTS)}{uploads}, got {json.dumps(name)}",
            field="object",
        )
    names = [entry["name"] for entry in fields.service_fields()]
    for key, value in body.items():
        if key == "object":
            continue
        try:
            entry = fields.field(key)
        except KeyError:
            entry = None
        if entry is None or entry["name"] not in names:
            raise RequestError(
                HTTPStatus.BAD_REQUEST, f"{key}: unknown field (expected object, " f"{', '.join(names)})", field=key
            )
        if entry["name"] in params:
            raise RequestError(
                HTTPStatus.BAD_REQUEST, f"{entry['name']}: given twice (also as {key})", field=entry["name"]
            )
        try:
            params[entry["name"]] = fields.check(entry["name"], value)
        except ValueError as error:
            raise RequestError(HTTPStatus.BAD_REQUEST, str(error), field=entry["name"]) from None
    return params


# -- the pieces the handler uses --------------------------------------------------------------
class _Store:
    """The run database, shared by every request thread."""

    def __init__(self, db_path: str | os.PathLike[str]):
        self._recorder = Recorder(db_path)
        self._lock = threading.Lock()
        self._closed = False

    def read(self, query: Callable[[Recorder], Any]) -> Any:
        with self._lock:
            if self._closed:
                raise RecorderError("the server is shutting down")
            return query(self._recorder)

    def run(self, run_id: int) -> dict[str, Any]:
        """The run's row. :raises RequestError: 404 if there is none."""
        try:
            return self.read(lambda r: r.get_run(run_id))
        except RecorderError:
            raise RequestError(HTTPStatus.NOT_FOUND, f"no run {run_id}") from None

    def close(self) -> None:
        with self._lock:
            self._closed = True
            self._recorder.close()


class _Launch:
    """One `graspga plan` child process; keeps the tail of its standard error."""

    def __init__(self, goal_id: str, command: list[str], process: subprocess.Popen):
        self.goal_id, self.command, self.process = goal_id, command, process
        self.stderr: collections.deque[str] = collections.deque(maxlen=20)
        self._reader = threading.Thread(target=self._drain, name=f"plan {goal_id[:8]}", daemon=True)
        self._reader.start()

    def _drain(self) -> None:
        assert self.process.stderr is not None
        for line in self.process.stderr:
            self.stderr.append(line.rstrip("\n"))
        self.process.wait()  # reaps the child as soon as it ends

    @property
    def running(self) -> bool:
        return self.process.poll() is None


class _Launcher:
    """Starts and cancels runs as `plan_command plan ...` children."""

    def __init__(self, plan_command: list[str], db_path: Path, domain: int, action_name: str, security_args: list[str]):
        self.plan_command, self.db_path = plan_command, db_path
        self.domain, self.action_name = domain, action_name
        self.security_args = security_args  # ["--security", DIR] or none
        self._launches: dict[str, _Launch] = {}
        self._lock = threading.Lock()

    def command(self, goal_id: str, params: Mapping[str, Any]) -> list[str]:
        command = [*self.plan_command, "plan", params["object"], "--db", str(self.db_path), "--goal-id", goal_id]
        command += fields.command_line({name: value for name, value in params.items() if name != "object"})
        dds = ["--domain", str(self.domain), "--action-name", self.action_name, *self.security_args]
        return command + dds + ["--quiet"]

    def start(self, params: Mapping[str, Any]) -> str:
        goal_id = str(uuid.uuid4())
        command = self.command(goal_id, params)
        with self._lock:
            running = sum(launch.running for launch in self._launches.values())
            if running >= MAX_RUNNING_LAUNCHES:
                raise RequestError(
                    HTTPStatus.TOO_MANY_REQUESTS,
                    f"{running} runs started here are still running; wait for one " "to finish or cancel it",
                )
            try:
                # A Ctrl-C meant for the server is not theirs: a session of their own.
                process = subprocess.Popen(command, **_child_io(stdout=subprocess.DEVNULL, start_new_session=True))
            except OSError as error:
                raise RequestError(HTTPStatus.INTERNAL_SERVER_ERROR, f"cannot start '{command[0]}': {error}") from None
            self._launches[goal_id] = _Launch(goal_id, command, process)
        return goal_id

    def get(self, goal_id: str | None) -> _Launch | None:
        with self._lock:
            return self._launches.get(goal_id) if goal_id else None

    def running(self) -> list[_Launch]:
        with self._lock:
            return [launch for launch in self._launches.values() if launch.running]

    def close(self) -> None:
        """Cancels every run still going (SIGINT, as Ctrl-C would) and waits for them."""
        with self._lock:
            launches = [launch for launch in self._launches.values() if launch.running]
        for launch in launches:
            _interrupt(launch.process)
        deadline = time.monotonic() + CANCEL_GRACE_S
        for launch in launches:
            try:
                launch.process.wait(max(0.0, deadline - time.monotonic()))
            except subprocess.TimeoutExpired:
                launch.process.kill()
                launch.process.wait()


def _interrupt(process: subprocess.Popen) -> None:
    try:
        process.send_signal(signal.SIGINT)
    except ProcessLookupError:
        pass


def _child_io(**options: Any) -> dict[str, Any]:
    """subprocess options of every child: no standard input, text standard error read by this
    server, the environment that imports this graspga; ``options`` add or override."""
    return dict(
        stdin=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, errors="replace", env=_child_env(), **options
    )


def _child_env() -> dict[str, str]:
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(filter(None, [str(PACKAGE_PARENT), env.get("PYTHONPATH")]))
    return env


class _Availability:
    """Whether a planning service answers, from `graspga ping`, cached for PING_CACHE_S."""

    def __init__(self, command: list[str], domain: int, action_name: str):
        self.command, self.domain, self.action_name = command, domain, action_name
        self._lock = threading.Lock()
        self._answer: dict[str, Any] | None = None
        self._at = 0.0

    def get(self) -> dict[str, Any]:
        with self._lock:  # concurrent requests share one ping
            if self._answer is None or time.monotonic() - self._at >= PING_CACHE_S:
                self._answer = self._ping()
                self._at = time.monotonic()
            return self._answer

    def _ping(self) -> dict[str, Any]:
        answer = {"available": False, "domain": self.domain, "action_name": self.action_name, "servers": []}
        try:
            done = subprocess.run(self.command, **_child_io(stdout=subprocess.PIPE, timeout=PING_TIMEOUT_S))
        except (OSError, subprocess.TimeoutExpired) as error:
            return dict(answer, message=f"cannot ask for a planning service: {error}")
        if done.returncode == 0:
            try:
                servers = json.loads(done.stdout)["servers"]
            except (ValueError, KeyError, TypeError):
                servers = []
            return dict(answer, available=True, servers=servers, message="")
        if done.returncode == 3:
            return dict(
                answer,
                message=f"no grasp-planning server answers on DDS domain "
                f"{self.domain} ({self.action_name}); start one with "
                f"`graspga-server --domain {self.domain}`",
            )
        last = (done.stderr.strip().splitlines() or [""])[-1]
        return dict(
            answer, message=f"`{' '.join(self.command)}` failed with status " f"{done.returncode}: {last}".rstrip(": ")
        )


class _DomainWatch:
    """The live domain from a `graspga monitor --json` child: started by the first GET
    /api/domain, stopped when no one has asked for DOMAIN_IDLE_S, restarted if it failed (no
    sooner than DOMAIN_RETRY_S). The child prints a snapshot line {"servers", "goals"} whenever
    something changed."""

    def __init__(self, command: list[str], domain: int, action_name: str):
        self.command, self.domain, self.action_name = command, domain, action_name
        self._lock = threading.Lock()
        self._process: subprocess.Popen | None = None
        self._snapshot: dict[str, Any] = {"servers": [], "goals": []}
        self._stderr: collections.deque[str] = collections.deque(maxlen=5)
        self._asked = self._failed_at = 0.0
        self._closed = False

    def get(self) -> dict[str, Any]:
        with self._lock:
            self._asked = time.monotonic()
            if self._process is None and not self._closed and self._asked - self._failed_at >= DOMAIN_RETRY_S:
                self._start_locked()
            watching = self._process is not None and self._process.poll() is None
            message = "" if watching else ("; ".join(self._stderr) or "the domain watcher is not running")
            return {"watching": watching, "message": message, **self._snapshot}

    def _start_locked(self) -> None:
        self._snapshot = {"servers": [], "goals": []}
        try:
            process = subprocess.Popen(self.command, **_child_io(stdout=subprocess.PIPE, start_new_session=True))
        except OSError as error:
            self._stderr.append(f"cannot start '{self.command[0]}': {error}")
            self._failed_at = time.monotonic()
            return
        self._process = process
        threading.Thread(target=self._read, args=(process,), name="domain watch", daemon=True).start()
        threading.Thread(target=self._drain_stderr, args=(process,), daemon=True).start()

    def _read(self, process: subprocess.Popen) -> None:
        assert process.stdout is not None
        for line in process.stdout:
            try:
                snapshot = json.loads(line)
            except ValueError:
                continue
            with self._lock:
                if self._process is process:
                    self._snapshot = {"servers": snapshot.get("servers", []), "goals": snapshot.get("goals", [])}
                idle = time.monotonic() - self._asked > DOMAIN_IDLE_S
            if idle:
                _interrupt(process)
        process.wait()
        with self._lock:
            if self._process is process:
                self._process = None
                if process.returncode not in (0, -signal.SIGINT):
                    self._failed_at = time.monotonic()
                    self._stderr.append(f"`graspga monitor` exited with status {process.returncode}")

    def _drain_stderr(self, process: subprocess.Popen) -> None:
        assert process.stderr is not None
        for line in process.stderr:
            if line.strip() and not line.startswith("monitoring "):
                with self._lock:
                    self._stderr.append(line.strip())

    def close(self) -> None:
        with self._lock:
            self._closed = True
            process = self._process
        if process is not None and process.poll() is None:
            _interrupt(process)
            try:
                process.wait(CANCEL_GRACE_S)
            except subprocess.TimeoutExpired:
                process.kill()
                process.wait()


class _Surfaces:
    """Object surfaces by source (``builtin:duck``, ``mesh:PATH``), the last few kept: a mesh is
    read by assimp in a child process, which takes tens of milliseconds."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._cache: collections.OrderedDict[str, dict[str, Any]] = collections.OrderedDict()

    def get(self, source: str) -> dict[str, Any]:
        with self._lock:
            if source in self._cache:
                self._cache.move_to_end(source)
                return self._cache[source]
        answer = self._load(source)
        with self._lock:
            self._cache[source] = answer
            while len(self._cache) > SURFACE_CACHE:
                self._cache.popitem(last=False)
        return answer

    @staticmethod
    def _load(source: str) -> dict[str, Any]:
        empty = {"vertex_count": 0, "face_count": 0, "vertices": [], "faces": []}
        try:
            surface = _native.object_surface(source)
        except (ValueError, RuntimeError) as error:
            return {"kind": "unavailable", **empty, "message": f"the surface cannot be read: {error}"}
        if surface is None:
            return {"kind": "points", **empty, "message": "a point set: it has no surface"}
        faces = len(surface["faces"])
        if faces > MAX_SURFACE_FACES:
            return {
                "kind": "unavailable",
                **empty,
                "message": f"the surface has {faces} faces, more than the viewer draws ({MAX_SURFACE_FACES})",
            }
        return {
            "kind": "mesh",
            "vertex_count": len(surface["vertices"]),
            "face_count": faces,
            "vertices": surface["vertices"].ravel().tolist(),
            "faces": surface["faces"].ravel().tolist(),
        }


# -- HTTP -------------------------------------------------------------------------------------
class GraspgaHTTPServer(ThreadingHTTPServer):
    """The HTTP server with its database, viewer root, launcher and availability cache."""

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
    ):
        self.limits = limits
        self.connection_slots = threading.BoundedSemaphore(limits.max_connections)
        self.stream_slots = threading.BoundedSemaphore(min(limits.max_event_streams, limits.max_connections - 1))
        self.store = _Store(db_path)
        try:
            super().__init__(address, _Handler)
        except BaseException:
            self.store.close()
            raise
        self.web_root = web_root.resolve()
        self.launcher = _Launcher(plan_command, db_path, domain, action_name, security_args)
        self.availability = _Availability(
            [
                *plan_command,
                "ping",
                "--json",
                "--domain",
                str(domain),
                "--action-name",
                action_name,
                "--server-timeout",
                "1",
                *security_args,
            ],
            domain,
            action_name,
        )
        self.objects = ObjectStore(data_dir if data_dir is not None else default_data_dir(db_path))
        self.surfaces = _Surfaces()
        dds = ["--domain", str(domain), "--action-name", action_name, *security_args]
        self.domain_watch = _DomainWatch([*plan_command, "monitor", "--json", *dds], domain, action_name)
        self.closing = threading.Event()
        self.loopback = _is_loopback(address[0])

    def process_request(self, request: Any, client_address: Any) -> None:
        """A thread for the connection if a slot is free; else a 503 from this thread."""
        if not self.connection_slots.acquire(blocking=False):
            try:
                request.settimeout(1.0)
                body = _dumps({"error": f"too many connections (at most {self.limits.max_connections}); retry"})
                request.sendall(
                    (
                        "HTTP/1.0 503 Service Unavailable\r\nContent-Type: application/json\r\n"
                        f"Retry-After: 1\r\nContent-Length: {len(body)}\r\nConnection: close\r\n\r\n{body}"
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


def _is_loopback(host: str) -> bool:
    if host == "localhost":
        return True
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return False


_RUN = r"/api/runs/([^/]+)"
_ROUTES: list[tuple[str, re.Pattern[str], str]] = [
    ("GET", re.compile(r"/api/runs"), "_list_runs"),
    ("POST", re.compile(r"/api/runs"), "_start_run"),
    ("GET", re.compile(_RUN), "_run_record"),
    ("GET", re.compile(_RUN + "/points"), "_run_points"),
    ("GET", re.compile(_RUN + "/events"), "_run_events"),
    ("GET", re.compile(_RUN + "/surface"), "_run_surface"),
    ("GET", re.compile(_RUN + "/export"), "_run_export"),
    ("POST", re.compile(_RUN + "/cancel"), "_cancel_run"),
    ("GET", re.compile(r"/api/objects"), "_list_objects"),
    ("POST", re.compile(r"/api/objects"), "_upload_object"),
    ("GET", re.compile(r"/api/server"), "_server_status"),
    ("GET", re.compile(r"/api/domain"), "_domain"),
    ("GET", re.compile(r"/api/schema"), "_schema"),
    ("GET", re.compile(r"/api/goals/([^/]+)"), "_goal_status"),
    ("POST", re.compile(r"/api/goals/([^/]+)/cancel"), "_cancel_goal"),
]


class _Handler(BaseHTTPRequestHandler):
    server: GraspgaHTTPServer
    server_version = "graspga-serve"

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
        body = _dumps({"error": message or short}).encode()
        self.send_response(code, short)
        self.send_header("Content-Type", "application/json; charset=utf-8")
        self.send_header("Content-Length", str(len(body)))
        self.send_header("Connection", "close")
        self.end_headers()
        if self.command != "HEAD" and code >= 200 and code not in (204, 304):
            self.wfile.write(body)

    def do_GET(self) -> None:
        self._handle("GET")

    def do_POST(self) -> None:
        self._handle("POST")

    def _handle(self, method: str) -> None:
        self._body_read = False
        try:
            self._check_host()
            target = urlsplit(self.path)
            if not target.path.startswith("/"):
                raise RequestError(HTTPStatus.BAD_REQUEST, "the request path must start with '/'")
            if target.path == "/api" or target.path.startswith("/api/"):
                self.query = parse_qs(target.query, keep_blank_values=True)
                self._api(method, target.path)
            elif method == "GET":
                self._static(target.path)
            else:
                raise RequestError(
                    HTTPStatus.METHOD_NOT_ALLOWED, f"{method} {target.path}: only " "GET is allowed outside /api"
                )
        except RequestError as error:
            if not self._body_read and self.headers.get("Content-Length", "0").strip() not in ("", "0"):
                self.close_connection = True  # its unread body must not be taken for the next request
            self._send_json({"error": error.message, **error.extra}, error.status)
        except (BrokenPipeError, ConnectionResetError, TimeoutError):
            self.close_connection = True

    def _check_host(self) -> None:
        """On loopback, refuse other host names: a page from elsewhere that rebinds its DNS name to
        127.0.0.1 must not read runs or start them."""
        if not self.server.loopback:
            return
        host = (self.headers.get("Host") or "").strip()
        name = urlsplit("//" + host).hostname or ""
        if name != "localhost" and not _is_loopback(name):
            raise RequestError(
                HTTPStatus.FORBIDDEN, f"unexpected Host '{host}': this server " "answers on loopback names only"
            )

    def _api(self, method: str, path: str) -> None:
        allowed = []
        for route_method, pattern, handler in _ROUTES:
            match = pattern.fullmatch(path)
            if match:
                if route_method == method:
                    getattr(self, handler)(*match.groups())
                    return
                allowed.append(route_method)
        if allowed:
            raise RequestError(HTTPStatus.METHOD_NOT_ALLOWED, f"{method} {path}: use " f"{' or '.join(allowed)}")
        raise RequestError(HTTPStatus.NOT_FOUND, f"no API endpoint {method} {path}")

    # -- reading runs -------------------------------------------------------------------
    @staticmethod
    def _run_id(text: str) -> int:
        if not text.isascii() or not text.isdigit():
            raise RequestError(HTTPStatus.NOT_FOUND, f"no run {unquote(text)}")
        return int(text)

    def _list_runs(self) -> None:
        self._send_json(self.server.store.read(lambda r: r.list_runs()))

    def _run_record(self, run: str) -> None:
        run_id = self._run_id(run)
        self.server.store.run(run_id)
        self._send_json(self.server.store.read(lambda r: r.run_record(run_id)))

    def _run_points(self, run: str) -> None:
        run_id = self._run_id(run)
        self.server.store.run(run_id)
        positions, normals = self.server.store.read(lambda r: r.points(run_id))
        self._send_json(
            {
                "count": len(positions),
                "positions": positions.ravel().tolist(),
                "normals": None if normals is None else normals.ravel().tolist(),
            }
        )

    def _run_surface(self, run: str) -> None:
        row = self.server.store.run(self._run_id(run))
        self._send_json(self.server.surfaces.get(row["object_source"] or ""))

    def _run_export(self, run: str) -> None:
        run_id = self._run_id(run)
        self.server.store.run(run_id)
        fmt = self._query_value("format", "json")
        if fmt not in EXPORT_FORMATS:
            raise RequestError(
                HTTPStatus.BAD_REQUEST,
                f"format: expected one of {', '.join(EXPORT_FORMATS)}, got {json.dumps(fmt)}",
                field="format",
            )
        record = self.server.store.read(lambda r: r.run_record(run_id))
        try:
            body = export(record, fmt).encode()  # what `graspga export` prints, byte for byte
        except ExportError as error:
            raise RequestError(HTTPStatus.CONFLICT, str(error)) from None
        types = {
            "json": "application/json",
            "csv": "text/csv",
            "ply": "application/octet-stream",
            "yaml": "application/yaml",
        }
        self.send_response(HTTPStatus.OK)
        self.send_header("Content-Type", types[fmt] + ("" if fmt == "ply" else "; charset=utf-8"))
        self.send_header("Content-Length", str(len(body)))
        self.send_header("Content-Disposition", f'attachment; filename="graspga-run-{run_id}.{fmt}"')
        self.send_header("Cache-Control", "no-store")
        self.send_header("X-Content-Type-Options", "nosniff")
        self.end_headers()
        self.wfile.write(body)

    def _query_value(self, name: str, default: str) -> str:
        values = self.query.get(name, [])
        if len(values) > 1:
            raise RequestError(HTTPStatus.BAD_REQUEST, f"{name}: given {len(values)} times", field=name)
        return values[0] if values else default

    # -- uploaded objects ---------------------------------------------------------------
    def _list_objects(self) -> None:
        objects = self.server.objects
        self._send_json(
            {
                "builtin": list(OBJECTS),
                "uploaded": self.server.store.read(objects.list),
                "max_upload_bytes": self.server.limits.max_upload_bytes,
                "extensions": list(EXTENSIONS),
            }
        )

    def _upload_object(self) -> None:
        self._check_origin()
        file_name = self._query_value("name", "")
        if not file_name.strip():
            raise RequestError(
                HTTPStatus.BAD_REQUEST, "name: required (the file's name, e.g. ?name=bunny.obj)", field="name"
            )
        if "\x00" in file_name or len(file_name) > 255:
            raise RequestError(HTTPStatus.BAD_REQUEST, "name: at most 255 characters and no NUL", field="name")
        try:
            objects_extension(file_name)
        except UploadError as error:
            self.close_connection = True  # the body is not read
            raise RequestError(HTTPStatus.UNSUPPORTED_MEDIA_TYPE, str(error), field="file") from None
        data = self._read_body(self.server.limits.max_upload_bytes, "the file", "the upload limit of ")
        try:
            entry, new = self.server.objects.save(self.server.store.read, file_name, data)
        except UploadError as error:
            raise RequestError(HTTPStatus.BAD_REQUEST, str(error), field="file") from None
        except OSError as error:
            raise RequestError(
                HTTPStatus.INTERNAL_SERVER_ERROR, f"cannot store {file_name}: {error.strerror or error}"
            ) from None
        self._send_json(entry, HTTPStatus.CREATED if new else HTTPStatus.OK)

    def _read_body(self, limit: int, what: str, limit_name: str = "") -> bytes:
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

    # -- the live domain ----------------------------------------------------------------
    def _domain(self) -> None:
        """The monitor's servers and goals in flight, with every goal started here that is still
        running (from the run database, so it is there before the monitor sees it)."""
        watch = self.server.domain_watch
        snapshot = watch.get()
        goals = {g["goal_id"]: dict(g, started_here=False, run_id=None) for g in snapshot["goals"]}
        for launch in self.server.launcher.running():
            goal = goals.setdefault(
                launch.goal_id,
                {
                    "goal_id": launch.goal_id,
                    "object": "",
                    "method": "",
                    "status": "accepted",
                    "generation": -1,
                    "generations": 0,
                    "best_epsilon": 0.0,
                    "unique": 0,
                    "server": "",
                },
            )
            goal["started_here"] = True
            goal["run_id"] = None
            row = self.server.store.read(lambda r: r.find_goal_run(launch.goal_id))
            if row is not None:
                goal["run_id"] = row["id"]
                goal["object"] = goal["object"] or row["object_name"]
                goal["method"] = goal["method"] or row["method"]
                goal["generations"] = goal["generations"] or row["generations"] or 0
                last = self.server.store.read(lambda r: r.last_generation(row["id"]))
                if last is not None and last["generation"] > goal["generation"]:
                    goal.update(
                        generation=last["generation"],
                        best_epsilon=last["best_epsilon"],
                        unique=last["unique_force_closure"],
                    )
                if goal["status"] == "accepted" and last is not None:
                    goal["status"] = "executing"
        in_flight = [g for g in goals.values() if g["status"] in ("accepted", "executing", "canceling", "unknown")]
        self._send_json(
            {
                "domain": watch.domain,
                "action_name": watch.action_name,
                "watching": snapshot["watching"],
                "message": snapshot["message"],
                "servers": snapshot["servers"],
                "goals": in_flight,
            }
        )

    def _cancel_goal(self, goal_id: str) -> None:
        self._check_origin()
        launch = self.server.launcher.get(goal_id)
        if launch is None:
            raise RequestError(
                HTTPStatus.CONFLICT,
                f"goal {unquote(goal_id)} was not started by this viewer; cancel it where it was started",
            )
        if not launch.running:
            raise RequestError(HTTPStatus.CONFLICT, f"goal {goal_id} has already ended")
        _interrupt(launch.process)
        row = self.server.store.read(lambda r: r.find_goal_run(goal_id))
        self._send_json({"goal_id": goal_id, "run_id": None if row is None else row["id"]}, HTTPStatus.ACCEPTED)

    def _run_events(self, run: str) -> None:
        """Server-sent events: every generation (id = its number, so a reconnecting EventSource
        resumes after Last-Event-ID) and a `status` event with the run row whenever it changes.
        The stream ends with the status that is no longer `running`, after every generation."""
        store = self.server.store
        run_id = self._run_id(run)
        store.run(run_id)  # 404 for a run that does not exist
        if not self.server.stream_slots.acquire(blocking=False):
            raise RequestError(
                HTTPStatus.SERVICE_UNAVAILABLE,
                f"too many open event streams (at most {self.server.limits.max_event_streams}); retry later",
            )
        try:
            self._stream_events(store, run_id)
        finally:
            self.server.stream_slots.release()

    def _stream_events(self, store: "_Store", run_id: int) -> None:
        last_id = self.headers.get("Last-Event-ID", "")
        sent = int(last_id) if last_id.isascii() and last_id.isdigit() else -1
        self.send_response(HTTPStatus.OK)
        self.send_header("Content-Type", "text/event-stream; charset=utf-8")
        self.send_header("Cache-Control", "no-store")
        self.end_headers()
        self.close_connection = True
        self.wfile.write(b"retry: 2000\n\n")
        last_row: dict[str, Any] | None = None
        quiet_since = time.monotonic()
        while True:
            try:
                # The row first: once it says finished, the generations read after it are all.
                row = store.read(lambda r: r.get_run(run_id))
                generations = store.read(lambda r: r.generations(run_id))
            except RecorderError:
                return  # the run was deleted, or the server is closing
            finished = row["status"] != "running"
            if row != last_row and not finished:
                self._send_event("status", row)
                last_row = row
                quiet_since = time.monotonic()
            for generation in generations:
                if generation["generation"] > sent:
                    self._send_event("generation", generation, event_id=generation["generation"])
                    sent = generation["generation"]
                    quiet_since = time.monotonic()
            if finished:  # the final status comes after every generation
                self._send_event("status", row)
                return
            if time.monotonic() - quiet_since > KEEPALIVE_S:
                self.wfile.write(b": keepalive\n\n")
                quiet_since = time.monotonic()
            if self.server.closing.wait(POLL_INTERVAL_S):
                return

    def _send_event(self, name: str, data: Any, event_id: int | None = None) -> None:
        text = f"event: {name}\n" + (f"id: {event_id}\n" if event_id is not None else "")
        self.wfile.write((text + f"data: {_dumps(data)}\n\n").encode())

    # -- starting and canceling runs ----------------------------------------------------------
    def _schema(self) -> None:
        self._send_json(plan_schema())

    def _server_status(self) -> None:
        self._send_json(self.server.availability.get())

    def _start_run(self) -> None:
        self._check_origin()
        content_type = self.headers.get("Content-Type", "").split(";")[0].strip().lower()
        if content_type != "application/json":
            raise RequestError(HTTPStatus.UNSUPPORTED_MEDIA_TYPE, "POST /api/runs takes Content-Type: application/json")
        data = self._read_body(self.server.limits.max_body_bytes, "the request body")
        try:
            body = json.loads(data or b"null")
        except (ValueError, UnicodeDecodeError) as error:
            raise RequestError(HTTPStatus.BAD_REQUEST, f"the request body is not JSON: {error}") from None
        objects, store = self.server.objects, self.server.store
        params = validate_plan_request(body, lambda name: store.read(lambda r: objects.resolve(r, name)))
        goal_id = self.server.launcher.start(params)
        self._send_json({"goal_id": goal_id}, HTTPStatus.ACCEPTED)

    def _cancel_run(self, run: str) -> None:
        self._check_origin()
        run_id = self._run_id(run)
        row = self.server.store.run(run_id)
        if row["status"] != "running":
            raise RequestError(HTTPStatus.CONFLICT, f"run {run_id} is not running ({row['status']})")
        launch = self.server.launcher.get(row["goal_id"])
        if launch is None:
            raise RequestError(
                HTTPStatus.CONFLICT, f"run {run_id} was not started by this server; " "cancel it where it was started"
            )
        if not launch.running:
            raise RequestError(HTTPStatus.CONFLICT, f"run {run_id}'s planner has already exited")
        _interrupt(launch.process)
        self._send_json({"run_id": run_id, "goal_id": row["goal_id"]}, HTTPStatus.ACCEPTED)

    def _goal_status(self, goal_id: str) -> None:
        launch = self.server.launcher.get(goal_id)
        if launch is None:
            raise RequestError(HTTPStatus.NOT_FOUND, f"no goal {unquote(goal_id)} started by this server")
        try:
            run_id = self.server.store.read(lambda r: r.find_run(goal_id))
        except RecorderError:
            run_id = None
        self._send_json(
            {
                "goal_id": goal_id,
                "running": launch.running,
                "returncode": launch.process.returncode,
                "stderr": "\n".join(launch.stderr),
                "run_id": run_id,
            }
        )

    def _check_origin(self) -> None:
        """Browsers send Origin on cross-site POSTs: only this server's own page may start runs."""
        origin = self.headers.get("Origin")
        if origin is not None and urlsplit(origin).netloc != self.headers.get("Host", ""):
            raise RequestError(HTTPStatus.FORBIDDEN, f"POST from origin '{origin}' refused")

    # -- static files -------------------------------------------------------------------
    def _static(self, raw_path: str) -> None:
        """A file of the built viewer. Paths are decoded once; `..`, backslashes, NUL and a leading
        `//` are refused outright, and what is left must resolve (symlinks followed) inside the
        web root."""
        root = self.server.web_root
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
        self.send_response(HTTPStatus.OK)
        self.send_header("Content-Type", content_type)
        self.send_header("Content-Length", str(len(body)))
        self.send_header("Cache-Control", "no-cache")
        self.send_header("X-Content-Type-Options", "nosniff")
        self.end_headers()
        self.wfile.write(body)

    # -- plumbing ----------------------------------------------------------------------
    def _send_json(self, data: Any, status: HTTPStatus = HTTPStatus.OK) -> None:
        body = _dumps(data).encode()
        self.send_response(status)
        self.send_header("Content-Type", "application/json; charset=utf-8")
        self.send_header("Content-Length", str(len(body)))
        self.send_header("Cache-Control", "no-store")
        self.send_header("X-Content-Type-Options", "nosniff")
        if status == HTTPStatus.SERVICE_UNAVAILABLE:
            self.send_header("Retry-After", "1")
        self.end_headers()
        self.wfile.write(body)

    def log_request(self, code: int | str = "-", size: int | str = "-") -> None:
        if isinstance(code, int) and code >= 400:  # the page polls: log only what went wrong
            super().log_request(code, size)


def _dumps(data: Any) -> str:
    return json.dumps(data, separators=(",", ":"), allow_nan=False)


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
    httpd = GraspgaHTTPServer((host, port), db, root, domain, action_name, command, security_args, limits, objects)
    _resume_in_background(httpd, db, domain, action_name)
    bound_host, bound_port = httpd.server_address[:2]
    shown = f"[{bound_host}]" if ":" in str(bound_host) else bound_host
    return httpd, f"http://{shown}:{bound_port}/"


def _resume_in_background(httpd: "GraspgaHTTPServer", db_path: Any, domain: int, action_name: str) -> None:
    """Runs left `interrupted` whose results a server still holds are recorded complete, as
    `graspga runs --resume` does, by a child process (this one keeps no DDS entities)."""
    command = [*httpd.launcher.plan_command, "runs", "--resume", "--limit", "1", "--db", str(db_path)]
    command += ["--domain", str(domain), "--action-name", action_name, *httpd.launcher.security_args]
    try:
        child = subprocess.Popen(
            command, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=_child_env()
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
