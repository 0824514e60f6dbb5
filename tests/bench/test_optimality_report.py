"""bench/optimality_report.py on graspga.optimum/1 records: the table's rows, the rewrite
between the markers, and the input errors."""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

SCRIPT = Path(__file__).resolve().parents[2] / "bench" / "optimality_report.py"
PYTHON = "/usr/bin/python3"


def record(name: str, points: int, m: int, optimum: float) -> dict:
    best = [{"indices": [0, 1, 2, i + 3], "epsilon": optimum * (1 - i / 200)} for i in range(100)]
    return {
        "schema": "graspga.optimum/1",
        "object": {"name": name, "source": f"builtin:{name}", "points": points},
        "contact_model": {"friction_half_angle_deg": 10.0, "cone_edges": m, "metric": "L1"},
        "fingers": 4,
        "grasps": 1_050_739_900,
        "force_closure": 21_014_798,
        "optimum": optimum,
        "quantiles": {"0.5": 0.01, "0.9": 0.03, "0.99": 0.05, "1": optimum},
        "best": best,
        "elapsed_s": 271.4,
        "threads": 2,
    }


def run(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([PYTHON, str(SCRIPT), *map(str, args)], capture_output=True, text=True)


def test_the_table_has_a_row_per_record_in_order(tmp_path):
    for name, points, m in [("torus", 400, 4), ("duck", 400, 4), ("duck", 200, 8)]:
        (tmp_path / f"{name}-{points}-m{m}.json").write_text(json.dumps(record(name, points, m, 0.1)))
    done = run(tmp_path, "-")
    assert done.returncode == 0, done.stderr
    rows = done.stdout.splitlines()[2:]
    assert [row.split(" | ")[0:3] for row in rows] == [
        ["| duck", "200", "8"],
        ["| duck", "400", "4"],
        ["| torus", "400", "4"],
    ]
    assert rows[1] == (
        "| duck | 400 | 4 | 1,050,739,900 | 21,014,798 (2.00 %) | 1.000000e-01 | [0, 1, 2, 3] "
        "| 1.000e-02 | 3.000e-02 | 5.000e-02 | 5.050e-02 | 271 s on 2 |"
    )


def test_the_document_is_rewritten_between_its_markers(tmp_path):
    records = tmp_path / "records"
    records.mkdir()
    (records / "duck-200-m4.json").write_text(json.dumps(record("duck", 200, 4, 0.2)))
    document = tmp_path / "optimality.md"
    document.write_text("# Optimality\n\n<!-- optima -->\nold\n<!-- /optima -->\n\nafter\n")
    assert run(records, document).returncode == 0
    text = document.read_text()
    assert text.startswith("# Optimality\n\n<!-- optima -->\n| object |") and text.endswith(
        "<!-- /optima -->\n\nafter\n"
    )
    assert "old" not in text and "| duck | 200 | 4 |" in text


def test_bad_input_is_named(tmp_path):
    assert run(tmp_path, "-").stderr == f"optimality_report: {tmp_path}: no graspga.optimum/1 records (*-m*.json)\n"
    (tmp_path / "x-200-m4.json").write_text(json.dumps({"schema": "graspga.run/1"}))
    done = run(tmp_path, "-")
    assert done.returncode == 2 and "not a graspga.optimum/1 record (schema 'graspga.run/1')" in done.stderr
    (tmp_path / "x-200-m4.json").write_text(json.dumps(record("duck", 200, 4, 0.2)))
    document = tmp_path / "doc.md"
    document.write_text("no markers\n")
    done = run(tmp_path, document)
    assert done.returncode == 2 and "has no <!-- optima --> ... <!-- /optima --> section" in done.stderr
