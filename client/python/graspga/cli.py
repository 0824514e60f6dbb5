"""The ``graspga`` command line: plan on a server with live progress, record every run in
SQLite, list / show / export / delete runs, monitor a domain, serve the viewer, run the demo.

Exit codes: 0 success, 1 bad input or failure, 2 bad command line, 3 no server (or lost),
4 goal rejected, 5 canceled, 6 aborted, 7 no result within the result timeout.
"""

from __future__ import annotations

import argparse
import json
import os
import signal
import sys
import threading
import time
import uuid
from pathlib import Path
from typing import Any, Callable, Sequence

EXIT_OK, EXIT_FAILURE, EXIT_USAGE, EXIT_NO_SERVER, EXIT_REJECTED, EXIT_CANCELED, EXIT_ABORTED, EXIT_TIMEOUT = range(8)
STATUS_EXIT = {"succeeded": EXIT_OK, "canceled": EXIT_CANCELED, "aborted": EXIT_ABORTED}


def _fail(message: str, code: int = EXIT_FAILURE) -> int:
    print(f"graspga: {message}", file=sys.stderr)
    return code


# -- argument types -----------------------------------------------------------------------------
def _int_in(lo: int, hi: int):
    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected an integer, got '{text}'") from None
        if not lo <= value <= hi:
            raise argparse.ArgumentTypeError(f"{value} is outside [{lo}, {hi}]")
        return value

    return parse


def _real_in(lo: float, hi: float, open_low: bool = False, open_high: bool = False):
    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected a number, got '{text}'") from None
        low_ok = value > lo if open_low else value >= lo
        high_ok = value < hi if open_high else value <= hi
        if not (low_ok and high_ok) or value != value:
            brackets = ("(" if open_low else "[") + f"{lo:g}, {hi:g}" + (")" if open_high else "]")
            raise argparse.ArgumentTypeError(f"{text} is outside {brackets}")
        return value

    return parse


def _domain(text: str) -> int:
    from . import _native

    try:
        return _native.parse_domain_id(text)
    except ValueError as error:
        raise argparse.ArgumentTypeError(str(error)) from None


def _add_dds(parser: argparse.ArgumentParser) -> None:
    from . import _native

    parser.add_argument("--domain", type=_domain, default=None, help="DDS domain id (default: ROS_DOMAIN_ID, else 0)")
    parser.add_argument(
        "--action-name",
        default=_native.DEFAULT_ACTION_NAME,
        help=f"action name (default {_native.DEFAULT_ACTION_NAME})",
    )
    parser.add_argument(
        "--profile",
        default=os.environ.get("GRASPGA_PROFILE", ""),
        help="Fast DDS XML transport profile (default: $GRASPGA_PROFILE)",
    )
    parser.add_argument(
        "--security",
        metavar="DIR",
        default=os.environ.get("GRASPGA_SECURITY", ""),
        help="DDS-Security: this identity's certificates, governance and permissions "
        "(docs/security.md; default: $GRASPGA_SECURITY)",
    )


def _add_db(parser: argparse.ArgumentParser) -> None:
    from .recorder import DEFAULT_DB

    parser.add_argument(
        "--db",
        default=os.environ.get("GRASPGA_DB", str(DEFAULT_DB)),
        help=f"run database (default: $GRASPGA_DB or {DEFAULT_DB})",
    )


def _add_planning(parser: argparse.ArgumentParser) -> None:
    from . import fields

    parser.add_argument("object", help="duck, ellipsoid42, torus, or a mesh / point file")
    parser.add_argument("--no-normals", action="store_true", help="send positions only: the server estimates normals")
    fields.add_arguments(parser, fields.service_fields())


# -- plan ---------------------------------------------------------------------------------------
def _print_grasps(grasps: list[dict[str, Any]], out=sys.stdout) -> None:
    if not grasps:
        print("no force-closure grasp found", file=out)
        return
    from .export import measures as asked_measures

    # The measures the run asked for (docs/search.md, "Quality measures"), as columns.
    measures = asked_measures({"grasps": grasps})
    header = "".join(f"  {m.replace('_', ' '):>13}" for m in measures)
    print(f"{'rank':>4}  {'epsilon':>13}{header}  contacts", file=out)
    for rank, grasp in enumerate(grasps, 1):
        values = "".join(f"  {grasp[m]:13.6e}" for m in measures)
        print(f"{rank:>4}  {grasp['epsilon']:13.6e}{values}  {list(grasp['indices'])}", file=out)


