"""`graspga serve`: the JSON API over real recorded runs, static files, server-sent events, and
starting / canceling runs through a fake `graspga plan` (tests/fake_plan.py)."""

from __future__ import annotations

import http.client
import json
import os
import socket
import sys
import threading
import time
from pathlib import Path
from urllib.parse import urlsplit

import numpy as np
import pytest

from graspga import fields
from graspga.recorder import Recorder, import_record
from graspga.server.http import HttpLimits, make_server
from offline_runs import offline_run

HERE = Path(__file__).resolve().parent
FAKE_PLAN = [sys.executable, str(HERE / "fake_plan.py")]
SECRET = "graspga-test-secret"
TIMEOUT_S = 20.0


# -- fixtures -------------------------------------------------------------------------------
@pytest.fixture(scope="session")
def offline():
    """Two real runs on the same duck: GA and random search."""
    return {method: offline_run("duck", method=method) for method in ("ga", "random")}


@pytest.fixture()
def db(tmp_path, offline):
    path = tmp_path / "runs.sqlite"
    with Recorder(path) as recorder:
        ids = {
            method: import_record(recorder, record, positions, normals)
            for method, (record, positions, normals) in offline.items()
        }
    return path, ids


@pytest.fixture()
def web_root(tmp_path):
    """A viewer root with a sibling secret, and symlinks that lead out of it."""
    top = tmp_path / "site"
    root = top / "dist"
    (root / "assets").mkdir(parents=True)
    (root / "index.html").write_text("<!doctype html><title>graspga</title>")
    (root / "main.js").write_text("export const x = 1;\n")
    (root / "assets" / "style.css").write_text("body {}\n")
    (top / "secret.txt").write_text(SECRET)
    (root / "leak.txt").symlink_to(top / "secret.txt")
    (root / "up").symlink_to(top)
    (root / "same.js").symlink_to(root / "main.js")
    return root


@pytest.fixture()
def serve(db, web_root, monkeypatch, tmp_path):
    """Starts servers on free ports; stops them and every run they started at the end."""
    monkeypatch.setenv("FAKE_PLAN_ARGV_LOG", str(tmp_path / "argv.jsonl"))
    started = []

    def start(**options):
        options.setdefault("plan_command", FAKE_PLAN)
        httpd, url = make_server(db[0], port=0, web_root=web_root, **options)
        thread = threading.Thread(target=httpd.serve_forever, args=(0.05,), daemon=True)
        thread.start()
        started.append((httpd, thread))
        return Api(url)

    yield start
    for httpd, thread in started:
        httpd.shutdown()
        httpd.server_close()
        thread.join(5)


class Api:
    """Raw HTTP: http.client sends the path exactly as given (no normalisation of `..`)."""

    def __init__(self, url: str):
        self.url = url
        self.host, self.port = urlsplit(url).hostname, urlsplit(url).port

    def request(self, method, path, body=None, headers=None):
        connection = http.client.HTTPConnection(self.host, self.port, timeout=TIMEOUT_S)
        try:
            if isinstance(body, (dict, list)):
                body = json.dumps(body)
                headers = {"Content-Type": "application/json", **(headers or {})}
            connection.request(method, path, body=body, headers=headers or {})
            response = connection.getresponse()
            return response.status, response.getheader("Content-Type", ""), response.read()
        finally:
            connection.close()

    def json(self, method, path, body=None, headers=None):
        status, content_type, data = self.request(method, path, body, headers)
        assert content_type.startswith("application/json"), (status, content_type, data)
        return status, json.loads(data)

    def get(self, path):
        status, data = self.json("GET", path)
        assert status == 200, (path, status, data)
        return data

    def events(self, path):
        """(name, data, arrival time) of every server-sent event until the server ends the
        stream."""
        connection = http.client.HTTPConnection(self.host, self.port, timeout=TIMEOUT_S)
        try:
            connection.request("GET", path)
            response = connection.getresponse()
            assert response.status == 200
            assert response.getheader("Content-Type").startswith("text/event-stream")
            events, fields = [], {}
            for raw in response:
                line = raw.decode().rstrip("\n")
                if not line:
                    if "event" in fields:
                        events.append((fields["event"], json.loads(fields["data"]), time.monotonic()))
                    fields = {}
                elif not line.startswith(":"):
                    key, _, value = line.partition(": ")
                    fields[key] = value
            return events
        finally:
            connection.close()


