"""The graspga CLI against a real graspga-server process and a real SQLite file."""

from __future__ import annotations

import json
import os
import signal
import sqlite3
import subprocess
import threading

import pytest

import graspga
from conftest import cli_command, run_cli, wait_until
from offline_runs import OFFLINE

SMALL = ["--points", "300", "--population", "20", "--generations", "6", "--seed", "3"]


def start_torus_plan(server, db, generations: int, *extra: str, capture: bool = False) -> subprocess.Popen:
    """`graspga plan torus` (300 points, population 20) in the background, as a user starts it;
    its output captured as text, or discarded."""
    output = subprocess.PIPE if capture else subprocess.DEVNULL
    command = [*cli_command(), "plan", "torus", "--points", "300", "--generations", str(generations)]
    command += ["--population", "20", *extra, "--domain", str(server.domain), "--db", str(db)]
    return subprocess.Popen(command, stdout=output, stderr=output, text=True)


def generations_recorded(db, run_id=1) -> int:
    if not db.exists():
        return 0
    with sqlite3.connect(db) as connection:
        try:
            return connection.execute("SELECT COUNT(*) FROM generations WHERE run_id = ?", (run_id,)).fetchone()[0]
        except sqlite3.OperationalError:
            return 0


def test_plan_records_the_run_and_export_matches_the_json(server, db, tmp_path):
    out = tmp_path / "run.json"
    result = run_cli("plan", "torus", *SMALL, "--domain", str(server.domain), "--db", str(db), "--json", str(out))
    assert result.returncode == 0, result.stderr
    assert "run 1 succeeded" in result.stdout
    record = json.loads(out.read_text())
    assert record["schema"] == "graspga.run/1"
    assert len(record["generations"]) == 7
    exported = json.loads(run_cli("export", "1", "--db", str(db)).stdout)
    assert exported["grasps"] == record["grasps"]
    assert [g["best_epsilon"] for g in exported["generations"]] == [g["best_epsilon"] for g in record["generations"]]
    listing = run_cli("runs", "--db", str(db)).stdout
    assert "torus" in listing and "succeeded" in listing
    csv = run_cli("export", "1", "--format", "csv", "--db", str(db)).stdout.splitlines()
    assert csv[0].startswith("rank,epsilon,index_0,contact_0_x") and "index_3" in csv[0] and "index_4" not in csv[0]
    assert len(csv) == 1 + len(record["grasps"])
    assert "unique force-closure grasps" in run_cli("show", "1", "--db", str(db)).stdout
    assert run_cli("delete", "1", "--db", str(db)).returncode == 0
    missing = run_cli("show", "1", "--db", str(db))
    assert missing.returncode == 1, missing.stderr
    assert "no run 1 in" in missing.stderr


def test_plan_matches_an_offline_run_with_the_same_seed(server, db):
    run = run_cli("plan", "ellipsoid42", *SMALL, "--domain", str(server.domain), "--db", str(db), "--json", "-", "-q")
    assert run.returncode == 0, run.stderr
    record = json.loads(run.stdout[run.stdout.index("{") :])
    duck = graspga.load_object("ellipsoid42", 300, seed=3)
    offline = graspga.plan_offline(
        duck.positions, duck.normals, name="ellipsoid42", seed=3, population=20, generations=6
    )
    assert [g["indices"] for g in record["grasps"]] == [g["indices"] for g in offline.grasps]
    assert [g["epsilon"] for g in record["grasps"]] == [g["epsilon"] for g in offline.grasps]


def test_plan_runs_the_explore_method_as_offline(server, db):
    run = run_cli(
        "plan",
        "torus",
        *SMALL,
        "--method",
        "explore",
        "--domain",
        str(server.domain),
        "--db",
        str(db),
        "--json",
        "-",
        "-q",
    )
    assert run.returncode == 0, run.stderr
    record = json.loads(run.stdout[run.stdout.index("{") :])
    assert record["search"]["method"] == "explore"
    torus = graspga.load_object("torus", 300, seed=3)
    offline = graspga.plan_offline(
        torus.positions, torus.normals, name="torus", seed=3, population=20, generations=6, method="explore"
    )
    assert [g["indices"] for g in record["grasps"]] == [g["indices"] for g in offline.grasps]
    ga = graspga.plan_offline(torus.positions, torus.normals, name="torus", seed=3, population=20, generations=6)
    assert offline.unique_force_closure > ga.unique_force_closure
    bad = run_cli("plan", "torus", "--method", "anneal", "--domain", str(server.domain), "--db", str(db))
    assert bad.returncode == 2 and "unknown value 'anneal' (expected ga, random, explore or climb)" in bad.stderr


