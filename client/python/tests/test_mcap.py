"""graspga export --format mcap: the recorded run's viz topics in an MCAP file, read back by npm's
@mcap/core (CRCs, summary, chunk indexes) and decoded by Foxglove's ROS 2 message libraries
(web/test/read-mcap.mjs), against the run's record."""

from __future__ import annotations

import json
import shutil
import struct
import subprocess
from pathlib import Path

import numpy as np
import pytest

import graspga
from conftest import cli_command, run_cli
from graspga import mcap
from graspga.export import ExportError, export

ROOT = Path(__file__).resolve().parents[3]
READER = ROOT / "web" / "test" / "read-mcap.mjs"
HAVE_READER = shutil.which("node") is not None and (ROOT / "web" / "node_modules" / "@mcap" / "core").is_dir()
pytestmark = pytest.mark.skipif(not HAVE_READER, reason="node and web/node_modules (@mcap/core) are needed")
ACTION = "/graspga/plan_grasps/viz"


def read_back(path: Path) -> dict:
    done = subprocess.run(["node", str(READER), str(path)], capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout)


@pytest.fixture
def recorded(tmp_path):
    """A run recorded as `graspga plan` records one: 300 torus points, 8 generations, top 4."""
    db = tmp_path / "runs.sqlite"
    torus = graspga.load_object("torus", 300, seed=3)
    run = graspga.plan_offline(
        torus.positions, torus.normals, name="torus", source="builtin:torus",
        seed=3, population=30, generations=8, top_k=4,
    )  # fmt: skip
    with graspga.Recorder(db) as recorder:
        run_id = recorder.record_run(
            run.record, torus.positions, torus.normals, origin="offline", goal_id="0f00ba11-0000-4000-8000-000000000001"
        )
        record = recorder.run_record(run_id)
    return db, run_id, record, torus


def test_the_mcap_export_holds_the_runs_topics_as_foxglove_reads_them(recorded, tmp_path):
    db, run_id, record, torus = recorded
    out = tmp_path / "run.mcap"
    done = run_cli("export", str(run_id), "--format", "mcap", "--db", str(db), "--output", str(out))
    assert done.returncode == 0, done.stderr
    file = read_back(out)
    assert file["profile"] == "ros2"
    assert file["schemas"] == [
        {"name": name, "encoding": "ros2msg"}
        for name in ("sensor_msgs/msg/PointCloud2", "visualization_msgs/msg/MarkerArray",
                     "graspga_interfaces/msg/GenerationStats", "geometry_msgs/msg/PoseArray")
    ]  # fmt: skip
    assert [c["topic"] for c in file["channels"]] == [f"{ACTION}/{t}" for t in ("cloud", "markers", "fitness", "poses")]
    assert {c["messageEncoding"] for c in file["channels"]} == {"cdr"}
    generations = len(record["generations"])
    topics = file["topics"]
    counts = {topic.rsplit("/", 1)[1]: entry["count"] for topic, entry in topics.items()}
    assert counts == {"cloud": 1, "markers": generations + 1, "fitness": generations, "poses": 1}
    assert file["statistics"]["messageCount"] == generations * 2 + 3
    start = mcap.start_time_ns(record)
    assert file["statistics"]["messageStartTime"] == str(start) == topics[f"{ACTION}/cloud"]["first"]
    end = start + int(record["elapsed_s"] * 1e9) + 1
    assert file["statistics"]["messageEndTime"] == str(end) == topics[f"{ACTION}/poses"]["first"]

    cloud = topics[f"{ACTION}/cloud"]["firstMessage"]
    assert cloud["header"]["frame_id"] == "object" and cloud["width"] == 300
    assert np.array_equal(
        np.array(cloud["positions"], dtype=np.float32).reshape(-1, 3), torus.positions.astype(np.float32)
    )

    markers = topics[f"{ACTION}/markers"]
    ns = "graspga/0f00ba11-0000-4000-8000-000000000001"
    assert {m["ns"] for m in markers["firstMessage"]["markers"]} == {f"{ns}/best"}
    last = markers["lastMessage"]["markers"]
    assert len(last) == 4 * len(record["grasps"])
    for rank, grasp in enumerate(record["grasps"]):
        spheres = last[4 * rank]
        assert spheres["ns"] == (f"{ns}/best" if rank == 0 else f"{ns}/rank_{rank + 1}")
        assert [[p["x"], p["y"], p["z"]] for p in spheres["points"]] == grasp["contacts"]
        assert last[4 * rank + 3]["text"].startswith(f"#{rank + 1} eps")
    poses = topics[f"{ACTION}/poses"]["firstMessage"]["poses"]
    assert [[p["position"][k] for k in "xyz"] for p in poses] == [g["pose"]["position"] for g in record["grasps"]]
    fitness = topics[f"{ACTION}/fitness"]
    first, final = fitness["firstMessage"], fitness["lastMessage"]
    assert (first["generation"], final["generation"]) == (0, generations - 1)
    assert final["best_epsilon"] == record["generations"][-1]["best_epsilon"]
    assert int(final["evaluations"]) == record["generations"][-1]["evaluations"]
    # The same run exports the same bytes, to a file or to standard output.
    piped = subprocess.run(
        [*cli_command(), "export", str(run_id), "--format", "mcap", "--db", str(db)],
        capture_output=True, timeout=60,
    )  # fmt: skip
    assert piped.returncode == 0 and piped.stdout == out.read_bytes()