def wait_for(predicate, what, timeout=TIMEOUT_S):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        value = predicate()
        if value:
            return value
        time.sleep(0.05)
    raise AssertionError(f"timed out waiting for {what}")


def run_with_goal(api, goal_id):
    return next((row for row in api.get("/api/runs") if row["goal_id"] == goal_id), None)


def argv_log(tmp_path, command="plan"):
    """The command lines the fake `graspga` ran as ``command`` (all of them for None): the
    server also runs ``runs --resume`` and ``ping`` in the background, at its own time."""
    log = tmp_path / "argv.jsonl"
    lines = [json.loads(line) for line in log.read_text().splitlines()] if log.exists() else []
    return [argv for argv in lines if command is None or argv[0] == command]


# -- reading runs ------------------------------------------------------------------------------
def test_list_runs_is_the_recorders(serve, db):
    api = serve()
    with Recorder(db[0]) as recorder:
        assert api.get("/api/runs") == json.loads(json.dumps(recorder.list_runs()))
    assert [row["id"] for row in api.get("/api/runs")] == sorted(db[1].values(), reverse=True)


def test_run_record_has_the_recorded_grasps(serve, db, offline):
    api = serve()
    for method, run_id in db[1].items():
        record = api.get(f"/api/runs/{run_id}")
        with Recorder(db[0]) as recorder:
            assert record == json.loads(json.dumps(recorder.run_record(run_id)))
        original = offline[method][0]
        assert record["schema"] == "graspga.run/1"
        assert (record["id"], record["status"]) == (run_id, "succeeded")
        assert record["search"]["method"] == method
        assert record["grasps"] == original["grasps"] and record["grasps"]
        assert record["generations"] == original["generations"]
        assert record["contact_model"]["friction_half_angle_deg"] == 10.0


def test_points_are_the_sampled_points(serve, db, offline):
    api = serve()
    _, positions, normals = offline["ga"]
    points = api.get(f"/api/runs/{db[1]['ga']}/points")
    assert points["count"] == len(positions) == 300
    assert points["positions"] == [c for p in positions for c in p]
    assert points["normals"] == [c for n in normals for c in n]


def test_points_without_normals_are_null(serve, db, offline):
    record, positions, _ = offline["ga"]
    with Recorder(db[0]) as recorder:
        run_id = import_record(recorder, record, positions, None)
    assert serve().get(f"/api/runs/{run_id}/points")["normals"] is None


@pytest.mark.parametrize("path", ["/api/runs/7", "/api/runs/7/points", "/api/runs/7/events", "/api/runs/7/cancel"])
def test_unknown_run_is_404(serve, path):
    method = "POST" if path.endswith("cancel") else "GET"
    assert serve().json(method, path) == (404, {"error": "no run 7"})


@pytest.mark.parametrize(
    "method, path, status",
    [
        ("GET", "/api/runs/abc", 404),
        ("GET", "/api/nothing", 404),
        ("GET", "/api", 404),
        ("DELETE", "/api/runs", 501),
        ("POST", "/api/server", 405),
        ("GET", "/api/runs/1/cancel", 405),
        ("POST", "/index.html", 405),
        ("GET", "/api/goals/00000000-0000-0000-0000-000000000000", 404),
    ],
)
def test_other_routes_are_refused(serve, method, path, status):
    code, _, body = serve().request(method, path)
    assert code == status
    if status != 501:  # http.server answers unknown methods itself, in HTML
        assert "error" in json.loads(body)


def test_foreign_host_names_are_refused(serve):
    """DNS rebinding: a page at evil.example resolving to 127.0.0.1 must not read the runs."""
    api = serve()
    assert api.json("GET", "/api/runs", headers={"Host": "evil.example:8000"})[0] == 403
    assert api.json("GET", "/api/runs", headers={"Host": f"localhost:{api.port}"})[0] == 200


