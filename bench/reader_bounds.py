#!/usr/bin/env python3
"""The input bounds of issue-style hostile files, measured: every kind of file graspga reads,
valid ones just under 1 MB and hostile ones (headers declaring far more than the file holds),
each loaded by graspga-offline (a 2 x 1 generation run, so loading dominates). Prints each
file's size, wall time and peak RSS against the bound: 64 MB + 20 x the file size, 1 s for files
under 1 MB. Exit status 1 if a file breaks a bound.

    /usr/bin/python3 bench/reader_bounds.py [--offline build/bin/graspga-offline]
"""

from __future__ import annotations

import argparse
import os
import base64
import json
import math
import random
import struct
import subprocess
import sys
import tempfile
from pathlib import Path

MB = 1 << 20


def sphere(n: int, rng: random.Random) -> list[tuple[float, float, float]]:
    """n points on the unit sphere (Fibonacci lattice, jittered so none repeats)."""
    golden = math.pi * (3.0 - math.sqrt(5.0))
    points = []
    for i in range(n):
        z = 1.0 - 2.0 * (i + 0.5) / n
        r = math.sqrt(1.0 - z * z)
        points.append((r * math.cos(golden * i), r * math.sin(golden * i), z + rng.uniform(-1e-9, 1e-9)))
    return points


def icosphere_like(n_lat: int, n_lon: int) -> tuple[list[tuple[float, float, float]], list[tuple[int, int, int]]]:
    """A closed UV sphere: vertices and outward triangles."""
    vertices = [(0.0, 0.0, 1.0)]
    for i in range(1, n_lat):
        theta = math.pi * i / n_lat
        for j in range(n_lon):
            phi = 2 * math.pi * j / n_lon
            vertices.append((math.sin(theta) * math.cos(phi), math.sin(theta) * math.sin(phi), math.cos(theta)))
    vertices.append((0.0, 0.0, -1.0))
    faces = []
    for j in range(n_lon):
        faces.append((0, 1 + j, 1 + (j + 1) % n_lon))
    for i in range(n_lat - 2):
        for j in range(n_lon):
            a, b = 1 + i * n_lon + j, 1 + i * n_lon + (j + 1) % n_lon
            c, d = a + n_lon, b + n_lon
            faces += [(a, c, b), (b, c, d)]
    last = len(vertices) - 1
    base = 1 + (n_lat - 2) * n_lon
    for j in range(n_lon):
        faces.append((base + j, last, base + (j + 1) % n_lon))
    return vertices, faces


