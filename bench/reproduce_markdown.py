"""The Markdown of bench/reproduce_report.py: number and p-value formats, the tables of every
section and report.md itself, all from the summary (reproduce_stats.summarize)."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any, Iterable, Sequence

from reproduce_input import MAIN_VARIANT, TABLE1_VARIANT
from reproduce_stats import GOAL_UNIQUE_RATIO, PAPER_TABLE1_SECONDS, SIGNIFICANCE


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