# -- static files ------------------------------------------------------------------------------
@pytest.mark.parametrize(
    "path, content_type, text",
    [
        ("/", "text/html", "<!doctype html>"),
        ("/index.html", "text/html", "<title>"),
        ("/main.js", "text/javascript", "export"),
        ("/assets/style.css", "text/css", "body"),
        ("/same.js?v=1", "text/javascript", "export"),
        ("/assets/", "application/json", "no file"),
    ],
)
def test_static_files_come_from_the_web_root(serve, path, content_type, text):
    _, got_type, body = serve().request("GET", path)
    assert got_type.startswith(content_type)
    assert text in body.decode()


@pytest.mark.parametrize(
    "path, status",
    [
        ("/../secret.txt", 403),
        ("/%2e%2e/secret.txt", 403),
        ("/%2E%2E%2Fsecret.txt", 403),
        ("/..%2fsecret.txt", 403),
        ("/assets/../../secret.txt", 403),
        ("/assets/%2e%2e/%2e%2e/secret.txt", 403),
        ("/%2e%2e%5csecret.txt", 403),
        ("/..\\secret.txt", 403),
        ("//etc/passwd", 404),
        ("/%2f%2e%2e/secret.txt", 403),
        ("/%2fetc%2fpasswd", 403),
        ("/%00", 403),
        ("/leak.txt", 403),
        ("/up/secret.txt", 403),
        ("/%252e%252e/secret.txt", 404),
        ("/etc/passwd", 404),
        ("/%ff", 400),
        ("http://127.0.0.1/../secret.txt", 403),
        ("secret.txt", 400),
    ],
)
def test_paths_outside_the_web_root_are_refused(serve, path, status):
    code, content_type, body = serve().request("GET", path)
    assert code == status, body
    assert content_type.startswith("application/json")
    assert SECRET not in body.decode(errors="replace") and "root:" not in body.decode(errors="replace")


def test_unbuilt_viewer_says_how_to_build_it(db, tmp_path):
    httpd, url = make_server(db[0], port=0, web_root=tmp_path / "missing")
    thread = threading.Thread(target=httpd.serve_forever, args=(0.05,), daemon=True)
    thread.start()
    try:
        status, body = Api(url).json("GET", "/")
        assert status == 404 and "npm run build" in body["error"]
    finally:
        httpd.shutdown()
        httpd.server_close()


# -- server-sent events ------------------------------------------------------------------------
def test_events_stream_a_run_being_written_and_end_with_it(serve, db, offline):
    record, positions, normals = offline["ga"]
    with Recorder(db[0]) as recorder:
        run_id = recorder.start_run(
            goal_id="live",
            origin="plan",
            object_name="duck",
            object_source="builtin:duck",
            positions=positions,
            normals=normals,
            parameters=fields.record_parameters(record),
        )
    writing = threading.Event()

    def write():
        with Recorder(db[0]) as recorder:
            writing.set()
            for generation in record["generations"][:4]:
                time.sleep(0.15)
                recorder.add_generation(run_id, generation)
            time.sleep(0.15)
            recorder.finish_run(run_id, "succeeded", "", record)  # adds generations 4 and 5

    writer = threading.Thread(target=write)
    writer.start()
    writing.wait()
    start = time.monotonic()
    events = serve().events(f"/api/runs/{run_id}/events")
    writer.join()
    end = time.monotonic()
    assert end - start < 5
    generations = [data for name, data, _ in events if name == "generation"]
    statuses = [data["status"] for name, data, _ in events if name == "status"]
    assert generations == record["generations"]
    assert statuses[0] == "running" and statuses[-1] == "succeeded"
    assert events[-1][0] == "status"
    # Live: generation 0 arrived as it was written, not at the end of the run.
    first = next(t for name, _, t in events if name == "generation")
    assert end - first > 0.3


def test_events_of_a_finished_run_replay_it_and_end(serve, db, offline):
    events = serve().events(f"/api/runs/{db[1]['random']}/events")
    assert [d for name, d, _ in events if name == "generation"] == offline["random"][0]["generations"]
    assert [(name, d["status"]) for name, d, _ in events if name == "status"] == [("status", "succeeded")]
    assert events[-1][0] == "status"


def test_events_resume_after_last_event_id(serve, db):
    api = serve()
    connection = http.client.HTTPConnection(api.host, api.port, timeout=TIMEOUT_S)
    connection.request("GET", f"/api/runs/{db[1]['ga']}/events", headers={"Last-Event-ID": "3"})
    text = connection.getresponse().read().decode()
    connection.close()
    assert "id: 3\n" not in text and "id: 4\n" in text and "id: 5\n" in text