def cmd_plan(args: argparse.Namespace) -> int:
    import graspga
    from tqdm import tqdm

    from . import fields
    from .recorder import Recorder
    from .recording import GoalRecording, failover_note, follow_goal, wait_accepted

    options = fields.with_defaults(fields.options_from_args(args, fields.service_fields()), fields.service_fields())
    points = options.pop("points")
    try:
        loaded = graspga.load_object(args.object, points, options["seed"])
    except (ValueError, RuntimeError) as error:
        return _fail(str(error))
    normals = None if args.no_normals else loaded.normals
    with graspga.Client(args.domain, args.action_name, args.profile, args.security) as client, Recorder(
        args.db
    ) as recorder:
        if not client.wait_for_server(args.server_timeout):
            return _fail(
                f"no graspga server for action '{args.action_name}' on domain {args.domain} "
                f"within {args.server_timeout:g} s (start one with graspga-server, or check "
                f"--domain and --action-name)",
                EXIT_NO_SERVER,
            )
        client.set_server_grace(args.server_timeout)
        try:
            goal = client.submit(
                loaded.positions,
                normals,
                name=loaded.name,
                source=loaded.source,
                goal_id=args.goal_id or str(uuid.uuid4()),
                result_timeout=args.result_timeout,
                **options,
            )
        except ValueError as error:
            return _fail(str(error))
        recording = GoalRecording.start(
            recorder,
            goal_id=goal.id,
            origin="plan",
            object_name=loaded.name,
            object_source=loaded.source,
            positions=loaded.positions,
            normals=normals,
            parameters=goal.parameters,
        )
        try:
            # The client sends the goal again until a server answers; its result timeout bounds it.
            wait_accepted(goal, None, recording)
        except graspga.GoalRejected as error:
            return _fail(f"goal rejected: {error}", EXIT_REJECTED)
        except (graspga.ServerNotFound, graspga.ServerLost) as error:
            return _fail(str(error), EXIT_NO_SERVER)
        except graspga.ResultTimeout as error:
            return _fail(str(error), EXIT_TIMEOUT)
        generations = options["generations"]
        print(
            f"run {recording.run_id}: goal {goal.id} accepted ({loaded.name}, {len(loaded.positions)} points, "
            f"{options['method']} {options['population']} x {generations})",
            file=sys.stderr,
        )
        bar = tqdm(
            total=generations + 1, unit="gen", file=sys.stderr, disable=args.quiet, dynamic_ncols=True, leave=True
        )
        start = time.monotonic()

        def progress(item: dict[str, Any]) -> None:
            rate = item["evaluations"] / max(time.monotonic() - start, 1e-9)
            bar.n = item["generation"] + 1
            bar.set_postfix_str(
                f"best eps {item['best_epsilon']:.3e}  unique {item['unique_force_closure']}  " f"{rate:,.0f} evals/s",
                refresh=False,
            )
            bar.refresh()

        def interrupted() -> None:
            bar.write("interrupted: canceling the goal (Ctrl-C again to stop waiting)", file=sys.stderr)

        def failed_over(failover: dict[str, Any]) -> None:
            bar.write(failover_note(failover), file=sys.stderr)

        try:
            run = follow_goal(
                goal, recording=recording, on_feedback=progress, on_interrupt=interrupted, on_failover=failed_over
            )
        except graspga.ServerLost as error:
            return _fail(str(error), EXIT_NO_SERVER)
        except graspga.ResultTimeout as error:
            return _fail(f"{error}; the run is recorded as aborted", EXIT_TIMEOUT)
        except KeyboardInterrupt:
            return _fail("stopped waiting; the run is recorded as interrupted", EXIT_CANCELED)
        finally:
            bar.close()
    print(f"run {recording.run_id} {run.status}: {run.message}")
    _print_grasps(run.grasps[: min(10, len(run.grasps))])
    if args.json:
        text = run.to_json() + "\n"
        if args.json == "-":
            sys.stdout.write(text)
        else:
            try:
                Path(args.json).write_text(text)
            except OSError as error:
                return _fail(f"cannot write '{args.json}': {error.strerror}")
    return STATUS_EXIT.get(run.status, EXIT_ABORTED)


def cmd_schema(args: argparse.Namespace) -> int:
    from . import fields

    if args.json:
        print(fields.json_text())
    elif args.markdown:
        print(fields.markdown_table())
    else:
        print(fields.text_table())
    return EXIT_OK


