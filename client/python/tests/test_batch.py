"""graspga batch: every object planned exactly once across a SIGKILL and --resume, with the
grasps graspga-offline gives for the same seed; bad files reported and skipped; manifests."""

from __future__ import annotations

import json
import sqlite3
import subprocess
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
import pytest
from conftest import cli_command, run_cli, wait_until
from offline_runs import OFFLINE, offline_run

from graspga.recorder import Recorder

#: Small objects, but enough generations that a batch of ten takes a second or two to kill.
PLAN = {"points": 120, "population": 40, "generations": 1500, "seed": 11}

pytestmark = pytest.mark.skipif(not OFFLINE.is_file(), reason=f"{OFFLINE} is not built")


def _flags(**options) -> list[str]:
    from graspga import fields

    return fields.command_line({**PLAN, **options})


def _box_obj(size: tuple[float, float, float]) -> str:
    sx, sy, sz = size
    corners = [(x * sx, y * sy, z * sz) for z in (0, 1) for y in (0, 1) for x in (0, 1)]
    faces = [(1, 3, 4), (1, 4, 2), (5, 6, 8), (5, 8, 7), (1, 2, 6), (1, 6, 5)]
    faces += [(2, 4, 8), (2, 8, 6), (4, 3, 7), (4, 7, 8), (3, 1, 5), (3, 5, 7)]
    return "".join(f"v {x} {y} {z}\n" for x, y, z in corners) + "".join(f"f {a} {b} {c}\n" for a, b, c in faces)


def _tetra_stl(scale: float) -> str:
    v = [(0, 0, 0), (scale, 0, 0), (0, scale, 0), (0, 0, scale)]
    facets = [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)]
    body = "".join(
        "facet normal 0 0 0\nouter loop\n"
        + "".join(f"vertex {x} {y} {z}\n" for x, y, z in (v[i] for i in f))
        + "endloop\nendfacet\n"
        for f in facets
    )
    return f"solid tetra\n{body}endsolid tetra\n"


def _meshes(directory: Path, count: int = 10) -> list[str]:
    """``count`` small meshes of different sizes, half boxes (OBJ), half tetrahedra (STL)."""
    directory.mkdir(parents=True, exist_ok=True)
    names = []
    for k in range(count):
        if k % 2:
            name = f"tetra{k:02d}.stl"
            (directory / name).write_text(_tetra_stl(1.0 + 0.3 * k))
        else:
            name = f"box{k:02d}.obj"
            (directory / name).write_text(_box_obj((1.0 + 0.2 * k, 1.0 + 0.1 * k, 0.5 + 0.05 * k)))
        names.append(name)
    return sorted(names)


def _batch(*args: str) -> list[str]:
    return [*cli_command(), "batch", *args]


def _lines(path: Path) -> list[dict]:
    return [json.loads(line) for line in path.read_text().splitlines()] if path.exists() else []


def _complete_lines(path: Path) -> int:
    return path.read_text().count("\n") if path.exists() else 0


def _ledger(db: Path) -> list[tuple[str, int]]:
    with sqlite3.connect(db) as connection:
        return connection.execute(
            "SELECT batch_item, COUNT(*) FROM runs WHERE batch_id IS NOT NULL GROUP BY batch_item ORDER BY batch_item"
        ).fetchall()


def _same_as_offline(line: dict, path: Path, **options) -> None:
    offline, _, _ = offline_run(str(path), **{**PLAN, **options})
    assert len(line["grasps"]) == len(offline["grasps"]) > 0, line["batch"]["item"]
    for ours, theirs in zip(line["grasps"], offline["grasps"]):
        # The members both have (a build whose programs and native module differ in version
        # writes a pose on one side only).
        shared = set(ours) & set(theirs)
        assert {"indices", "contacts", "normals", "epsilon"} <= shared
        assert {key: ours[key] for key in shared} == {key: theirs[key] for key in shared}, line["batch"]["item"]
    assert line["search"]["seed"] == offline["search"]["seed"]
    assert line["object"]["num_points"] == offline["object"]["num_points"]