# -- starting and canceling runs -----------------------------------------------------------------
GOOD = {
    "object": "duck",
    "method": "ga",
    "points": 300,
    "population": 20,
    "generations": 5,
    "seed": 1,
    "friction_half_angle_deg": 10.0,
    "cone_edges": 8,
    "metric": "L1",
}


@pytest.mark.parametrize(
    "change, field",
    [
        ({"object": "cube"}, "object"),
        ({"object": None}, "object"),
        ({"method": "annealing"}, "method"),
        ({"points": "many"}, "points"),
        ({"points": 3}, "points"),
        ({"points": True}, "points"),
        ({"population": 1}, "population"),
        ({"generations": 0}, "generations"),
        ({"generations": 2.5}, "generations"),
        ({"seed": -1}, "seed"),
        ({"friction_half_angle_deg": 90}, "friction_half_angle_deg"),
        ({"friction_half_angle_deg": 0}, "friction_half_angle_deg"),
        ({"friction_half_angle_deg": "10"}, "friction_half_angle_deg"),
        ({"half_angle": 10.0}, "friction_half_angle_deg"),  # the alias, given twice
        ({"mutation_scheme": "swap"}, "mutation_scheme"),
        ({"time_limit_s": -1}, "time_limit_s"),
        ({"cone_edges": 2}, "cone_edges"),
        ({"cone_edges": 65}, "cone_edges"),
        ({"metric": "l2"}, "metric"),
        ({"colour": "red"}, "colour"),
        ({"fingers": 6}, "fingers"),
        ({"exclude_halfspace": [[0, 0, -1]]}, "exclude_halfspace"),
        ({"exclude_halfspace": "0,0,-1,0.1"}, "exclude_halfspace"),  # a list of tuples, not flag text
        ({"approach": [[0, 0, 1, 30], [1, 0, 0, 30]]}, "approach"),
        ({"frame_id": "base link"}, "frame_id"),
        ({"frame_id": ""}, "frame_id"),
        ({"unit": "inch"}, "unit"),
    ],
)
def test_start_validates_every_field(serve, change, field, tmp_path):
    body = {**GOOD, **change}
    if change.get("object", "") is None:
        del body["object"]
    status, answer = serve().json("POST", "/api/runs", body)
    assert status == 400
    assert answer["field"] == field and answer["error"].startswith(field + ":")
    assert argv_log(tmp_path) == []  # nothing was started


@pytest.mark.parametrize(
    "body, headers, status",
    [
        ("[1, 2]", {"Content-Type": "application/json"}, 400),
        ("{not json", {"Content-Type": "application/json"}, 400),
        (json.dumps(GOOD), {"Content-Type": "text/plain"}, 415),
        (json.dumps(GOOD), {"Content-Type": "application/json", "Origin": "http://evil.example"}, 403),
    ],
)
def test_start_refuses_bad_requests(serve, body, headers, status, tmp_path):
    assert serve().json("POST", "/api/runs", body, headers)[0] == status
    assert argv_log(tmp_path) == []


def test_schema_lists_every_field_a_run_takes(serve):
    answer = serve().get("/api/schema")
    assert answer["objects"] == ["duck", "ellipsoid42", "torus"]
    names = [entry["name"] for entry in answer["fields"]]
    assert names == [entry["name"] for entry in fields.schema() if entry["service"]]
    population = answer["fields"][names.index("population")]
    assert (population["default"], population["min"], population["max"]) == (100, 2, 1_000_000)
    assert "mutation_scheme" in names and "threads" not in names  # threads: offline only
    halfspace = answer["fields"][names.index("exclude_halfspace")]
    assert (halfspace["type"], halfspace["default"], halfspace["arity"], halfspace["syntax"]) == (
        "tuples",
        [],
        4,
        "NX,NY,NZ,D",
    )
    frame_id = answer["fields"][names.index("frame_id")]
    assert (frame_id["type"], frame_id["default"], frame_id["max_items"]) == ("text", "object", 256)


