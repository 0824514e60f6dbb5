"""The runs: GET /api/runs and one run's record, points, surface, export and live events;
POST /api/runs starts one (a `graspga plan` child) and POST /api/runs/<id>/cancel cancels it;
GET /api/goals/<goal_id> and POST /api/goals/<goal_id>/cancel, the same by the goal id of a run
started here."""

from __future__ import annotations

import json
import time
from http import HTTPStatus
from typing import Any
from urllib.parse import unquote

from ..errors import RecorderError
from ..export import FORMATS as EXPORT_FORMATS
from ..export import ExportError, export
from .children import interrupt
from .common import RequestError, dumps
from .limits import EVENT_RETRY_MS, KEEPALIVE_S, POLL_INTERVAL_S
from .request import ApiRequestHandler
from .routes_schema import validate_plan_request
from .store import Store


# -- reading runs ---------------------------------------------------------------------------
def list_runs(request: ApiRequestHandler) -> None:
    request.send_json(request.server.store.read(lambda r: r.list_runs()))


def run_record(request: ApiRequestHandler, run: str) -> None:
    run_id = request.parse_run_id(run)
    request.server.store.run(run_id)
    request.send_json(request.server.store.read(lambda r: r.run_record(run_id)))


def run_points(request: ApiRequestHandler, run: str) -> None:
    run_id = request.parse_run_id(run)
    request.server.store.run(run_id)
    positions, normals = request.server.store.read(lambda r: r.points(run_id))
    request.send_json(
        {
            "count": len(positions),
            "positions": positions.ravel().tolist(),
            "normals": None if normals is None else normals.ravel().tolist(),
        }
    )


def run_surface(request: ApiRequestHandler, run: str) -> None:
    row = request.server.store.run(request.parse_run_id(run))
    request.send_json(request.server.surfaces.get(row["object_source"] or ""))


def run_export(request: ApiRequestHandler, run: str) -> None:
    run_id = request.parse_run_id(run)
    request.server.store.run(run_id)
    fmt = request.query_value("format", "json")
    if fmt not in EXPORT_FORMATS:
        raise RequestError(
            HTTPStatus.BAD_REQUEST,
            f"format: expected one of {', '.join(EXPORT_FORMATS)}, got {json.dumps(fmt)}",
            field="format",
        )
    record = request.server.store.read(lambda r: r.run_record(run_id))
    points = request.server.store.read(lambda r: r.points(run_id)) if fmt == "mcap" else None
    try:
        data = export(record, fmt, points)  # what `graspga export` prints, byte for byte
    except ExportError as error:
        raise RequestError(HTTPStatus.CONFLICT, str(error)) from None
    body = data if isinstance(data, bytes) else data.encode()
    types = {
        "json": "application/json",
        "csv": "text/csv",
        "ply": "application/octet-stream",
        "yaml": "application/yaml",
        "mcap": "application/octet-stream",
    }
    request.send_response(HTTPStatus.OK)
    binary = fmt in ("ply", "mcap")
    request.send_header("Content-Type", types[fmt] + ("" if binary else "; charset=utf-8"))
    request.send_header("Content-Length", str(len(body)))
    request.send_header("Content-Disposition", f'attachment; filename="graspga-run-{run_id}.{fmt}"')
    request.send_header("Cache-Control", "no-store")
    request.send_header("X-Content-Type-Options", "nosniff")
    request.end_headers()
    request.wfile.write(body)


# -- the event stream -----------------------------------------------------------------------
def run_events(request: ApiRequestHandler, run: str) -> None:
    """Server-sent events: every generation (id = its number, so a reconnecting EventSource
    resumes after Last-Event-ID) and a `status` event with the run row whenever it changes.
    The stream ends with the status that is no longer `running`, after every generation."""
    store = request.server.store
    run_id = request.parse_run_id(run)
    store.run(run_id)  # 404 for a run that does not exist
    if not request.server.stream_slots.acquire(blocking=False):
        raise RequestError(
            HTTPStatus.SERVICE_UNAVAILABLE,
            f"too many open event streams (at most {request.server.limits.max_event_streams}); retry later",
        )
    try:
        stream_events(request, store, run_id)
    finally:
        request.server.stream_slots.release()


