"""The figures of bench/reproduce_report.py (PNG, matplotlib without pyplot): per object the mean
unique solutions and average epsilon by resolution and method, the archive growth by
generation, and the GA / random ratio of every variant."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any, Sequence

import numpy as np
from matplotlib.figure import Figure
from reproduce_input import BASELINE_METHODS, MAIN_VARIANT, Dataset, _ordered
from reproduce_markdown import format_number, sensitivity_rows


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
