"""Every limit of `graspga serve`'s HTTP API in one place: sizes, counts, intervals and timeouts.

The ones a caller may change per server are the fields of :class:`HttpLimits` (given to
``make_server``); the others are fixed. Past a limit the API answers 413 (a body), 429 (runs
started here), 503 with Retry-After (a connection or an event stream too many), or closes a
stalled connection.
"""

from __future__ import annotations

import dataclasses

# -- request bodies -----------------------------------------------------------------------------
MAX_BODY_BYTES = 64 * 1024  # a JSON request body (POST /api/runs); past it: 413
MAX_UPLOAD_BYTES = 64 * 1024 * 1024  # an uploaded object file (POST /api/objects); past it: 413
MAX_UPLOAD_NAME_CHARS = 255  # an uploaded file's name (?name=); longer: 400

# -- connections --------------------------------------------------------------------------------
REQUEST_TIMEOUT_S = 10.0  # a request's line, headers and body must each arrive within this (socket timeout)
MAX_CONNECTIONS = 64  # connections served at once, a thread each; more are answered 503 at once
MAX_EVENT_STREAMS = 16  # open event streams (GET /api/runs/<id>/events); more are answered 503
BUSY_REPLY_TIMEOUT_S = 1.0  # the socket timeout of a 503 sent by the accepting thread (too many connections)
RETRY_AFTER_S = 1  # the Retry-After header of a 503

# -- event streams (GET /api/runs/<id>/events) -----------------------------------------------
POLL_INTERVAL_S = 0.2  # how often an event stream looks at the database
KEEPALIVE_S = 15.0  # comment lines on a quiet event stream, to notice gone clients
EVENT_RETRY_MS = 2000  # the stream's `retry:` field: how soon a browser's EventSource reconnects

# -- runs started here (POST /api/runs, GET /api/goals/<goal_id>) ------------------------------
MAX_RUNNING_LAUNCHES = 4  # concurrent `graspga plan` children (the machine has few cores); more: 429
LAUNCH_STDERR_LINES = 20  # the last lines of a child's standard error kept for GET /api/goals/<goal_id>
CANCEL_GRACE_S = 5.0  # on shutdown: SIGINT to children, then SIGKILL after this
RESUME_LIST_LIMIT = 1  # `graspga runs --resume --limit` of the child started with the server (its listing is unread)

# -- the planning service and the live domain (GET /api/server, GET /api/domain) ----------------
PING_CACHE_S = 2.0  # /api/server runs `graspga ping` at most this often
PING_TIMEOUT_S = 15.0  # a `graspga ping` child taking longer is killed: the service is unavailable
PING_SERVER_TIMEOUT_S = 1  # that child's --server-timeout: how long it waits for a server to answer
DOMAIN_IDLE_S = 60.0  # the domain watcher stops when /api/domain is not asked for this long
DOMAIN_RETRY_S = 5.0  # and is restarted no sooner than this after it failed
DOMAIN_STDERR_LINES = 5  # the last lines of the watcher's standard error kept for GET /api/domain's message

# -- surfaces and uploaded objects ------------------------------------------------------------
MAX_SURFACE_FACES = 2_000_000  # GET .../surface draws no bigger mesh
SURFACE_CACHE = 8  # surfaces kept in memory, by object source
UPLOAD_CHECK_POINTS = 64  # points sampled from an uploaded mesh to check it (a run samples its own count)
MAX_STORED_STEM = 64  # characters of an uploaded file's name kept in its stored name


@dataclasses.dataclass(frozen=True)
class HttpLimits:
    """What one client can take of the server. Past them: 413 for a body, the connection closed
    for a stalled request, 503 (with Retry-After) for a connection or an event stream too many."""

    max_body_bytes: int = MAX_BODY_BYTES
    #: An uploaded object file (POST /api/objects).
    max_upload_bytes: int = MAX_UPLOAD_BYTES
    #: A request's line, headers and body must each arrive within this (a socket timeout); a
    #: response no one reads fails after it too.
    request_timeout_s: float = REQUEST_TIMEOUT_S
    #: Connections served at once (a thread each); more are answered 503 at once, by the
    #: accepting thread, without a thread of their own.
    max_connections: int = MAX_CONNECTIONS
    #: Open event streams, each a connection for the life of a run; they never take the last
    #: connections, so reads and starts keep working.
    max_event_streams: int = MAX_EVENT_STREAMS
