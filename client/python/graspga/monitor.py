"""``graspga monitor``: a live table of the servers on a domain (id, host, workers, queue, running
goals) and of every goal, whoever submitted it (like ``ros2 topic echo`` on the action's topics),
optionally recording all of them (like ``rosbag``)."""

from __future__ import annotations

import argparse
import json
import sqlite3
import sys
import time
from typing import Any

from . import _native
from .recording import GoalRecording


class _Tracked:
    def __init__(self, goal_id: str):
        self.goal_id = goal_id
        self.name = "?"
        self.method = "?"
        self.generations = 0
        self.generation = -1
        self.best_epsilon = 0.0
        self.unique = 0
        self.status = "unknown"
        self.server = ""
        self.recording: GoalRecording | None = None


def server_table(servers: dict[str, dict[str, Any]]) -> str:
    """One line per live server: id, host, pid, workers, running, queued (of max), accepting."""
    lines = [f"{'server':36}  {'host':16}  {'pid':>7}  {'workers':>7}  {'running':>7}  {'queued':>9}  accepting"]
    for s in sorted(servers.values(), key=lambda s: s["id"]):
        queued = f"{len(s['queued'])}/{s['max_queued']}"
        lines.append(
            f"{s['id']:36}  {s['host'][:16]:16}  {s['pid']:>7}  {s['workers']:>7}  {len(s['running']):>7}  "
            f"{queued:>9}  {'yes' if s['accepting'] else 'no'}"
        )
    return "\n".join(lines)


def _table(goals: dict[str, _Tracked], servers: dict[str, dict[str, Any]] | None = None) -> str:
    lines = []
    if servers:
        lines += [server_table(servers), ""]
    lines.append(
        f"{'goal':36}  {'object':12}  {'method':6}  {'status':10}  {'generation':>11}  {'best eps':>10}  {'unique':>6}"
        "  server"
    )
    for t in goals.values():
        gen = f"{max(t.generation, 0)}/{t.generations}" if t.generations else "-"
        lines.append(
            f"{t.goal_id:36}  {t.name[:12]:12}  {t.method:6}  {t.status:10}  {gen:>11}  "
            f"{t.best_epsilon:10.4e}  {t.unique:>6}  {t.server[:13]}"
        )
    return "\n".join(lines)


#: Goal statuses after which a goal is no longer in flight.
TERMINAL = ("succeeded", "canceled", "aborted")
#: --json: a snapshot at most this often while things change, and at least this often when not.
JSON_MIN_INTERVAL_S = 0.25
JSON_HEARTBEAT_S = 2.0


def snapshot(goals: dict[str, _Tracked], servers: dict[str, dict[str, Any]]) -> dict[str, Any]:
    """What ``--json`` prints: the live servers and every goal in flight."""
    return {
        "servers": sorted(servers.values(), key=lambda s: s["id"]),
        "goals": [
            {
                "goal_id": t.goal_id,
                "object": "" if t.name == "?" else t.name,
                "method": "" if t.method == "?" else t.method,
                "status": t.status,
                "generation": t.generation,
                "generations": t.generations,
                "best_epsilon": t.best_epsilon,
                "unique": t.unique,
                "server": t.server,
            }
            for t in goals.values()
            if t.status not in TERMINAL
        ],
    }


def _monitor_json(observer: Any, deadline: float | None) -> int:
    """One JSON line per change (at most every JSON_MIN_INTERVAL_S, at least every
    JSON_HEARTBEAT_S): {"servers": [...], "goals": [...]}, as `graspga serve`'s /api/domain reads it.
    Finished goals are dropped, so a long watch holds only what is in flight."""
    goals: dict[str, _Tracked] = {}
    servers: dict[str, dict[str, Any]] = {}
    last_line, last_at, changed = "", 0.0, True
    try:
        while deadline is None or time.monotonic() < deadline:
            event = observer.next(0.1)
            if event is not None:
                _apply(event, goals, servers, None)
                changed = True
            now = time.monotonic()
            if (changed and now - last_at >= JSON_MIN_INTERVAL_S) or now - last_at >= JSON_HEARTBEAT_S:
                line = json.dumps(snapshot(goals, servers), separators=(",", ":"))
                if line != last_line or now - last_at >= JSON_HEARTBEAT_S:
                    print(line, flush=True)
                    last_line = line
                last_at, changed = now, False
                for goal_id in [g for g, t in goals.items() if t.status in TERMINAL]:
                    del goals[goal_id]
    except (KeyboardInterrupt, BrokenPipeError):
        pass
    return 0


