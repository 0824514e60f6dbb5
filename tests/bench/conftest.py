"""Fixtures for the reproduce_report.py tests: the script as a module and synthetic
graspga-reproduce output directories drawn from a seeded numpy RNG."""

from __future__ import annotations

import importlib.util
import json
import sys
from pathlib import Path
from types import ModuleType
from typing import Any

import numpy as np
import pytest

SCRIPT = Path(__file__).resolve().parents[2] / "bench" / "reproduce_report.py"
OBJECTS = ("ellipsoid42", "torus", "duck")
RESOLUTIONS = (400, 800, 1200)
EQUAL_CELL = ("torus", 800)  # GA and random draw the same values there
GENERATIONS = 10

# explore against GA per (object, points) of the paper variant: (unique factor, average epsilon
# factor applied to a permutation of GA's values) and whether that meets the goal (unique x2 and
# average epsilon not significantly lower).
EXPLORE = {
    ("ellipsoid42", 400): (3.0, 1.0, True),  # more solutions, same quality
    ("ellipsoid42", 1200): (3.0, 1.2, True),  # more and better
    ("torus", 400): (1.5, 1.0, False),  # not enough more
    ("duck", 400): (3.0, 0.5, False),  # much worse quality
    ("duck", 1200): (3.0, 0.99, True),  # slightly lower, not significantly
}
GA_EPSILON = 0.05


def load_script() -> ModuleType:
    """bench/reproduce_report.py imported as a module."""
    spec = importlib.util.spec_from_file_location("reproduce_report", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # dataclasses look their module up there
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="session")
def report_module() -> ModuleType:
    return load_script()


def make_run(
    variant: str,
    obj: str,
    points: int,
    method: str,
    repetition: int,
    unique: int,
    average_epsilon: float,
    seconds: float,
    evaluations: int = 10100,
) -> dict[str, Any]:
    """One runs.jsonl record with consistent per-generation curves."""
    growth = np.linspace(0.0, 1.0, GENERATIONS + 1) ** 0.7
    unique_by_generation = [int(round(unique * share)) for share in growth]
    best = 0.0 if unique == 0 else 1.5 * average_epsilon
    return {
        "variant": variant,
        "object": obj,
        "points": points,
        "method": method,
        "repetition": repetition,
        "seed": 1000 * repetition + len(method),
        "evaluations": evaluations,
        "distinct_evaluations": evaluations - 7 * repetition % 50,
        "unique_force_closure": unique,
        "average_epsilon": average_epsilon if unique else 0.0,
        "best_epsilon": best,
        "final_population_force_closure": unique // 3,
        "contact_points": min(points, unique),
        "seconds": seconds,
        "unique_by_generation": unique_by_generation,
        "best_by_generation": [best * share for share in growth],
    }


def _cell_runs(
    rng: np.random.Generator, variant: str, obj: str, points: int, repetitions: int, with_explore: bool
) -> list[dict[str, Any]]:
    """GA, random (and explore) runs of one cell."""
    ga_unique = rng.poisson(100 + points / 20, repetitions)
    ga_epsilon = rng.normal(GA_EPSILON, 0.005, repetitions)
    if (obj, points) == EQUAL_CELL:
        random_unique, random_epsilon = rng.permutation(ga_unique), rng.permutation(ga_epsilon)
    else:
        random_unique, random_epsilon = rng.poisson(10, repetitions), rng.normal(0.03, 0.005, repetitions)
    runs = []
    for rep in range(repetitions):
        runs.append(
            make_run(
                variant,
                obj,
                points,
                "ga",
                rep,
                int(ga_unique[rep]),
                float(ga_epsilon[rep]),
                float(rng.uniform(1.0, 2.0)),
            )
        )
        runs.append(
            make_run(
                variant,
                obj,
                points,
                "random",
                rep,
                int(random_unique[rep]),
                float(random_epsilon[rep]),
                float(rng.uniform(1.0, 2.0)),
            )
        )
    if with_explore and (obj, points) in EXPLORE:
        unique_factor, epsilon_factor, _ = EXPLORE[(obj, points)]
        unique = rng.poisson(unique_factor * (100 + points / 20), repetitions)
        explore_epsilon = epsilon_factor * rng.permutation(ga_epsilon)
        runs += [
            make_run(
                variant,
                obj,
                points,
                "explore",
                rep,
                int(unique[rep]),
                float(explore_epsilon[rep]),
                float(rng.uniform(1.0, 2.0)),
            )
            for rep in range(repetitions)
        ]
    return runs


def write_reproduce_dir(directory: Path, repetitions: int = 30, seed: int = 7) -> list[dict[str, Any]]:
    """A full synthetic output directory (paper, fixed_set, rank_selection, table1); returns the runs."""
    rng = np.random.default_rng(seed)
    directory.mkdir(parents=True, exist_ok=True)
    runs: list[dict[str, Any]] = []
    for variant in ("paper", "fixed_set"):
        for obj in OBJECTS:
            for points in RESOLUTIONS:
                runs += _cell_runs(rng, variant, obj, points, repetitions, variant == "paper")
    for obj in OBJECTS:
        runs += _cell_runs(rng, "rank_selection", obj, 1200, max(1, repetitions // 3), False)
        for rep in range(min(repetitions, 3)):
            for method, seconds in (("ga", 50.0 + rep), ("random", 40.0 + 2 * rep)):
                runs.append(make_run("table1", obj, 1200, method, rep, 500, GA_EPSILON, seconds, 101000))
    meta = {
        "format": "graspga.reproduce/1",
        "mode": "full" if repetitions > 1 else "quick",
        "repetitions": repetitions,
        "date": "2024-01-01",
        "machine": "test machine",
        "variants": {
            "paper": "paper parameters, point set redrawn per repetition",
            "fixed_set": "one point set per cell",
            "rank_selection": "rank selection instead of GAlib's",
            "table1": "1200 points, 101,000 evaluations",
        },
        "objects": list(OBJECTS),
        "resolutions": list(RESOLUTIONS),
        "methods": ["ga", "random", "explore"],
    }
    (directory / "meta.json").write_text(json.dumps(meta), encoding="utf-8")
    order = rng.permutation(len(runs))  # the reader must not depend on the line order
    lines = [json.dumps(runs[index]) for index in order]
    (directory / "runs.jsonl").write_text("\n".join(lines) + "\n", encoding="utf-8")
    return runs


@pytest.fixture(scope="session")
def full_report(tmp_path_factory, report_module) -> dict[str, Any]:
    """The report of a 30-repetition synthetic directory, generated once."""
    directory = tmp_path_factory.mktemp("full")
    runs = write_reproduce_dir(directory)
    assert report_module.main([str(directory)]) == 0
    return {
        "dir": directory,
        "runs": runs,
        "report": (directory / "report.md").read_text(encoding="utf-8"),
        "summary": json.loads((directory / "summary.json").read_text(encoding="utf-8")),
    }