def stream_events(request: ApiRequestHandler, store: Store, run_id: int) -> None:
    last_id = request.headers.get("Last-Event-ID", "")
    sent = int(last_id) if last_id.isascii() and last_id.isdigit() else -1
    request.send_response(HTTPStatus.OK)
    request.send_header("Content-Type", "text/event-stream; charset=utf-8")
    request.send_header("Cache-Control", "no-store")
    request.end_headers()
    request.close_connection = True
    request.wfile.write(f"retry: {EVENT_RETRY_MS}\n\n".encode())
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
            send_event(request, "status", row)
            last_row = row
            quiet_since = time.monotonic()
        for generation in generations:
            if generation["generation"] > sent:
                send_event(request, "generation", generation, event_id=generation["generation"])
                sent = generation["generation"]
                quiet_since = time.monotonic()
        if finished:  # the final status comes after every generation
            send_event(request, "status", row)
            return
        if time.monotonic() - quiet_since > KEEPALIVE_S:
            request.wfile.write(b": keepalive\n\n")
            quiet_since = time.monotonic()
        if request.server.closing.wait(POLL_INTERVAL_S):
            return


def send_event(request: ApiRequestHandler, name: str, data: Any, event_id: int | None = None) -> None:
    text = f"event: {name}\n" + (f"id: {event_id}\n" if event_id is not None else "")
    request.wfile.write((text + f"data: {dumps(data)}\n\n").encode())


# -- starting and canceling runs, and the goals started here --------------------------------
def start_run(request: ApiRequestHandler) -> None:
    request.check_origin()
    content_type = request.headers.get("Content-Type", "").split(";")[0].strip().lower()
    if content_type != "application/json":
        raise RequestError(HTTPStatus.UNSUPPORTED_MEDIA_TYPE, "POST /api/runs takes Content-Type: application/json")
    data = request.read_body(request.server.limits.max_body_bytes, "the request body")
    try:
        body = json.loads(data or b"null")
    except (ValueError, UnicodeDecodeError) as error:
        raise RequestError(HTTPStatus.BAD_REQUEST, f"the request body is not JSON: {error}") from None
    objects, store = request.server.objects, request.server.store
    params = validate_plan_request(body, lambda name: store.read(lambda r: objects.resolve(r, name)))
    goal_id = request.server.launcher.start(params)
    request.send_json({"goal_id": goal_id}, HTTPStatus.ACCEPTED)


def cancel_run(request: ApiRequestHandler, run: str) -> None:
    request.check_origin()
    run_id = request.parse_run_id(run)
    row = request.server.store.run(run_id)
    if row["status"] != "running":
        raise RequestError(HTTPStatus.CONFLICT, f"run {run_id} is not running ({row['status']})")
    launch = request.server.launcher.get(row["goal_id"])
    if launch is None:
        raise RequestError(
            HTTPStatus.CONFLICT, f"run {run_id} was not started by this server; " "cancel it where it was started"
        )
    if not launch.running:
        raise RequestError(HTTPStatus.CONFLICT, f"run {run_id}'s planner has already exited")
    interrupt(launch.process)
    request.send_json({"run_id": run_id, "goal_id": row["goal_id"]}, HTTPStatus.ACCEPTED)


def goal_status(request: ApiRequestHandler, goal_id: str) -> None:
    launch = request.server.launcher.get(goal_id)
    if launch is None:
        raise RequestError(HTTPStatus.NOT_FOUND, f"no goal {unquote(goal_id)} started by this server")
    try:
        run_id = request.server.store.read(lambda r: r.find_run(goal_id))
    except RecorderError:
        run_id = None
    request.send_json(
        {
            "goal_id": goal_id,
            "running": launch.running,
            "returncode": launch.process.returncode,
            "stderr": "\n".join(launch.stderr),
            "run_id": run_id,
        }
    )


def cancel_goal(request: ApiRequestHandler, goal_id: str) -> None:
    request.check_origin()
    launch = request.server.launcher.get(goal_id)
    if launch is None:
        raise RequestError(
            HTTPStatus.CONFLICT,
            f"goal {unquote(goal_id)} was not started by this viewer; cancel it where it was started",
        )
    if not launch.running:
        raise RequestError(HTTPStatus.CONFLICT, f"goal {goal_id} has already ended")
    interrupt(launch.process)
    row = request.server.store.read(lambda r: r.find_goal_run(goal_id))
    request.send_json({"goal_id": goal_id, "run_id": None if row is None else row["id"]}, HTTPStatus.ACCEPTED)
