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
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import warnings
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Iterable, Sequence

import numpy as np
from matplotlib.figure import Figure
from scipy import stats

FORMAT = "graspga.reproduce/1"
SUMMARY_FORMAT = "graspga.reproduce-report/1"
EXIT_OK, EXIT_WRITE_FAILED, EXIT_BAD_INPUT = 0, 1, 2

MAIN_VARIANT = "paper"
BASELINE_METHODS = ("ga", "random")
SIGNIFICANCE = 0.05
GOAL_UNIQUE_RATIO = 2.0
TABLE1_VARIANT = "table1"
# Table I of the paper: worst-case seconds at 101,000 evaluations of 1,200 points (3.0 GHz Intel).
PAPER_TABLE1_SECONDS = {
    "ellipsoid42": {"ga": 52.0, "random": 58.0},
    "torus": {"ga": 112.0, "random": 73.0},
    "duck": {"ga": 78.0, "random": 47.0},
}
METRICS = (
    "unique_force_closure",
    "average_epsilon",
    "best_epsilon",
    "seconds",
    "evaluations",
    "distinct_evaluations",
    "final_population_force_closure",
    "contact_points",
)
COMPARED_METRICS = ("unique_force_closure", "average_epsilon")


class InputError(Exception):
    """Bad input; the message is the whole one-line explanation shown to the user."""


# -- reading and validating the input ------------------------------------------------------------
@dataclass(frozen=True)
class FieldKind:
    """A JSON value kind: a name for messages and a predicate for one (scalar) value."""

    description: str
    accepts: Callable[[Any], bool]
    element: FieldKind | None = None  # set for arrays: the kind of every element


def _is_int(value: Any) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


def _is_number(value: Any) -> bool:
    return (_is_int(value) or isinstance(value, float)) and math.isfinite(value)


INTEGER = FieldKind("an integer", _is_int)
NUMBER = FieldKind("a finite number", _is_number)
STRING = FieldKind("a string", lambda value: isinstance(value, str))
OBJECT = FieldKind("an object", lambda value: isinstance(value, dict))
INTEGERS = FieldKind("an array of integers", lambda value: isinstance(value, list), INTEGER)
NUMBERS = FieldKind("an array of finite numbers", lambda value: isinstance(value, list), NUMBER)
STRINGS = FieldKind("an array of strings", lambda value: isinstance(value, list), STRING)

RUN_FIELDS = {
    "variant": STRING,
    "object": STRING,
    "points": INTEGER,
    "method": STRING,
    "repetition": INTEGER,
    "seed": INTEGER,
    "evaluations": INTEGER,
    "distinct_evaluations": INTEGER,
    "unique_force_closure": INTEGER,
    "average_epsilon": NUMBER,
    "best_epsilon": NUMBER,
    "final_population_force_closure": INTEGER,
    "contact_points": INTEGER,
    "seconds": NUMBER,
    "unique_by_generation": INTEGERS,
    "best_by_generation": NUMBERS,
}
META_FIELDS = {
    "format": STRING,
    "mode": STRING,
    "repetitions": INTEGER,
    "date": STRING,
    "machine": STRING,
    "variants": OBJECT,
    "objects": STRINGS,
    "resolutions": INTEGERS,
    "methods": STRINGS,
}


def _json_type(value: Any) -> str:
    """The JSON name of a parsed value's type, for messages."""
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "boolean"
    if _is_int(value):
        return "integer"
    if isinstance(value, float):
        return "number" if math.isfinite(value) else str(value).replace("inf", "Infinity").replace("nan", "NaN")
    if isinstance(value, str):
        return "string"
    return "array" if isinstance(value, list) else "object"


def check_fields(record: Any, fields: dict[str, FieldKind], required: Iterable[str], where: str) -> None:
    """Raise InputError unless ``record`` is a JSON object whose ``required`` fields exist and
    whose known fields have the kinds in ``fields`` (unknown fields are ignored)."""
    if not isinstance(record, dict):
        raise InputError(f"{where}: not a JSON object")
    for name in required:
        if name not in record:
            raise InputError(f"{where}: field '{name}' missing")
    for name, kind in fields.items():
        if name not in record:
            continue
        value = record[name]
        if not kind.accepts(value):
            raise InputError(f"{where}: field '{name}' must be {kind.description}, got {_json_type(value)}")
        if kind.element is not None:
            for index, item in enumerate(value):
                if not kind.element.accepts(item):
                    raise InputError(
                        f"{where}: field '{name}' element {index} must be "
                        f"{kind.element.description}, got {_json_type(item)}"
                    )