def cmd_ping(args: argparse.Namespace) -> int:
    import graspga

    from .monitor import server_table

    with graspga.Client(args.domain, args.action_name, args.profile, args.security) as client:
        found = client.wait_for_server(args.server_timeout)
        servers = client.servers if found else []
    if args.json:
        print(json.dumps({"available": found, "servers": servers}))
    elif found:
        print(f"graspga servers on domain {args.domain} ({args.action_name}): {len(servers)}")
        print(server_table({s["id"]: s for s in servers}))
    if found:
        return EXIT_OK
    print(f"graspga server on domain {args.domain} ({args.action_name}): not found", file=sys.stderr)
    return EXIT_NO_SERVER


def resume_runs(recorder: Any, client: Any, timeout: float, log: Callable[[str], None]) -> int:
    """Attaches to the goal of every ``interrupted`` run whose result a server still holds and
    records it complete; a goal still running is followed to its end. Returns how many runs were
    completed; the others stay ``interrupted`` (no server holds their goal any more)."""
    import graspga

    from .recording import GoalRecording, follow_goal

    completed = 0
    for row in recorder.interrupted_runs():
        goal = client.attach(row["goal_id"])
        recording = GoalRecording(recorder, row["id"])
        # A held result arrives at once (transient local); a running goal's status within a second.
        deadline = time.monotonic() + timeout
        run = goal.result(0.0)
        while run is None and time.monotonic() < deadline and goal.status == 0:
            run = goal.result(0.05)
        if run is None and goal.status == 0:
            log(f"run {row['id']} (goal {row['goal_id']}): no server holds its goal any more; left interrupted")
            continue
        try:
            if run is None:
                log(f"run {row['id']} (goal {row['goal_id']}): still running on a server; following it")
                run = follow_goal(goal)
        except (graspga.ServerLost, graspga.GraspgaError) as error:
            log(f"run {row['id']}: {error}; left interrupted")
            continue
        recording.note("resumed: the result was read from the server after the recording process had ended")
        recording.finish(run.status, run.message, run.record, run.estimated_normals)
        completed += 1
        log(f"run {row['id']} (goal {row['goal_id']}): recorded {run.status}")
    return completed


# -- recorded runs ------------------------------------------------------------------------------
def _open_recorder(args: argparse.Namespace):
    from .recorder import Recorder

    return Recorder(args.db)


def cmd_runs(args: argparse.Namespace) -> int:
    if args.resume:
        import graspga

        with graspga.Client(args.domain, args.action_name, args.profile, args.security) as client, _open_recorder(
            args
        ) as recorder:
            if not recorder.interrupted_runs():
                print("no interrupted runs to resume", file=sys.stderr)
            elif not client.wait_for_server(args.server_timeout):
                return _fail(
                    f"no graspga server for action '{args.action_name}' on domain {args.domain} "
                    f"within {args.server_timeout:g} s: cannot resume",
                    EXIT_NO_SERVER,
                )
            else:
                done = resume_runs(recorder, client, args.server_timeout, lambda line: print(line, file=sys.stderr))
                print(f"resumed {done} interrupted runs", file=sys.stderr)
    with _open_recorder(args) as recorder:
        runs = recorder.list_runs(args.limit)
    if not runs:
        print(f"no runs in {args.db} (make one with: graspga plan duck, or graspga demo)")
        return EXIT_OK
    header = (
        f"{'id':>4}  {'date':19}  {'object':12}  {'method':7}  {'status':11}  {'best eps':>10}  "
        f"{'unique':>6}  {'time':>8}"
    )
    print(header)
    for run in runs:
        date = (run["created_at"] or "")[:19].replace("T", " ")
        best = f"{run['best_epsilon']:.4e}" if run["best_epsilon"] is not None else "-"
        elapsed = f"{run['elapsed_s']:.2f}s" if run["elapsed_s"] is not None else "-"
        print(
            f"{run['id']:>4}  {date:19}  {run['object_name'][:12]:12}  {run['method']:7}  "
            f"{run['status']:11}  {best:>10}  {run['unique_force_closure'] or 0:>6}  {elapsed:>8}"
        )
    return EXIT_OK


