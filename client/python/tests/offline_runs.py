"""Real runs for tests: graspga-offline's graspga.run/1 record and its sampled points.

Shared by test_serve.py, fake_plan.py and the web viewer's end-to-end fixture, so every test
looks at runs the planner really produced.
"""

from __future__ import annotations

import json
import os
import struct
import subprocess
import tempfile
from pathlib import Path

REPO = Path(__file__).resolve().parents[3]
OFFLINE = Path(os.environ.get("GRASPGA_OFFLINE", REPO / "build" / "bin" / "graspga-offline"))

PLY_PROPERTIES = ["x", "y", "z", "nx", "ny", "nz"]


def read_ply(path: str | os.PathLike[str]) -> tuple[list[list[float]], list[list[float]]]:
    """Positions and normals of a binary little-endian PLY of doubles x y z nx ny nz."""
    data = Path(path).read_bytes()
    end = data.index(b"end_header\n") + len(b"end_header\n")
    header = data[:end].decode("ascii").splitlines()
    if "format binary_little_endian 1.0" not in header:
        raise ValueError(f"{path}: not a binary little-endian PLY")
    count = next(int(line.split()[2]) for line in header if line.startswith("element vertex"))
    properties = [line.split()[2] for line in header if line.startswith("property double")]
    if properties != PLY_PROPERTIES:
        raise ValueError(f"{path}: expected double properties {PLY_PROPERTIES}, got {properties}")
    values = struct.unpack_from(f"<{6 * count}d", data, end)
    rows = [values[6 * i : 6 * i + 6] for i in range(count)]
    return [list(r[:3]) for r in rows], [list(r[3:]) for r in rows]


#: Small runs unless a test asks for more.
TEST_DEFAULTS = {"points": 300, "population": 20, "generations": 5}


def offline_args(object_name: str = "duck", **options) -> list[str]:
    """graspga-offline's command line: request fields by name or alias (graspga.schema)."""
    from graspga import fields

    return ["--object", object_name, *fields.command_line({**TEST_DEFAULTS, **options})]


def offline_run(object_name: str = "duck", **options) -> tuple[dict, list, list]:
    """Runs graspga-offline; returns (record, positions, normals)."""
    if not OFFLINE.is_file():
        raise FileNotFoundError(
            f"{OFFLINE} is missing: build graspga first " "(cmake --build build) or set GRASPGA_OFFLINE"
        )
    with tempfile.TemporaryDirectory(prefix="graspga-offline-") as tmp:
        record_path, ply_path = Path(tmp) / "run.json", Path(tmp) / "points.ply"
        subprocess.run(
            [
                str(OFFLINE),
                *offline_args(object_name, **options),
                "--quiet",
                "--json",
                str(record_path),
                "--points-out",
                str(ply_path),
            ],
            check=True,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.PIPE,
            timeout=60,
        )
        record = json.loads(record_path.read_text())
        positions, normals = read_ply(ply_path)
    return record, positions, normals