def load_meta(path: Path) -> dict[str, Any]:
    """Read and validate meta.json; only ``format`` is required, other known fields are type-checked."""
    if not path.is_file():
        raise InputError(f"{path}: no such file")
    try:
        meta = json.loads(path.read_text(encoding="utf-8"))
    except (json.JSONDecodeError, UnicodeDecodeError) as error:
        raise InputError(f"meta.json: not JSON: {error}") from None
    check_fields(meta, META_FIELDS, ["format"], "meta.json")
    if meta["format"] != FORMAT:
        raise InputError(f"meta.json: unknown format '{meta['format']}' (expected '{FORMAT}')")
    for name, description in meta.get("variants", {}).items():
        if not isinstance(description, str):
            raise InputError(
                f"meta.json: description of variant '{name}' must be a string, " f"got {_json_type(description)}"
            )
    return meta


def load_runs(path: Path) -> list[dict[str, Any]]:
    """Read and validate runs.jsonl (blank lines are skipped); a run repeated within its cell
    (same variant, object, points, method and repetition) is an error."""
    if not path.is_file():
        raise InputError(f"{path}: no such file")
    runs: list[dict[str, Any]] = []
    first_line: dict[tuple, int] = {}
    with path.open(encoding="utf-8", errors="replace") as lines:
        for number, line in enumerate(lines, start=1):
            if not line.strip():
                continue
            where = f"runs.jsonl line {number}"
            try:
                run = json.loads(line)
            except json.JSONDecodeError as error:
                raise InputError(f"{where}: not JSON: {error}") from None
            check_fields(run, RUN_FIELDS, RUN_FIELDS.keys(), where)
            key = (run["variant"], run["object"], run["points"], run["method"], run["repetition"])
            if key in first_line:
                raise InputError(
                    f"{where}: repeats the run on line {first_line[key]} (variant '{key[0]}', "
                    f"object '{key[1]}', points {key[2]}, method '{key[3]}', repetition {key[4]})"
                )
            first_line[key] = number
            runs.append(run)
    return runs


def _ordered(present: Iterable, preferred: Sequence = ()) -> list:
    """``present`` values in ``preferred`` order first, the rest sorted."""
    present = set(present)
    head = [value for value in dict.fromkeys(preferred) if value in present]
    return head + sorted(present.difference(head))


@dataclass(frozen=True)
class Dataset:
    """The validated input; ``cells`` holds the runs by (variant, object, points, method), by repetition."""

    meta: dict[str, Any]
    runs: list[dict[str, Any]]
    cells: dict[tuple[str, str, int, str], list[dict[str, Any]]]

    @classmethod
    def from_runs(cls, meta: dict[str, Any], runs: list[dict[str, Any]]) -> Dataset:
        """Group ``runs`` by cell and method."""
        cells: dict[tuple[str, str, int, str], list[dict[str, Any]]] = {}
        for run in sorted(runs, key=lambda run: run["repetition"]):
            cells.setdefault((run["variant"], run["object"], run["points"], run["method"]), []).append(run)
        return cls(meta, runs, cells)

    def cell(self, variant: str, obj: str, points: int, method: str) -> list[dict[str, Any]]:
        """The runs of one method in one cell, by repetition (empty if there are none)."""
        return self.cells.get((variant, obj, points, method), [])

    def variants(self) -> list[str]:
        """Variants with runs: paper first, then meta.json's order, then the rest."""
        preferred = [MAIN_VARIANT, "fixed_set", *self.meta.get("variants", {})]
        return _ordered((key[0] for key in self.cells), preferred)

    def objects(self, variant: str) -> list[str]:
        """Objects with runs of ``variant``, in meta.json's order."""
        return _ordered((key[1] for key in self.cells if key[0] == variant), self.meta.get("objects", []))

    def points(self, variant: str, obj: str) -> list[int]:
        """Resolutions with runs of ``variant`` on ``obj``, ascending."""
        return _ordered(key[2] for key in self.cells if key[:2] == (variant, obj))

    def methods(self, variant: str, obj: str | None = None, points: int | None = None) -> list[str]:
        """Methods with runs in ``variant`` (optionally one object / resolution): ga, random, then the rest."""
        return _ordered(
            (key[3] for key in self.cells if key[0] == variant and obj in (None, key[1]) and points in (None, key[2])),
            [*BASELINE_METHODS, *self.meta.get("methods", [])],
        )

    def variant_runs(self, variant: str, obj: str | None = None, method: str | None = None) -> list[dict[str, Any]]:
        """All runs of ``variant`` (optionally one object / method), over all resolutions."""
        return [
            run
            for key, runs in self.cells.items()
            if key[0] == variant and obj in (None, key[1]) and method in (None, key[3])
            for run in runs
        ]

    def description(self, variant: str) -> str:
        """meta.json's one-line description of ``variant``, or an empty string."""
        return self.meta.get("variants", {}).get(variant, "")