def test_ctrl_c_cancels_the_goal_and_records_it_as_canceled(server, db):
    process = start_torus_plan(server, db, 100000, capture=True)
    assert wait_until(lambda: generations_recorded(db) >= 2)
    process.send_signal(signal.SIGINT)
    stdout, stderr = process.communicate(timeout=30)
    assert process.returncode == 5, stderr
    assert "canceling the goal" in stderr
    with graspga.Recorder(db) as recorder:
        run = recorder.get_run(1)
        assert run["status"] == "canceled"
        assert "canceled on request after" in run["message"]
        assert len(recorder.generations(1)) >= 2


def test_ctrl_c_cancels_even_when_sigint_was_ignored_at_start(server, db):
    """A background job of a script starts with SIGINT ignored, and so do its children (`graspga
    serve` started with `&`, then its `graspga plan`s): SIGINT still cancels."""
    command = [*cli_command(), "plan", "torus", "--points", "300", "--generations", "100000"]
    command += ["--population", "20", "--domain", str(server.domain), "--db", str(db)]
    process = subprocess.Popen(
        command,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_IGN),
    )
    assert wait_until(lambda: generations_recorded(db) >= 2)
    process.send_signal(signal.SIGINT)
    _, stderr = process.communicate(timeout=30)
    assert process.returncode == 5, stderr
    with graspga.Recorder(db) as recorder:
        assert recorder.get_run(1)["status"] == "canceled"


def test_a_result_that_does_not_come_in_time_ends_the_run_and_exits_seven(server, db):
    """--result-timeout bounds the whole wait: the goal is canceled on its server, the run is
    recorded aborted with the reason, and the exit code is 7."""
    process = start_torus_plan(server, db, 1000000, "--result-timeout", "2", capture=True)
    _, stderr = process.communicate(timeout=30)
    assert process.returncode == 7, stderr
    assert "within 2 s (its result timeout)" in stderr
    assert "was asked to cancel it" in stderr
    with graspga.Recorder(db) as recorder:
        run = recorder.get_run(1)
        assert run["status"] == "aborted"
        assert "its result timeout" in run["message"]


def test_the_python_client_raises_result_timeout(server):
    duck = graspga.load_object("torus", 300, seed=3)
    with graspga.Client(server.domain) as client:
        client.require_server()
        with pytest.raises(graspga.ResultTimeout, match="within 1 s"):
            client.plan(duck.positions, duck.normals, generations=1000000, population=20, result_timeout=1)
        with pytest.raises(ValueError, match="result_timeout must be >= 0"):
            client.submit(duck.positions, duck.normals, result_timeout=-1)


def test_a_killed_client_leaves_an_interrupted_run_with_its_generations(server, db):
    process = start_torus_plan(server, db, 100000)
    assert wait_until(lambda: generations_recorded(db) >= 3)
    process.kill()
    process.wait()
    listing = run_cli("runs", "--db", str(db)).stdout
    assert "interrupted" in listing
    with graspga.Recorder(db) as recorder:
        assert recorder.get_run(1)["status"] == "interrupted"
        assert len(recorder.generations(1)) >= 3


def test_runs_resume_records_the_result_a_server_still_holds(server, db):
    process = start_torus_plan(server, db, 20000, "--seed", "8")
    assert wait_until(lambda: generations_recorded(db) >= 3)
    process.kill()
    process.wait()
    # (--server-timeout: over shared memory the server answers new clients only once the killed
    # client's lease has run out, about 3 s.)
    done = run_cli(
        "runs", "--resume", "--db", str(db), "--domain", str(server.domain), "--server-timeout", "15", timeout=180
    )
    assert done.returncode == 0, done.stderr
    assert "resumed 1 interrupted runs" in done.stderr
    with graspga.Recorder(db) as recorder:
        row = recorder.get_run(1)
        assert row["status"] == "succeeded"
        assert "resumed" in row["notes"]
        assert len(recorder.generations(1)) == 20001
        offline = graspga.plan_offline(
            *_torus_points(8), name="torus", seed=8, population=20, generations=20000, threads=1
        )
        assert [g["indices"] for g in recorder.grasps(1)] == [list(g["indices"]) for g in offline.grasps]
    again = run_cli("runs", "--resume", "--db", str(db), "--domain", str(server.domain))
    assert "no interrupted runs to resume" in again.stderr