def test_start_passes_tuples_and_text_as_the_cli_takes_them(serve, db, tmp_path):
    """Each tuple becomes one flag (joined to it when it starts with '-'), and the recorded run
    holds the lists and the frame as C++ writes them."""
    api = serve()
    constraints = {"exclude_halfspace": [[0, 0, -1, 0.3], [-1, 0, 0, 0.5]], "approach": [[0, 0, 1, 120]]}
    status, answer = api.json(
        "POST",
        "/api/runs",
        {"object": "duck", "points": 300, "population": 20, "generations": 3, "fingers": 3, "frame_id": "duck/base"}
        | constraints,
    )
    assert status == 202, answer
    argv = wait_for(lambda: argv_log(tmp_path), "the plan command")[0]
    assert argv[argv.index("--fingers") + 1] == "3" and argv[argv.index("--frame-id") + 1] == "duck/base"
    assert argv[argv.index("--exclude-halfspace") + 1] == "0,0,-1,0.3"
    assert "--exclude-halfspace=-1,0,0,0.5" in argv and argv[argv.index("--approach") + 1] == "0,0,1,120"
    goal = wait_for(lambda: (g := api.get(f"/api/goals/{answer['goal_id']}")) and not g["running"] and g, "the exit")
    assert goal["returncode"] == 0, goal["stderr"]
    row = run_with_goal(api, answer["goal_id"])
    assert row["exclude_halfspace"] == constraints["exclude_halfspace"] and row["fingers"] == 3
    record = api.get(f"/api/runs/{row['id']}")
    assert record["hand"]["exclude_halfspace"] == constraints["exclude_halfspace"]
    assert record["hand"]["approach"] == constraints["approach"] and record["hand"]["fingers"] == 3
    assert record["frame"] == {"frame_id": "duck/base", "unit": "m"}
    assert all(len(grasp["indices"]) == 3 and "pose" in grasp for grasp in record["grasps"])
    assert all(len(generation["best_grasp"]) == 3 for generation in record["generations"])


def test_start_takes_aliases_and_canonical_choices(serve, tmp_path):
    status, _ = serve().json(
        "POST",
        "/api/runs",
        {
            "object": "DUCK",
            "half_angle": 12.5,
            "metric": "linf",
            "mutation_scheme": "gene",
            "points": 300,
            "generations": 2,
            "population": 10,
        },
    )
    assert status == 202
    argv = wait_for(lambda: argv_log(tmp_path), "the plan command")[0]
    assert argv[1] == "duck"
    assert argv[argv.index("--friction-half-angle-deg") + 1] == "12.5"
    assert argv[argv.index("--metric") + 1] == "Linf"
    assert argv[argv.index("--mutation-scheme") + 1] == "gene"


def test_start_runs_the_plan_command_and_the_run_completes(serve, db, offline, tmp_path):
    api = serve(domain=7, action_name="test/plan")
    status, answer = api.json(
        "POST", "/api/runs", {"object": "duck", "method": "random", "points": 300, "population": 20, "generations": 5}
    )
    assert status == 202
    goal_id = answer["goal_id"]
    row = wait_for(
        lambda: (r := run_with_goal(api, goal_id)) and r["status"] != "running" and r, "the started run to finish"
    )
    assert row["status"] == "succeeded" and row["origin"] == "plan"
    record = api.get(f"/api/runs/{row['id']}")
    assert record["grasps"] == offline["random"][0]["grasps"]  # same parameters, same seed
    assert argv_log(tmp_path) == [
        [
            "plan",
            "duck",
            "--db",
            str(db[0].resolve()),
            "--goal-id",
            goal_id,
            "--method",
            "random",
            "--points",
            "300",
            "--population",
            "20",
            "--generations",
            "5",
            "--domain",
            "7",
            "--action-name",
            "test/plan",
            "--quiet",
        ]
    ]  # the other fields: the table's defaults
    goal = wait_for(lambda: (g := api.get(f"/api/goals/{goal_id}")) and not g["running"] and g, "the planner to exit")
    assert (goal["returncode"], goal["run_id"]) == (0, row["id"])


