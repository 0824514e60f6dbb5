"""The request fields: GET /api/schema, and the check of a POST /api/runs body against them
(the same table as every front end's, graspga.fields)."""

from __future__ import annotations

import json
from http import HTTPStatus
from typing import Any, Callable

from .. import _native, fields
from .common import RequestError
from .objects import REFERENCE_PREFIX
from .request import ApiRequestHandler

#: The built-in objects a run may name.
OBJECTS = tuple(_native.builtin_objects())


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


def schema(request: ApiRequestHandler) -> None:
    request.send_json(plan_schema())
