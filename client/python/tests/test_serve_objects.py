"""`graspga serve` for one's own objects: uploads checked by the project's readers and kept in
the data directory, surfaces, exports byte-identical to `graspga export`, and the live domain
(a fake monitor, and a real `graspga monitor --json` beside a real server)."""

from __future__ import annotations

import hashlib
import json
import re
import subprocess
import threading
import time
from pathlib import Path
from urllib.parse import quote

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from conftest import cli_command, database_at_version, run_cli, wait_until
import graspga
from graspga import _native, fields
from graspga.recorder import Recorder
from graspga.server.http import HttpLimits
from graspga.server.objects import EXTENSIONS, safe_stem
from test_serve import Api, db, offline, serve, web_root  # noqa: F401 (fixtures)

DUCK = Path("/usr/share/assimp/models/Collada/duck.dae")
# The unit cube, wound outward, 6 quads.
CUBE_OBJ = (
    b"v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
    b"f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n"
)


def upload(api: Api, name: str, data: bytes, headers=None):
    return api.json(
        "POST",
        f"/api/objects?name={quote(name)}",
        body=data,
        headers={"Content-Type": "application/octet-stream", **(headers or {})},
    )


def wait_run(api: Api, goal_id: str) -> dict:
    answer = {}

    def ended():
        nonlocal answer
        answer = api.get(f"/api/goals/{goal_id}")
        return not answer["running"] and answer["run_id"] is not None

    assert wait_until(ended, 60), answer
    return answer


# -- uploads --------------------------------------------------------------------------------
def test_a_mesh_upload_is_stored_in_the_data_directory_and_listed(serve, db, tmp_path):
    api = serve()
    status, entry = upload(api, "my cube.obj", CUBE_OBJ)
    assert status == 201, entry
    assert entry["object"] == f"upload:{entry['id']}"
    assert (entry["name"], entry["file_name"], entry["kind"]) == ("my_cube", "my cube.obj", "mesh")
    assert (entry["vertices"], entry["faces"], entry["points"]) == (8, 12, None)  # quads triangulated
    assert entry["bytes"] == len(CUBE_OBJ) and entry["sha256"] == hashlib.sha256(CUBE_OBJ).hexdigest()
    data_dir = db[0].with_name("runs.objects")
    stored = data_dir / entry["sha256"][:16] / "my_cube.obj"
    assert stored.read_bytes() == CUBE_OBJ
    assert [p.name for p in stored.parent.iterdir()] == ["my_cube.obj"]  # no temporary left
    listing = api.get("/api/objects")
    assert listing["builtin"] == ["duck", "ellipsoid42", "torus"]
    assert listing["uploaded"] == [entry]
    assert listing["extensions"] == list(EXTENSIONS)
    assert listing["max_upload_bytes"] == 64 * 1024 * 1024
    # The same bytes again, under another name: the stored entry, not a second copy.
    status, again = upload(api, "other.obj", CUBE_OBJ)
    assert (status, again) == (200, entry)
    with Recorder(db[0]) as recorder:
        assert len(recorder.list_objects()) == 1


def test_an_upload_whose_file_was_deleted_is_stored_again(serve, db):
    api = serve()
    _, entry = upload(api, "cube.obj", CUBE_OBJ)
    stored = db[0].with_name("runs.objects") / entry["sha256"][:16] / "cube.obj"
    stored.unlink()
    status, answer = api.json("POST", "/api/runs", {"object": entry["object"]})
    assert status == 400 and answer["error"].startswith(f"object: uploaded object {entry['id']} (cube.obj): its file ")
    status, again = upload(api, "renamed.obj", CUBE_OBJ)
    assert (status, again) == (200, entry)
    assert stored.read_bytes() == CUBE_OBJ


def test_a_point_file_upload_keeps_its_points(serve):
    api = serve()
    rng = np.random.default_rng(3)
    points = rng.normal(size=(200, 3))
    points /= np.linalg.norm(points, axis=1, keepdims=True)
    text = "".join(f"{x!r} {y!r} {z!r} {-x!r} {-y!r} {-z!r}\n" for x, y, z in points).encode()
    status, entry = upload(api, "sphere.xyz", text)
    assert status == 201, entry
    assert (entry["kind"], entry["points"], entry["faces"], entry["normals_origin"]) == ("points", 200, None, "file")


