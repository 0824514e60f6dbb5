"""The DDS domain: GET /api/server (whether a planning service answers, from `graspga ping`) and
GET /api/domain (its servers and every goal in flight, from `graspga monitor --json`, with the
goals started here marked)."""

from __future__ import annotations

from .request import ApiRequestHandler


def server_status(request: ApiRequestHandler) -> None:
    request.send_json(request.server.availability.get())


def domain(request: ApiRequestHandler) -> None:
    """The monitor's servers and goals in flight, with every goal started here that is still
    running (from the run database, so it is there before the monitor sees it)."""
    watch = request.server.domain_watch
    snapshot = watch.get()
    goals = {g["goal_id"]: dict(g, started_here=False, run_id=None) for g in snapshot["goals"]}
    for launch in request.server.launcher.running():
        goal = goals.setdefault(
            launch.goal_id,
            {
                "goal_id": launch.goal_id,
                "object": "",
                "method": "",
                "status": "accepted",
                "generation": -1,
                "generations": 0,
                "best_epsilon": 0.0,
                "unique": 0,
                "server": "",
            },
        )
        goal["started_here"] = True
        goal["run_id"] = None
        row = request.server.store.read(lambda r: r.find_goal_run(launch.goal_id))
        if row is not None:
            goal["run_id"] = row["id"]
            goal["object"] = goal["object"] or row["object_name"]
            goal["method"] = goal["method"] or row["method"]
            goal["generations"] = goal["generations"] or row["generations"] or 0
            last = request.server.store.read(lambda r: r.last_generation(row["id"]))
            if last is not None and last["generation"] > goal["generation"]:
                goal.update(
                    generation=last["generation"],
                    best_epsilon=last["best_epsilon"],
                    unique=last["unique_force_closure"],
                )
            if goal["status"] == "accepted" and last is not None:
                goal["status"] = "executing"
    in_flight = [g for g in goals.values() if g["status"] in ("accepted", "executing", "canceling", "unknown")]
    request.send_json(
        {
            "domain": watch.domain,
            "action_name": watch.action_name,
            "watching": snapshot["watching"],
            "message": snapshot["message"],
            "servers": snapshot["servers"],
            "goals": in_flight,
        }
    )