def load_dataset(directory: Path) -> Dataset:
    """Read ``directory``'s meta.json and runs.jsonl; InputError if anything is missing or malformed."""
    if not directory.is_dir():
        raise InputError(f"{directory}: no such directory")
    meta = load_meta(directory / "meta.json")
    runs = load_runs(directory / "runs.jsonl")
    if not any(run["variant"] == MAIN_VARIANT for run in runs):
        raise InputError(f"no runs of variant '{MAIN_VARIANT}'")
    return Dataset.from_runs(meta, runs)


# -- statistics ----------------------------------------------------------------------------------
def describe(values: Sequence[float]) -> dict[str, float | None]:
    """Mean, sample sd (None below two values), min, median and max of a non-empty sample."""
    data = np.asarray(values, dtype=float)
    return {
        "mean": float(np.mean(data)),
        "sd": float(np.std(data, ddof=1)) if data.size > 1 else None,
        "min": float(np.min(data)),
        "median": float(np.median(data)),
        "max": float(np.max(data)),
    }


def method_stats(runs: Sequence[dict[str, Any]]) -> dict[str, Any]:
    """Descriptive statistics of every metric over the runs of one method in one cell."""
    summary: dict[str, Any] = {"n": len(runs)}
    for metric in METRICS:
        summary[metric] = describe([run[metric] for run in runs])
    summary["runs_without_force_closure"] = sum(run["unique_force_closure"] == 0 for run in runs)
    return summary


def ratio_of_means(a: np.ndarray, b: np.ndarray) -> float | None:
    """mean(a) / mean(b); infinity when only the denominator is 0, None when both are."""
    numerator, denominator = float(np.mean(a)), float(np.mean(b))
    if denominator == 0:
        return math.inf if numerator > 0 else None
    return numerator / denominator


def _testable(a: np.ndarray, b: np.ndarray) -> bool:
    """Whether a two-sample test can run: two or more values each, not both constant."""
    return a.size >= 2 and b.size >= 2 and (np.ptp(a) > 0 or np.ptp(b) > 0)


def compare(a_values: Sequence[float], b_values: Sequence[float]) -> dict[str, float | None]:
    """Sample ``a`` against ``b``: ratio of means, Welch p (two-sided and for 'a lower'),
    two-sided Mann-Whitney U p; p-values are None when the tests cannot run."""
    a, b = np.asarray(a_values, dtype=float), np.asarray(b_values, dtype=float)
    result = {"ratio": ratio_of_means(a, b), "welch_p": None, "welch_p_lower": None, "mannwhitney_p": None}
    if _testable(a, b):
        with warnings.catch_warnings():  # scipy warns on (near-)constant samples; the p-values are still valid
            warnings.simplefilter("ignore", RuntimeWarning)
            result["welch_p"] = float(stats.ttest_ind(a, b, equal_var=False).pvalue)
            result["welch_p_lower"] = float(stats.ttest_ind(a, b, equal_var=False, alternative="less").pvalue)
            result["mannwhitney_p"] = float(stats.mannwhitneyu(a, b, alternative="two-sided").pvalue)
    return result


def compare_methods(a_runs: Sequence[dict], b_runs: Sequence[dict]) -> dict[str, dict[str, float | None]]:
    """compare() on unique force-closure counts and on average epsilon."""
    return {
        metric: compare([run[metric] for run in a_runs], [run[metric] for run in b_runs]) for metric in COMPARED_METRICS
    }


def beats_on_both(comparison: dict[str, dict[str, float | None]]) -> bool | None:
    """Both ratios > 1, each with Mann-Whitney p < SIGNIFICANCE; None (undecided) when the ratios
    are > 1 but a test cannot run."""
    tests = [comparison[metric] for metric in COMPARED_METRICS]
    if any(test["ratio"] is None or test["ratio"] <= 1 for test in tests):
        return False
    if any(test["mannwhitney_p"] is None for test in tests):
        return None
    return all(test["mannwhitney_p"] < SIGNIFICANCE for test in tests)


def meets_goal(comparison: dict[str, dict[str, float | None]]) -> bool | None:
    """Unique ratio >= GOAL_UNIQUE_RATIO and average epsilon not significantly lower: its ratio
    >= 1, or the one-sided Welch p for 'lower' >= SIGNIFICANCE; None (undecided) when that
    decides and the test cannot run."""
    unique, epsilon = comparison["unique_force_closure"], comparison["average_epsilon"]
    if unique["ratio"] is None or unique["ratio"] < GOAL_UNIQUE_RATIO or epsilon["ratio"] is None:
        return False
    if epsilon["ratio"] >= 1:
        return True
    return None if epsilon["welch_p_lower"] is None else epsilon["welch_p_lower"] >= SIGNIFICANCE


def other_methods(methods: Iterable[str]) -> list[str]:
    """Methods that are neither GA nor random search (compared with GA)."""
    return [method for method in methods if method not in BASELINE_METHODS]


