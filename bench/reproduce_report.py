#!/usr/bin/python3
"""Report on a ``graspga-reproduce`` output directory: figures in the spirit of the paper's
Figs. 7-12, Markdown tables with GA-vs-random statistics (report.md) and the numbers behind
them (summary.json).

Input: ``<dir>/meta.json`` (format ``graspga.reproduce/1``) and ``<dir>/runs.jsonl`` (one search
run per line). Every problem with the input is reported as one line on stderr, exit code 2.

Statistics: ``sd`` is the sample standard deviation (ddof=1); tests are Welch's t-test and the
two-sided Mann-Whitney U test (scipy.stats); a test is "n/a" (null in summary.json) when either
sample has fewer than two runs or both samples have zero variance. A ratio of means is null in
summary.json when its denominator is 0 ("inf" in report.md when only the denominator is).

The script's parts are modules beside it: reproduce_input (meta.json and runs.jsonl),
reproduce_stats (the statistics), reproduce_markdown (report.md) and reproduce_figures (the
PNG figures); this file is the command line, and exports the names of all four.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path
from typing import Any, Sequence

# Its modules are beside it: importable when it is run as a script and when it is imported by path.
_HERE = str(Path(__file__).resolve().parent)
if _HERE not in sys.path:
    sys.path.insert(0, _HERE)

from reproduce_input import (  # noqa: E402
    BASELINE_METHODS,
    Dataset,
    FORMAT,
    FieldKind,
    INTEGER,
    INTEGERS,
    InputError,
    MAIN_VARIANT,
    META_FIELDS,
    NUMBER,
    NUMBERS,
    OBJECT,
    RUN_FIELDS,
    STRING,
    STRINGS,
    TABLE1_VARIANT,
    check_fields,
    load_dataset,
    load_meta,
    load_runs,
)
from reproduce_stats import (  # noqa: E402
    COMPARED_METRICS,
    GOAL_UNIQUE_RATIO,
    METRICS,
    PAPER_TABLE1_SECONDS,
    SIGNIFICANCE,
    SUMMARY_FORMAT,
    beats_on_both,
    compare,
    compare_methods,
    describe,
    meets_goal,
    method_stats,
    other_methods,
    ratio_of_means,
    sensitivity_points,
    summarize,
    table1_summary,
)
from reproduce_markdown import (  # noqa: E402
    _cells,
    count_verdicts,
    explore_table,
    format_mean_sd,
    format_number,
    format_p,
    format_verdict,
    markdown_table,
    sensitivity_rows,
    sensitivity_table,
    table1_section,
    variant_tables,
    write_report,
)
from reproduce_figures import (  # noqa: E402
    plot_cell_metric,
    plot_convergence,
    plot_sensitivity,
    write_figures,
)

__all__ = [
    "FORMAT",
    "SUMMARY_FORMAT",
    "EXIT_OK",
    "EXIT_WRITE_FAILED",
    "EXIT_BAD_INPUT",
    "MAIN_VARIANT",
    "BASELINE_METHODS",
    "SIGNIFICANCE",
    "GOAL_UNIQUE_RATIO",
    "TABLE1_VARIANT",
    "PAPER_TABLE1_SECONDS",
    "METRICS",
    "COMPARED_METRICS",
    "InputError",
    "FieldKind",
    "INTEGER",
    "NUMBER",
    "STRING",
    "OBJECT",
    "INTEGERS",
    "NUMBERS",
    "STRINGS",
    "RUN_FIELDS",
    "META_FIELDS",
    "check_fields",
    "load_meta",
    "load_runs",
    "Dataset",
    "load_dataset",
    "describe",
    "method_stats",
    "ratio_of_means",
    "compare",
    "compare_methods",
    "beats_on_both",
    "meets_goal",
    "other_methods",
    "summarize",
    "sensitivity_points",
    "table1_summary",
    "format_p",
    "format_number",
    "format_verdict",
    "count_verdicts",
    "format_mean_sd",
    "markdown_table",
    "variant_tables",
    "explore_table",
    "sensitivity_rows",
    "sensitivity_table",
    "table1_section",
    "write_report",
    "plot_cell_metric",
    "plot_convergence",
    "plot_sensitivity",
    "write_figures",
    "console_summary",
    "parse_args",
    "main",
    "_json_ready",
]

EXIT_OK, EXIT_WRITE_FAILED, EXIT_BAD_INPUT = 0, 1, 2


# -- command line --------------------------------------------------------------------------------
def _json_ready(value: Any) -> Any:
    """``value`` with non-finite floats (infinite ratios) replaced by None: strict JSON."""
    if isinstance(value, dict):
        return {key: _json_ready(item) for key, item in value.items()}
    if isinstance(value, list):
        return [_json_ready(item) for item in value]
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def console_summary(summary: dict[str, Any], report: Path) -> str:
    """A few lines for stdout: the report path and GA against random at the largest resolution."""
    points = str(summary["sensitivity_points"])
    lines = [f"report: {report}"]
    for obj, cells in summary["variants"][MAIN_VARIANT]["objects"].items():
        cell = cells.get(points)
        if cell is None or "ga_vs_random" not in cell["comparisons"]:
            continue
        comparison, means = cell["comparisons"]["ga_vs_random"], cell["methods"]
        unique, epsilon = comparison["unique_force_closure"], comparison["average_epsilon"]
        lines.append(
            f"{obj} @ {points}: unique GA {format_number(means['ga']['unique_force_closure']['mean'])} vs "
            f"random {format_number(means['random']['unique_force_closure']['mean'])} "
            f"(x{format_number(unique['ratio'])}, p {format_p(unique['mannwhitney_p'])}); average ε "
            f"x{format_number(epsilon['ratio'])} (p {format_p(epsilon['mannwhitney_p'])})"
        )
    goals = [
        comparison["meets_goal"]
        for variant in summary["variants"]
        for _, _, cell in _cells(summary, variant)
        for name, comparison in cell["comparisons"].items()
        if name != "ga_vs_random"
    ]
    if goals:
        lines.append(f"other methods meet the goal in {count_verdicts(goals)}")
    return "\n".join(lines)


def parse_args(argv: Sequence[str] | None) -> argparse.Namespace:
    """The command line: an input directory and an optional output directory."""
    parser = argparse.ArgumentParser(
        prog="reproduce_report.py",
        description="Figures, report.md and summary.json from a graspga-reproduce output directory.",
        epilog="Exit codes: 0 success, 1 cannot write the output, 2 bad command line or bad input.",
    )
    parser.add_argument("dir", type=Path, help="directory with meta.json and runs.jsonl")
    parser.add_argument("--out", type=Path, help="output directory (default: the input directory)")
    return parser.parse_args(argv)


def main(argv: Sequence[str] | None = None) -> int:
    """Run the report; returns the exit code."""
    args = parse_args(argv)
    out = args.out or args.dir
    try:
        data = load_dataset(args.dir)
    except InputError as error:
        print(f"reproduce_report: {error}", file=sys.stderr)
        return EXIT_BAD_INPUT
    summary = summarize(data)
    try:
        out.mkdir(parents=True, exist_ok=True)
        figures = write_figures(summary, data, out)
        report = out / "report.md"
        write_report(summary, figures, report)
        (out / "summary.json").write_text(
            json.dumps(_json_ready(summary), indent=1, allow_nan=False) + "\n", encoding="utf-8"
        )
    except OSError as error:
        print(f"reproduce_report: cannot write the output: {error}", file=sys.stderr)
        return EXIT_WRITE_FAILED
    print(console_summary(summary, report))
    return EXIT_OK


if __name__ == "__main__":
    sys.exit(main())
