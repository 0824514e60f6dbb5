"""The ``graspga`` command line: plan on a server with live progress, record every run in
SQLite, list / show / export / delete runs, monitor a domain, serve the viewer, run the demo.

Exit codes: 0 success, 1 bad input or failure, 2 bad command line, 3 no server (or lost),
4 goal rejected, 5 canceled, 6 aborted, 7 no result within the result timeout.
"""

from __future__ import annotations

import argparse
import signal
import threading
import uuid
from typing import Sequence

from .commands.domain import cmd_monitor, cmd_ping
from .commands.options import add_db, add_dds, add_planning, int_in, real_in
from .commands.plan import cmd_batch, cmd_plan, cmd_schema
from .commands.runs import cmd_delete, cmd_export, cmd_import, cmd_runs, cmd_show, resume_runs
from .commands.viewer import cmd_demo, cmd_serve
from .errors import (
    EXIT_ABORTED,
    EXIT_CANCELED,
    EXIT_FAILURE,
    EXIT_NO_SERVER,
    EXIT_OK,
    EXIT_REJECTED,
    EXIT_TIMEOUT,
    EXIT_USAGE,
    STATUS_EXIT,
)
from .errors import fail as _fail

# The names graspga.cli had before its subcommands moved to graspga.commands: still exported here.
__all__ = [
    "main",
    "build_parser",
    "resume_runs",
    "cmd_plan",
    "cmd_schema",
    "cmd_ping",
    "cmd_runs",
    "cmd_show",
    "cmd_export",
    "cmd_batch",
    "cmd_import",
    "cmd_delete",
    "cmd_monitor",
    "cmd_serve",
    "cmd_demo",
    "EXIT_OK",
    "EXIT_FAILURE",
    "EXIT_USAGE",
    "EXIT_NO_SERVER",
    "EXIT_REJECTED",
    "EXIT_CANCELED",
    "EXIT_ABORTED",
    "EXIT_TIMEOUT",
    "STATUS_EXIT",
]


