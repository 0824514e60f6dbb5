"""graspga export: every format read back with a real parser (csv, yaml.safe_load, the project's
PLY reader) gives the recorded run's contacts, normals, poses, epsilons and rank colours."""

from __future__ import annotations

import csv
import io
import json
import math

import numpy as np
import pytest
import yaml
from conftest import database_at_version, run_cli

import graspga
from graspga import _native, export
from graspga.recorder import Recorder, import_record


def _recorded(db, top_k: int = 6, unit: str | None = "mm", poses: bool = True, fingers: int = 4, frame="part_frame"):
    """A real offline run of ``fingers`` fingers in ``frame`` and ``unit``, recorded; frame,
    unit or poses None / False: left out, as in records from before them. Returns (run id, the
    recorded record)."""
    cube = graspga.load_object("ellipsoid42", 200, seed=4)
    record = graspga.plan_offline(
        cube.positions,
        cube.normals,
        seed=4,
        population=20,
        generations=8,
        top_k=top_k,
        fingers=fingers,
        friction_half_angle_deg=20,  # 3 fingers need more friction for force closure
        frame_id=frame or "object",
        unit=unit or "m",
    ).record
    if frame is None and unit is None:
        del record["frame"]
    if not poses:
        for grasp in record["grasps"]:
            del grasp["pose"]
    with Recorder(db) as recorder:
        run_id = import_record(recorder, record, cube.positions, cube.normals)
        return run_id, recorder.run_record(run_id)


def _export(db, run_id, fmt, tmp_path=None) -> str:
    args = ["export", str(run_id), "--format", fmt, "--db", str(db)]
    if tmp_path is None:
        result = run_cli(*args)
        assert result.returncode == 0, result.stderr
        return result.stdout
    out = tmp_path / f"run.{fmt}"
    result = run_cli(*args, "--output", str(out))
    assert result.returncode == 0 and result.stdout == "", result.stderr
    return out.read_text()


def test_recorder_keeps_pose_frame_and_unit(db):
    run_id, record = _recorded(db)
    assert record["frame"] == {"frame_id": "part_frame", "unit": "mm"}
    for grasp in record["grasps"]:
        position, orientation = _native.grasp_pose(np.array(grasp["contacts"]), np.array(grasp["normals"]))
        assert grasp["pose"] == {"position": list(position), "orientation": list(orientation)}


def test_json_is_the_run_record(db, tmp_path):
    run_id, record = _recorded(db)
    assert json.loads(_export(db, run_id, "json", tmp_path)) == record


@pytest.mark.parametrize("fingers", [3, 4, 5])
def test_csv_has_contacts_normals_pose_and_epsilon(db, fingers):
    run_id, record = _recorded(db, fingers=fingers)
    rows = list(csv.DictReader(io.StringIO(_export(db, run_id, "csv"))))
    assert len(rows) == len(record["grasps"]) > 1
    assert list(rows[0])[:9] == ["rank", "epsilon", "index_0"] + [f"contact_0_{a}" for a in "xyz"] + [
        f"normal_0_{a}" for a in "xyz"
    ]
    assert f"index_{fingers - 1}" in rows[0] and f"index_{fingers}" not in rows[0]
    for rank, (row, grasp) in enumerate(zip(rows, record["grasps"]), 1):
        assert int(row["rank"]) == rank and float(row["epsilon"]) == grasp["epsilon"]
        for f in range(fingers):
            assert int(row[f"index_{f}"]) == grasp["indices"][f]
            assert [float(row[f"contact_{f}_{a}"]) for a in "xyz"] == grasp["contacts"][f]
            assert [float(row[f"normal_{f}_{a}"]) for a in "xyz"] == grasp["normals"][f]
        assert [float(row[f"position_{a}"]) for a in "xyz"] == grasp["pose"]["position"]
        assert [float(row[f"orientation_{a}"]) for a in "xyzw"] == grasp["pose"]["orientation"]
        assert row["frame_id"] == "part_frame" and row["unit"] == "mm"


def test_csv_of_a_run_without_poses(db):
    """Runs recorded before poses: the native module computes them, or the columns stay empty."""
    run_id, record = _recorded(db, poses=False, unit=None, frame=None)
    rows = list(csv.DictReader(io.StringIO(_export(db, run_id, "csv"))))
    for row, grasp in zip(rows, record["grasps"]):
        pose_cells = [row[f"position_{a}"] for a in "xyz"] + [row[f"orientation_{a}"] for a in "xyzw"]
        if hasattr(_native, "grasp_pose"):
            position, orientation = _native.grasp_pose(np.array(grasp["contacts"]), np.array(grasp["normals"]))
            assert [float(c) for c in pose_cells] == [*position, *orientation]
        else:
            assert pose_cells == [""] * 7
        assert row["frame_id"] == "object" and row["unit"] == ""