def files(dir: Path) -> list[tuple[str, Path]]:
    rng = random.Random(1)
    out = []

    def add(name: str, data: bytes | str) -> None:
        path = dir / name
        path.write_bytes(data.encode() if isinstance(data, str) else data)
        out.append((name, path))

    points = sphere(20000, rng)
    add(
        "points.xyz (x y z nx ny nz)",
        "".join(f"{x:.9f} {y:.9f} {z:.9f} {-x:.6f} {-y:.6f} {-z:.6f}\n" for x, y, z in points),
    )
    out[-1] = (out[-1][0], out[-1][1].rename(dir / "points_normals.xyz"))
    add("cloud.xyz (no normals)", "".join(f"{x:.9f} {y:.9f} {z:.9f}\n" for x, y, z in points[:15000]))
    out[-1] = (out[-1][0], out[-1][1].rename(dir / "cloud.xyz"))
    header = (
        "ply\nformat binary_little_endian 1.0\nelement vertex {}\n"
        + "".join(f"property double {p}\n" for p in ("x", "y", "z", "nx", "ny", "nz"))
        + "end_header\n"
    )
    many = sphere(21000, rng)
    add(
        "cloud.ply",
        header.format(len(many)).encode() + b"".join(struct.pack("<6d", x, y, z, -x, -y, -z) for x, y, z in many),
    )
    add(
        "ascii.ply",
        "ply\nformat ascii 1.0\nelement vertex 20000\nproperty float x\nproperty float y\n"
        "property float z\nend_header\n" + "".join(f"{x:.7f} {y:.7f} {z:.7f}\n" for x, y, z in points),
    )
    vertices, faces = icosphere_like(120, 200)
    add(
        "sphere.obj",
        "".join(f"v {x:.6f} {y:.6f} {z:.6f}\n" for x, y, z in vertices)
        + "".join(f"f {a + 1} {b + 1} {c + 1}\n" for a, b, c in faces),
    )
    stl_faces = faces[:20000]
    add(
        "sphere.stl",
        b"\0" * 80
        + struct.pack("<I", len(stl_faces))
        + b"".join(
            struct.pack("<3f", 0, 0, 0) + b"".join(struct.pack("<3f", *vertices[i]) for i in f) + b"\0\0"
            for f in stl_faces
        ),
    )
    add(
        "sphere.off",
        f"OFF\n{len(vertices)} {len(faces)} 0\n"
        + "".join(f"{x:.6f} {y:.6f} {z:.6f}\n" for x, y, z in vertices)
        + "".join(f"3 {a} {b} {c}\n" for a, b, c in faces),
    )
    small_v, small_f = icosphere_like(60, 100)
    buffer = b"".join(struct.pack("<3f", *v) for v in small_v) + b"".join(struct.pack("<3I", *f) for f in small_f)
    gltf = {
        "asset": {"version": "2.0"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
        "buffers": [
            {
                "byteLength": len(buffer),
                "uri": "data:application/octet-stream;base64," + base64.b64encode(buffer).decode(),
            }
        ],
        "bufferViews": [
            {"buffer": 0, "byteOffset": 0, "byteLength": 12 * len(small_v)},
            {"buffer": 0, "byteOffset": 12 * len(small_v), "byteLength": 12 * len(small_f)},
        ],
        "accessors": [
            {
                "bufferView": 0,
                "componentType": 5126,
                "count": len(small_v),
                "type": "VEC3",
                "min": [-1, -1, -1],
                "max": [1, 1, 1],
            },
            {"bufferView": 1, "componentType": 5125, "count": 3 * len(small_f), "type": "SCALAR"},
        ],
    }
    add("sphere.gltf", json.dumps(gltf))
    # Hostile: headers that declare far more than the file holds.
    add(
        "huge-count.ply",
        "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty double x\n"
        "property double y\nproperty double z\nend_header\n" + "\0" * 96,
    )
    add(
        "huge-faces.ply",
        "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
        "element face 2000000000\nproperty list uchar int vertex_indices\nend_header\n"
        "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n",
    )
    add("huge-counts.off", "OFF\n1000000000 1000000000 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")
    add("huge-count.stl", b"\0" * 80 + struct.pack("<I", 4000000000) + b"\0" * 50)
    add(
        "empty-rows.ply",
        "ply\nformat binary_little_endian 1.0\nelement nothing 9000000000000000000\n"
        "element vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\n" + "\0" * 12,
    )
    huge_accessor = json.loads(json.dumps(gltf))
    huge_accessor["accessors"][0]["count"] = 2000000000
    add("huge-accessor.gltf", json.dumps(huge_accessor))
    add("deep.gltf", "[" * 100000 + "]" * 100000)
    add("nan.xyz", "0 0 0\n1 nan 0\n0 1 0\n0 0 1\n")
    return out


def measure(offline: Path, path: Path) -> tuple[float, float, int, int, str]:
    """(wall s, CPU s, peak RSS bytes, exit status, last stderr line) of graspga-offline on the
    file. CPU time is user + system, the reader process's included."""
    command = [
        "/usr/bin/time",
        "-f",
        "%e %U %S %M",
        str(offline),
        "--object",
        str(path),
        "--population",
        "2",
        "--generations",
        "1",
        "--points",
        "200",
        "--quiet",
    ]
    done = subprocess.run(command, capture_output=True, text=True, timeout=300)
    lines = done.stderr.strip().splitlines()
    wall, user, system, rss_kb = lines[-1].split()
    message = next((line for line in reversed(lines[:-1]) if line.startswith("graspga-offline:")), "")
    return float(wall), float(user) + float(system), int(rss_kb) * 1024, done.returncode, message


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--offline", default=str(Path(__file__).resolve().parents[1] / "build/bin/graspga-offline"))
    args = parser.parse_args()
    failures = 0
    # The time bound is judged on CPU time: graspga-offline reads on one thread, so that is its
    # wall time on an idle machine, and it does not move with what else the 2 cores are doing.
    load = os.getloadavg()[0]
    print(f"load average {load:.1f} at the start")
    print(f"{'file':<28} {'size':>9} {'wall':>7} {'CPU':>7} {'peak RSS':>9} {'RSS bound':>9}  result")
    with tempfile.TemporaryDirectory(prefix="graspga-bounds-") as tmp:
        for name, path in files(Path(tmp)):
            size = path.stat().st_size
            wall, cpu, rss, status, message = measure(Path(args.offline), path)
            bound = 64 * MB + 20 * size
            ok = rss <= bound and (size >= MB or cpu <= 1.0)
            failures += not ok
            result = "read" if status == 0 else f"refused: {message.split(': ', 2)[-1][:70]}"
            print(
                f"{path.name:<28} {size / 1024:>7.0f} kB {wall:>5.2f} s {cpu:>5.2f} s {rss / MB:>6.0f} MB "
                f"{bound / MB:>6.0f} MB  "
                f"{'ok' if ok else 'OVER'}  {result}"
            )
    print(f"{failures} files over a bound")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
