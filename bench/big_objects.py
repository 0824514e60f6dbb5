#!/usr/bin/python3
"""Big objects: time and peak memory of normal estimation and of whole planning runs on the
bundled duck sampled with 10^5 to 10^7 points (docs/performance.md, "Big objects").

    PYTHONPATH=build/python bench/big_objects.py [--build build] [--points 100000 1000000]
        [--huge] [--no-cgal] [--json out.json]

Each figure is one measurement on a fresh sample (seed 1) or a fresh process:

- normals: graspga.estimate_normals on the positions alone, in this process ("pca", every core,
  and "cgal", the reference), against the mesh's face normals: seconds, the fraction pointing
  inward (dot > 0) and the median angle;
- offline: graspga-offline as a whole process (time and peak RSS): a binary PLY with normals
  (the GA, and explore), and a text file of positions only (normal estimation included);
- python: graspga.plan_offline, and graspga.Client.plan against a graspga-server (started on
  --domain, default transports), on the 10^6 numpy arrays in a child interpreter: its peak RSS
  above the RSS it had with the arrays loaded (and, for the client, its server matched).

--huge adds 10^7 points (a 480 MB PLY; about a minute). Files go to a temporary directory.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import textwrap
import time
from pathlib import Path
from typing import Any

import numpy as np

SEED = 1


def _angles(estimated: np.ndarray, truth: np.ndarray) -> tuple[float, float]:
    cosine = np.clip(np.einsum("ij,ij->i", estimated, truth), -1.0, 1.0)
    return float(np.mean(cosine > 0.0)), float(np.degrees(np.median(np.arccos(cosine))))


def normals_rows(points: list[int], cgal: bool) -> list[dict[str, Any]]:
    import graspga

    rows = []
    for n in points:
        duck = graspga.load_object("duck", n, seed=SEED)
        for estimator in ("pca", "cgal") if cgal else ("pca",):
            start = time.perf_counter()
            estimated = graspga.estimate_normals(duck.positions, estimator=estimator)
            elapsed = time.perf_counter() - start
            inward, median = _angles(estimated, duck.normals)
            rows.append(
                {"points": n, "estimator": estimator, "seconds": elapsed, "inward": inward, "median_degrees": median}
            )
            print(
                f"normals  {n:>9,} points  {estimator:<4}  {elapsed:7.3f} s  inward {100 * inward:.3f} %  "
                f"median angle {median:.3f} deg",
                flush=True,
            )
    return rows


def measure(command: list[str]) -> tuple[float, float]:
    """Wall seconds and peak RSS (MB) of a whole child process; raises if it fails. GNU time
    runs it: the peak a child inherits at fork would otherwise be this interpreter's."""
    with tempfile.NamedTemporaryFile("r", suffix=".time") as figures:
        start = time.perf_counter()
        child = subprocess.run(
            ["/usr/bin/time", "-o", figures.name, "-f", "%M", *command],
            stdout=subprocess.DEVNULL,
            stderr=subprocess.PIPE,
            text=True,
        )
        elapsed = time.perf_counter() - start
        if child.returncode != 0:
            raise RuntimeError(f"{' '.join(command)} failed ({child.returncode}): {child.stderr.strip()}")
        return elapsed, int(figures.read().split()[-1]) / 1024.0


def write_inputs(directory: Path, n: int) -> tuple[Path, Path]:
    """The duck at n points: a binary PLY with normals and a text file of positions only."""
    import graspga

    duck = graspga.load_object("duck", n, seed=SEED)
    ply = directory / f"duck-{n}.ply"
    graspga.write_ply(str(ply), duck.positions, duck.normals)
    xyz = directory / f"duck-{n}.xyz"
    np.savetxt(xyz, duck.positions, fmt="%.17g")
    return ply, xyz


def offline_rows(build: Path, points: list[int], directory: Path) -> list[dict[str, Any]]:
    offline = str(build / "bin" / "graspga-offline")
    rows = []
    for n in points:
        ply, xyz = write_inputs(directory, n)
        cases = [
            ("binary PLY with normals, ga", [offline, "-q", "--object", str(ply)]),
            ("binary PLY with normals, explore", [offline, "-q", "--object", str(ply), "--method", "explore"]),
            ("text positions only (normals estimated), ga", [offline, "-q", "--object", str(xyz)]),
        ]
        payload_mb = 48.0 * n / 1e6
        for case, command in cases:
            seconds, rss = measure(command)
            rows.append({"points": n, "case": case, "seconds": seconds, "peak_rss_mb": rss, "payload_mb": payload_mb})
            print(
                f"offline  {n:>9,} points  {case:<45} {seconds:7.2f} s  peak RSS {rss:7.0f} MB "
                f"({rss / payload_mb:.1f} x the {payload_mb:.0f} MB payload)",
                flush=True,
            )
        ply.unlink()
        xyz.unlink()
    return rows


