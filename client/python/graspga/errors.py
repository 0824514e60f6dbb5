"""The exceptions graspga raises on purpose, and the exit codes of the ``graspga`` command line.

Every other module of the package may import this one; it imports none of them but the
extension, whose three exceptions (raised by the C++ client) are re-exported here. The
modules that raised these exceptions before they were gathered here (``graspga.client``,
``graspga.recorder``, ``graspga.export``, ``graspga.batch``) still export them by their names.
"""

from __future__ import annotations

import sys

from ._native import ResultTimeout, SecurityError, ServerLost

__all__ = [
    "EXIT_OK",
    "EXIT_FAILURE",
    "EXIT_USAGE",
    "EXIT_NO_SERVER",
    "EXIT_REJECTED",
    "EXIT_CANCELED",
    "EXIT_ABORTED",
    "EXIT_TIMEOUT",
    "STATUS_EXIT",
    "fail",
    "GraspgaError",
    "ServerNotFound",
    "GoalRejected",
    "ServerLost",
    "ResultTimeout",
    "SecurityError",
    "RecorderError",
    "ExportError",
    "BatchUsageError",
]

# -- exit codes of the command line -------------------------------------------------------------
EXIT_OK, EXIT_FAILURE, EXIT_USAGE, EXIT_NO_SERVER, EXIT_REJECTED, EXIT_CANCELED, EXIT_ABORTED, EXIT_TIMEOUT = range(8)
STATUS_EXIT = {"succeeded": EXIT_OK, "canceled": EXIT_CANCELED, "aborted": EXIT_ABORTED}


def fail(message: str, code: int = EXIT_FAILURE) -> int:
    """Prints ``graspga: message`` on standard error and returns ``code``, the exit code."""
    print(f"graspga: {message}", file=sys.stderr)
    return code


# -- the DDS client ----------------------------------------------------------------------------
class GraspgaError(Exception):
    """Base of the errors graspga raises on purpose."""


class ServerNotFound(GraspgaError):
    """No graspga server answered on the domain and action name."""


class GoalRejected(GraspgaError):
    """The server rejected the goal; the message is its reason."""


# -- the run database, exports and batches -----------------------------------------------------
class RecorderError(Exception):
    """A database that cannot be opened or a run that does not exist."""


class ExportError(Exception):
    """A record that cannot be written in the format asked for."""


class BatchUsageError(Exception):
    """A batch that cannot start: a bad directory, manifest or flag (exit status 2)."""