def summarize(data: Dataset) -> dict[str, Any]:
    """Every cell's statistics and comparisons, nested variant / object / points / method."""
    variants: dict[str, Any] = {}
    for variant in data.variants():
        objects: dict[str, Any] = {}
        for obj in data.objects(variant):
            cells: dict[str, Any] = {}
            for points in data.points(variant, obj):
                runs = {
                    method: data.cell(variant, obj, points, method) for method in data.methods(variant, obj, points)
                }
                comparisons: dict[str, Any] = {}
                if all(method in runs for method in BASELINE_METHODS):
                    comparisons["ga_vs_random"] = compare_methods(runs["ga"], runs["random"])
                    comparisons["ga_vs_random"]["ga_beats_random_on_both"] = beats_on_both(comparisons["ga_vs_random"])
                for method in other_methods(runs) if "ga" in runs else []:
                    comparison = compare_methods(runs[method], runs["ga"])
                    comparison["meets_goal"] = meets_goal(comparison)
                    comparisons[f"{method}_vs_ga"] = comparison
                cells[str(points)] = {
                    "methods": {method: method_stats(method_runs) for method, method_runs in runs.items()},
                    "comparisons": comparisons,
                }
            objects[obj] = cells
        variants[variant] = {
            "description": data.description(variant),
            "runs": len(data.variant_runs(variant)),
            "objects": objects,
        }
    return {
        "format": SUMMARY_FORMAT,
        "input": {key: data.meta.get(key) for key in ("format", "mode", "repetitions", "date", "machine")},
        "runs": len(data.runs),
        "sensitivity_points": sensitivity_points(data),
        "variants": variants,
        "table1": table1_summary(data),
    }


def sensitivity_points(data: Dataset) -> int:
    """The resolution of the sensitivity comparison: 1200 if the paper variant has it, else its largest."""
    resolutions = {run["points"] for run in data.variant_runs(MAIN_VARIANT)}
    return 1200 if 1200 in resolutions else max(resolutions)


def table1_summary(data: Dataset) -> dict[str, Any]:
    """Worst and median seconds per object and method of the table1 variant, beside the paper's."""
    table: dict[str, Any] = {}
    for obj in data.objects(TABLE1_VARIANT):
        table[obj] = {}
        for method in data.methods(TABLE1_VARIANT, obj):
            runs = data.variant_runs(TABLE1_VARIANT, obj, method)
            table[obj][method] = {
                "n": len(runs),
                "points": sorted({run["points"] for run in runs}),
                "evaluations": describe([run["evaluations"] for run in runs]),
                "worst_seconds": max(run["seconds"] for run in runs),
                "median_seconds": float(np.median([run["seconds"] for run in runs])),
                "paper_worst_seconds": PAPER_TABLE1_SECONDS.get(obj, {}).get(method),
            }
    return table


# -- formatting ----------------------------------------------------------------------------------
def format_p(p: float | None) -> str:
    """A p-value as '0.27', '0.0012' or '3e-41'; 'n/a' when the test could not run."""
    if p is None:
        return "n/a"
    if p == 0:
        return "<1e-300"
    if p >= 1e-3:
        return f"{p:.2g}"
    mantissa, exponent = f"{p:.0e}".split("e")
    return f"{mantissa}e{int(exponent)}"


def format_number(value: float | None, digits: int = 3) -> str:
    """Three significant digits, no exponent from 100 up (1234, not 1.23e+03); 'inf'; 'n/a' for None."""
    if value is None:
        return "n/a"
    if math.isinf(value):
        return "inf"
    if abs(value) >= 10 ** (digits - 1):
        return f"{value:.0f}"
    return f"{value:.{digits}g}"


def format_verdict(verdict: bool | None) -> str:
    """'yes', 'no', or 'n/a' for a verdict the tests could not decide."""
    return "n/a" if verdict is None else "yes" if verdict else "no"


def count_verdicts(verdicts: Sequence[bool | None]) -> str:
    """'k of N cells', with the number of undecided cells when there are any."""
    text = f"{sum(verdict is True for verdict in verdicts)} of {len(verdicts)} cells"
    undecided = sum(verdict is None for verdict in verdicts)
    return text + (f" ({undecided} undecided: a test could not run)" if undecided else "")


def format_mean_sd(description: dict[str, float | None]) -> str:
    """'mean ± sd', or just the mean when there is no sd (a single run)."""
    mean = format_number(description["mean"])
    return mean if description["sd"] is None else f"{mean} ± {format_number(description['sd'])}"


def _numeric_cell(text: str) -> bool:
    """Whether a table cell reads as a number ('12.3 ± 4', '3e-41', '<1e-300', '30/30', 'n/a', ...)."""
    if text in ("n/a", "inf", "-"):
        return True
    try:
        float(text.split(" ")[0].split("/")[0].lstrip("<"))
    except ValueError:
        return False
    return True