def _read_ascii_ply(text: str) -> tuple[list[str], list[list[str]]]:
    header, _, body = text.partition("end_header\n")
    lines = header.splitlines()
    assert lines[:2] == ["ply", "format ascii 1.0"]
    names = [line.split()[2] for line in lines if line.startswith("property ")]
    count = next(int(line.split()[2]) for line in lines if line.startswith("element vertex"))
    rows = [line.split() for line in body.splitlines()]
    assert len(rows) == count and all(len(row) == len(names) for row in rows)
    return names, rows


def test_ply_vertices_are_contacts_coloured_by_rank(db, tmp_path):
    run_id, record = _recorded(db)
    names, rows = _read_ascii_ply(_export(db, run_id, "ply", tmp_path))
    assert names == ["x", "y", "z", "nx", "ny", "nz", "red", "green", "blue", "rank", "finger"]
    grasps = record["grasps"]
    assert len(rows) == 4 * len(grasps)
    for row in rows:
        rank, finger = int(row[9]), int(row[10])
        grasp = grasps[rank - 1]
        assert [float(v) for v in row[:3]] == grasp["contacts"][finger]
        assert [float(v) for v in row[3:6]] == grasp["normals"][finger]
        assert tuple(int(v) for v in row[6:9]) == export.rank_colour(rank, len(grasps))
    first, last = (tuple(int(v) for v in rows[i][6:9]) for i in (0, -1))
    assert first == export.BEST_COLOUR and last == export.WORST_COLOUR


def test_ply_loads_with_the_projects_reader(db, tmp_path):
    """graspga's point-file reader takes the extra properties. A run of one grasp (its load
    refuses points given twice, and several grasps share contacts)."""
    run_id, record = _recorded(db, top_k=1)
    path = tmp_path / "run.ply"
    path.write_text(_export(db, run_id, "ply"))
    loaded = _native.load_object(str(path))
    (grasp,) = record["grasps"]
    assert loaded["normals_origin"] == "file"
    np.testing.assert_array_equal(loaded["positions"], np.array(grasp["contacts"]))
    np.testing.assert_allclose(loaded["normals"], np.array(grasp["normals"]), rtol=0, atol=1e-15)
    assert export.rank_colour(1, 1) == export.BEST_COLOUR


@pytest.mark.parametrize("unit, scale", [("mm", 0.001), ("m", 1.0)])
def test_yaml_is_a_moveit_grasp_list_in_metres(db, unit, scale):
    run_id, record = _recorded(db, unit=unit)
    grasps = yaml.safe_load(_export(db, run_id, "yaml"))
    assert len(grasps) == len(record["grasps"])
    for rank, (loaded, grasp) in enumerate(zip(grasps, record["grasps"]), 1):
        assert list(loaded) == ["id", "grasp_pose", "grasp_quality"]
        assert loaded["id"] == f"grasp_{rank}" and loaded["grasp_quality"] == grasp["epsilon"]
        assert loaded["grasp_pose"]["header"] == {"frame_id": "part_frame"}
        pose = loaded["grasp_pose"]["pose"]
        assert [pose["position"][a] for a in "xyz"] == [
            v * scale if scale != 1.0 else v for v in grasp["pose"]["position"]
        ]
        assert [pose["orientation"][a] for a in "xyzw"] == grasp["pose"]["orientation"]
        assert math.isclose(sum(q * q for q in pose["orientation"].values()), 1.0, rel_tol=1e-12)


def test_bad_run_format_and_output_are_clear_errors(db, tmp_path):
    run_id, _ = _recorded(db)
    result = run_cli("export", "999", "--db", str(db))
    assert result.returncode == 1 and f"no run 999 in '{db}'" in result.stderr
    result = run_cli("export", str(run_id), "--format", "xml", "--db", str(db))
    assert result.returncode == 2 and "invalid choice: 'xml'" in result.stderr
    result = run_cli("export", str(run_id), "--db", str(db), "--output", str(tmp_path / "no" / "such.csv"))
    assert result.returncode == 1 and "cannot write" in result.stderr


def test_yaml_without_poses_says_why(db):
    if hasattr(_native, "grasp_pose"):
        pytest.skip("this build computes poses")
    run_id, _ = _recorded(db, poses=False)
    result = run_cli("export", str(run_id), "--format", "yaml", "--db", str(db))
    assert result.returncode == 1 and "has no pose" in result.stderr and "grasp_pose" in result.stderr


def test_a_version_3_database_is_upgraded_in_place(tmp_path):
    """Databases from before poses and batches: migration 4 adds them; old rows export."""
    from graspga import recorder as recorder_module

    path = database_at_version(tmp_path / "old.sqlite", 3)
    run_id, record = _recorded(path, poses=False, unit=None, frame=None)
    with Recorder(path) as recorder:
        assert recorder.schema_version == len(recorder_module.MIGRATIONS) == 7
    assert "pose" not in record["grasps"][0] and record["frame"] == {"frame_id": None, "unit": None}
    assert len(list(csv.DictReader(io.StringIO(_export(path, run_id, "csv"))))) == len(record["grasps"])
