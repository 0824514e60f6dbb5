"""Servers of graspga: `graspga serve`, the web viewer and its JSON API over the run database."""

from .http import make_server, serve
from .limits import HttpLimits
from .routes_schema import validate_plan_request

__all__ = ["HttpLimits", "make_server", "serve", "validate_plan_request"]
