#!/usr/bin/python3
"""The certified optima of docs/optimality/*.json (graspga-optimum --json records) as the
Markdown table of docs/optimality.md, written between its ``<!-- optima -->`` markers.

    bench/optimality_report.py docs/optimality docs/optimality.md     # rewrite the table
    bench/optimality_report.py docs/optimality -                      # print it

Every problem with the input is one line on stderr, exit code 2.
"""

from __future__ import annotations

import argparse
import json
import re
import sys
from pathlib import Path
from typing import Any

FORMAT = "graspga.optimum/1"
BEGIN, END = "<!-- optima -->", "<!-- /optima -->"
EXIT_OK, EXIT_WRITE_FAILED, EXIT_BAD_INPUT = 0, 1, 2
OBJECT_ORDER = ("duck", "ellipsoid42", "torus")


class InputError(Exception):
    pass


def load(directory: Path) -> list[dict[str, Any]]:
    records = []
    for path in sorted(directory.glob("*-m*.json")):  # OBJECT-POINTS-mM.json
        try:
            record = json.loads(path.read_text())
        except (OSError, ValueError) as error:
            raise InputError(f"{path}: {error}") from None
        if record.get("schema") != FORMAT:
            raise InputError(f"{path}: not a {FORMAT} record (schema {record.get('schema')!r})")
        for key in ("object", "contact_model", "fingers", "grasps", "force_closure", "optimum", "best", "quantiles"):
            if key not in record:
                raise InputError(f"{path}: no '{key}'")
        records.append(record)
    if not records:
        raise InputError(f"{directory}: no {FORMAT} records (*-m*.json)")

    def order(r: dict[str, Any]) -> tuple:
        name = r["object"]["name"]
        rank = OBJECT_ORDER.index(name) if name in OBJECT_ORDER else len(OBJECT_ORDER)
        return (r["object"]["points"], r["contact_model"]["cone_edges"], rank, name)

    return sorted(records, key=order)


def table(records: list[dict[str, Any]]) -> str:
    lines = [
        "| object | points | m | grasps | force closure | optimum epsilon | its grasp "
        "| median | p90 | p99 | 100th best | time |",
        "|---|---:|---:|---:|---:|---:|---|---:|---:|---:|---:|---:|",
    ]
    for r in records:
        q = r["quantiles"]
        best = r["best"]
        share = 100.0 * r["force_closure"] / r["grasps"]
        hundredth = f"{best[99]['epsilon']:.3e}" if len(best) >= 100 else "-"
        tails = " | ".join(f"{q[p]:.3e}" if p in q else "-" for p in ("0.5", "0.9", "0.99"))
        lines.append(
            f"| {r['object']['name']} | {r['object']['points']} | {r['contact_model']['cone_edges']} "
            f"| {r['grasps']:,} | {r['force_closure']:,} ({share:.2f} %) | {r['optimum']:.6e} "
            f"| {best[0]['indices'] if best else '-'} | {tails} "
            f"| {hundredth} | {r['elapsed_s']:.0f} s on {r['threads']} |"
        )
    return "\n".join(lines) + "\n"


def rewrite(document: str, body: str, begin: str = BEGIN, end: str = END) -> str:
    """``document`` with ``body`` between its ``begin`` and ``end`` marker lines."""
    pattern = re.compile(re.escape(begin) + r"\n.*?" + re.escape(end), re.S)
    if not pattern.search(document):
        raise InputError(f"the document has no {begin} ... {end} section")
    return pattern.sub(lambda _: f"{begin}\n{body}{end}", document)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("directory", type=Path, help="graspga-optimum --json records")
    parser.add_argument("document", help="the Markdown file to rewrite, or - to print the table")
    args = parser.parse_args(argv)
    try:
        body = table(load(args.directory))
        if args.document == "-":
            sys.stdout.write(body)
            return EXIT_OK
        path = Path(args.document)
        text = rewrite(path.read_text(), body)
    except InputError as error:
        print(f"optimality_report: {error}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except OSError as error:
        print(f"optimality_report: {error}", file=sys.stderr)
        return EXIT_BAD_INPUT
    try:
        path.write_text(text)
    except OSError as error:
        print(f"optimality_report: cannot write {path}: {error}", file=sys.stderr)
        return EXIT_WRITE_FAILED
    return EXIT_OK


if __name__ == "__main__":
    sys.exit(main())