def test_killed_batch_resumes_with_each_object_planned_once(tmp_path, db):
    names = _meshes(tmp_path / "parts")
    out = tmp_path / "parts.jsonl"
    args = [str(tmp_path / "parts"), "--offline", "--db", str(db), "--out", str(out), "--quiet", *_flags()]
    first = subprocess.Popen(_batch(*args, "--jobs", "1"), stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    try:
        assert wait_until(lambda: _complete_lines(out) >= 1 or first.poll() is not None, timeout=30, interval=0.01)
    finally:
        first.kill()
        first.wait()
    done = _ledger(db)
    assert 0 < len(done) < len(names), f"the batch was not killed midway: {len(done)} done"
    with open(out, "a") as torn:  # as if the kill came in the middle of a line
        torn.write('{"schema": "graspga.run/1", "object": {"na')

    resumed = subprocess.run(_batch(*args, "--jobs", "2", "--resume"), capture_output=True, text=True, timeout=60)
    assert resumed.returncode == 0, resumed.stderr
    assert f"{len(names)} objects, {len(names)} recorded ({len(names) - len(done)} now, {len(done)} before)" in (
        resumed.stderr
    )
    assert _ledger(db) == [(name, 1) for name in names]
    with sqlite3.connect(db) as connection:
        assert connection.execute("SELECT COUNT(*) FROM runs").fetchone()[0] == len(names)
    lines = _lines(out)
    assert [line["batch"]["item"] for line in lines] == names  # once each, in item order
    for line in lines:
        assert line["schema"] == "graspga.run/1" and line["status"] == "succeeded"
        assert line["batch"]["run_id"] == line["id"]
    with ThreadPoolExecutor(4) as pool:  # graspga-offline runs, side by side
        list(pool.map(lambda line: _same_as_offline(line, tmp_path / "parts" / line["batch"]["item"]), lines))

    again = subprocess.run(_batch(*args, "--resume"), capture_output=True, text=True, timeout=60)
    assert again.returncode == 0 and "(0 now, 10 before)" in again.stderr
    assert _lines(out) == lines


def test_a_bad_file_is_reported_and_skipped(tmp_path, db):
    names = _meshes(tmp_path / "parts", 2)
    (tmp_path / "parts" / "broken.stl").write_text("solid broken\nthis is not a facet\n")
    (tmp_path / "parts" / "notes.md").write_text("not an object\n")
    out = tmp_path / "out.jsonl"
    result = run_cli(
        "batch", str(tmp_path / "parts"), "--offline", "--db", str(db), "--out", str(out), *_flags(generations=5)
    )
    assert result.returncode == 1, result.stderr
    assert "broken.stl: " in result.stderr and "'" + str(tmp_path / "parts" / "broken.stl") + "'" in result.stderr
    assert "3 objects, 2 recorded (2 now, 0 before), 1 failed, 1 files no reader takes left out" in result.stderr
    assert [line["batch"]["item"] for line in _lines(out)] == names


def test_manifest_overrides_and_errors(tmp_path, db):
    names = _meshes(tmp_path / "meshes", 2)
    manifest = tmp_path / "jobs.csv"
    manifest.write_text(
        "path,seed,method,top_k\n"
        f"meshes/{names[0]},5,,\n"
        f"meshes/{names[0]},,random,3\n"
        f"meshes/{names[1]},7,,2\n"
        f"meshes/{names[1]},-1,,\n"
    )
    out = tmp_path / "jobs.jsonl"
    base = [str(manifest), "--offline", "--db", str(db), "--out", str(out), "-q", *_flags(generations=20)]
    result = run_cli("batch", *base)
    assert result.returncode == 1, result.stderr
    assert f"meshes/{names[1]}#2: manifest line 5: seed: -1 is outside" in result.stderr
    lines = {line["batch"]["item"]: line for line in _lines(out)}
    assert list(lines) == [f"meshes/{names[0]}", f"meshes/{names[0]}#2", f"meshes/{names[1]}"]
    first, second, third = lines.values()
    assert first["search"]["seed"] == 5 and first["search"]["method"] == "ga"
    assert second["search"]["seed"] == PLAN["seed"] and second["search"]["method"] == "random"
    assert third["search"]["seed"] == 7 and len(second["grasps"]) <= 3 and len(third["grasps"]) <= 2
    _same_as_offline(first, tmp_path / "meshes" / names[0], seed=5, generations=20)
    _same_as_offline(second, tmp_path / "meshes" / names[0], method="random", top_k=3, generations=20)
    _same_as_offline(third, tmp_path / "meshes" / names[1], seed=7, top_k=2, generations=20)

    manifest.write_text("path,colour\nmeshes/a.obj,red\n")
    result = run_cli("batch", *base)
    assert result.returncode == 2 and "column 'colour' is not a request field" in result.stderr
    manifest.write_text("file\nmeshes/a.obj\n")
    result = run_cli("batch", *base)
    assert result.returncode == 2 and "'path'" in result.stderr
    other = [str(tmp_path / "meshes"), "--offline", "--db", str(db), "--out", str(tmp_path / "dir.jsonl")]
    changed = run_cli("batch", *other, "--resume", "-q", *_flags(generations=5))
    assert changed.returncode == 0 and "no earlier batch" in changed.stderr  # another input: a new batch


def test_manifest_cells_give_tuples_text_and_fingers(tmp_path, db):
    """A tuples cell holds every tuple, separated by ';'; a bad one names its line and field."""
    names = _meshes(tmp_path / "meshes", 2)
    manifest = tmp_path / "jobs.csv"
    manifest.write_text(
        "path,fingers,exclude_halfspace,frame_id,half_angle\n"
        f'meshes/{names[0]},3,"0,0,-1,-0.2;-1,0,0,-0.1",part_a,25\n'
        f'meshes/{names[1]},,"0,0,-1",,\n'
    )
    out = tmp_path / "jobs.jsonl"
    result = run_cli(
        "batch", str(manifest), "--offline", "--db", str(db), "--out", str(out), "-q", *_flags(generations=20)
    )
    assert result.returncode == 1, result.stderr
    assert "manifest line 3: exclude_halfspace: expected 4 numbers NX,NY,NZ,D, got 3" in result.stderr
    (line,) = _lines(out)
    assert line["hand"]["fingers"] == 3 and line["frame"]["frame_id"] == "part_a"
    assert line["hand"]["exclude_halfspace"] == [[0.0, 0.0, -1.0, -0.2], [-1.0, 0.0, 0.0, -0.1]]
    assert all(len(grasp["indices"]) == 3 for grasp in line["grasps"])
    _same_as_offline(
        line,
        tmp_path / "meshes" / names[0],
        generations=20,
        fingers=3,
        exclude_halfspace=[[0, 0, -1, -0.2], [-1, 0, 0, -0.1]],
        frame_id="part_a",
        friction_half_angle_deg=25,
    )


def test_resume_with_other_flags_is_refused(tmp_path, db):
    _meshes(tmp_path / "parts", 1)
    args = [str(tmp_path / "parts"), "--offline", "--db", str(db), "--out", str(tmp_path / "o.jsonl"), "-q"]
    assert run_cli("batch", *args, *_flags(generations=5)).returncode == 0
    result = run_cli("batch", *args, "--resume", *_flags(generations=6))
    assert result.returncode == 2 and "generations 5 (now 6)" in result.stderr
    result = run_cli("batch", *args, *_flags(generations=5), "--feedback-every", "2")
    assert result.returncode == 2 and "--feedback-every is taken only without --offline" in result.stderr


def test_batch_on_a_server_gives_the_offline_grasps(server, tmp_path, db):
    names = _meshes(tmp_path / "parts", 2)
    out = tmp_path / "served.jsonl"
    result = run_cli(
        "batch",
        str(tmp_path / "parts"),
        "--jobs",
        "2",
        "--domain",
        str(server.domain),
        "--db",
        str(db),
        "--out",
        str(out),
        "-q",
        *_flags(generations=20),
    )
    assert result.returncode == 0, result.stderr
    lines = _lines(out)
    assert [line["batch"]["item"] for line in lines] == names
    for line in lines:
        assert line["goal_id"]
        _same_as_offline(line, tmp_path / "parts" / line["batch"]["item"], generations=20)


def test_fit_size_sizes_every_object_and_is_recorded(tmp_path, db):
    """--fit-size: each object's bounding-box diagonal becomes 0.08, and its record says by what."""
    _meshes(tmp_path / "parts", 2)
    out = tmp_path / "out.jsonl"
    result = run_cli(
        "batch", str(tmp_path / "parts"), "--offline", "--db", str(db), "--out", str(out),
        *_flags(generations=5, fit_size=0.08),
    )  # fmt: skip
    assert result.returncode == 0, result.stderr
    with Recorder(db) as recorder:
        for line in _lines(out):
            positions, _ = recorder.points(line["batch"]["run_id"])
            assert abs(np.linalg.norm(np.ptp(positions, axis=0)) - 0.08) < 1e-12
            assert 0.0 < line["object"]["scale"] < 1.0