def test_an_upload_the_reader_loads_with_a_warning_is_stored_and_answers_the_warning(serve, db):
    api = serve()
    status, entry = upload(api, "Wuson.ply", Path("/usr/share/assimp/models/PLY/Wuson.ply").read_bytes())
    assert status == 201, entry
    assert entry["kind"] == "mesh" and len(entry["warnings"]) == 1, entry
    assert entry["warnings"][0].startswith("PLY file 'Wuson.ply': line 3: skipped the header line"), entry
    assert str(db[0].parent) not in entry["warnings"][0]
    assert [row["file_name"] for row in api.get("/api/objects")["uploaded"]] == ["Wuson.ply"]


def test_a_bad_file_gets_the_readers_message_naming_it(serve, db):
    api = serve()
    status, answer = upload(api, "broken.obj", b"this is not a mesh\n")
    assert status == 400
    assert answer["field"] == "file"
    assert answer["error"] == "mesh file 'broken.obj' has no triangle faces", answer
    assert ".incoming" not in answer["error"] and str(db[0].parent) not in answer["error"]
    status, answer = upload(api, "few.xyz", b"0 0 0\n1 0 0\n0 1 0\n")
    assert status == 400 and "few.xyz" in answer["error"] and "points" in answer["error"], answer
    # Nothing is kept of a refused file.
    data_dir = db[0].with_name("runs.objects")
    assert [p for p in data_dir.rglob("*") if p.is_file()] == []
    assert api.get("/api/objects")["uploaded"] == []


def test_an_unknown_type_is_415_and_a_big_file_413(serve):
    api = serve(limits=HttpLimits(max_upload_bytes=1000))
    status, answer = upload(api, "model.exe", b"MZ")
    assert status == 415
    assert answer["error"] == f"model.exe: unsupported file type; expected one of {', '.join(EXTENSIONS)}"
    status, answer = upload(api, "big.obj", b"#" * 1001)
    assert status == 413
    assert answer["error"] == "the file of 1001 bytes is over the upload limit of 1000 bytes"
    status, answer = api.json(
        "POST", "/api/objects", body=CUBE_OBJ, headers={"Content-Type": "application/octet-stream"}
    )
    assert (status, answer["error"]) == (400, "name: required (the file's name, e.g. ?name=bunny.obj)")
    status, answer = upload(api, "cube.obj", CUBE_OBJ, headers={"Origin": "http://evil.example"})
    assert status == 403


@pytest.mark.parametrize(
    "name, stem",
    [
        ("../../etc/passwd.obj", "passwd"),
        ("..\\..\\boot.ini.obj", "boot.ini"),
        ("/abs/path/x.OBJ", "x"),
        ("..cube.obj", "cube"),
        ("_.obj", "object"),
        ("a b;c$(rm).obj", "a_b_c_rm"),
        ("é.obj", "object"),
    ],
)
def test_an_uploaded_name_never_leaves_the_data_directory(serve, db, name, stem):
    assert safe_stem(name) == stem
    api = serve()
    status, entry = upload(api, name, CUBE_OBJ)
    assert status == 201, entry
    data_dir = db[0].with_name("runs.objects").resolve()
    files = [p for p in data_dir.rglob("*") if p.is_file()]
    assert len(files) == 1 and data_dir in files[0].resolve().parents
    assert files[0].name == stem + Path(name.replace("\\", "/")).suffix.lower()


@settings(max_examples=300, derandomize=True, deadline=None)
@given(st.text(min_size=1, max_size=300))
def test_any_uploaded_name_gives_a_plain_stem(name):
    stem = safe_stem(name)
    assert re.fullmatch(r"[A-Za-z0-9_.-]{1,64}", stem) and stem not in (".", "..")
    assert "/" not in stem and not stem.startswith(".")


