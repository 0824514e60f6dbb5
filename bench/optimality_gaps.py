#!/usr/bin/python3
"""How close the searches come to the certified optimum: for every graspga-optimum record in a
directory (docs/optimality/), GA, random search, explore and climb are run on exactly those points
(load_object with the record's sampling seed) at each evaluation budget, over seeded
repetitions, and compared with what exists:

- best: the best epsilon found as a fraction of the optimum (and how many runs reach 99 %);
- unique: the distinct force-closure grasps found as a fraction of all that exist;
- top 100: the fraction of the 100 best grasps that exist which the run found.

    PYTHONPATH=build/python bench/optimality_gaps.py docs/optimality --out docs/optimality/gaps.json \\
        [--budgets 1000 10100 100000 1000000] [--methods ga climb] [--repetitions 30] [--jobs 2] \\
        [--document docs/optimality.md --section gaps-400] [--update]

A budget B runs population 100 for B / 100 - 1 generations (10,100: the paper's 100 x 101).
Writes the summary JSON (graspga.optimality-gaps/1) and prints its Markdown table; with
--document FILE the table replaces the section between ``<!-- NAME -->`` and ``<!-- /NAME -->``
there (--section NAME, default gaps). With --update the rows of --out that this run does not
redo are kept (say, a method added later, run alone).
"""

from __future__ import annotations

import argparse
import json
import multiprocessing
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np
from optimality_report import InputError, rewrite  # beside this script

FORMAT = "graspga.optimality-gaps/1"
METHODS = ("ga", "random", "explore", "climb")
POPULATION = 100
TARGET = 0.99
# The grasps a run reports, best first. Enough for "top 100 found": a found grasp g among the
# 100 best that exist has fewer than 100 found grasps strictly better than it (each of them is
# better than g among all that exist), so it ranks within the run's first 100 + ties; 1000
# leaves room for ties. Reporting all distinct grasps (10^5 at 10^6 evaluations) cost more
# than the search in JSON alone; their count comes from the record's unique_force_closure.
REPORTED = 1000

_points: dict[tuple[str, int, int], tuple[np.ndarray, np.ndarray]] = {}


