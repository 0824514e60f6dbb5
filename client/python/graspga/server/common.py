"""What every part of `graspga serve` shares: the API's refusal (RequestError), its JSON encoding
and what counts as a loopback host."""

from __future__ import annotations

import ipaddress
import json
from http import HTTPStatus
from typing import Any


class RequestError(Exception):
    """A request the API refuses; becomes {"error": message} with ``status``."""

    def __init__(self, status: HTTPStatus, message: str, **extra: Any):
        super().__init__(message)
        self.status, self.message, self.extra = status, message, extra


def dumps(data: Any) -> str:
    """The API's JSON: compact, strict (no NaN or infinity)."""
    return json.dumps(data, separators=(",", ":"), allow_nan=False)


def is_loopback(host: str) -> bool:
    """Whether ``host`` (a bound address or a Host header's name) is localhost or a loopback IP."""
    if host == "localhost":
        return True
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return False
