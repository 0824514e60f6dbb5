"""Quality measures beyond epsilon and the climb search from Python: plan_offline gives the same
grasps and figures as graspga-offline for a seed, bad combinations are clear errors, the run
database keeps the measures (and upgrades from version 5), and exports carry them."""

from __future__ import annotations

import csv
import io
import json
import re
import subprocess

import pytest
from conftest import BUILD, database_at_version, run_cli

import graspga
from graspga import recorder as recorder_module
from graspga.recorder import Recorder, import_record

MEASURED = dict(
    method="climb",
    seed=3,
    population=30,
    generations=10,
    top_k=8,
    volume_quality="on",
    robust_samples=12,
    robust_radius=0.05,
    sort_by="robust_mean",
)


def _plan(**overrides):
    torus = graspga.load_object("torus", 300, seed=3)
    options = {**MEASURED, **overrides}
    return torus, graspga.plan_offline(torus.positions, torus.normals, **options).record


def test_measured_grasps_are_sorted_and_equal_graspga_offline(tmp_path):
    torus, record = _plan()
    grasps = record["grasps"]
    assert len(grasps) == 8
    for g in grasps:
        assert g["volume"] > 0 and 0 <= g["robust_p10"] <= g["robust_mean"]
    means = [g["robust_mean"] for g in grasps]
    assert means == sorted(means, reverse=True)
    assert record["search"]["method"] == "climb" and record["search"]["sort_by"] == "robust_mean"

    out = tmp_path / "offline.json"
    flags = [f"--{k.replace('_', '-')}={v}" for k, v in MEASURED.items()]
    subprocess.run(
        [str(BUILD / "bin" / "graspga-offline"), "--object", "torus", "--points", "300", "-q", "--json", str(out)]
        + flags,
        check=True,
        capture_output=True,
    )
    offline = json.loads(out.read_text())
    keys = ("indices", "epsilon", "volume", "robust_mean", "robust_p10")
    assert [{k: g[k] for k in keys} for g in offline["grasps"]] == [{k: g[k] for k in keys} for g in grasps]


def test_without_measures_the_grasps_have_none():
    _, record = _plan(volume_quality="off", robust_samples=0, robust_radius=0, sort_by="epsilon")
    assert all(not {"volume", "robust_mean", "robust_p10"} & set(g) for g in record["grasps"])
    epsilons = [g["epsilon"] for g in record["grasps"]]
    assert epsilons == sorted(epsilons, reverse=True)


@pytest.mark.parametrize(
    "overrides, message",
    [
        (dict(robust_radius=0), "robust_radius: must be > 0 when robust_samples is set"),
        (dict(robust_samples=0, sort_by="robust_p10"), "sort_by: robust_p10 needs robust_samples > 0"),
        (
            dict(sort_by="quality"),
            "sort_by: unknown value 'quality' (expected epsilon, volume, robust_mean or robust_p10)",
        ),
        (dict(volume_quality="yes"), "volume_quality: unknown value 'yes' (expected off or on)"),
    ],
)
def test_bad_combinations_are_clear_errors(overrides, message):
    with pytest.raises(ValueError, match=re.escape(message)):
        _plan(**overrides)


def test_the_database_keeps_the_measures_and_exports_them(db):
    torus, record = _plan()
    with Recorder(db) as recorder:
        run_id = import_record(recorder, record, torus.positions, torus.normals)
        stored = recorder.run_record(run_id)
        row = recorder.get_run(run_id)
    assert stored["grasps"] == record["grasps"]
    assert row["best_epsilon"] == max(g["epsilon"] for g in record["grasps"])
    assert (row["volume_quality"], row["robust_samples"], row["sort_by"]) == ("on", 12, "robust_mean")
    result = run_cli("export", str(run_id), "--format", "csv", "--db", str(db))
    assert result.returncode == 0, result.stderr
    rows = list(csv.DictReader(io.StringIO(result.stdout)))
    assert list(rows[0])[-3:] == ["volume", "robust_mean", "robust_p10"]
    for r, g in zip(rows, record["grasps"]):
        assert [float(r[m]) for m in ("volume", "robust_mean", "robust_p10")] == [
            g["volume"],
            g["robust_mean"],
            g["robust_p10"],
        ]


def test_a_version_5_database_is_upgraded_and_its_runs_say_they_had_no_measures(tmp_path):
    import sqlite3

    path = database_at_version(tmp_path / "old.sqlite", 5)
    with sqlite3.connect(path) as connection:  # a run graspga recorded before the measures
        connection.execute(
            "INSERT INTO runs (created_at, origin, object_name, num_points, method, status) "
            "VALUES ('2026-12-01T00:00:00Z', 'offline', 'duck', 40, 'ga', 'succeeded')"
        )
    with Recorder(path) as recorder:
        assert recorder.schema_version == len(recorder_module.MIGRATIONS) == 7
        row = recorder.get_run(1)
    assert (row["volume_quality"], row["robust_samples"], row["robust_radius"], row["sort_by"]) == (
        "off",
        0,
        0,
        "epsilon",
    )