# -- entry point --------------------------------------------------------------------------------
def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="graspga", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)

    plan = sub.add_parser("plan", help="plan grasps on a running graspga-server, live, and record the run")
    add_planning(plan)
    add_dds(plan)
    add_db(plan)
    plan.add_argument(
        "--server-timeout",
        type=real_in(0, 3600),
        default=10.0,
        help="seconds to wait for a server, at the start and when every server is lost",
    )
    plan.add_argument(
        "--result-timeout",
        type=real_in(0, 31 * 86400),
        default=None,
        help="seconds to wait for the result in all, then cancel the goal and exit 7 "
        "(default: the goal's time limit + 60, or 3600 without one; 0: no limit)",
    )
    plan.add_argument("--json", help="write the graspga.run/1 record ('-': standard output)")
    plan.add_argument("--goal-id", type=lambda t: str(uuid.UUID(t)), help="goal UUID (default: a new one)")
    plan.add_argument("--quiet", "-q", action="store_true", help="no progress bar")
    plan.set_defaults(func=cmd_plan)

    schema_parser = sub.add_parser("schema", help="the request fields: name, type, default, range, help")
    form = schema_parser.add_mutually_exclusive_group()
    form.add_argument("--json", action="store_true", help="as JSON (what GET /api/schema serves)")
    form.add_argument("--markdown", action="store_true", help="as the table of docs/run-schema.md")
    schema_parser.set_defaults(func=cmd_schema)

    ping = sub.add_parser("ping", help="exit 0 if a graspga server answers, 3 if not")
    add_dds(ping)
    ping.add_argument("--server-timeout", type=real_in(0, 3600), default=2.0)
    ping.add_argument("--json", action="store_true", help='print {"available", "servers": [...]} as JSON')
    ping.set_defaults(func=cmd_ping)

    runs = sub.add_parser("runs", help="list recorded runs, newest first")
    add_db(runs)
    runs.add_argument("--limit", type=int_in(1, 10**9))
    runs.add_argument(
        "--resume",
        action="store_true",
        help="first attach to the goal of every interrupted run whose result a server still holds, "
        "and record it complete",
    )
    add_dds(runs)
    runs.add_argument("--server-timeout", type=real_in(0, 3600), default=3.0)
    runs.set_defaults(func=cmd_runs)

    for name, func, help_text in (
        ("show", cmd_show, "show one recorded run"),
        ("delete", cmd_delete, "delete a recorded run"),
    ):
        p = sub.add_parser(name, help=help_text)
        p.add_argument("run", help="run id or goal id (prefix)")
        add_db(p)
        p.set_defaults(func=func)

    export = sub.add_parser(
        "export",
        help="export a recorded run: JSON (graspga.run/1), CSV, PLY of the contacts, a YAML "
        "moveit_msgs/Grasp list, or MCAP of its viz topics for Foxglove (docs/run-schema.md, Exports)",
    )
    export.add_argument("run", help="run id or goal id (prefix)")
    export.add_argument("--format", choices=["json", "csv", "ply", "yaml", "mcap"], default="json")
    export.add_argument("--output", "-o", help="file (default: standard output)")
    add_db(export)
    export.set_defaults(func=cmd_export)

    batch = sub.add_parser(
        "batch",
        help="plan every object of a directory or manifest, N at a time, record each run, write JSONL; "
        "resumable (exit 1 if some object failed)",
    )
    from .batch import add_arguments as add_batch_arguments

    add_batch_arguments(batch)
    add_dds(batch)
    add_db(batch)
    batch.set_defaults(func=cmd_batch)

    imported = sub.add_parser(
        "import", help="record a graspga-offline run: its --json record and the --points-out PLY of its points"
    )
    imported.add_argument("record", help="the graspga.run/1 JSON file")
    imported.add_argument("--points", required=True, help="the run's points (graspga-offline --points-out FILE)")
    add_db(imported)
    imported.set_defaults(func=cmd_import)

    monitor = sub.add_parser("monitor", help="live table of every goal on the domain; --db records them all")
    add_dds(monitor)
    monitor.add_argument("--db", help="record every goal into this database")
    monitor.add_argument(
        "--json", action="store_true", help='print a JSON line {"servers", "goals": in flight} at each change'
    )
    monitor.add_argument(
        "--duration", type=real_in(0, 1e9), default=0.0, help="stop after this many seconds (0: Ctrl-C)"
    )
    monitor.set_defaults(func=cmd_monitor)

    serve = sub.add_parser("serve", help="serve the viewer and the read-only JSON API of a run database")
    add_db(serve)
    add_dds(serve)
    serve.add_argument("--host", default="127.0.0.1", help="address to bind (default loopback)")
    serve.add_argument("--port", type=int_in(0, 65535), default=8000)
    serve.add_argument("--web-root", help="built viewer directory (default: this build's web/dist)")
    serve.add_argument(
        "--data-dir", help="where objects uploaded in the viewer are kept (default: DB's stem + .objects beside it)"
    )
    serve.set_defaults(func=cmd_serve)

    demo = sub.add_parser(
        "demo",
        help="start a server, run GA, random search, explore and climb on the duck, record each, serve the viewer",
    )
    add_db(demo)
    add_dds(demo)
    demo.add_argument("--host", default="127.0.0.1")
    demo.add_argument("--port", type=int_in(0, 65535), default=8000)
    demo.add_argument("--web-root")
    demo.add_argument("--server-bin", help="graspga-server executable (default: this build's)")
    from . import fields

    fields.add_arguments(demo, [fields.field("population"), fields.field("generations")])
    demo.add_argument("--no-serve", action="store_true", help="record the runs, then exit")
    demo.set_defaults(func=cmd_demo)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    # SIGINT is how a plan is canceled (Ctrl-C, `graspga serve`'s cancel, a batch stopping): a
    # process started with it ignored (a background job of a script, a child of one) would run
    # on, since Python then leaves it ignored. The documented meaning wins.
    if threading.current_thread() is threading.main_thread():
        signal.signal(signal.SIGINT, signal.default_int_handler)
    parser = build_parser()
    args = parser.parse_args(argv)
    from . import _native
    from .recorder import RecorderError

    if getattr(args, "domain", 0) is None:
        try:
            args.domain = _native.default_domain_id()
        except ValueError as error:
            return _fail(str(error), EXIT_USAGE)  # it names ROS_DOMAIN_ID

    try:
        return args.func(args)
    except (RecorderError, _native.SecurityError) as error:
        return _fail(str(error))
    except BrokenPipeError:
        return EXIT_OK