def markdown_table(headers: Sequence[str], rows: Iterable[Sequence[str]]) -> str:
    """A GitHub Markdown table; columns of numbers right-aligned, others left-aligned."""
    rows = [list(row) for row in rows]
    align = [
        "---:" if rows and all(_numeric_cell(row[index]) for row in rows) else "---" for index in range(len(headers))
    ]
    lines = ["| " + " | ".join(headers) + " |", "|" + "|".join(align) + "|"]
    lines += ["| " + " | ".join(row) + " |" for row in rows]
    return "\n".join(lines)


def _cells(summary: dict[str, Any], variant: str) -> Iterable[tuple[str, str, dict[str, Any]]]:
    """(object, points, cell) of one variant in report order."""
    for obj, cells in summary["variants"][variant]["objects"].items():
        for points, cell in cells.items():
            yield obj, points, cell


def variant_tables(summary: dict[str, Any], variant: str) -> str:
    """Per-method statistics and the GA-vs-random comparison of every cell of ``variant``."""
    rows = []
    for obj, points, cell in _cells(summary, variant):
        for method, s in cell["methods"].items():
            rows.append(
                [
                    obj,
                    points,
                    method,
                    str(s["n"]),
                    format_number(s["evaluations"]["mean"]),
                    format_mean_sd(s["unique_force_closure"]),
                    format_mean_sd(s["average_epsilon"]),
                    format_mean_sd(s["best_epsilon"]),
                    format_number(s["final_population_force_closure"]["mean"]),
                    format_number(s["contact_points"]["mean"]),
                    format_number(s["seconds"]["mean"]),
                    format_number(s["seconds"]["max"]),
                ]
            )
    methods = markdown_table(
        [
            "object",
            "points",
            "method",
            "n",
            "evaluations",
            "unique FC (mean ± sd)",
            "average ε (mean ± sd)",
            "best ε (mean ± sd)",
            "final population FC",
            "contact points",
            "mean s",
            "worst s",
        ],
        rows,
    )
    rows = []
    for obj, points, cell in _cells(summary, variant):
        comparison = cell["comparisons"].get("ga_vs_random")
        if comparison is None:
            continue
        unique, epsilon = comparison["unique_force_closure"], comparison["average_epsilon"]
        rows.append(
            [
                obj,
                points,
                format_number(unique["ratio"]),
                format_p(unique["welch_p"]),
                format_p(unique["mannwhitney_p"]),
                format_number(epsilon["ratio"]),
                format_p(epsilon["welch_p"]),
                format_p(epsilon["mannwhitney_p"]),
                format_verdict(comparison["ga_beats_random_on_both"]),
            ]
        )
    tests = markdown_table(
        [
            "object",
            "points",
            "unique GA/random",
            "Welch p",
            "Mann-Whitney p",
            "average ε GA/random",
            "Welch p",
            "Mann-Whitney p",
            "GA beats random on both",
        ],
        rows,
    )
    legend = (
        "*final population FC*: distinct force-closure grasps in the last generation (GA) or the last "
        'block of one population (random), another reading of "number of solutions"; *contact points*: '
        "distinct surface points used by the grasps found, how much of the surface they cover."
    )
    return f"{methods}\n\n{legend}\n\nGA against random search (ratios of means; two-sided p-values):\n\n" f"{tests}\n"


def explore_table(summary: dict[str, Any]) -> str | None:
    """Every method other than GA and random against GA, per cell; None when there is none."""
    rows = []
    for variant in summary["variants"]:
        for obj, points, cell in _cells(summary, variant):
            for method in cell["methods"]:
                comparison = cell["comparisons"].get(f"{method}_vs_ga")
                if comparison is None:
                    continue
                unique, epsilon = comparison["unique_force_closure"], comparison["average_epsilon"]
                means = cell["methods"]
                rows.append(
                    [
                        variant,
                        obj,
                        points,
                        method,
                        f"{format_number(means[method]['unique_force_closure']['mean'])} vs "
                        f"{format_number(means['ga']['unique_force_closure']['mean'])}",
                        format_number(unique["ratio"]),
                        format_p(unique["mannwhitney_p"]),
                        format_number(epsilon["ratio"]),
                        format_p(epsilon["welch_p_lower"]),
                        format_p(epsilon["mannwhitney_p"]),
                        format_verdict(comparison["meets_goal"]),
                    ]
                )
    if not rows:
        return None
    return markdown_table(
        [
            "variant",
            "object",
            "points",
            "method",
            "unique mean (method vs GA)",
            "unique ratio",
            "Mann-Whitney p",
            "average ε ratio",
            "Welch p (method lower)",
            "Mann-Whitney p",
            "meets goal",
        ],
        rows,
    )


