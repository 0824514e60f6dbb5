"""The statistics of bench/reproduce_report.py: descriptive statistics of every metric per cell
and method, GA against random and the other methods against GA (ratios of means, Welch's t-test,
Mann-Whitney U), and the Table I run times; :func:`summarize` nests them as summary.json holds
them."""

from __future__ import annotations

import math
import warnings
from typing import Any, Iterable, Sequence

import numpy as np
from reproduce_input import BASELINE_METHODS, MAIN_VARIANT, TABLE1_VARIANT, Dataset
from scipy import stats

SUMMARY_FORMAT = "graspga.reproduce-report/1"

SIGNIFICANCE = 0.05
GOAL_UNIQUE_RATIO = 2.0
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
