"""bench/big_objects.py as a smoke: every figure at 10^4 points, from this build's
programs and Python module (a real graspga-server for the client row), and its input errors."""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path

SCRIPT = Path(__file__).resolve().parents[2] / "bench" / "big_objects.py"
PYTHON = "/usr/bin/python3"
BUILD = Path(os.environ.get("GRASPGA_BUILD_DIR", Path(__file__).resolve().parents[2] / "build"))
DOMAIN = 19  # outside the C++ (100-199) and Python (20-99) test domains


def run(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [PYTHON, str(SCRIPT), "--build", str(BUILD), *map(str, args)],
        capture_output=True,
        text=True,
        env=os.environ,
        timeout=240,
    )


def test_prints_and_writes_every_figure(tmp_path):
    out = tmp_path / "big.json"
    done = run("--points", 10000, "--domain", DOMAIN, "--json", out)
    assert done.returncode == 0, done.stderr
    figures = json.loads(out.read_text())
    pca, cgal = figures["normals"]
    assert (pca["estimator"], cgal["estimator"]) == ("pca", "cgal")
    # At 10^4 points on the duck (the quality tests pin 2 x 10^4): PCA 99.94 % inward, CGAL 97.8 %.
    assert pca["seconds"] > 0 and pca["inward"] >= 0.999 and pca["median_degrees"] < 5
    assert cgal["seconds"] > 0 and cgal["inward"] >= 0.95
    cases = [row["case"] for row in figures["offline"]]
    assert len(cases) == 3 and all(row["peak_rss_mb"] > 1 for row in figures["offline"])
    assert [row["way"] for row in figures["python"]] == ["plan_offline", "Client.plan"]
    assert all(row["grasps"] > 0 for row in figures["python"])
    assert "Client.plan" in done.stdout and "text positions only" in done.stdout


def test_input_errors_name_the_problem(tmp_path):
    done = run("--points", 10)
    assert done.returncode == 2 and "--points must be at least 1000: [10]" in done.stderr
    missing = subprocess.run(
        [PYTHON, str(SCRIPT), "--build", str(tmp_path)], capture_output=True, text=True, env=os.environ
    )
    assert missing.returncode == 2 and f"no {tmp_path}/bin/graspga-offline: build first" in missing.stderr