def test_a_run_on_an_uploaded_object_plans_on_the_stored_file(serve, db, tmp_path):
    api = serve()
    _, entry = upload(api, "cube.obj", CUBE_OBJ)
    status, started = api.json("POST", "/api/runs", {"object": entry["object"], "points": 150, "generations": 3})
    assert status == 202, started
    run = wait_run(api, started["goal_id"])
    record = api.get(f"/api/runs/{run['run_id']}")
    assert record["status"] == "succeeded"
    stored = db[0].with_name("runs.objects").resolve() / entry["sha256"][:16] / "cube.obj"
    assert record["object"]["name"] == "cube"
    assert record["object"]["source"] == f"mesh:{stored}"
    argv = [json.loads(line) for line in (tmp_path / "argv.jsonl").read_text().splitlines()]
    assert [a for a in argv if a[0] == "plan"][-1][1] == str(stored)
    # Its surface is the stored mesh.
    surface = api.get(f"/api/runs/{run['run_id']}/surface")
    assert (surface["kind"], surface["vertex_count"], surface["face_count"]) == ("mesh", 8, 12)
    assert len(surface["vertices"]) == 24 and len(surface["faces"]) == 36
    assert sorted(set(surface["faces"])) == list(range(8))


def test_a_run_on_a_missing_upload_names_it(serve):
    api = serve()
    for reference, message in [
        ("upload:7", "object: no uploaded object 7"),
        ("upload:x", "object: expected upload:<id> (GET /api/objects), got 'upload:x'"),
        (
            "cube",
            'object: expected one of duck, ellipsoid42, torus or upload:<id> (GET /api/objects), got "cube"',
        ),
    ]:
        status, answer = api.json("POST", "/api/runs", {"object": reference})
        assert (status, answer) == (400, {"error": message, "field": "object"})


# -- surfaces and exports -------------------------------------------------------------------
def test_the_surface_of_a_builtin_is_its_mesh(serve, db):
    api = serve()
    surface = api.get(f"/api/runs/{db[1]['ga']}/surface")
    mesh = _native.object_surface("builtin:duck")
    assert surface["kind"] == "mesh"
    assert surface["vertex_count"] == len(mesh["vertices"]) and surface["face_count"] == len(mesh["faces"])
    assert surface["vertices"] == mesh["vertices"].ravel().tolist()
    assert surface["faces"] == mesh["faces"].ravel().tolist()
    # Every recorded point lies on the mesh's bounding box: the same frame and units.
    points = np.asarray(api.get(f"/api/runs/{db[1]['ga']}/points")["positions"]).reshape(-1, 3)
    assert (points.min(0) >= mesh["vertices"].min(0) - 1e-12).all()
    assert (points.max(0) <= mesh["vertices"].max(0) + 1e-12).all()
    status, answer = api.json("GET", "/api/runs/999/surface")
    assert status == 404 and answer["error"] == "no run 999"


def test_a_point_set_has_no_surface(serve, db, tmp_path):
    cloud = tmp_path / "cloud.ply"
    loaded = _native.load_object("torus", points=100)
    _native.write_ply(str(cloud), loaded["positions"], loaded["normals"])
    api = serve()
    with Recorder(db[0]) as recorder:
        run_id, gone = (
            recorder.start_run(
                goal_id=None,
                origin="import",
                object_name=name,
                object_source=source,
                positions=loaded["positions"],
                normals=loaded["normals"],
                parameters=fields.with_defaults({}, fields.service_fields()),
            )
            for name, source in [("cloud", f"points:{cloud}"), ("gone", f"mesh:{tmp_path / 'gone.obj'}")]
        )
    surface = api.get(f"/api/runs/{run_id}/surface")
    assert (surface["kind"], surface["face_count"], surface["faces"]) == ("points", 0, [])
    surface = api.get(f"/api/runs/{gone}/surface")
    assert surface["kind"] == "unavailable" and "gone.obj" in surface["message"]