def _object(name: str, points: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    import graspga

    key = (name, points, seed)
    if key not in _points:
        loaded = graspga.load_object(name, points, seed=seed)
        _points[key] = (loaded.positions, loaded.normals)
    return _points[key]


def one_run(task: dict[str, Any]) -> dict[str, Any]:
    """One search on a record's points: its best epsilon and its distinct force-closure grasps."""
    import graspga

    positions, normals = _object(task["object"], task["points"], task["sampling_seed"])
    start = time.perf_counter()
    run = graspga.plan_offline(
        positions,
        normals,
        method=task["method"],
        seed=task["seed"],
        population=POPULATION,
        generations=task["budget"] // POPULATION - 1,
        cone_edges=task["cone_edges"],
        friction_half_angle_deg=task["half_angle"],
        metric=task["metric"],
        top_k=REPORTED,
        threads=1,
    )
    elapsed = time.perf_counter() - start
    found = [tuple(sorted(g["indices"])) for g in run.grasps]
    return {
        **{key: task[key] for key in ("record", "method", "budget", "seed")},
        "evaluations": run.record["evaluations"],
        "best": run.grasps[0]["epsilon"] if run.grasps else 0.0,
        "unique": run.record["unique_force_closure"],
        "found": found,
        "elapsed_s": elapsed,
    }


def summarize(records: dict[str, dict[str, Any]], runs: list[dict[str, Any]]) -> list[dict[str, Any]]:
    cells: dict[tuple[str, int, str], list[dict[str, Any]]] = {}
    for run in runs:
        cells.setdefault((run["record"], run["budget"], run["method"]), []).append(run)
    rows = []
    for (name, budget, method), group in sorted(
        cells.items(), key=lambda item: (item[0][0], item[0][1], METHODS.index(item[0][2]))
    ):
        record = records[name]
        top = {tuple(sorted(g["indices"])) for g in record["best"][:100]}
        best = np.array([r["best"] / record["optimum"] for r in group])
        unique = np.array([r["unique"] / record["force_closure"] for r in group])
        top_found = np.array([len(top & set(r["found"])) / len(top) for r in group])
        rows.append(
            {
                "record": name,
                "object": record["object"]["name"],
                "points": record["object"]["points"],
                "cone_edges": record["contact_model"]["cone_edges"],
                "budget": budget,
                "method": method,
                "repetitions": len(group),
                "evaluations": int(np.mean([r["evaluations"] for r in group])),
                "best_fraction_mean": float(best.mean()),
                "best_fraction_sd": float(best.std(ddof=1)) if len(best) > 1 else 0.0,
                "best_fraction_min": float(best.min()),
                "runs_at_99_percent": float(np.mean(best >= TARGET)),
                "runs_at_optimum": float(np.mean(best >= 1.0 - 1e-12)),
                "unique_fraction_mean": float(unique.mean()),
                "top100_fraction_mean": float(top_found.mean()),
                "elapsed_s_mean": float(np.mean([r["elapsed_s"] for r in group])),
            }
        )
    return rows


def table(rows: list[dict[str, Any]]) -> str:
    lines = [
        "| object | points | m | budget | method | best / optimum (mean ± sd, min) | runs >= 99 % "
        "| runs at optimum | unique / all FC | top 100 found | s a run |",
        "|---|---:|---:|---:|---|---|---:|---:|---:|---:|---:|",
    ]
    for r in rows:
        lines.append(
            f"| {r['object']} | {r['points']} | {r['cone_edges']} | {r['budget']:,} | {r['method']} "
            f"| {r['best_fraction_mean']:.4f} ± {r['best_fraction_sd']:.4f} ({r['best_fraction_min']:.4f}) "
            f"| {100 * r['runs_at_99_percent']:.0f} % | {100 * r['runs_at_optimum']:.0f} % "
            f"| {100 * r['unique_fraction_mean']:.3f} % | {100 * r['top100_fraction_mean']:.1f} % "
            f"| {r['elapsed_s_mean']:.3f} |"
        )
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("directory", type=Path, help="graspga-optimum --json records (*-m*.json)")
    parser.add_argument("--out", type=Path, required=True, help="summary JSON to write")
    parser.add_argument("--budgets", type=int, nargs="+", default=[1000, 10100, 100000, 1000000])
    parser.add_argument("--methods", nargs="+", default=list(METHODS), choices=METHODS)
    parser.add_argument("--repetitions", type=int, default=30)
    parser.add_argument("--points", type=int, nargs="*", help="only records of these point counts")
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument(
        "--update",
        action="store_true",
        help="keep the rows of --out that this run does not redo (other methods, budgets, records)",
    )
    parser.add_argument("--document", type=Path, help="Markdown file whose gaps section is rewritten")
    parser.add_argument("--section", default="gaps", help="the section's marker name: <!-- NAME --> ... <!-- /NAME -->")
    args = parser.parse_args(argv)

    records = {}
    for path in sorted(args.directory.glob("*-m*.json")):
        record = json.loads(path.read_text())
        if record.get("schema") == "graspga.optimum/1" and (
            not args.points or record["object"]["points"] in args.points
        ):
            records[path.stem] = record
    if not records:
        print(f"optimality_gaps: no graspga.optimum/1 records in {args.directory}", file=sys.stderr)
        return 2
    bad = [b for b in args.budgets if b < 2 * POPULATION or b % POPULATION]
    if bad:
        print(
            f"optimality_gaps: budgets must be multiples of {POPULATION}, at least {2 * POPULATION}: {bad}",
            file=sys.stderr,
        )
        return 2
    tasks = [
        {
            "record": name,
            "object": r["object"]["name"],
            "points": r["object"]["points"],
            "sampling_seed": r["sampling_seed"],
            "cone_edges": r["contact_model"]["cone_edges"],
            "half_angle": r["contact_model"]["friction_half_angle_deg"],
            "metric": r["contact_model"]["metric"],
            "method": method,
            "budget": budget,
            "seed": seed,
        }
        for name, r in records.items()
        for budget in args.budgets
        for method in args.methods
        for seed in range(1, args.repetitions + 1)
    ]
    start = time.perf_counter()
    with multiprocessing.Pool(args.jobs) as pool:
        runs = pool.map(one_run, tasks, chunksize=4)
    rows = summarize(records, runs)
    budgets = sorted(set(args.budgets))
    if args.update and args.out.exists():
        kept = json.loads(args.out.read_text())
        if kept.get("schema") != FORMAT or kept.get("repetitions") != args.repetitions:
            print(f"optimality_gaps: {args.out} is not a {FORMAT} of {args.repetitions} repetitions", file=sys.stderr)
            return 2
        redone = {(r["record"], r["budget"], r["method"]) for r in rows}
        rows += [r for r in kept["rows"] if (r["record"], r["budget"], r["method"]) not in redone]
        rows.sort(key=lambda r: (r["record"], r["budget"], METHODS.index(r["method"])))
        budgets = sorted(set(budgets) | set(kept["budgets"]))
    args.out.write_text(
        json.dumps(
            {
                "schema": FORMAT,
                "budgets": budgets,
                "repetitions": args.repetitions,
                "population": POPULATION,
                "elapsed_s": time.perf_counter() - start,
                "rows": rows,
            },
            indent=1,
        )
        + "\n"
    )
    text = table(rows)
    sys.stdout.write(text)
    if args.document:
        try:
            begin, end = f"<!-- {args.section} -->", f"<!-- /{args.section} -->"
            args.document.write_text(rewrite(args.document.read_text(), text, begin, end))
        except InputError as error:
            print(f"optimality_gaps: {args.document}: {error}", file=sys.stderr)
            return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