def test_a_millimetre_run_is_drawn_in_metres(tmp_path):
    torus = graspga.load_object("torus", 200, seed=5)
    positions = torus.positions * 1000.0
    run = graspga.plan_offline(positions, torus.normals, name="torus", seed=5, population=20, generations=3, unit="mm")
    data = mcap.to_mcap({**run.record, "id": 1}, positions, torus.normals)
    (tmp_path / "mm.mcap").write_bytes(data)
    topics = read_back(tmp_path / "mm.mcap")["topics"]
    cloud = np.array(topics[f"{ACTION}/cloud"]["firstMessage"]["positions"]).reshape(-1, 3)
    assert np.allclose(cloud, torus.positions, atol=1e-6)
    first = topics[f"{ACTION}/poses"]["firstMessage"]["poses"][0]["position"]
    assert np.allclose([first[k] for k in "xyz"], np.array(run.record["grasps"][0]["pose"]["position"]) / 1000.0)


def test_the_writer_splits_chunks_and_indexes_each(monkeypatch, tmp_path):
    monkeypatch.setattr(mcap, "CHUNK_BYTES", 64)
    schemas = {"std_msgs/msg/ColorRGBA": "float32 r\nfloat32 g\nfloat32 b\nfloat32 a\n"}
    messages = [
        (f"/c{i % 2}", "std_msgs/msg/ColorRGBA", 1000 + i, b"\x00\x01\x00\x00" + struct.pack("<4f", i, 0, 0, 1))
        for i in range(10)
    ]
    (tmp_path / "c.mcap").write_bytes(mcap.write_mcap(messages, schemas))
    file = read_back(tmp_path / "c.mcap")
    assert file["statistics"]["messageCount"] == 10 and file["statistics"]["chunkCount"] >= 5
    assert file["records"]["Message"] == 10 and file["records"]["ChunkIndex"] == file["statistics"]["chunkCount"]
    assert file["topics"]["/c1"]["count"] == 5 and file["topics"]["/c1"]["lastMessage"]["r"] == 9.0
    assert (file["statistics"]["messageStartTime"], file["statistics"]["messageEndTime"]) == ("1000", "1009")


def test_an_empty_run_is_a_valid_file(tmp_path):
    (tmp_path / "e.mcap").write_bytes(mcap.write_mcap([], {}))
    file = read_back(tmp_path / "e.mcap")
    assert file["statistics"]["messageCount"] == 0 and file["topics"] == {}


def test_a_damaged_file_is_refused_by_the_reader(recorded, tmp_path):
    db, run_id, record, torus = recorded
    with graspga.Recorder(db) as recorder:
        data = bytearray(mcap.to_mcap(record, *recorder.points(run_id)))
    data[len(data) // 2] ^= 0xFF  # inside the chunk: its CRC no longer holds
    (tmp_path / "bad.mcap").write_bytes(data)
    done = subprocess.run(["node", str(READER), str(tmp_path / "bad.mcap")], capture_output=True, text=True, timeout=60)
    assert done.returncode == 1 and "crc" in done.stderr.lower()


def test_bad_inputs_are_named(recorded, tmp_path):
    db, run_id, record, torus = recorded
    broken = dict(record, generations=[dict(record["generations"][0], best_grasp=[0, 1, 2, 999])])
    with pytest.raises(
        ExportError, match=r"mcap: run record: generations\[0\]\.best_grasp\[3\]: 999 is outside \[0, 299\]"
    ):
        export(broken, "mcap", (torus.positions, torus.normals))
    with pytest.raises(ExportError, match="mcap: the record is of 300 points, not of the 200 given"):
        export(record, "mcap", (torus.positions[:200], torus.normals[:200]))
    with pytest.raises(ExportError, match="mcap export needs the run's points"):
        export(record, "mcap")
    with pytest.raises(ValueError, match=r"normals: 2 for 300 positions"):
        mcap.to_mcap(record, torus.positions, torus.normals[:2])
