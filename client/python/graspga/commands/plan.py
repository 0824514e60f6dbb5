"""``graspga plan``, ``graspga batch`` and ``graspga schema``: planning on a server, and the
request fields planning takes."""

from __future__ import annotations

import argparse
import sys
import time
import uuid
from pathlib import Path
from typing import Any

from ..errors import (
    EXIT_ABORTED,
    EXIT_CANCELED,
    EXIT_NO_SERVER,
    EXIT_OK,
    EXIT_REJECTED,
    EXIT_TIMEOUT,
    STATUS_EXIT,
    fail,
)


def print_grasps(grasps: list[dict[str, Any]], out=sys.stdout) -> None:
    if not grasps:
        print("no force-closure grasp found", file=out)
        return
    from ..export import measures as asked_measures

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

    from .. import fields
    from ..recorder import Recorder
    from ..recording import GoalRecording, failover_note, follow_goal, wait_accepted

    options = fields.with_defaults(fields.options_from_args(args, fields.service_fields()), fields.service_fields())
    points, scale, fit_size = options.pop("points"), options.pop("scale", 1.0), options.pop("fit_size", 0.0)
    try:
        loaded = graspga.load_object(args.object, points, options["seed"], scale, fit_size)
    except (ValueError, RuntimeError) as error:
        return fail(str(error))
    normals = None if args.no_normals else loaded.normals
    with graspga.Client(args.domain, args.action_name, args.profile, args.security) as client, Recorder(
        args.db
    ) as recorder:
        if not client.wait_for_server(args.server_timeout):
            return fail(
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
            return fail(str(error))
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
            return fail(f"goal rejected: {error}", EXIT_REJECTED)
        except (graspga.ServerNotFound, graspga.ServerLost) as error:
            return fail(str(error), EXIT_NO_SERVER)
        except graspga.ResultTimeout as error:
            return fail(str(error), EXIT_TIMEOUT)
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
            return fail(str(error), EXIT_NO_SERVER)
        except graspga.ResultTimeout as error:
            return fail(f"{error}; the run is recorded as aborted", EXIT_TIMEOUT)
        except KeyboardInterrupt:
            return fail("stopped waiting; the run is recorded as interrupted", EXIT_CANCELED)
        finally:
            bar.close()
        if loaded.scale != 1.0:  # sized here (--scale, --fit-size): the server never knew
            recorder.set_object_scale(recording.run_id, loaded.scale)
            run.record.setdefault("object", {})["scale"] = loaded.scale
    print(f"run {recording.run_id} {run.status}: {run.message}")
    fits = run.record.get("hand_fits")
    if fits:
        print(f"hand {fits['hand']}: tried on {fits['tried']} grasps, fitted {fits['fitted']}")
    print_grasps(run.grasps[: min(10, len(run.grasps))])
    if args.json:
        text = run.to_json() + "\n"
        if args.json == "-":
            sys.stdout.write(text)
        else:
            try:
                Path(args.json).write_text(text)
            except OSError as error:
                return fail(f"cannot write '{args.json}': {error.strerror}")
    return STATUS_EXIT.get(run.status, EXIT_ABORTED)


def cmd_schema(args: argparse.Namespace) -> int:
    from .. import fields

    if args.json:
        print(fields.json_text())
    elif args.markdown:
        print(fields.markdown_table())
    else:
        print(fields.text_table())
    return EXIT_OK


def cmd_batch(args: argparse.Namespace) -> int:
    from ..batch import run_batch

    return run_batch(args)
