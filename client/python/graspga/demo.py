"""``graspga demo``: the README's main job. Starts a local graspga-server, runs the paper's GA,
random search, the explore search and the climb search on the bundled duck, records each, and
serves the viewer."""

from __future__ import annotations

import argparse
import os
import signal
import subprocess
import sys
from pathlib import Path

from . import _paths


def mcap_view_path(run_id: int) -> str:
    """The viewer's MCAP view of a run's MCAP export (web/src/transforms/export-files.js)."""
    return f"mcap.html?src=%2Fapi%2Fruns%2F{run_id}%2Fexport%3Fformat%3Dmcap"


def demo(args: argparse.Namespace, web_root: Path) -> int:
    import graspga
    from tqdm import tqdm

    from . import fields
    from .recorder import Recorder
    from .recording import GoalRecording, follow_goal, wait_accepted

    if args.security:
        print(
            "graspga: demo takes no --security: it starts its own server, which needs a server "
            "identity (start graspga-server --security SERVER_DIR yourself; docs/security.md)",
            file=sys.stderr,
        )
        return 2
    server_bin = args.server_bin or os.environ.get("GRASPGA_SERVER_BIN") or _paths.SERVER_BIN
    if not Path(server_bin).exists():
        print(f"graspga: graspga-server not found at '{server_bin}' (build it, or pass --server-bin)", file=sys.stderr)
        return 1
    server = subprocess.Popen(
        [server_bin, "--domain", str(args.domain), "--action-name", args.action_name]
        + (["--profile", args.profile] if args.profile else [])
    )
    options = fields.with_defaults(
        {name: getattr(args, name) for name in ("population", "generations") if getattr(args, name) is not None},
        [fields.field("population"), fields.field("generations")],
    )
    run_ids: list[int] = []
    try:
        duck = graspga.load_object("duck", 1200, seed=1)
        with graspga.Client(args.domain, args.action_name, args.profile) as client, Recorder(args.db) as recorder:
            client.require_server(15.0)
            for method in ("ga", "random", "explore", "climb"):
                goal = client.submit(
                    duck.positions, duck.normals, name="duck", source=duck.source, method=method, seed=1, **options
                )
                recording = GoalRecording.start(
                    recorder,
                    goal_id=goal.id,
                    origin="demo",
                    object_name="duck",
                    object_source=duck.source,
                    positions=duck.positions,
                    normals=duck.normals,
                    parameters=goal.parameters,
                )
                wait_accepted(goal, 15.0, recording)
                with tqdm(
                    total=options["generations"] + 1, desc=f"{method:7} on duck", unit="gen", file=sys.stderr
                ) as bar:

                    def progress(item: dict, bar=bar) -> None:
                        bar.n = item["generation"] + 1
                        bar.set_postfix_str(
                            f"best eps {item['best_epsilon']:.3e} unique {item['unique_force_closure']}"
                        )

                    run = follow_goal(goal, recording=recording, on_feedback=progress)
                run_ids.append(recording.run_id)
                print(
                    f"run {recording.run_id}: {method} {run.status}, {run.unique_force_closure} unique "
                    f"force-closure grasps, best epsilon {run.best_epsilon:.6e}"
                )
    finally:
        server.send_signal(signal.SIGTERM)
        server.wait(timeout=30)
    print(f"recorded in {args.db}")
    if run_ids:
        print(
            f"for Foxglove: graspga export {run_ids[0]} --format mcap -o duck-ga.mcap (or the viewer's MCAP view "
            f"at /{mcap_view_path(run_ids[0])})"
        )
    if args.no_serve:
        return 0
    from .server.http import serve

    serve(args.db, host=args.host, port=args.port, web_root=web_root, domain=args.domain, action_name=args.action_name)
    return 0
