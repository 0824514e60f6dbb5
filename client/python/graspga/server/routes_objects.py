"""Uploaded objects: GET /api/objects lists them (and the built-in ones), POST /api/objects
stores one (graspga.server.objects checks and keeps it)."""

from __future__ import annotations

from http import HTTPStatus

from .common import RequestError
from .limits import MAX_UPLOAD_NAME_CHARS
from .objects import EXTENSIONS, UploadError
from .objects import extension_of as objects_extension
from .request import ApiRequestHandler
from .routes_schema import OBJECTS


def list_objects(request: ApiRequestHandler) -> None:
    objects = request.server.objects
    request.send_json(
        {
            "builtin": list(OBJECTS),
            "uploaded": request.server.store.read(objects.list),
            "max_upload_bytes": request.server.limits.max_upload_bytes,
            "extensions": list(EXTENSIONS),
        }
    )


def upload_object(request: ApiRequestHandler) -> None:
    request.check_origin()
    file_name = request.query_value("name", "")
    if not file_name.strip():
        raise RequestError(
            HTTPStatus.BAD_REQUEST, "name: required (the file's name, e.g. ?name=bunny.obj)", field="name"
        )
    if "\x00" in file_name or len(file_name) > MAX_UPLOAD_NAME_CHARS:
        raise RequestError(
            HTTPStatus.BAD_REQUEST, f"name: at most {MAX_UPLOAD_NAME_CHARS} characters and no NUL", field="name"
        )
    try:
        objects_extension(file_name)
    except UploadError as error:
        request.close_connection = True  # the body is not read
        raise RequestError(HTTPStatus.UNSUPPORTED_MEDIA_TYPE, str(error), field="file") from None
    data = request.read_body(request.server.limits.max_upload_bytes, "the file", "the upload limit of ")
    try:
        entry, new = request.server.objects.save(request.server.store.read, file_name, data)
    except UploadError as error:
        raise RequestError(HTTPStatus.BAD_REQUEST, str(error), field="file") from None
    except OSError as error:
        raise RequestError(
            HTTPStatus.INTERNAL_SERVER_ERROR, f"cannot store {file_name}: {error.strerror or error}"
        ) from None
    request.send_json(entry, HTTPStatus.CREATED if new else HTTPStatus.OK)