def monitor(args: argparse.Namespace) -> int:
    if getattr(args, "json", False):
        if args.db:
            print("graspga monitor: --json does not record (--db); run a second monitor to record", file=sys.stderr)
            return 2
        observer = _native.Observer(args.domain, args.action_name, args.profile, args.security)
        return _monitor_json(observer, time.monotonic() + args.duration if args.duration else None)
    recorder = None
    if args.db:
        from .recorder import Recorder

        recorder = Recorder(args.db)
    observer = _native.Observer(args.domain, args.action_name, args.profile, args.security)
    goals: dict[str, _Tracked] = {}
    servers: dict[str, dict[str, Any]] = {}
    deadline = time.monotonic() + args.duration if args.duration else None
    interactive = sys.stdout.isatty()
    last_draw = 0.0
    secured = f" (secured: reading {', '.join(observer.readable_topics)})" if args.security else ""
    print(
        f"monitoring {args.action_name} on domain {args.domain}"
        + (f", recording into {args.db}" if recorder else "")
        + secured,
        file=sys.stderr,
    )
    try:
        while deadline is None or time.monotonic() < deadline:
            event = observer.next(0.2)
            joined_or_left = event is not None and event["kind"] == "server" and _membership(event, servers)
            if event is not None:
                _apply(event, goals, servers, recorder)
            now = time.monotonic()
            if (goals or servers) and (event is None or now - last_draw > 0.5):
                if interactive:
                    sys.stdout.write("\x1b[H\x1b[J" + _table(goals, servers) + "\n")
                elif event is not None and (event["kind"] in ("result", "goal") or joined_or_left):
                    print(_table(goals, servers))
                sys.stdout.flush()
                last_draw = now
    except KeyboardInterrupt:
        pass
    finally:
        if recorder is not None:
            recorder.close()
    print(_table(goals, servers))
    return 0


def _membership(event: dict[str, Any], servers: dict[str, dict[str, Any]]) -> bool:
    """True if a server event (not yet applied) changes which servers there are."""
    return event["alive"] != (event["server"]["id"] in servers)


def _apply(event: dict[str, Any], goals: dict[str, _Tracked], servers: dict[str, dict[str, Any]], recorder) -> None:
    kind = event["kind"]
    if kind == "server":
        server = event["server"]
        if event["alive"]:
            servers[server["id"]] = server
        else:
            servers.pop(server["id"], None)
        return
    if kind == "status":
        for goal_id, status in event["statuses"]:
            goals.setdefault(goal_id, _Tracked(goal_id)).status = status
        return
    goal_id = event.get("goal_id") or event["result"]["goal_id"]
    tracked = goals.setdefault(goal_id, _Tracked(goal_id))
    if kind == "goal_event":
        if event["accepted"]:
            tracked.server = event["server_id"]
    elif kind == "goal":
        tracked.name = event["name"]
        tracked.method = event["parameters"]["method"] or "ga"
        tracked.generations = event["parameters"]["generations"]
        if recorder is not None:
            try:
                tracked.recording = GoalRecording.start(
                    recorder,
                    goal_id=goal_id,
                    origin="monitor",
                    object_name=event["name"],
                    object_source=event["source"],
                    positions=event["positions"],
                    normals=event["normals"],
                    parameters=event["parameters"],
                )
            except sqlite3.IntegrityError:
                tracked.recording = None  # another graspga process records this goal already
    elif kind == "feedback":
        f = event["feedback"]
        tracked.generation = f["generation"]
        tracked.best_epsilon = f["best_epsilon"]
        tracked.unique = f["unique_force_closure"]
        if tracked.recording is not None:
            tracked.recording.feedback(f)
    elif kind == "result":
        result = event["result"]
        tracked.status = result["status_name"]
        tracked.unique = result["unique_force_closure"]
        tracked.best_epsilon = max(tracked.best_epsilon, result["best_epsilon"])
        if tracked.recording is not None:
            record = json.loads(result["record"]) if result["record"] else None
            tracked.recording.finish(result["status_name"], result["message"], record, result["estimated_normals"])