def sensitivity_rows(summary: dict[str, Any]) -> list[dict[str, Any]]:
    """GA against random per variant and object at the sensitivity resolution."""
    points = str(summary["sensitivity_points"])
    rows = []
    for variant, content in summary["variants"].items():
        for obj, cells in content["objects"].items():
            cell = cells.get(points)
            if cell is None or "ga_vs_random" not in cell["comparisons"]:
                continue
            rows.append(
                {
                    "variant": variant,
                    "object": obj,
                    "ga": cell["methods"]["ga"],
                    "random": cell["methods"]["random"],
                    "comparison": cell["comparisons"]["ga_vs_random"],
                }
            )
    return rows


def sensitivity_table(rows: Sequence[dict[str, Any]]) -> str:
    """The sensitivity rows as Markdown."""
    lines = []
    for row in rows:
        ga, rnd, comparison = row["ga"], row["random"], row["comparison"]
        unique, epsilon = comparison["unique_force_closure"], comparison["average_epsilon"]
        lines.append(
            [
                row["variant"],
                row["object"],
                f"{ga['n']}/{rnd['n']}",
                format_number(ga["unique_force_closure"]["mean"]),
                format_number(rnd["unique_force_closure"]["mean"]),
                format_number(unique["ratio"]),
                format_p(unique["mannwhitney_p"]),
                format_number(ga["average_epsilon"]["mean"]),
                format_number(rnd["average_epsilon"]["mean"]),
                format_number(epsilon["ratio"]),
                format_p(epsilon["mannwhitney_p"]),
                format_verdict(comparison["ga_beats_random_on_both"]),
            ]
        )
    return markdown_table(
        [
            "variant",
            "object",
            "n (GA/random)",
            "GA unique",
            "random unique",
            "ratio",
            "Mann-Whitney p",
            "GA average ε",
            "random average ε",
            "ratio",
            "Mann-Whitney p",
            "GA beats random on both",
        ],
        lines,
    )


def table1_section(summary: dict[str, Any]) -> str:
    """The Table I equivalent: worst and median seconds beside the paper's worst case."""
    table = summary["table1"]
    if not table:
        return f"No runs of variant '{TABLE1_VARIANT}'.\n"
    rows, ratios = [], []
    for obj, methods in table.items():
        for method, entry in methods.items():
            evaluations = entry["evaluations"]
            evaluation_text = (
                format_number(evaluations["min"])
                if evaluations["min"] == evaluations["max"]
                else f"{format_number(evaluations['min'])}-{format_number(evaluations['max'])}"
            )
            rows.append(
                [
                    obj,
                    method,
                    ", ".join(map(str, entry["points"])),
                    str(entry["n"]),
                    evaluation_text,
                    format_number(entry["worst_seconds"]),
                    format_number(entry["median_seconds"]),
                    format_number(entry["paper_worst_seconds"]) if entry["paper_worst_seconds"] else "-",
                ]
            )
        if "ga" in methods and "random" in methods and methods["random"]["worst_seconds"] > 0:
            paper = PAPER_TABLE1_SECONDS.get(obj)
            ratios.append(
                [
                    obj,
                    format_number(methods["ga"]["worst_seconds"] / methods["random"]["worst_seconds"]),
                    format_number(paper["ga"] / paper["random"]) if paper else "-",
                ]
            )
    text = markdown_table(
        ["object", "method", "points", "n", "evaluations", "worst s", "median s", "paper worst s"], rows
    )
    if ratios:
        text += "\n\nGA time / random time (worst case):\n\n" + markdown_table(["object", "measured", "paper"], ratios)
    return text + "\n"