@pytest.mark.parametrize("fmt", ["json", "csv", "ply", "yaml", "mcap"])
def test_an_export_download_is_byte_identical_to_graspga_export(serve, db, fmt):
    api = serve()
    run_id = db[1]["ga"]
    status, content_type, body = api.request("GET", f"/api/runs/{run_id}/export?format={fmt}")
    assert status == 200
    expected = subprocess.run(
        [*cli_command(), "export", str(run_id), "--db", str(db[0]), "--format", fmt],
        capture_output=True,
        check=True,
    ).stdout
    assert body == expected
    assert (
        content_type.split(";")[0]
        == {
            "json": "application/json",
            "csv": "text/csv",
            "ply": "application/octet-stream",
            "yaml": "application/yaml",
            "mcap": "application/octet-stream",
        }[fmt]
    )


def test_an_export_names_its_file_and_refuses_an_unknown_format(serve, db):
    api = serve()
    run_id = db[1]["ga"]
    connection = __import__("http.client").client.HTTPConnection(api.host, api.port, timeout=10)
    connection.request("GET", f"/api/runs/{run_id}/export?format=csv")
    response = connection.getresponse()
    response.read()
    assert response.getheader("Content-Disposition") == f'attachment; filename="graspga-run-{run_id}.csv"'
    connection.close()
    status, answer = api.json("GET", f"/api/runs/{run_id}/export?format=obj")
    assert (status, answer["error"]) == (400, 'format: expected one of json, csv, ply, yaml, mcap, got "obj"')
    status, answer = api.json("GET", f"/api/runs/{run_id}/export?format=csv&format=ply")
    assert (status, answer["error"]) == (400, "format: given 2 times")


# -- the live domain ------------------------------------------------------------------------
def test_the_domain_lists_the_servers_and_a_goal_started_here_until_it_is_canceled(serve, monkeypatch):
    monkeypatch.setenv("FAKE_PLAN_DELAY", "0.3")
    api = serve()
    assert wait_until(lambda: api.get("/api/domain")["servers"] != [], 10)
    domain = api.get("/api/domain")
    assert domain["watching"] is True and domain["message"] == ""
    assert [s["host"] for s in domain["servers"]] == ["fake"]
    status, started = api.json("POST", "/api/runs", {"object": "duck", "points": 200, "generations": 40})
    goal_id = started["goal_id"]

    def listed():
        goals = api.get("/api/domain")["goals"]
        return goals and goals[0]["run_id"] is not None and goals[0]["generation"] >= 1

    assert wait_until(listed, 30)
    (goal,) = api.get("/api/domain")["goals"]
    assert goal["goal_id"] == goal_id and goal["started_here"] is True
    assert (goal["object"], goal["method"], goal["generations"], goal["status"]) == ("duck", "ga", 40, "executing")
    assert goal["best_epsilon"] >= 0 and goal["unique"] >= 0
    status, answer = api.json("POST", f"/api/goals/{goal_id}/cancel")
    assert status == 202 and answer == {"goal_id": goal_id, "run_id": goal["run_id"]}
    assert wait_until(lambda: api.get("/api/domain")["goals"] == [], 20)
    assert api.get(f"/api/runs/{goal['run_id']}")["status"] == "canceled"
    status, answer = api.json("POST", f"/api/goals/{goal_id}/cancel")
    assert (status, answer["error"]) == (409, f"goal {goal_id} has already ended")
    status, answer = api.json("POST", "/api/goals/0a0b/cancel")
    assert (status, answer["error"]) == (
        409,
        "goal 0a0b was not started by this viewer; cancel it where it was started",
    )


def test_a_domain_watcher_that_fails_says_so(serve, monkeypatch):
    monkeypatch.setenv("FAKE_PING_EXIT", "3")
    api = serve()
    api.get("/api/domain")
    assert wait_until(lambda: "cannot join the domain" in api.get("/api/domain")["message"], 10)
    domain = api.get("/api/domain")
    assert domain["watching"] is False and domain["servers"] == [] and domain["goals"] == []