def test_cancel_interrupts_the_run_started_here(serve, monkeypatch):
    monkeypatch.setenv("FAKE_PLAN_DELAY", "0.3")
    api = serve()
    goal_id = api.json("POST", "/api/runs", {**GOOD, "generations": 30})[1]["goal_id"]
    row = wait_for(lambda: run_with_goal(api, goal_id), "the run row")
    wait_for(lambda: api.get(f"/api/runs/{row['id']}")["generations"], "a generation")
    assert api.json("POST", f"/api/runs/{row['id']}/cancel") == (202, {"run_id": row["id"], "goal_id": goal_id})
    final = wait_for(
        lambda: (r := api.get(f"/api/runs/{row['id']}"))["status"] != "running" and r,
        "the cancel to be recorded",
        timeout=5,
    )
    assert final["status"] == "canceled" and final["stopped"]
    assert 0 < len(final["generations"]) < 31
    status, answer = api.json("POST", f"/api/runs/{row['id']}/cancel")
    assert status == 409 and "not running" in answer["error"]


def test_cancel_of_a_run_not_started_here_is_409(serve, db, offline):
    record, positions, normals = offline["ga"]
    with Recorder(db[0]) as recorder:  # running, recorded by this (live) process
        run_id = recorder.start_run(
            goal_id="elsewhere",
            origin="plan",
            object_name="duck",
            object_source="",
            positions=positions,
            normals=normals,
            parameters=fields.record_parameters(record),
        )
    api = serve()
    status, answer = api.json("POST", f"/api/runs/{run_id}/cancel")
    assert status == 409 and "not started by this server" in answer["error"]
    status, answer = api.json("POST", f"/api/runs/{db[1]['ga']}/cancel")
    assert status == 409 and "not running (succeeded)" in answer["error"]


def test_shutdown_cancels_the_runs_it_started(db, web_root, monkeypatch):
    monkeypatch.setenv("FAKE_PLAN_DELAY", "0.3")
    httpd, url = make_server(db[0], port=0, web_root=web_root, plan_command=FAKE_PLAN)
    thread = threading.Thread(target=httpd.serve_forever, args=(0.05,), daemon=True)
    thread.start()
    api = Api(url)
    goal_id = api.json("POST", "/api/runs", {**GOOD, "generations": 30})[1]["goal_id"]
    wait_for(lambda: run_with_goal(api, goal_id), "the run row")
    httpd.shutdown()
    httpd.server_close()
    with Recorder(db[0]) as recorder:
        row = next(r for r in recorder.list_runs() if r["goal_id"] == goal_id)
    assert row["status"] == "canceled"


def test_a_planner_that_fails_reports_it(serve, monkeypatch):
    monkeypatch.setenv("FAKE_PLAN_EXIT", "3")
    api = serve()
    goal_id = api.json("POST", "/api/runs", GOOD)[1]["goal_id"]
    goal = wait_for(lambda: (g := api.get(f"/api/goals/{goal_id}")) and not g["running"] and g, "the planner to exit")
    assert goal["returncode"] == 3 and goal["run_id"] is None
    assert "no grasp-planning server" in goal["stderr"]


# -- /api/server ------------------------------------------------------------------------------
@pytest.mark.parametrize("exit_code, available", [("0", True), ("3", False), ("1", False)])
def test_server_availability_comes_from_ping(serve, monkeypatch, tmp_path, exit_code, available):
    monkeypatch.setenv("FAKE_PING_EXIT", exit_code)
    api = serve(domain=12, action_name="test/plan")
    answer = api.get("/api/server")
    assert answer["available"] is available
    assert (answer["domain"], answer["action_name"]) == (12, "test/plan")
    assert bool(answer["message"]) is not available
    assert [s["host"] for s in answer["servers"]] == (["fake"] if available else [])
    api.get("/api/server")  # cached: no second ping
    pings = argv_log(tmp_path, "ping")
    assert pings == [["ping", "--json", "--domain", "12", "--action-name", "test/plan", "--server-timeout", "1"]]


def test_every_command_serve_runs_gets_its_security_directory(serve, tmp_path):
    api = serve(domain=12, action_name="test/plan", security="/etc/graspga/security")
    api.get("/api/server")
    goal_id = api.json("POST", "/api/runs", GOOD)[1]["goal_id"]
    wait_for(lambda: run_with_goal(api, goal_id), "the run row")
    assert wait_for(lambda: argv_log(tmp_path, "runs"), "graspga runs --resume")
    for command in ("ping", "plan", "runs"):
        argv = argv_log(tmp_path, command)[0]
        assert argv[argv.index("--security") + 1] == "/etc/graspga/security", argv
        assert argv[argv.index("--domain") + 1] == "12", argv