def write_report(summary: dict[str, Any], figures: dict[str, list[str]], path: Path) -> None:
    """report.md from the summary; ``figures`` maps a section name to the figure file names in it."""
    meta = summary["input"]
    points = summary["sensitivity_points"]
    parts = [
        "# Reproduction: 4-finger force-closure grasps from surface points with a GA\n",
        f"Input: format `{meta['format']}`, mode `{meta.get('mode') or '?'}`, {meta.get('repetitions') or '?'} "
        f"repetitions, date {meta.get('date') or '?'}, machine {meta.get('machine') or '?'}; "
        f"{summary['runs']} runs.\n",
    ]
    if meta.get("mode") == "quick":
        parts.append("**Quick mode**: few repetitions; the p-values say little.\n")
    parts.append("## Variants\n")
    parts += [
        f"- `{variant}` ({content['runs']} runs): {content['description'] or 'no description'}"
        for variant, content in summary["variants"].items()
    ]
    parts.append("\nAll cells of every variant are in `summary.json`.\n")

    parts.append(f"## Main experiment (variant `{MAIN_VARIANT}`)\n")
    parts.append(variant_tables(summary, MAIN_VARIANT))
    cells = [
        cell["comparisons"]["ga_vs_random"]
        for _, _, cell in _cells(summary, MAIN_VARIANT)
        if "ga_vs_random" in cell["comparisons"]
    ]
    parts.append(
        f'The paper: "In all results, GA outperforms random search in both measure[s]". Here GA beats '
        f"random on both measures (both ratios > 1 with Mann-Whitney p < {SIGNIFICANCE}) in "
        f"{count_verdicts([comparison['ga_beats_random_on_both'] for comparison in cells])}.\n"
    )
    parts += [f"![{name}]({name})" for name in figures.get(MAIN_VARIANT, [])]

    if "fixed_set" in summary["variants"]:
        parts.append("\n## One point set per cell (variant `fixed_set`)\n")
        parts.append(variant_tables(summary, "fixed_set"))

    explore = explore_table(summary)
    if explore is not None:
        parts.append("\n## Other methods against GA\n")
        parts.append(explore)
        parts.append(
            f"\n*Meets goal*: unique ratio (method / GA) >= {GOAL_UNIQUE_RATIO:g} and average ε not "
            f"significantly worse, i.e. average ε ratio >= 1 or one-sided Welch p for 'method lower' >= "
            f"{SIGNIFICANCE}; n/a when the average ε ratio is < 1 and that test cannot run.\n"
        )

    parts.append(f"\n## Sensitivity: GA against random at {points} points\n")
    rows = sensitivity_rows(summary)
    parts.append(sensitivity_table(rows) if rows else f"No variant has runs of both GA and random at {points} points.")
    parts.append(
        f"\n*GA beats random on both*: unique and average ε ratios (GA / random) both > 1, each with "
        f"two-sided Mann-Whitney p < {SIGNIFICANCE}; n/a when both ratios are > 1 but a test cannot run.\n"
    )
    parts += [f"![{name}]({name})" for name in figures.get("sensitivity", [])]

    parts.append(f"\n## Table I: run time at the `{TABLE1_VARIANT}` budget\n")
    parts.append(table1_section(summary))
    parts.append(
        f"Paper (Table I): worst-case run time at 101,000 evaluations of 1,200 points, Visual C++ on a "
        f"3.0 GHz Intel CPU. Here: machine {meta.get('machine') or '?'}.\n"
    )

    parts.append("\n## Notes\n")
    parts.append(
        "- ± is the sample standard deviation (ddof=1), shown only for n >= 2.\n"
        "- Average ε is the mean ε over a run's unique force-closure grasps, 0 for a run that found none.\n"
        "- Ratios are ratios of means; p-values are Welch's t-test and the Mann-Whitney U test "
        '(two-sided unless stated); "n/a" when either sample has fewer than 2 runs or both have '
        "zero variance."
    )
    path.write_text("\n".join(parts) + "\n", encoding="utf-8")


# -- figures -------------------------------------------------------------------------------------
def _method_colors(methods: Sequence[str]) -> dict[str, str]:
    """One tab10 color per method, GA and random always the first two."""
    ordered = _ordered(methods, BASELINE_METHODS)
    palette = [f"C{index % 10}" for index in range(len(ordered))]
    return dict(zip(ordered, palette))


def _save(figure: Figure, path: Path) -> None:
    figure.tight_layout()
    figure.savefig(path, dpi=110)


def plot_cell_metric(
    summary: dict[str, Any], obj: str, metric: str, labels: tuple[str, str], colors: dict[str, str], path: Path
) -> None:
    """Grouped bars of one metric's mean (error bar: sd) per resolution and method, one object;
    ``labels`` are the y axis label and the title."""
    ylabel, title = labels
    cells = summary["variants"][MAIN_VARIANT]["objects"][obj]
    resolutions = list(cells)
    methods = _ordered({method for cell in cells.values() for method in cell["methods"]}, BASELINE_METHODS)
    figure = Figure(figsize=(6.4, 4.4))
    axes = figure.add_subplot()
    width = 0.8 / len(methods)
    top = 0.0
    for index, method in enumerate(methods):
        x = [position + (index - (len(methods) - 1) / 2) * width for position in range(len(resolutions))]
        entries = [cells[points]["methods"].get(method) for points in resolutions]
        means = [entry[metric]["mean"] if entry else np.nan for entry in entries]
        sds = [(entry[metric]["sd"] or 0.0) if entry else 0.0 for entry in entries]
        axes.bar(x, means, width, yerr=sds, capsize=4, label=method, color=colors[method])
        top = max([top, *(mean + sd for mean, sd in zip(means, sds) if not np.isnan(mean))])
    n = sorted({entry["n"] for cell in cells.values() for entry in cell["methods"].values()})
    axes.set_xticks(range(len(resolutions)), resolutions)
    axes.set_ylim(0, 1.3 * top if top > 0 else 1.0)  # headroom for the legend
    axes.set_xlabel("surface points")
    axes.set_ylabel(ylabel)
    axes.set_title(f"{obj}: {title} (n = {'/'.join(map(str, n))}, error bars: sd)")
    axes.legend(title="method", loc="upper center", ncol=len(methods))
    axes.grid(axis="y", alpha=0.3)
    _save(figure, path)


