"""``graspga runs`` (and ``--resume``), ``show``, ``export``, ``import`` and ``delete``: the
recorded runs of a database."""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path
from typing import Any, Callable

from ..errors import EXIT_NO_SERVER, EXIT_OK, EXIT_USAGE, fail
from .plan import print_grasps


def resume_runs(recorder: Any, client: Any, timeout: float, log: Callable[[str], None]) -> int:
    """Attaches to the goal of every ``interrupted`` run whose result a server still holds and
    records it complete; a goal still running is followed to its end. Returns how many runs were
    completed; the others stay ``interrupted`` (no server holds their goal any more)."""
    import graspga

    from ..recording import GoalRecording, follow_goal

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


def open_recorder(args: argparse.Namespace):
    from ..recorder import Recorder

    return Recorder(args.db)


def cmd_runs(args: argparse.Namespace) -> int:
    if args.resume:
        import graspga

        with graspga.Client(args.domain, args.action_name, args.profile, args.security) as client, open_recorder(
            args
        ) as recorder:
            if not recorder.interrupted_runs():
                print("no interrupted runs to resume", file=sys.stderr)
            elif not client.wait_for_server(args.server_timeout):
                return fail(
                    f"no graspga server for action '{args.action_name}' on domain {args.domain} "
                    f"within {args.server_timeout:g} s: cannot resume",
                    EXIT_NO_SERVER,
                )
            else:
                done = resume_runs(recorder, client, args.server_timeout, lambda line: print(line, file=sys.stderr))
                print(f"resumed {done} interrupted runs", file=sys.stderr)
    with open_recorder(args) as recorder:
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
    with open_recorder(args) as recorder:
        record = recorder.run_record(recorder.find_run(args.run))
    print(f"run {record['id']} ({record['goal_id']}): {record['status']}  {record['message'] or ''}")
    print(f"object {record['object']['name']} ({record['object']['source']}), {record['object']['num_points']} points")
    from .. import fields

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
    print_grasps(record["grasps"])
    return EXIT_OK


def cmd_export(args: argparse.Namespace) -> int:
    from ..export import ExportError, export

    with open_recorder(args) as recorder:
        run_id = recorder.find_run(args.run)
        record = recorder.run_record(run_id)
        points = recorder.points(run_id) if args.format == "mcap" else None
    try:
        data = export(record, args.format, points)
    except ExportError as error:
        return fail(str(error))
    if args.output in (None, "-"):
        if isinstance(data, bytes):
            if sys.stdout.isatty():
                return fail(f"{args.format} is binary: give --output FILE (or redirect standard output)")
            sys.stdout.flush()
            sys.stdout.buffer.write(data)
            sys.stdout.buffer.flush()
        else:
            sys.stdout.write(data)
        return EXIT_OK
    try:
        if isinstance(data, bytes):
            Path(args.output).write_bytes(data)
        else:
            Path(args.output).write_text(data, encoding="utf-8")
    except OSError as error:
        return fail(f"cannot write '{args.output}': {error.strerror}")
    return EXIT_OK


def cmd_import(args: argparse.Namespace) -> int:
    """Records a graspga-offline run (its --json record and --points-out PLY) in the database."""
    import numpy as np

    from .. import _native
    from ..recorder import import_record

    try:
        text = Path(args.record).read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as error:
        return fail(f"cannot read run file '{args.record}': {error}", EXIT_USAGE)
    try:
        record = json.loads(_native.read_run_json(text, f"run file '{args.record}'"))
        points = _native.load_object(args.points)
    except ValueError as error:
        return fail(str(error), EXIT_USAGE)
    positions, normals = points["positions"], points["normals"]
    count = record["object"]["num_points"]
    if len(positions) != count:
        return fail(
            f"point file '{args.points}' has {len(positions)} points, but the run was planned on {count}", EXIT_USAGE
        )
    for rank, grasp in enumerate(record["grasps"], 1):
        if not np.array_equal(positions[grasp["indices"]], np.asarray(grasp["contacts"])):
            return fail(
                f"point file '{args.points}' is not the run's: the contacts of grasp {rank} are not its points "
                f"{grasp['indices']}",
                EXIT_USAGE,
            )
    with open_recorder(args) as recorder:
        run_id = import_record(
            recorder, record, positions, normals, status="canceled" if record["stopped"] else "succeeded"
        )
    print(f"imported run {run_id}: {record['object']['name']}, {len(record['grasps'])} grasps")
    return EXIT_OK


def cmd_delete(args: argparse.Namespace) -> int:
    with open_recorder(args) as recorder:
        run_id = recorder.find_run(args.run)
        recorder.delete_run(run_id)
    print(f"deleted run {run_id}")
    return EXIT_OK