def _torus_points(seed: int):
    torus = graspga.load_object("torus", 300, seed=seed)
    return torus.positions, torus.normals


def test_ping_lists_the_servers_as_json(server, domain):
    done = run_cli("ping", "--json", "--domain", str(domain), "--server-timeout", "10")
    assert done.returncode == 0, done.stderr
    answer = json.loads(done.stdout)
    assert answer["available"] is True
    (only,) = answer["servers"]
    assert only["workers"] >= 1 and only["accepting"] is True and only["running"] == []
    assert only["max_queued"] == 16 and only["pid"] == server.process.pid


def test_two_concurrent_plans_record_into_one_database(server, db):
    processes = [
        subprocess.Popen(
            [*cli_command(), "plan", name, *SMALL, "--domain", str(server.domain), "--db", str(db), "-q"],
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
        )
        for name in ("torus", "ellipsoid42")
    ]
    for process in processes:
        process.communicate(timeout=120)
        assert process.returncode == 0
    with graspga.Recorder(db) as recorder:
        runs = recorder.list_runs()
        assert sorted(r["object_name"] for r in runs) == ["ellipsoid42", "torus"]
        assert all(r["status"] == "succeeded" and len(recorder.generations(r["id"])) == 7 for r in runs)


@pytest.mark.parametrize(
    "args, code, message",
    [
        (["plan", "teapot"], 1, "unknown object 'teapot'"),
        (["plan", "/nonexistent/part.stl"], 1, "/nonexistent/part.stl"),
        (["plan", "duck", "--population", "1"], 2, "argument --population: 1 is outside [2, 1000000]"),
        (["plan", "duck", "--half-angle", "90"], 2, "--half-angle: 90 deg is outside (0, 90)"),
        (["plan", "duck", "--friction-half-angle-deg", "0"], 2, "0 deg is outside (0, 90)"),
        (["plan", "duck", "--metric", "l2"], 2, "--metric: unknown value 'l2' (expected L1 or Linf)"),
        (["plan", "duck", "--mutation-scheme", "swap"], 2, "unknown value 'swap' (expected galib or gene)"),
        (["plan", "duck", "--threads", "2"], 2, "unrecognized arguments: --threads"),  # offline only
        (["plan", "duck", "--fingers", "6"], 2, "argument --fingers: 6 is outside [3, 5]"),
        (["plan", "duck", "--approach", "0,0,1"], 2, "argument --approach: expected 4 numbers DX,DY,DZ,DEG, got 3"),
        (["plan", "duck", "--approach", "0,0,1,9", "--approach", "1,0,0,9"], 2, "--approach: 2 given, at most 1"),
        (["plan", "duck", "--frame-id", "a b"], 2, "argument --frame-id: 'a b' has the character ' '"),
        (["plan", "duck", "--domain", "999"], 2, "--domain: domain id '999' is not an integer in [0, 232]"),
        (["show", "42"], 1, "no run 42"),
    ],
)
def test_bad_inputs_give_their_message_and_exit_code(db, args, code, message):
    result = (
        run_cli(*args, "--db", str(db))
        if args[0] != "plan"
        else run_cli(*args, "--db", str(db), "--server-timeout", "1")
    )
    assert result.returncode == code, result.stderr
    assert message in result.stderr


def test_bad_point_file_names_the_problem(db, tmp_path):
    bad = tmp_path / "scan.xyz"
    bad.write_text("0 0 0\n1 0\n")
    result = run_cli("plan", str(bad), "--db", str(db), "--server-timeout", "1")
    assert result.returncode == 1
    assert "line 2" in result.stderr


def test_no_server_is_a_clear_message_and_exit_code(domain, db):
    result = run_cli(
        "plan", "torus", "--points", "100", "--domain", str(domain), "--db", str(db), "--server-timeout", "1"
    )
    assert result.returncode == 3
    assert f"no graspga server for action 'graspga/plan_grasps' on domain {domain} within 1 s" in result.stderr
    assert run_cli("ping", "--domain", str(domain), "--server-timeout", "0.5").returncode == 3


def test_rejected_goal_is_recorded_and_exits_four(domain, db):
    from conftest import Server

    server = Server(domain, "--max-points", "100")
    try:
        result = run_cli("plan", "torus", "--points", "300", "--domain", str(domain), "--db", str(db))
        assert result.returncode == 4
        assert "goal rejected: object 'torus': has 300 points, more than the server's limit of 100" in result.stderr
        with graspga.Recorder(db) as recorder:
            assert recorder.get_run(1)["status"] == "rejected"
    finally:
        server.stop()


