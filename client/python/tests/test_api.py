"""The Python API: numpy in and out, the GIL released while C++ waits, deterministic closing."""

from __future__ import annotations

import threading
import time

import numpy as np
import pytest

import graspga


def test_load_object_and_epsilon_are_numpy():
    torus = graspga.load_object("torus", 500, seed=2)
    assert torus.positions.shape == (500, 3) and torus.normals.shape == (500, 3)
    assert np.allclose(np.linalg.norm(torus.normals, axis=1), 1.0)
    run = graspga.plan_offline(torus.positions, torus.normals, seed=2, population=20, generations=5)
    best = run.grasps[0]
    eps = graspga.epsilon(torus.positions, torus.normals, np.array([best["indices"], [0, 0, 1, 2]]))
    assert eps[0] == pytest.approx(best["epsilon"], rel=1e-12) and eps[1] == 0.0


def test_a_header_line_the_reader_skips_is_a_warning_and_kept_with_the_object():
    wuson = "/usr/share/assimp/models/PLY/Wuson.ply"  # Blender's exporter writes "Created by ..."
    with pytest.warns(UserWarning, match=r"line 3: skipped the header line 'Created by Blender3D") as caught:
        loaded = graspga.load_object(wuson, 300, seed=1)
    assert len(caught) == 1 and wuson in str(caught[0].message)
    assert loaded.positions.shape == (300, 3) and loaded.warnings == (str(caught[0].message),)
    assert graspga.load_object("torus", 50).warnings == ()


def test_bad_inputs_raise_clear_errors():
    with pytest.raises(ValueError, match="unknown object 'teapot'"):
        graspga.load_object("teapot")
    with pytest.raises(ValueError, match=r"positions must have shape \(N, 3\)"):
        graspga.epsilon(np.zeros((5, 2)), np.zeros((5, 2)), [[0, 1, 2, 3]])
    torus = graspga.load_object("torus", 100)
    with pytest.raises(IndexError, match="grasp index 100 is outside the 100 points"):
        graspga.epsilon(torus.positions, torus.normals, [[0, 1, 2, 100]])
    with pytest.raises(ValueError, match=r"^population: 1 is outside \[2, 1000000\]$"):
        graspga.plan_offline(torus.positions, torus.normals, population=1)
    with pytest.raises(ValueError, match="^friction_half_angle_deg: 90 deg is outside"):
        graspga.plan_offline(torus.positions, torus.normals, half_angle=90)
    with pytest.raises(ValueError, match="^population: expected a number, got True"):
        graspga.plan_offline(torus.positions, torus.normals, population=True)
    with pytest.raises(TypeError, match="unknown plan option 'colour' \\(expected method, seed"):
        graspga.plan_offline(torus.positions, torus.normals, colour="red")
    with pytest.raises(TypeError, match="unknown plan option 'points'"):  # the points are given
        graspga.plan_offline(torus.positions, torus.normals, points=10)


def test_offline_callback_can_stop_the_search():
    torus = graspga.load_object("torus", 200)
    seen = []
    run = graspga.plan_offline(
        torus.positions,
        torus.normals,
        population=10,
        generations=50,
        on_generation=lambda g: seen.append(g["generation"]) or g["generation"] < 3,
    )
    assert seen == [0, 1, 2, 3]
    assert run.status == "canceled" and len(run.generations) == 4


def test_client_plan_streams_feedback(server):
    torus = graspga.load_object("torus", 300, seed=5)
    feedback = []
    with graspga.Client(server.domain) as client:
        run = client.plan(
            torus.positions,
            torus.normals,
            name="torus",
            seed=5,
            population=20,
            generations=40,
            on_feedback=feedback.append,
        )
    assert run.status == "succeeded"
    assert [f["generation"] for f in feedback] == list(range(41))
    assert feedback[-1]["best_grasp"]["contacts"].shape == (4, 3)
    offline = graspga.plan_offline(torus.positions, torus.normals, seed=5, population=20, generations=40)
    assert [g["epsilon"] for g in run.grasps] == [g["epsilon"] for g in offline.grasps]


