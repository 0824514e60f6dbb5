"""The server's viz topics (docs/ros2.md, "RViz2 and Foxglove") as RViz2 receives them: each
sample captured by type name alone (graspga-topic-capture) and decoded with ROS 2's own .msg
definitions (idl/ros/upstream via ros_cdr), against the goal's graspga.run/1 record."""

from __future__ import annotations

import json
import os
import struct
import subprocess
import threading
import time
from pathlib import Path

import pytest

from ros_cdr import decode

BUILD = Path(os.environ.get("GRASPGA_BUILD_DIR", Path(__file__).resolve().parents[2] / "build"))
SERVER = BUILD / "bin" / "graspga-server"
REQUEST = BUILD / "bin" / "graspga-request"
CAPTURE = BUILD / "bin" / "graspga-topic-capture"
ACTION = "rt/graspga/plan_grasps"
TOPICS = {
    "cloud": ("sensor_msgs::msg::dds_::PointCloud2_", f"{ACTION}/viz/cloud"),
    "markers": ("visualization_msgs::msg::dds_::MarkerArray_", f"{ACTION}/viz/markers"),
    "poses": ("geometry_msgs::msg::dds_::PoseArray_", f"{ACTION}/viz/poses"),
    "fitness": ("graspga_interfaces::msg::dds_::GenerationStats_", f"{ACTION}/viz/fitness"),
}
GENERATION_STATS = [  # idl/ros/graspga_interfaces/msg/GenerationStats.msg, graspga's own message
    ("generation", "int32"),
    ("evaluations", "int64"),
    ("best_epsilon", "double"),
    ("mean_fitness", "double"),
    ("unique_force_closure", "uint32"),
]
SPHERE_LIST, CUBE, SPHERE, CYLINDER, LINE_LIST, TEXT, TRIANGLE_LIST = 7, 1, 2, 3, 5, 9, 11

pytestmark = pytest.mark.skipif(not CAPTURE.exists(), reason="graspga-topic-capture is not built")


class Server:
    def __init__(self, domain: int, *arguments: str):
        self.process = subprocess.Popen(
            [str(SERVER), "--domain", str(domain), "--workers", "1", *arguments],
            stdout=subprocess.DEVNULL,
            stderr=subprocess.PIPE,
            text=True,
        )
        self.serving = threading.Event()
        self.log: list[str] = []
        threading.Thread(target=self._read, daemon=True).start()
        assert self.serving.wait(20), "graspga-server did not start: " + "".join(self.log)

    def _read(self):
        for line in self.process.stderr:
            self.log.append(line)
            if " serving " in line:
                self.serving.set()

    def stop(self):
        self.process.terminate()
        self.process.wait(20)


@pytest.fixture
def server(request):
    servers = []

    def start(domain, *arguments):
        servers.append(Server(domain, *arguments))
        return servers[-1]

    yield start
    for s in servers:
        s.stop()


class Capture:
    """A graspga-topic-capture process; samples() waits for it to end."""

    def __init__(self, domain, kind, out: Path, *arguments):
        self.kind = kind
        self.out = out / kind
        self.out.mkdir(parents=True, exist_ok=True)
        type_name, topic = TOPICS[kind]
        self.process = subprocess.Popen(
            [
                str(CAPTURE),
                "--domain",
                str(domain),
                "--topic",
                topic,
                "--type",
                type_name,
                "--out",
                str(self.out),
                *arguments,
            ],
            stdout=subprocess.PIPE,
            text=True,
        )
        self.lines: list[str] = []
        self.matched = threading.Event()
        self.reader = threading.Thread(target=self._read, daemon=True)
        self.reader.start()

    def _read(self):
        for line in self.process.stdout:
            self.lines.append(line.strip())
            if line.strip() == "matched":
                self.matched.set()

    def samples(self):
        self.process.wait(60)
        self.reader.join(5)
        assert self.lines and self.lines[-1].startswith("samples "), self.lines
        type_name = TOPICS[self.kind][0]
        structs = None
        if self.kind == "fitness":
            from ros_cdr import upstream_structs
            from rosidl_rules import FieldType

            structs = upstream_structs()
            structs[type_name] = [(n, FieldType(t)) for n, t in GENERATION_STATS] + [
                ("best_grasp", FieldType("int32", sequence=True, sequence_bound=5))
            ]
        return [decode(path.read_bytes(), type_name, structs) for path in sorted(self.out.glob("*.cdr"))]

    @property
    def writers(self) -> int:
        return int(self.lines[-1].split()[3])