PYTHON_CHILD = textwrap.dedent(
    """
    import json, sys, graspga
    n, domain = int(sys.argv[1]), int(sys.argv[2])
    duck = graspga.load_object("duck", n, seed=1)
    positions, normals = duck.positions, duck.normals
    del duck
    def status_mb(field):
        with open("/proc/self/status") as f:
            return next(int(line.split()[1]) for line in f if line.startswith(field)) / 1024
    def rss_mb():  # the current RSS, with the peak reset to it (what loading took is gone)
        with open("/proc/self/clear_refs", "w") as f:
            f.write("5")
        return status_mb("VmRSS:")
    if domain < 0:
        base = rss_mb()
        run = graspga.plan_offline(positions, normals, seed=1)
    else:
        client = graspga.Client(domain=domain)
        client.wait_for_server(20)
        base = rss_mb()
        run = client.plan(positions, normals, seed=1, server_timeout=20)
    peak = status_mb("VmHWM:")
    print(json.dumps({"base_mb": base, "peak_mb": peak, "grasps": len(run.grasps)}))
    """
)


def python_rows(build: Path, points: list[int], domain: int) -> list[dict[str, Any]]:
    """plan_offline, and Client.plan against a graspga-server on `domain` (default transports)."""
    rows = []
    server = subprocess.Popen(
        [str(build / "bin" / "graspga-server"), "--domain", str(domain)],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    try:
        for n in points:
            for way, child_domain in (("plan_offline", -1), ("Client.plan", domain)):
                out = subprocess.run(
                    [sys.executable, "-c", PYTHON_CHILD, str(n), str(child_domain)],
                    check=True,
                    capture_output=True,
                    text=True,
                ).stdout
                figures = json.loads(out)
                payload_mb = 48.0 * n / 1e6
                above = figures["peak_mb"] - figures["base_mb"]
                rows.append({"points": n, "way": way, "payload_mb": payload_mb, **figures, "above_base_mb": above})
                print(
                    f"python   {n:>9,} points  {way:<12}: peak {above:7.1f} MB above its base with the arrays "
                    f"({above / payload_mb:.2f} x the {payload_mb:.0f} MB payload)",
                    flush=True,
                )
    finally:
        server.terminate()
        server.wait(timeout=30)
    return rows


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--build", type=Path, default=Path("build"))
    parser.add_argument("--points", type=int, nargs="+", default=[100_000, 1_000_000])
    parser.add_argument("--huge", action="store_true", help="also 10^7 points (offline only)")
    parser.add_argument("--no-cgal", action="store_true", help="skip CGAL's reference normals (23 s at 10^6)")
    parser.add_argument("--json", type=Path, help="write every figure here")
    parser.add_argument("--domain", type=int, default=63, help="DDS domain of the Python client's server")
    args = parser.parse_args(argv)
    if not Path("/usr/bin/time").exists():
        print("big_objects: needs GNU time (/usr/bin/time; Debian package time)", file=sys.stderr)
        return 2
    if not (args.build / "bin" / "graspga-offline").exists():
        print(f"big_objects: no {args.build}/bin/graspga-offline: build first", file=sys.stderr)
        return 2
    bad = [n for n in args.points if n < 1000]
    if bad:
        print(f"big_objects: --points must be at least 1000: {bad}", file=sys.stderr)
        return 2
    figures: dict[str, Any] = {"normals": normals_rows(args.points, not args.no_cgal)}
    with tempfile.TemporaryDirectory(prefix="graspga-big-") as directory:
        figures["offline"] = offline_rows(
            args.build, args.points + ([10_000_000] if args.huge else []), Path(directory)
        )
    figures["python"] = python_rows(
        args.build, [n for n in args.points if n >= 1_000_000] or args.points[-1:], args.domain
    )
    if args.json:
        args.json.write_text(json.dumps(figures, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