def cmd_show(args: argparse.Namespace) -> int:
    with _open_recorder(args) as recorder:
        record = recorder.run_record(recorder.find_run(args.run))
    print(f"run {record['id']} ({record['goal_id']}): {record['status']}  {record['message'] or ''}")
    print(f"object {record['object']['name']} ({record['object']['source']}), {record['object']['num_points']} points")
    from . import fields

    groups: dict[str, list[str]] = {}
    for entry in fields.wire_fields():
        value = record[fields.record_group(entry)].get(entry["name"])
        text = "unknown" if value is None else fields.value_text(entry, value)
        unit = f" {entry['unit']}" if entry["unit"] and value is not None else ""
        groups.setdefault(fields.record_group(entry), []).append(f"{entry['name']} {text}{unit}")
    for group, values in groups.items():
        print(f"{group.replace('_', ' ')}: {', '.join(values)}")
    print(
        f"{record['evaluations']} evaluations, {record['unique_force_closure']} unique force-closure grasps, "
        f"{len(record['generations'])} generations recorded"
    )
    _print_grasps(record["grasps"])
    return EXIT_OK


def cmd_export(args: argparse.Namespace) -> int:
    from .export import ExportError, export

    with _open_recorder(args) as recorder:
        record = recorder.run_record(recorder.find_run(args.run))
    try:
        text = export(record, args.format)
    except ExportError as error:
        return _fail(str(error))
    if args.output in (None, "-"):
        sys.stdout.write(text)
        return EXIT_OK
    try:
        Path(args.output).write_text(text, encoding="utf-8")
    except OSError as error:
        return _fail(f"cannot write '{args.output}': {error.strerror}")
    return EXIT_OK


def cmd_batch(args: argparse.Namespace) -> int:
    from .batch import run_batch

    return run_batch(args)


def cmd_import(args: argparse.Namespace) -> int:
    """Records a graspga-offline run (its --json record and --points-out PLY) in the database."""
    import numpy as np

    from . import _native
    from .recorder import import_record

    try:
        text = Path(args.record).read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as error:
        return _fail(f"cannot read run file '{args.record}': {error}", EXIT_USAGE)
    try:
        record = json.loads(_native.read_run_json(text, f"run file '{args.record}'"))
        points = _native.load_object(args.points)
    except ValueError as error:
        return _fail(str(error), EXIT_USAGE)
    positions, normals = points["positions"], points["normals"]
    count = record["object"]["num_points"]
    if len(positions) != count:
        return _fail(
            f"point file '{args.points}' has {len(positions)} points, but the run was planned on {count}", EXIT_USAGE
        )
    for rank, grasp in enumerate(record["grasps"], 1):
        if not np.array_equal(positions[grasp["indices"]], np.asarray(grasp["contacts"])):
            return _fail(
                f"point file '{args.points}' is not the run's: the contacts of grasp {rank} are not its points "
                f"{grasp['indices']}",
                EXIT_USAGE,
            )
    with _open_recorder(args) as recorder:
        run_id = import_record(
            recorder, record, positions, normals, status="canceled" if record["stopped"] else "succeeded"
        )
    print(f"imported run {run_id}: {record['object']['name']}, {len(record['grasps'])} grasps")
    return EXIT_OK


def cmd_delete(args: argparse.Namespace) -> int:
    with _open_recorder(args) as recorder:
        run_id = recorder.find_run(args.run)
        recorder.delete_run(run_id)
    print(f"deleted run {run_id}")
    return EXIT_OK


# -- monitor, serve, demo -----------------------------------------------------------------------
def cmd_monitor(args: argparse.Namespace) -> int:
    from .monitor import monitor

    return monitor(args)


def _web_root(explicit: str | None) -> Path:
    from . import _paths

    return Path(explicit or os.environ.get("GRASPGA_WEB_ROOT") or _paths.WEB_ROOT)


def cmd_serve(args: argparse.Namespace) -> int:
    from .server.http import serve

    serve(
        args.db,
        host=args.host,
        port=args.port,
        web_root=_web_root(args.web_root),
        domain=args.domain,
        action_name=args.action_name,
        security=args.security,
        data_dir=args.data_dir,
    )
    return EXIT_OK


def cmd_demo(args: argparse.Namespace) -> int:
    from .demo import demo

    return demo(args, _web_root(args.web_root))


