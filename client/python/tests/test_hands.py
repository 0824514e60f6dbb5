"""Hands in Python's plan_offline: the same seed gives the same hand configurations as
graspga-offline, bit for bit, and a wrong hand is named before any search."""

from __future__ import annotations

import csv
import io
import json
import re

import numpy as np
import pytest
import yaml
from conftest import database_at_version, run_cli
from offline_runs import offline_run

import graspga
from graspga.recorder import Recorder


def test_plan_offline_fits_the_same_hands_as_graspga_offline():
    record, positions, normals = offline_run(
        "duck", fit_size=0.08, hand="allegro4", method="climb", points=1200, population=100, generations=30, top_k=5
    )
    assert record["object"]["scale"] > 0 and record["hand_fits"]["fitted"] == len(record["grasps"]) > 0
    run = graspga.plan_offline(
        np.array(positions), np.array(normals), hand="allegro4", method="climb", population=100, generations=30, top_k=5
    )
    assert run.record["hand_fits"] == record["hand_fits"]
    for ours, theirs in zip(run.record["grasps"], record["grasps"], strict=True):
        assert ours["indices"] == theirs["indices"]
        assert ours["hand"] == theirs["hand"]
        assert len(ours["hand"]["joint_names"]) == 16


def test_a_hand_with_other_fingers_than_the_request_is_named():
    torus = graspga.load_object("torus", 200)
    with pytest.raises(ValueError, match=r"hand: barrett3 has 3 fingers, the request 4 \(set fingers to 3\)"):
        graspga.plan_offline(torus.positions, torus.normals, hand="barrett3", generations=1)


def test_an_unknown_hand_is_named():
    torus = graspga.load_object("torus", 200)
    with pytest.raises(ValueError, match=r"no bundled hand 'shadow' \(allegro4 or barrett3\)"):
        graspga.plan_offline(torus.positions, torus.normals, hand="shadow", generations=1)
    with pytest.raises(ValueError, match=r"hand description '/nonexistent/h.yaml' does not exist"):
        graspga.plan_offline(torus.positions, torus.normals, hand="/nonexistent/h.yaml", generations=1)


def test_graspga_plan_over_dds_records_and_exports_the_hand(server, db, tmp_path):
    """`graspga plan --hand` on a real server: the run database keeps each grasp's hand, the CSV
    has its joints, and the YAML export is moveit_msgs/Grasp with the hand's postures."""
    result = run_cli(
        "plan", "duck", "--domain", str(server.domain), "--db", str(db), "--fit-size", "0.08",
        "--hand", "allegro4", "--method", "climb", "--generations", "30", "--top-k", "3",
        "--hand-candidates", "60",
    )  # fmt: skip
    assert result.returncode == 0, result.stderr
    assert re.search(r"^hand allegro4: tried on \d+ grasps, fitted 3$", result.stdout, re.M), result.stdout
    with Recorder(db) as recorder:
        run_id = recorder.list_runs()[-1]["id"]
        record = recorder.run_record(run_id)
    assert record["hand"]["hand"] == "allegro4" and record["hand"]["hand_candidates"] == 60
    assert record["object"]["scale"] == graspga.load_object("duck", 1200, 1, fit_size=0.08).scale
    assert record["hand_fits"]["hand"] == "allegro4" and record["hand_fits"]["fitted"] == len(record["grasps"]) > 0
    names = record["grasps"][0]["hand"]["joint_names"]
    assert len(names) == 16 and all(len(g["hand"]["joint_positions"]) == 16 for g in record["grasps"])
    rows = list(csv.DictReader(io.StringIO(run_cli("export", str(run_id), "--format", "csv", "--db", str(db)).stdout)))
    assert float(rows[0][f"joint_{names[0]}"]) == record["grasps"][0]["hand"]["joint_positions"][0]
    assert rows[0]["hand"] == "allegro4" and rows[0]["finger_0"] in ("thumb", "index", "middle", "ring")
    grasps = yaml.safe_load(run_cli("export", str(run_id), "--format", "yaml", "--db", str(db)).stdout)
    first = grasps[0]
    assert first["grasp_posture"]["joint_names"] == names
    assert first["grasp_posture"]["points"][0]["positions"] == record["grasps"][0]["hand"]["joint_positions"]
    assert first["pre_grasp_posture"]["points"][0]["positions"] == record["grasps"][0]["hand"]["pre_grasp_positions"]
    palm = record["grasps"][0]["hand"]["palm"]
    assert first["grasp_pose"]["pose"]["position"] == dict(zip("xyz", palm["position"]))
    ply = run_cli("export", str(run_id), "--format", "ply", "--db", str(db)).stdout
    assert "property double tip_x" in ply


def test_a_database_before_hands_is_upgraded_and_says_none(tmp_path):
    """Migration 7: runs recorded before hands had none, and their grasps no hand."""
    import sqlite3

    path = database_at_version(tmp_path / "old.sqlite", 6)
    with sqlite3.connect(path) as connection:
        connection.execute(
            "INSERT INTO runs (created_at, origin, object_name, num_points, method, status) "
            "VALUES ('2026-01-01T00:00:00Z', 'import', 'duck', 10, 'ga', 'succeeded')"
        )
    with Recorder(path) as recorder:
        (run,) = recorder.list_runs()
        assert run["hand"] == "none" and run["hand_candidates"] == 300 and run["hand_fits"] is None
        assert "hand_fits" not in recorder.run_record(run["id"])


def test_graspga_import_keeps_an_offline_runs_hands(db, tmp_path):
    """A graspga-offline run with a hand, imported: every grasp's hand and the counts are kept."""
    import subprocess

    from offline_runs import OFFLINE

    record_path, points_path = tmp_path / "run.json", tmp_path / "points.ply"
    subprocess.run(
        [str(OFFLINE), "--object", "duck", "--fit-size", "0.08", "--hand", "allegro4", "--method", "climb",
         "--generations", "30", "--top-k", "3", "--hand-candidates", "60", "--quiet",
         "--json", str(record_path), "--points-out", str(points_path)],
        check=True, capture_output=True, timeout=120,
    )  # fmt: skip
    result = run_cli("import", str(record_path), "--points", str(points_path), "--db", str(db))
    assert result.returncode == 0, result.stderr
    written = json.loads(record_path.read_text())
    with Recorder(db) as recorder:
        recorded = recorder.run_record(recorder.list_runs()[0]["id"])
    assert recorded["hand_fits"] == written["hand_fits"]
    assert recorded["object"]["scale"] == written["object"]["scale"]
    assert [g["hand"] for g in recorded["grasps"]] == [g["hand"] for g in written["grasps"]]


def test_a_hand_that_fits_no_grasp_gives_an_empty_result_with_its_counts():
    """A torus 2.8 m across is far too big for the Allegro hand: no grasp fits, none is reported."""
    torus = graspga.load_object("torus", 200, fit_size=2.8)
    run = graspga.plan_offline(torus.positions, torus.normals, hand="allegro4", generations=5, hand_candidates=25)
    assert run.record["grasps"] == []
    tried = min(25, run.record["unique_force_closure"])  # every distinct force-closure grasp, up to 25
    assert tried > 0 and run.record["hand_fits"] == {"hand": "allegro4", "tried": tried, "fitted": 0}