def test_a_three_finger_constrained_run_is_recorded_as_cpp_writes_it(server, tmp_path):
    """Fingers, an excluded half-space and a frame travel to the server, come back in feedback
    (3 indices and a pose) and in the record, and the recorder gives the same record back."""
    duck = graspga.load_object("duck", 400, seed=3)
    options = dict(
        seed=3,
        population=30,
        generations=15,
        fingers=3,
        friction_half_angle_deg=20,  # 3 contacts at 10 degrees rarely close the duck
        exclude_halfspace=[(0, 0, -1, 0.1), [1, 0, 0, 0.5]],
        frame_id="duck_link",
        unit="mm",
    )
    feedback = []
    with graspga.Client(server.domain) as client, graspga.Recorder(tmp_path / "runs.sqlite") as recorder:
        run = client.plan(
            duck.positions, duck.normals, name="duck", on_feedback=feedback.append, recorder=recorder, **options
        )
        recorded = recorder.run_record(recorder.find_run(run.goal_id))
    assert run.status == "succeeded" and run.grasps
    best = feedback[-1]["best_grasp"]
    assert len(best["indices"]) == 3 and best["contacts"].shape == (3, 3) and len(best["pose"]["orientation"]) == 4
    assert run.record["hand"]["fingers"] == 3
    assert run.record["hand"]["exclude_halfspace"] == [[0.0, 0.0, -1.0, 0.1], [1.0, 0.0, 0.0, 0.5]]
    assert run.record["frame"] == {"frame_id": "duck_link", "unit": "mm"}
    for grasp in run.grasps:
        assert len(grasp["indices"]) == 3 and np.asarray(grasp["contacts"]).shape == (3, 3)
        assert all(-contact[2] <= 0.1 and contact[0] <= 0.5 for contact in grasp["contacts"])
    for key in ("object", "search", "contact_model", "hand", "frame", "grasps", "generations"):
        assert recorded[key] == run.record[key], key
    offline = graspga.plan_offline(duck.positions, duck.normals, **options)
    assert [g["indices"] for g in offline.grasps] == [g["indices"] for g in run.grasps]


def test_waits_release_the_gil(server):
    """A Python thread keeps running while the binding waits in C++ (here for a long goal)."""
    ticks = []
    stop = threading.Event()

    def count():
        while not stop.is_set():
            ticks.append(time.monotonic())
            time.sleep(0.005)

    torus = graspga.load_object("torus", 300, seed=6)
    with graspga.Client(server.domain) as client:
        client.require_server(10)
        goal = client.submit(torus.positions, torus.normals, population=20, generations=1_000_000)
        goal.wait_accepted(10)
        counter = threading.Thread(target=count)
        counter.start()
        try:
            start = time.monotonic()
            assert goal.result(1.0) is None  # blocks in C++ for a second
            waited = time.monotonic() - start
        finally:
            stop.set()
            counter.join()
        goal.cancel(5.0)
        assert goal.result(10.0).status == "canceled"
    assert waited >= 0.9
    assert len(ticks) > 50, f"only {len(ticks)} ticks of the Python thread during a 1 s wait"


def test_closed_client_rejects_further_use(server):
    client = graspga.Client(server.domain)
    assert client.wait_for_server(10)
    torus = graspga.load_object("torus", 100)
    goal = client.submit(torus.positions, torus.normals, population=4, generations=1)
    client.close()
    with pytest.raises(RuntimeError, match="closed"):
        goal.result(1.0)
    with pytest.raises(RuntimeError, match="closed"):
        client.wait_for_server(1)


def test_server_that_never_answers_raises_server_not_found(domain):
    with graspga.Client(domain) as client:
        torus = graspga.load_object("torus", 100)
        with pytest.raises(graspga.ServerNotFound, match=f"domain {domain}"):
            client.plan(torus.positions, torus.normals, server_timeout=0.5)


def test_recorder_schema_is_versioned(tmp_path):
    with graspga.Recorder(tmp_path / "r.sqlite") as recorder:
        assert recorder.schema_version == 7
    (tmp_path / "junk.sqlite").write_text("not a database")
    with pytest.raises(graspga.RecorderError, match="is not a graspga run database"):
        graspga.Recorder(tmp_path / "junk.sqlite")
