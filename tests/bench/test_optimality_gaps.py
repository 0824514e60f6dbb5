"""bench/optimality_gaps.py on a tiny real case: its rows per method and budget, --update keeping
the rows it does not redo, and its input errors."""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path

from test_optimality_report import record

SCRIPT = Path(__file__).resolve().parents[2] / "bench" / "optimality_gaps.py"
PYTHON = "/usr/bin/python3"


def run(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([PYTHON, str(SCRIPT), *map(str, args)], capture_output=True, text=True, env=os.environ)


def optimum_record(name: str, points: int, m: int, optimum: float) -> dict:
    """A graspga.optimum/1 record as graspga-optimum writes it (its figures made up)."""
    return {**record(name, points, m, optimum), "sampling_seed": 1}


def test_update_keeps_the_rows_it_does_not_redo(tmp_path):
    records = tmp_path / "records"
    records.mkdir()
    (records / "torus-40-m4.json").write_text(json.dumps(optimum_record("torus", 40, 4, 0.2)))
    out = tmp_path / "gaps.json"
    common = ["--budgets", "200", "--repetitions", "2", "--jobs", "1", "--out", out]
    done = run(records, "--methods", "ga", "random", *common)
    assert done.returncode == 0, done.stderr
    done = run(records, "--methods", "climb", *common, "--update")
    assert done.returncode == 0, done.stderr
    rows = json.loads(out.read_text())["rows"]
    assert [(r["method"], r["budget"], r["repetitions"]) for r in rows] == [
        ("ga", 200, 2),
        ("random", 200, 2),
        ("climb", 200, 2),
    ]
    assert all(0 < r["best_fraction_mean"] and r["evaluations"] == 200 for r in rows)
    assert done.stdout.count("| torus | 40 | 4 | 200 |") == 3
    # A summary of another repetition count is not merged into.
    bad = run(records, "--methods", "ga", *common[:2], "--repetitions", "3", *common[4:], "--update")
    assert bad.returncode == 2
    assert bad.stderr == f"optimality_gaps: {out} is not a graspga.optimality-gaps/1 of 3 repetitions\n"


def test_bad_budgets_are_named(tmp_path):
    (tmp_path / "torus-40-m4.json").write_text(json.dumps(optimum_record("torus", 40, 4, 0.2)))
    bad = run(tmp_path, "--budgets", "150", "--out", tmp_path / "g.json")
    assert bad.returncode == 2
    assert bad.stderr == "optimality_gaps: budgets must be multiples of 100, at least 200: [150]\n"