# -- entry point --------------------------------------------------------------------------------
def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="graspga", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)

    plan = sub.add_parser("plan", help="plan grasps on a running graspga-server, live, and record the run")
    _add_planning(plan)
    _add_dds(plan)
    _add_db(plan)
    plan.add_argument(
        "--server-timeout",
        type=_real_in(0, 3600),
        default=10.0,
        help="seconds to wait for a server, at the start and when every server is lost",
    )
    plan.add_argument(
        "--result-timeout",
        type=_real_in(0, 31 * 86400),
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
    _add_dds(ping)
    ping.add_argument("--server-timeout", type=_real_in(0, 3600), default=2.0)
    ping.add_argument("--json", action="store_true", help='print {"available", "servers": [...]} as JSON')
    ping.set_defaults(func=cmd_ping)

    runs = sub.add_parser("runs", help="list recorded runs, newest first")
    _add_db(runs)
    runs.add_argument("--limit", type=_int_in(1, 10**9))
    runs.add_argument(
        "--resume",
        action="store_true",
        help="first attach to the goal of every interrupted run whose result a server still holds, "
        "and record it complete",
    )
    _add_dds(runs)
    runs.add_argument("--server-timeout", type=_real_in(0, 3600), default=3.0)
    runs.set_defaults(func=cmd_runs)

    for name, func, help_text in (
        ("show", cmd_show, "show one recorded run"),
        ("delete", cmd_delete, "delete a recorded run"),
    ):
        p = sub.add_parser(name, help=help_text)
        p.add_argument("run", help="run id or goal id (prefix)")
        _add_db(p)
        p.set_defaults(func=func)

    export = sub.add_parser(
        "export",
        help="export a recorded run: JSON (graspga.run/1), CSV, PLY of the contacts, or YAML "
        "moveit_msgs/Grasp list (docs/run-schema.md, Exports)",
    )
    export.add_argument("run", help="run id or goal id (prefix)")
    export.add_argument("--format", choices=["json", "csv", "ply", "yaml"], default="json")
    export.add_argument("--output", "-o", help="file (default: standard output)")
    _add_db(export)
    export.set_defaults(func=cmd_export)

    batch = sub.add_parser(
        "batch",
        help="plan every object of a directory or manifest, N at a time, record each run, write JSONL; "
        "resumable (exit 1 if some object failed)",
    )
    from .batch import add_arguments as add_batch_arguments

    add_batch_arguments(batch)
    _add_dds(batch)
    _add_db(batch)
    batch.set_defaults(func=cmd_batch)

    imported = sub.add_parser(
        "import", help="record a graspga-offline run: its --json record and the --points-out PLY of its points"
    )
    imported.add_argument("record", help="the graspga.run/1 JSON file")
    imported.add_argument("--points", required=True, help="the run's points (graspga-offline --points-out FILE)")
    _add_db(imported)
    imported.set_defaults(func=cmd_import)

    monitor = sub.add_parser("monitor", help="live table of every goal on the domain; --db records them all")
    _add_dds(monitor)
    monitor.add_argument("--db", help="record every goal into this database")
    monitor.add_argument(
        "--json", action="store_true", help='print a JSON line {"servers", "goals": in flight} at each change'
    )
    monitor.add_argument(
        "--duration", type=_real_in(0, 1e9), default=0.0, help="stop after this many seconds (0: Ctrl-C)"
    )
    monitor.set_defaults(func=cmd_monitor)

    serve = sub.add_parser("serve", help="serve the viewer and the read-only JSON API of a run database")
    _add_db(serve)
    _add_dds(serve)
    serve.add_argument("--host", default="127.0.0.1", help="address to bind (default loopback)")
    serve.add_argument("--port", type=_int_in(0, 65535), default=8000)
    serve.add_argument("--web-root", help="built viewer directory (default: this build's web/dist)")
    serve.add_argument(
        "--data-dir", help="where objects uploaded in the viewer are kept (default: DB's stem + .objects beside it)"
    )
    serve.set_defaults(func=cmd_serve)

    demo = sub.add_parser(
        "demo",
        help="start a server, run GA, random search, explore and climb on the duck, record each, serve the viewer",
    )
    _add_db(demo)
    _add_dds(demo)
    demo.add_argument("--host", default="127.0.0.1")
    demo.add_argument("--port", type=_int_in(0, 65535), default=8000)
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
            return _fail(f"ROS_DOMAIN_ID: {error}", EXIT_USAGE)

    try:
        return args.func(args)
    except (RecorderError, _native.SecurityError) as error:
        return _fail(str(error))
    except BrokenPipeError:
        return EXIT_OK