def test_monitor_records_goals_submitted_by_others(server, tmp_path):
    monitor_db = tmp_path / "monitor.sqlite"
    monitor = subprocess.Popen(
        [*cli_command(), "monitor", "--domain", str(server.domain), "--db", str(monitor_db), "--duration", "20"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        # The goal topic is volatile: let the monitor match before submitting.
        with graspga.Client(server.domain) as client:
            client.require_server(10)
            wait_until(lambda: False, timeout=1.5)
            duck = graspga.load_object("torus", 300, seed=4)
            run = client.plan(duck.positions, duck.normals, name="torus", seed=4, population=20, generations=5)
        assert run.status == "succeeded"

        def recorded():
            try:
                with graspga.Recorder(monitor_db) as r:
                    return any(x["status"] == "succeeded" for x in r.list_runs())
            except graspga.RecorderError:
                return False

        assert wait_until(recorded, timeout=15)
        with graspga.Recorder(monitor_db) as recorder:
            row = recorder.list_runs()[0]
            assert row["origin"] == "monitor" and row["object_name"] == "torus"
            assert [g["indices"] for g in recorder.grasps(row["id"])] == [list(g["indices"]) for g in run.grasps]
            assert len(recorder.generations(row["id"])) == 6
    finally:
        monitor.send_signal(signal.SIGINT)
        output, _ = monitor.communicate(timeout=15)
    # The servers on the domain come first: one, with its worker count.
    assert "server" in output and "workers" in output and "accepting" in output


def test_a_planned_run_is_served_with_the_grasps_export_gives(server, db, tmp_path):
    from graspga.server.http import make_server
    import urllib.request

    assert run_cli("plan", "torus", *SMALL, "--domain", str(server.domain), "--db", str(db), "-q").returncode == 0
    exported = json.loads(run_cli("export", "1", "--db", str(db)).stdout)
    web = tmp_path / "web"
    web.mkdir()
    (web / "index.html").write_text("<html></html>")
    httpd, url = make_server(db, port=0, web_root=web, domain=server.domain)
    thread = threading.Thread(target=httpd.serve_forever, daemon=True)
    thread.start()
    try:
        with urllib.request.urlopen(f"{url.rstrip('/')}/api/runs/1", timeout=10) as response:
            served = json.load(response)
        with urllib.request.urlopen(f"{url.rstrip('/')}/api/runs/1/points", timeout=10) as response:
            points = json.load(response)
    finally:
        httpd.shutdown()
        httpd.server_close()
    assert served["grasps"] == exported["grasps"]
    assert served["generations"] == exported["generations"]
    assert points["count"] == 300 and len(points["positions"]) == 900


def test_plan_records_the_mutation_scheme_it_sent(server, db):
    run = run_cli(
        "plan",
        "torus",
        *SMALL,
        "--mutation-scheme",
        "gene",
        "--domain",
        str(server.domain),
        "--db",
        str(db),
        "--json",
        "-",
        "-q",
    )
    assert run.returncode == 0, run.stderr
    record = json.loads(run.stdout[run.stdout.index("{") :])
    assert record["search"]["mutation_scheme"] == "gene"
    exported = json.loads(run_cli("export", "1", "--db", str(db)).stdout)
    assert exported["search"]["mutation_scheme"] == "gene"
    torus = graspga.load_object("torus", 300, seed=3)
    offline = graspga.plan_offline(
        torus.positions, torus.normals, name="torus", seed=3, population=20, generations=6, mutation_scheme="gene"
    )
    assert [g["indices"] for g in record["grasps"]] == [g["indices"] for g in offline.grasps]
    galib = graspga.plan_offline(torus.positions, torus.normals, name="torus", seed=3, population=20, generations=6)
    assert [g["indices"] for g in galib.grasps] != [g["indices"] for g in offline.grasps]


def test_plan_sends_the_hand_and_frame_and_records_them(server, db):
    """A 3-finger plan with two excluded half-spaces (a repeated flag, one starting with '-')
    and a frame: the server plans what graspga-offline plans, and show / export say so."""
    flags = ["--fingers", "3", "--half-angle", "20", "--exclude-halfspace", "0,0,-1,0.3"]
    flags += ["--exclude-halfspace=-1,0,0,0.5", "--frame-id", "torus_link", "--unit", "mm"]
    run = run_cli("plan", "torus", *SMALL, *flags, "--domain", str(server.domain), "--db", str(db), "--json", "-", "-q")
    assert run.returncode == 0, run.stderr
    record = json.loads(run.stdout[run.stdout.index("{") :])
    assert record["hand"]["fingers"] == 3
    assert record["hand"]["exclude_halfspace"] == [[0.0, 0.0, -1.0, 0.3], [-1.0, 0.0, 0.0, 0.5]]
    assert record["frame"] == {"frame_id": "torus_link", "unit": "mm"}
    assert record["grasps"] and all(len(grasp["indices"]) == 3 for grasp in record["grasps"])
    offline = subprocess.run(
        [str(OFFLINE), "--object", "torus", *SMALL, *flags, "--quiet", "--json", "-"],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert offline.returncode == 0, offline.stderr
    assert json.loads(offline.stdout)["grasps"] == record["grasps"]
    exported = json.loads(run_cli("export", "1", "--db", str(db)).stdout)
    for key in ("hand", "frame", "grasps"):
        assert exported[key] == record[key], key
    shown = run_cli("show", "1", "--db", str(db)).stdout
    assert "hand: fingers 3, " in shown and "exclude_halfspace 0,0,-1,0.3;-1,0,0,0.5" in shown
    assert "frame: frame_id torus_link, unit mm" in shown


def test_schema_command_lists_every_field(db):
    text = run_cli("schema").stdout
    as_json = json.loads(run_cli("schema", "--json").stdout)
    assert [f["name"] for f in as_json] == [f["name"] for f in graspga.schema()]
    for field in as_json:
        assert field["name"] in text
    assert "mutation_scheme" in text and "[2, 1000000]" in text


def test_bad_ros_domain_id_is_refused(db):
    result = run_cli("ping", env={**os.environ, "ROS_DOMAIN_ID": "banana"})
    assert result.returncode == 2
    assert result.stderr.strip() == "graspga: ROS_DOMAIN_ID: domain id 'banana' is not an integer in [0, 232]"


def offline_run_files(tmp_path):
    """A graspga-offline run on the torus: its --json record and its --points-out PLY."""
    record_path, points_path = tmp_path / "run.json", tmp_path / "points.ply"
    subprocess.run(
        [
            str(OFFLINE),
            "--object",
            "torus",
            *SMALL,
            "--quiet",
            "--json",
            str(record_path),
            "--points-out",
            str(points_path),
        ],
        check=True,
        capture_output=True,
    )
    return record_path, points_path


def test_import_records_an_offline_run_as_it_was(db, tmp_path):
    record_path, points_path = offline_run_files(tmp_path)
    result = run_cli("import", str(record_path), "--points", str(points_path), "--db", str(db))
    assert result.returncode == 0, result.stderr
    written = json.loads(record_path.read_text())
    assert result.stdout == f"imported run 1: torus, {len(written['grasps'])} grasps\n"
    exported = json.loads(run_cli("export", "1", "--db", str(db)).stdout)
    assert exported["grasps"] == written["grasps"]  # bit for bit
    assert exported["generations"] == written["generations"]
    assert exported["status"] == "succeeded"
    with sqlite3.connect(db) as connection:
        assert connection.execute("SELECT origin FROM runs").fetchall() == [("import",)]


def test_import_names_what_is_wrong(db, tmp_path):
    record_path, points_path = offline_run_files(tmp_path)
    record = json.loads(record_path.read_text())
    record["grasps"][0]["indices"][2] = 300
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps(record))
    result = run_cli("import", str(bad), "--points", str(points_path), "--db", str(db))
    assert result.returncode == 2
    assert f"run file '{bad}': grasps[0].indices[2]: 300 is outside [0, 299]" in result.stderr
    other = tmp_path / "other.ply"
    subprocess.run(
        [str(OFFLINE), "--object", "duck", *SMALL, "--quiet", "--points-out", str(other)],
        check=True,
        capture_output=True,
    )
    result = run_cli("import", str(record_path), "--points", str(other), "--db", str(db))
    assert result.returncode == 2
    assert f"point file '{other}' is not the run's: the contacts of grasp 1 are not its points" in result.stderr
    result = run_cli("import", str(tmp_path / "missing.json"), "--points", str(points_path), "--db", str(db))
    assert result.returncode == 2 and "cannot read run file" in result.stderr
    assert run_cli("runs", "--db", str(db)).stdout.count("\n") <= 1  # nothing was recorded