def run_goal(domain, tmp_path, *fields):
    record = tmp_path / "record.json"
    done = subprocess.run(
        [str(REQUEST), "--domain", str(domain), "-q", "--json", str(record), *fields],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert done.returncode == 0, done.stderr
    return json.loads(record.read_text())


def cloud_points(cloud):
    data = bytes(cloud["data"])
    return [struct.unpack_from("<6f", data, 24 * i) for i in range(cloud["width"])]


def near(a, b, tolerance=1e-9):
    return all(abs(x - y) <= tolerance for x, y in zip(a, b))


def xyz(point):
    return [point["x"], point["y"], point["z"]]


def test_a_goal_draws_its_cloud_markers_and_poses_in_ros_2s_types(server, tmp_path):
    domain = 194
    server(domain)
    live = [Capture(domain, kind, tmp_path, "--idle", "1.5") for kind in ("markers", "poses", "fitness")]
    for capture in live:
        assert capture.matched.wait(20), f"no {capture.kind} writer matched"
    record = run_goal(domain, tmp_path, "--object", "duck", "--seed", "3", "--top-k", "5")
    # A late RViz2 with its display set to transient local still gets the goal's cloud.
    late = Capture(domain, "cloud", tmp_path, "--transient-local", "--count", "1", "--timeout", "20")
    markers, poses, fitness = (capture.samples() for capture in live)
    (cloud,) = late.samples()

    assert cloud["header"]["frame_id"] == "object" and cloud["header"]["stamp"]["sec"] > 0
    assert (cloud["height"], cloud["width"], cloud["point_step"], cloud["row_step"]) == (1, 1200, 24, 28800)
    assert [(f["name"], f["offset"], f["datatype"], f["count"]) for f in cloud["fields"]] == [
        (name, 4 * i, 7, 1) for i, name in enumerate(["x", "y", "z", "normal_x", "normal_y", "normal_z"])
    ]
    assert cloud["is_bigendian"] is False and cloud["is_dense"] is True
    points = cloud_points(cloud)
    for grasp in record["grasps"]:
        for index, contact, normal in zip(grasp["indices"], grasp["contacts"], grasp["normals"]):
            assert near(points[index][:3], contact, 1e-6) and near(points[index][3:], normal, 1e-6)

    goal = markers[0]["markers"][0]["ns"].split("/")[1]
    result = markers[-1]["markers"]
    assert [m["ns"] for m in result] == [
        f"graspga/{goal}/{name}" for name in ["best"] + [f"rank_{k}" for k in range(2, 6)] for _ in range(4)
    ]
    assert [m["type"] for m in result] == [SPHERE_LIST, TRIANGLE_LIST, LINE_LIST, TEXT] * 5
    for marker in result:
        assert marker["header"]["frame_id"] == "object" and marker["header"]["stamp"]["sec"] > 0
        assert marker["action"] == 0 and marker["pose"]["orientation"]["w"] == 1.0
    for rank, grasp in enumerate(record["grasps"]):
        spheres, cones, axes, text = result[4 * rank : 4 * rank + 4]
        assert [xyz(p) for p in spheres["points"]] == grasp["contacts"]
        assert len(cones["points"]) == 4 * 8 * 3  # 4 contacts, a triangle per pyramid face
        assert text["text"].startswith(f"#{rank + 1} eps {grasp['epsilon']:.4g}")
        assert xyz(axes["points"][0]) == grasp["pose"]["position"]
        assert spheres["color"]["a"] <= (1.0 if rank == 0 else result[4 * rank - 4]["color"]["a"])
    # Every feedback's markers before: the best so far, in the goal's "best" namespace.
    assert all(m["ns"] == f"graspga/{goal}/best" for sample in markers[:-1] for m in sample["markers"])
    assert "(generation " in markers[0]["markers"][3]["text"]

    (result_poses,) = poses
    assert result_poses["header"]["frame_id"] == "object"
    assert [(xyz(p["position"]), p["orientation"]) for p in result_poses["poses"]] == [
        (g["pose"]["position"], dict(zip("xyzw", g["pose"]["orientation"]))) for g in record["grasps"]
    ]
    generations = [f["generation"] for f in fitness]
    assert generations == sorted(generations) and 1 <= len(fitness) <= len(record["generations"])
    stats = {g["generation"]: g for g in record["generations"]}
    for sample in fitness:
        assert sample["best_epsilon"] == stats[sample["generation"]]["best_epsilon"]
        assert sample["evaluations"] == stats[sample["generation"]]["evaluations"]


def test_the_rate_limit_holds_on_a_fast_goal(server, tmp_path):
    domain = 195
    server(domain)
    live = [Capture(domain, kind, tmp_path, "--idle", "1.5") for kind in ("markers", "fitness")]
    for capture in live:
        assert capture.matched.wait(20)
    record = run_goal(domain, tmp_path, "--object", "duck", "--generations", "3000", "--top-k", "1")
    markers, fitness = (capture.samples() for capture in live)
    feedback = markers[:-1]
    allowed = int(record["elapsed_s"] / 0.1) + 2  # at most one each 0.1 s, the first at once
    assert 2 <= len(feedback) <= allowed, (len(feedback), record["elapsed_s"])
    assert 2 <= len(fitness) <= allowed and len(fitness) < len(record["generations"]) / 10


def test_viz_best_draws_the_best_grasp_only(server, tmp_path):
    domain = 196
    server(domain, "--viz", "best")
    live = [Capture(domain, kind, tmp_path, "--idle", "1.5") for kind in ("markers", "poses")]
    for capture in live:
        assert capture.matched.wait(20)
    record = run_goal(domain, tmp_path, "--object", "torus", "--top-k", "5")
    markers, poses = (capture.samples() for capture in live)
    assert {m["ns"].rsplit("/", 1)[1] for m in markers[-1]["markers"]} == {"best"}
    assert [xyz(p["position"]) for p in poses[-1]["poses"]] == [record["grasps"][0]["pose"]["position"]]


def test_a_hand_is_drawn_at_its_joint_angles(server, tmp_path):
    domain = 196
    server(domain)
    capture = Capture(domain, "markers", tmp_path, "--idle", "1.5")
    assert capture.matched.wait(20)
    record = run_goal(domain, tmp_path, "--hand", "allegro4", "--fit-size", "0.08", "--top-k", "1")
    hand = [m for m in capture.samples()[-1]["markers"] if m["ns"].endswith("/hand")]
    assert record["grasps"][0]["hand"]["hand"] == "allegro4"
    assert hand and {m["type"] for m in hand} <= {CUBE, SPHERE, CYLINDER, TRIANGLE_LIST}
    # The hand's shapes sit around its fingertips: each tip centre is inside the hand's extent.
    centres = [xyz(m["pose"]["position"]) for m in hand if m["type"] != TRIANGLE_LIST]
    for tip in record["grasps"][0]["hand"]["tip_centres"]:
        assert min(sum((a - b) ** 2 for a, b in zip(tip, c)) ** 0.5 for c in centres) < 0.03


def test_viz_off_publishes_nothing(server, tmp_path):
    domain = 197
    server(domain, "--viz", "off")
    captures = [Capture(domain, kind, tmp_path, "--transient-local", "--timeout", "6") for kind in TOPICS]
    time.sleep(1.0)  # the readers are discovered (nothing to match)
    record = run_goal(domain, tmp_path, "--object", "duck", "--top-k", "2")
    assert len(record["grasps"]) == 2
    for capture in captures:
        assert capture.samples() == [] and capture.writers == 0, capture.kind