def plot_convergence(data: Dataset, points: int, colors: dict[str, str], path: Path) -> None:
    """Mean (band: ± sd) archive size by generation per method, one subplot per object."""
    objects = data.objects(MAIN_VARIANT)
    figure = Figure(figsize=(4.2 * len(objects), 4.0))
    for index, obj in enumerate(objects):
        axes = figure.add_subplot(1, len(objects), index + 1)
        for method in data.methods(MAIN_VARIANT, obj, points):
            curves = [
                run["unique_by_generation"]
                for run in data.cell(MAIN_VARIANT, obj, points, method)
                if run["unique_by_generation"]
            ]
            if not curves:
                continue
            length = min(map(len, curves))  # runs of one method normally share their length
            curve = np.asarray([values[:length] for values in curves], dtype=float)
            mean = curve.mean(axis=0)
            generation = np.arange(length)
            axes.plot(generation, mean, color=colors[method], label=f"{method} (n={len(curves)})")
            if len(curves) > 1:
                sd = curve.std(axis=0, ddof=1)
                axes.fill_between(generation, mean - sd, mean + sd, color=colors[method], alpha=0.2)
        axes.set_title(f"{obj}, {points} points")
        axes.set_xlabel("generation (0 = initial population)")
        axes.set_ylabel("unique force-closure grasps found")
        axes.grid(alpha=0.3)
        if axes.lines:
            axes.legend()
    figure.suptitle(f"Archive growth, variant '{MAIN_VARIANT}' (mean ± sd)")
    _save(figure, path)


def plot_sensitivity(rows: Sequence[dict[str, Any]], points: int, path: Path) -> None:
    """GA / random ratio of mean unique solutions, bars per object grouped by variant."""
    variants = list(dict.fromkeys(row["variant"] for row in rows))
    objects = list(dict.fromkeys(row["object"] for row in rows))
    ratios = {(row["variant"], row["object"]): row["comparison"]["unique_force_closure"]["ratio"] for row in rows}
    finite = [value for value in ratios.values() if value is not None and math.isfinite(value) and value > 0]
    figure = Figure(figsize=(max(6.4, 1.1 * len(variants) + 2), 4.6))
    axes = figure.add_subplot()
    width = 0.8 / max(1, len(objects))
    for index, obj in enumerate(objects):
        x = [position + (index - (len(objects) - 1) / 2) * width for position in range(len(variants))]
        values = [ratios.get((variant, obj)) for variant in variants]
        heights = [value if value is not None and math.isfinite(value) else np.nan for value in values]
        bars = axes.bar(x, heights, width, label=obj, color=f"C{index % 10}")
        axes.bar_label(bars, [format_number(value) for value in values], fontsize=7)
    if finite and max(finite) / min(finite) > 10:
        axes.set_yscale("log")
    axes.axhline(1.0, color="black", linewidth=1, linestyle="--", label="ratio 1")
    axes.set_xticks(range(len(variants)), variants, rotation=30, ha="right")
    axes.set_xlabel("variant")
    axes.set_ylabel("mean unique solutions, GA / random")
    axes.set_title(f"GA / random unique force-closure grasps at {points} points")
    axes.legend(title="object", loc="upper left", bbox_to_anchor=(1.01, 1.0))
    axes.grid(axis="y", alpha=0.3)
    _save(figure, path)


def write_figures(summary: dict[str, Any], data: Dataset, out: Path) -> dict[str, list[str]]:
    """All PNG figures; returns the file names per report section."""
    names: list[str] = []
    colors = _method_colors(data.methods(MAIN_VARIANT))  # one color per method in every figure
    for obj in data.objects(MAIN_VARIANT):
        for metric, suffix, labels in (
            ("unique_force_closure", "solutions", ("unique force-closure grasps", "number of solutions")),
            ("average_epsilon", "fitness", ("average ε of the solutions", "average fitness ε")),
        ):
            name = f"fig_{obj}_{suffix}.png"
            plot_cell_metric(summary, obj, metric, labels, colors, out / name)
            names.append(name)
    points = summary["sensitivity_points"]
    plot_convergence(data, points, colors, out / "fig_convergence.png")
    names.append("fig_convergence.png")
    plot_sensitivity(sensitivity_rows(summary), points, out / "fig_sensitivity.png")
    return {MAIN_VARIANT: names, "sensitivity": ["fig_sensitivity.png"]}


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