def test_serve_resumes_interrupted_runs_at_start(serve, tmp_path):
    serve(domain=12, action_name="test/plan")
    assert wait_for(
        lambda: any(argv[1] == "--resume" and "12" in argv for argv in argv_log(tmp_path, "runs")),
        "graspga runs --resume",
    )


def test_real_cli_ping_without_a_service_says_unavailable(serve, domain):
    """The real `graspga ping` (this interpreter's -m graspga) on a domain nobody serves
    (`domain` and `server` are conftest.py's: a domain of its own, a real graspga-server)."""
    api = serve(plan_command=None, domain=domain)
    start = time.monotonic()
    answer = api.get("/api/server")
    assert answer["available"] is False and answer["message"], answer
    assert time.monotonic() - start < 15, answer


GRASPGA_SERVER = Path(os.environ.get("GRASPGA_BUILD_DIR", HERE.parents[2] / "build")) / "bin" / "graspga-server"


@pytest.mark.skipif(not GRASPGA_SERVER.is_file(), reason="graspga-server is not built")
def test_real_cli_plans_on_a_real_service(serve, server, offline):
    """POST /api/runs through the real `graspga plan` against a real graspga-server."""
    api = serve(plan_command=None, domain=server.domain)
    assert wait_for(lambda: api.get("/api/server")["available"], "graspga ping to find it")
    goal_id = api.json("POST", "/api/runs", {**GOOD, "method": "random"})[1]["goal_id"]
    goal = wait_for(
        lambda: (g := api.get(f"/api/goals/{goal_id}")) and not g["running"] and g, "graspga plan to finish"
    )
    assert goal["returncode"] == 0, goal["stderr"]
    record = api.get(f"/api/runs/{goal['run_id']}")
    assert record["status"] == "succeeded"
    assert [g["indices"] for g in record["grasps"]] == [g["indices"] for g in offline["random"][0]["grasps"]]


# -- limits: what one client can take of the server -----------------------------------------
def limited_server(db, web_root, **limits):
    httpd, url = make_server(db[0], port=0, web_root=web_root, plan_command=FAKE_PLAN, limits=HttpLimits(**limits))
    thread = threading.Thread(target=httpd.serve_forever, args=(0.05,), daemon=True)
    thread.start()
    return httpd, Api(url)


@pytest.fixture()
def limited(db, web_root, monkeypatch, tmp_path):
    monkeypatch.setenv("FAKE_PLAN_ARGV_LOG", str(tmp_path / "argv.jsonl"))
    started = []

    def start(**limits):
        httpd, api = limited_server(db, web_root, **limits)
        started.append(httpd)
        return api

    yield start
    for httpd in started:
        httpd.shutdown()
        httpd.server_close()


def running_run(db):
    """A run that stays `running` (no one finishes it), so its event stream stays open."""
    with Recorder(db[0]) as recorder:
        return recorder.start_run(
            goal_id=None,
            origin="test",
            object_name="cube",
            object_source="test",
            positions=np.eye(4, 3),
            normals=None,
            parameters=fields.with_defaults({}, fields.schema()),
        )


def raw_socket(api):
    return socket.create_connection((api.host, api.port), timeout=TIMEOUT_S)


def read_all(sock):
    chunks = []
    while chunk := sock.recv(65536):
        chunks.append(chunk)
    return b"".join(chunks)


def test_an_oversized_body_gets_413_unread(limited, tmp_path):
    api = limited(max_body_bytes=1000)
    body = json.dumps({**GOOD, "pad": "x" * 2000})
    status, answer = api.json("POST", "/api/runs", body, {"Content-Type": "application/json"})
    assert status == 413
    assert answer["error"] == f"the request body of {len(body)} bytes is over 1000 bytes"
    assert argv_log(tmp_path) == []
    assert api.json("POST", "/api/runs", GOOD)[0] == 202  # a body within the limit still starts


