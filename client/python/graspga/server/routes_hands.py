"""The bundled hands (docs/hands.md): GET /api/hands/<name>, which the viewer draws a grasp's
hand from."""

from __future__ import annotations

from http import HTTPStatus

from .. import _native
from .common import RequestError
from .request import ApiRequestHandler

#: The hands a run on a server may name: only these are served (no file is read for a client).
HANDS = tuple(_native.bundled_hands())


def hand(request: ApiRequestHandler, name: str) -> None:
    """{"name", "palm", "urdf", "joint_names", "fingers", "tips"} of a bundled hand; 404 for another."""
    if name not in HANDS:
        raise RequestError(HTTPStatus.NOT_FOUND, f"no bundled hand '{name}' ({' or '.join(HANDS)})")
    request.send_json(_native.hand_model(name))
