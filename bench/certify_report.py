#!/usr/bin/python3
"""The certifying pass (graspga-optimum --certify) against the committed exhaustive optima of
docs/optimality/*.json: for each record, certify the same object, points and contact model and
check that it gives the record's optimum and grasp; with --side-by-side also run the exhaustive
pass (graspga-optimum --no-distribution) on the same machine right before it. Prints the
Markdown table of docs/optimality.md ("Certify"), or writes it between its ``<!-- certify -->``
markers.

    bench/certify_report.py build docs/optimality --points 200 --side-by-side -
    bench/certify_report.py build docs/optimality --points 400 docs/optimality.md

Exit 1 if a certified optimum differs from its record's, 2 for bad input.
"""

from __future__ import annotations

import argparse
import json
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

BEGIN, END = "<!-- certify -->", "<!-- /certify -->"
OBJECT_ORDER = ("duck", "ellipsoid42", "torus")


def run_json(binary: Path, arguments: list[str]) -> tuple[dict[str, Any], float]:
    with tempfile.TemporaryDirectory() as scratch:
        path = Path(scratch) / "out.json"
        start = time.monotonic()
        done = subprocess.run([str(binary), *arguments, "-q", "--json", str(path)], capture_output=True, text=True)
        wall = time.monotonic() - start
        if done.returncode != 0:
            raise SystemExit(f"certify_report: {' '.join(arguments)}: {done.stderr.strip()}")
        return json.loads(path.read_text()), wall


def main() -> int:
    parser = argparse.ArgumentParser()
    parser.add_argument("build", type=Path, help="the build directory (bin/graspga-optimum)")
    parser.add_argument("records", type=Path, help="docs/optimality")
    parser.add_argument("--points", type=int, action="append", help="only records of N points (repeatable)")
    parser.add_argument("--side-by-side", action="store_true", help="also time the exhaustive pass")
    parser.add_argument("out", help="docs/optimality.md to rewrite between the markers, or - to print")
    args = parser.parse_args()
    binary = args.build / "bin" / "graspga-optimum"
    records = []
    for path in sorted(args.records.glob("*.json")):
        record = json.loads(path.read_text())
        if record.get("schema") != "graspga.optimum/1":
            continue
        if args.points and record["object"]["points"] not in args.points:
            continue
        records.append(record)
    records.sort(
        key=lambda r: (r["object"]["points"], r["contact_model"]["cone_edges"], OBJECT_ORDER.index(r["object"]["name"]))
    )
    if not records:
        print("certify_report: no graspga.optimum/1 records", file=sys.stderr)
        return 2
    rows, wrong = [], 0
    for record in records:
        name, points = record["object"]["name"], record["object"]["points"]
        m = record["contact_model"]["cone_edges"]
        common = [
            "--object",
            name,
            "--points",
            str(points),
            "--cone-edges",
            str(m),
            "--seed",
            str(record["sampling_seed"]),
        ]
        exhaustive_s = f"{record['elapsed_s']:.0f} s (committed)"
        ratio_base = record["elapsed_s"]
        if args.side_by_side:
            _, wall = run_json(binary, [*common, "--no-distribution", "--top-k", "1"])
            exhaustive_s, ratio_base = f"{wall:.1f} s", wall
        got, wall = run_json(binary, ["--certify", *common])
        same = (
            got["certified"]
            and got["optimum"] == record["optimum"]
            and got["best"]["indices"] == record["best"][0]["indices"]
        )
        wrong += not same
        rows.append(
            f"| {name} | {points} | {m} | {record['optimum']:.9e} | {'yes' if same else '**no**'} | "
            f"{got['candidates']:,} ({100 * got['candidates'] / got['grasps']:.3f} %) | {exhaustive_s} | "
            f"{wall:.1f} s | {ratio_base / wall:.0f}x |"
        )
        print(rows[-1], file=sys.stderr)
    table = "\n".join(
        [
            "| object | points | m | optimum epsilon | certified equal | examined | exhaustive | certify | speed-up |",
            "|---|---:|---:|---:|---|---:|---:|---:|---:|",
            *rows,
        ]
    )
    if args.out == "-":
        print(table)
    else:
        document = Path(args.out)
        text = document.read_text()
        pattern = re.compile(re.escape(BEGIN) + r".*?" + re.escape(END), re.DOTALL)
        if not pattern.search(text):
            print(f"certify_report: {document} has no {BEGIN} ... {END} markers", file=sys.stderr)
            return 2
        document.write_text(pattern.sub(lambda _: f"{BEGIN}\n{table}\n{END}", text))
    return 1 if wrong else 0


if __name__ == "__main__":
    sys.exit(main())
