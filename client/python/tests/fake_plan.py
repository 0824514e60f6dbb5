"""A stand-in for `graspga plan` / `graspga ping` that needs no DDS server, for tests of
`graspga serve`'s POST /api/runs and cancel.

`plan` takes the real command line, runs graspga-offline for a real record, then records it with
Recorder as the real CLI would: the run row and points first, one generation every
FAKE_PLAN_DELAY seconds (default 0.05), then the result. SIGINT cancels: the run is recorded as
canceled with the generations so far, exit status 5.

Environment knobs: FAKE_PLAN_DELAY; FAKE_PLAN_EXIT=N makes `plan` fail at once with status N;
FAKE_PING_EXIT=N is `ping`'s exit status (default 0, available; `ping --json` then lists one
server); `monitor --json` prints that server and no goals every 0.2 s until SIGINT (or, with
FAKE_PING_EXIT set, exits with it at once, as a monitor that cannot join the domain);
`runs --resume` does nothing; FAKE_PLAN_ARGV_LOG=FILE appends each command line as a JSON line.
"""

from __future__ import annotations

import argparse
import json
import os
import signal
import sys
import time

from graspga import fields  # graspga from PYTHONPATH, as the server passes it
from graspga.recorder import Recorder
from offline_runs import offline_run  # beside this script


def parse(argv: list[str]) -> argparse.Namespace:
    parser = argparse.ArgumentParser(prog="fake_plan")
    commands = parser.add_subparsers(dest="command", required=True)
    plan = commands.add_parser("plan")
    plan.add_argument("object")
    plan.add_argument("--db", required=True)
    plan.add_argument("--goal-id", required=True)
    fields.add_arguments(plan, fields.service_fields())  # the real CLI's request fields
    plan.add_argument("--domain", type=int, default=0)
    plan.add_argument("--action-name", default="graspga/plan_grasps")
    plan.add_argument("--security", default="")
    plan.add_argument("--quiet", action="store_true")
    ping = commands.add_parser("ping")
    ping.add_argument("--domain", type=int, default=0)
    ping.add_argument("--action-name", default="graspga/plan_grasps")
    ping.add_argument("--security", default="")
    ping.add_argument("--server-timeout", type=float, default=1.0)
    ping.add_argument("--json", action="store_true")
    monitor = commands.add_parser("monitor")
    monitor.add_argument("--json", action="store_true")
    monitor.add_argument("--domain", type=int, default=0)
    monitor.add_argument("--action-name", default="graspga/plan_grasps")
    monitor.add_argument("--security", default="")
    runs = commands.add_parser("runs")  # `graspga serve` resumes interrupted runs at start
    runs.add_argument("--resume", action="store_true")
    runs.add_argument("--limit", type=int)
    runs.add_argument("--db", required=True)
    runs.add_argument("--domain", type=int, default=0)
    runs.add_argument("--action-name", default="graspga/plan_grasps")
    runs.add_argument("--security", default="")
    return parser.parse_args(argv)


#: The one server `ping --json` reports.
FAKE_SERVER = {
    "id": "01020304-0506-0708-090a-0b0c00000000",
    "host": "fake",
    "pid": 1,
    "workers": 2,
    "max_queued": 16,
    "accepting": True,
    "running": [],
    "queued": [],
}


def plan(args: argparse.Namespace) -> int:
    canceled = False

    def on_sigint(*_: object) -> None:
        nonlocal canceled
        canceled = True

    signal.signal(signal.SIGINT, on_sigint)
    if "FAKE_PLAN_EXIT" in os.environ:
        print("fake_plan: no grasp-planning server answered", file=sys.stderr)
        return int(os.environ["FAKE_PLAN_EXIT"])
    delay = float(os.environ.get("FAKE_PLAN_DELAY", "0.05"))
    given = fields.with_defaults(fields.options_from_args(args, fields.service_fields()), fields.service_fields())
    record, positions, normals = offline_run(
        args.object, **{name: value for name, value in given.items() if fields.field(name)["offline"]}
    )
    with Recorder(args.db) as recorder:
        run_id = recorder.start_run(
            goal_id=args.goal_id,
            origin="plan",
            object_name=record["object"]["name"],
            object_source=record["object"]["source"],
            positions=positions,
            normals=normals,
            parameters=fields.record_parameters(record),
        )
        done = []
        for generation in record["generations"]:
            if canceled:
                break
            recorder.add_generation(run_id, generation)
            done.append(generation)
            time.sleep(delay)
        if canceled:
            partial = dict(record, generations=done, grasps=[], stopped=True)
            recorder.finish_run(run_id, "canceled", "canceled by SIGINT", partial)
            return 5
        recorder.finish_run(run_id, "succeeded", "", record)
    return 0


def monitor() -> int:
    if "FAKE_PING_EXIT" in os.environ:
        print("fake_plan: cannot join the domain", file=sys.stderr)
        return int(os.environ["FAKE_PING_EXIT"])
    try:
        while True:
            print(json.dumps({"servers": [FAKE_SERVER], "goals": []}), flush=True)
            time.sleep(0.2)
    except (KeyboardInterrupt, BrokenPipeError):
        return 0


def main(argv: list[str]) -> int:
    args = parse(argv)
    log = os.environ.get("FAKE_PLAN_ARGV_LOG")
    if log:
        with open(log, "a") as out:
            out.write(json.dumps(argv) + "\n")
    if args.command == "ping":
        code = int(os.environ.get("FAKE_PING_EXIT", "0"))
        if args.json:
            print(json.dumps({"available": code == 0, "servers": [FAKE_SERVER] if code == 0 else []}))
        return code
    if args.command == "runs":
        return 0
    if args.command == "monitor":
        return monitor()
    return plan(args)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