def test_a_body_shorter_than_its_length_is_refused(limited):
    api = limited(request_timeout_s=0.5)
    with raw_socket(api) as sock:
        sock.sendall(
            b"POST /api/runs HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\n"
            b'Content-Length: 100\r\n\r\n{"object":'
        )
        sock.shutdown(socket.SHUT_WR)
        answer = read_all(sock)
    assert answer.startswith(b"HTTP/1.0 400"), answer
    assert b"the request body ended after 10 of its 100 bytes" in answer


@pytest.mark.parametrize(
    "sent",
    [
        b"",
        b"GET /api/sche",
        b"GET /api/schema HTTP/1.1\r\nHost: 127.0.0.1\r\n",
        b"POST /api/runs HTTP/1.1\r\n"
        b'Host: 127.0.0.1\r\nContent-Type: application/json\r\nContent-Length: 50\r\n\r\n{"obj',
    ],
    ids=["nothing", "half a request line", "headers without their end", "half a body"],
)
def test_a_stalled_request_is_closed_after_the_timeout(limited, sent):
    api = limited(request_timeout_s=0.5)
    with raw_socket(api) as sock:
        sock.sendall(sent)
        start = time.monotonic()
        answer = read_all(sock)  # the server closes it (with 400 for a body cut short)
        waited = time.monotonic() - start
    assert 0.4 < waited < 5.0, waited
    assert answer == b"" or answer.startswith(b"HTTP/1.0 400"), answer
    assert api.get("/api/schema")["objects"]  # and serves the next one


def test_event_streams_are_limited_and_leave_connections_for_the_rest(limited, db):
    api = limited(max_event_streams=3, max_connections=8)
    run_id = running_run(db)
    streams = []
    try:
        for _ in range(3):
            sock = raw_socket(api)
            sock.sendall(f"GET /api/runs/{run_id}/events HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n".encode())
            assert sock.recv(12) == b"HTTP/1.0 200"
            streams.append(sock)
        status, _, data = api.request("GET", f"/api/runs/{run_id}/events")
        assert status == 503
        assert json.loads(data) == {"error": "too many open event streams (at most 3); retry later"}
        assert api.get("/api/schema")["objects"]  # reads still work
        assert api.json("POST", "/api/runs", GOOD)[0] == 202  # and so do starts
    finally:
        for sock in streams:
            sock.close()
    # A closed stream gives its slot back (the server notices at its next write).
    with Recorder(db[0]) as recorder:
        recorder.finish_run(run_id, "canceled", "test over", None)
    wait_for(lambda: api.request("GET", f"/api/runs/{run_id}/events")[0] == 200, "a free event-stream slot")


def test_connections_past_the_limit_get_503_without_a_thread(limited):
    api = limited(max_connections=4, request_timeout_s=5.0)
    idle = [raw_socket(api) for _ in range(4)]
    try:
        time.sleep(0.2)  # accepted, each holding a thread waiting for its request
        threads = threading.active_count()
        with raw_socket(api) as sock:
            answer = read_all(sock)
        assert answer.startswith(b"HTTP/1.0 503 Service Unavailable"), answer
        assert b"Retry-After: 1" in answer
        assert b'"too many connections (at most 4); retry"' in answer
        assert threading.active_count() == threads
    finally:
        for sock in idle:
            sock.close()
    assert wait_for(lambda: api.request("GET", "/api/schema")[0] == 200, "a free connection")


def test_malformed_requests_get_json_errors_with_a_status_line(serve):
    api = serve()
    for raw, status, error in [
        (b"BREW / HTCPCP/1.0\r\n\r\n", b"400", "Bad request version ('HTCPCP/1.0')"),
        (b"GET /api/schema\r\n\r\n", b"400", "HTTP/0.9 requests are not served; use HTTP/1.0 or HTTP/1.1"),
        (b"POST /api/runs\r\n\r\n", b"400", "Bad HTTP/0.9 request type ('POST')"),
        (b"DELETE /api/runs/1 HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n", b"501", "Unsupported method ('DELETE')"),
    ]:
        with raw_socket(api) as sock:
            sock.sendall(raw)
            answer = read_all(sock)
        head, _, body = answer.partition(b"\r\n\r\n")
        assert head.startswith(b"HTTP/1.0 " + status), answer
        assert b"Content-Type: application/json" in head
        assert json.loads(body) == {"error": error}