def test_monitor_json_shows_a_real_server_and_its_goal_in_flight(server, domain, tmp_path):
    monitor = subprocess.Popen(
        [*cli_command(), "monitor", "--json", "--domain", str(domain), "--duration", "60"],
        stdout=subprocess.PIPE,
        stderr=subprocess.DEVNULL,
        text=True,
    )
    lines: list[dict] = []
    reader = threading.Thread(target=lambda: [lines.append(json.loads(line)) for line in monitor.stdout], daemon=True)
    reader.start()
    try:
        assert wait_until(lambda: lines and lines[-1]["servers"], 30), lines[-1:]
        (listed,) = lines[-1]["servers"]
        assert {"id", "host", "pid", "workers", "running", "queued", "max_queued", "accepting"} <= listed.keys()
        # Like `ros2 topic echo`, a monitor sees only goals sent after it matched the sender's
        # writer: the client is given a second to be discovered before it sends.
        with graspga.Client(domain) as client:
            assert client.wait_for_server(15)
            time.sleep(1.0)
            torus = graspga.load_object("torus", 400)
            goal = client.submit(torus.positions, torus.normals, name="torus", generations=20000, feedback_every=50)

            def in_flight():
                goals = lines[-1]["goals"] if lines else []
                return goals and goals[0]["generation"] > 0

            assert wait_until(in_flight, 30), lines[-1:]
            seen = lines[-1]["goals"][0]
            assert (seen["goal_id"], seen["object"], seen["method"], seen["status"], seen["generations"]) == (
                goal.id,
                "torus",
                "ga",
                "executing",
                20000,
            )
            assert seen["server"] == listed["id"]
            goal.cancel()
        assert wait_until(lambda: lines[-1]["goals"] == [], 30), lines[-1]
    finally:
        monitor.terminate()
        monitor.wait(10)


def test_monitor_json_does_not_record():
    answer = run_cli("monitor", "--json", "--db", "x.sqlite", "--duration", "1")
    assert answer.returncode == 2
    assert "--json does not record (--db)" in answer.stderr


def test_a_version_4_database_gets_the_objects_table(tmp_path):
    with Recorder(database_at_version(tmp_path / "old.sqlite", 4)) as recorder:
        assert recorder.schema_version == 7 and recorder.list_objects() == []
        from graspga.server.objects import ObjectStore

        entry, new = ObjectStore(tmp_path / "objects").save(lambda query: query(recorder), "cube.obj", CUBE_OBJ)
        assert new and recorder.list_objects()[0]["id"] == entry["id"]


def test_a_refused_upload_closes_its_connection_so_its_body_is_not_a_request(serve):
    import socket

    api = serve()
    body = b"GET /api/objects HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n"  # a body that reads as a request
    first = (
        f"POST /api/objects HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/octet-stream\r\n"
        f"Content-Length: {len(body)}\r\n\r\n"
    ).encode()
    with socket.create_connection((api.host, api.port), timeout=10) as connection:
        connection.sendall(first + body)
        answer = b""
        while chunk := connection.recv(65536):
            answer += chunk
    assert answer.startswith(b"HTTP/1.1 400 ") or answer.startswith(b"HTTP/1.0 400 "), answer[:60]
    assert answer.count(b"HTTP/1.") == 1, answer  # one answer, then the connection is closed


def test_a_data_directory_that_cannot_be_written_is_a_500_naming_it(serve, tmp_path):
    (tmp_path / "plain-file").write_text("not a directory")
    api = serve(data_dir=tmp_path / "plain-file" / "objects")
    status, answer = upload(api, "cube.obj", CUBE_OBJ)
    assert status == 500
    assert answer["error"] == "cannot store cube.obj: Not a directory"


def test_a_client_that_leaves_before_the_refusal_leaves_no_traceback(serve, capfd):
    import socket
    import struct

    api = serve()
    for _ in range(20):
        with socket.create_connection((api.host, api.port), timeout=10) as connection:
            connection.sendall(
                b"POST /api/objects?name=big.obj HTTP/1.1\r\nHost: 127.0.0.1\r\n"
                b"Content-Type: application/octet-stream\r\nContent-Length: 999999999999\r\n\r\n"
            )
            # Closed at once with a reset: the server's answer (413) finds no one to read it.
            connection.setsockopt(socket.SOL_SOCKET, socket.SO_LINGER, struct.pack("ii", 1, 0))
    assert api.get("/api/objects")["uploaded"] == []  # and the server serves on
    assert "Traceback" not in capfd.readouterr().err
