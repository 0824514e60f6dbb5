"""bench/reproduce_report.py on synthetic graspga-reproduce output: figures, report.md rows,
summary.json numbers against numpy, the statistics, the goal rule, and every input error."""

from __future__ import annotations

import json
import math
import re
import struct
import subprocess
from collections import defaultdict
from pathlib import Path

import numpy as np
import pytest
from matplotlib import image

from conftest import EQUAL_CELL, EXPLORE, OBJECTS, SCRIPT, write_reproduce_dir

PYTHON = "/usr/bin/python3"
FIGURES = [f"fig_{obj}_{kind}.png" for obj in OBJECTS for kind in ("solutions", "fitness")] + [
    "fig_convergence.png",
    "fig_sensitivity.png",
]


def _cell(summary: dict, obj: str, points: int, variant: str = "paper") -> dict:
    return summary["variants"][variant]["objects"][obj][str(points)]


# -- outputs ---------------------------------------------------------------------------------------
@pytest.mark.parametrize("name", FIGURES)
def test_figures_are_valid_pngs(full_report, name):
    path = full_report["dir"] / name
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    width, height = struct.unpack(">II", data[16:24])  # IHDR
    assert width >= 400 and height >= 300
    assert len(data) > 10_000
    pixels = image.imread(path)
    assert pixels.std() > 0.05  # not a blank canvas


def test_report_has_the_expected_rows(full_report):
    report = full_report["report"]
    for heading in (
        "## Main experiment (variant `paper`)",
        "## One point set per cell (variant `fixed_set`)",
        "## Other methods against GA",
        "## Sensitivity: GA against random at 1200 points",
        "## Table I: run time at the `table1` budget",
    ):
        assert heading in report
    for obj in OBJECTS:
        for points in (400, 800, 1200):
            for method in ("ga", "random"):
                assert re.search(rf"^\| {obj} \| {points} \| {method} \| 30 \| 10100 \| ", report, re.M)
    assert "\n| torus | 800 | 1 | 1 | 1 | 1 | 1 | 1 | no |\n" in report  # the equal cell
    assert "| final population FC | contact points | mean s | worst s |" in report
    assert "*contact points*: distinct surface points used by the grasps found" in report
    # Table I: GA took 50, 51, 52 s, random 40, 42, 44 s; the paper's worst case beside them.
    assert "\n| torus | ga | 1200 | 3 | 101000 | 52 | 51 | 112 |\n" in report
    assert "\n| duck | random | 1200 | 3 | 101000 | 44 | 42 | 47 |\n" in report
    assert "\n| ellipsoid42 | 1.18 | 0.897 |\n" in report
    assert "- `rank_selection` (60 runs): rank selection instead of GAlib's" in report
    for name in FIGURES:
        assert f"![{name}]({name})" in report


def test_p_values_small_for_different_and_large_for_equal_cells(full_report):
    summary = full_report["summary"]
    different = _cell(summary, "ellipsoid42", 400)["comparisons"]["ga_vs_random"]
    for metric in ("unique_force_closure", "average_epsilon"):
        assert different[metric]["welch_p"] < 1e-15
        assert different[metric]["mannwhitney_p"] < 1e-8
        assert different[metric]["ratio"] > 1.3
    assert different["ga_beats_random_on_both"] is True
    equal = _cell(summary, *EQUAL_CELL)["comparisons"]["ga_vs_random"]
    for metric in ("unique_force_closure", "average_epsilon"):
        assert equal[metric]["ratio"] == pytest.approx(1.0)
        assert equal[metric]["welch_p"] > 0.9
        assert equal[metric]["mannwhitney_p"] > 0.9
    assert equal["ga_beats_random_on_both"] is False


def test_summary_numbers_equal_numpy(full_report):
    cells = defaultdict(list)
    for run in full_report["runs"]:
        cells[(run["variant"], run["object"], run["points"], run["method"])].append(run)
    summary = full_report["summary"]
    assert summary["runs"] == len(full_report["runs"])
    for (variant, obj, points, method), runs in cells.items():
        stats = _cell(summary, obj, points, variant)["methods"][method]
        assert stats["n"] == len(runs)
        for metric in ("unique_force_closure", "average_epsilon", "best_epsilon", "seconds"):
            values = np.array([run[metric] for run in runs], dtype=float)
            assert stats[metric]["mean"] == pytest.approx(np.mean(values), rel=1e-12)
            assert stats[metric]["sd"] == pytest.approx(np.std(values, ddof=1), rel=1e-12)
            assert stats[metric]["max"] == np.max(values)


@pytest.mark.parametrize("cell", sorted(EXPLORE))
def test_meets_goal_in_the_right_cells(full_report, cell):
    obj, points = cell
    expected = EXPLORE[cell][2]
    comparison = _cell(full_report["summary"], obj, points)["comparisons"]["explore_vs_ga"]
    assert comparison["meets_goal"] is expected
    row = next(
        line
        for line in full_report["report"].splitlines()
        if line.startswith(f"| paper | {obj} | {points} | explore |")
    )
    assert row.endswith("| yes |" if expected else "| no |")


def test_only_cells_with_explore_are_compared_with_ga(full_report):
    summary = full_report["summary"]
    for obj in OBJECTS:
        for points in (400, 800, 1200):
            comparisons = _cell(summary, obj, points)["comparisons"]
            assert ("explore_vs_ga" in comparisons) == ((obj, points) in EXPLORE)
    assert "explore_vs_ga" not in _cell(summary, "duck", 400, "fixed_set")["comparisons"]


def test_quick_mode_single_repetition_gives_na(tmp_path, report_module, capsys):
    write_reproduce_dir(tmp_path, repetitions=1)
    assert report_module.main([str(tmp_path)]) == 0
    summary = json.loads((tmp_path / "summary.json").read_text())
    for obj in OBJECTS:
        cell = _cell(summary, obj, 1200)
        assert cell["methods"]["ga"]["n"] == 1
        assert cell["methods"]["ga"]["unique_force_closure"]["sd"] is None
        for test in cell["comparisons"]["ga_vs_random"].values():
            if isinstance(test, dict):
                assert test["welch_p"] is None and test["mannwhitney_p"] is None
        assert cell["comparisons"]["ga_vs_random"]["ga_beats_random_on_both"] is None
    # duck at 1200: explore's average epsilon is lower by 1% and no test can say whether significantly.
    assert _cell(summary, "duck", 1200)["comparisons"]["explore_vs_ga"]["meets_goal"] is None
    assert _cell(summary, "torus", 400)["comparisons"]["explore_vs_ga"]["meets_goal"] is False
    report = (tmp_path / "report.md").read_text()
    assert "**Quick mode**" in report
    assert re.search(
        r"^\| ellipsoid42 \| 400 \| [0-9.]+ \| n/a \| n/a \| [0-9.]+ \| n/a \| n/a \| n/a \|$", report, re.M
    )
    assert "other methods meet the goal in 2 of 5 cells (2 undecided: a test could not run)" in capsys.readouterr().out


def test_script_runs_as_a_subprocess_with_generic_names(tmp_path):
    source, out = tmp_path / "in", tmp_path / "out"
    write_reproduce_dir(source, repetitions=3)
    lines = (source / "runs.jsonl").read_text().splitlines()
    renamed = [
        line.replace('"method": "explore"', '"method": "tabu"').replace(
            '"variant": "rank_selection"', '"variant": "cone_m8"'
        )
        for line in lines
    ]
    (source / "runs.jsonl").write_text("\n".join(renamed) + "\n")
    done = subprocess.run(
        [PYTHON, str(SCRIPT), str(source), "--out", str(out)], capture_output=True, text=True, timeout=60
    )
    assert done.returncode == 0, done.stderr
    assert done.stdout.splitlines()[0] == f"report: {out / 'report.md'}"
    assert done.stderr == ""
    for name in [*FIGURES, "report.md", "summary.json"]:
        assert (out / name).is_file()
    assert not (source / "report.md").exists()
    report = (out / "report.md").read_text()
    assert "- `cone_m8` (" in report and "): no description" in report
    assert "\n| cone_m8 | duck | 1/1 |" in report
    assert "| paper | ellipsoid42 | 400 | tabu |" in report
    summary = json.loads((out / "summary.json").read_text())
    assert "tabu_vs_ga" in _cell(summary, "ellipsoid42", 400)["comparisons"]


def test_help():
    done = subprocess.run([PYTHON, str(SCRIPT), "--help"], capture_output=True, text=True, timeout=30)
    assert done.returncode == 0
    assert "usage: reproduce_report.py [-h] [--out OUT] dir" in done.stdout


# -- statistics and formatting --------------------------------------------------------------------
@pytest.mark.parametrize(
    "p, text",
    [
        (3.2e-41, "3e-41"),
        (0.27, "0.27"),
        (0.0012, "0.0012"),
        (4.6e-4, "5e-4"),
        (1.0, "1"),
        (0.0, "<1e-300"),
        (None, "n/a"),
    ],
)
def test_format_p(report_module, p, text):
    assert report_module.format_p(p) == text


def test_tests_cannot_run_on_single_runs_or_two_constant_samples(report_module):
    for a, b in (([5.0], [3.0, 4.0]), ([5, 5, 5], [3, 3, 3]), ([2, 2], [2, 2])):
        result = report_module.compare(a, b)
        assert result["welch_p"] is None and result["welch_p_lower"] is None and result["mannwhitney_p"] is None
    one_constant = report_module.compare([5] * 8, [3, 4] * 4)
    assert one_constant["welch_p"] < 0.01 and one_constant["mannwhitney_p"] < 0.05


def test_ratio_with_zero_denominator(report_module):
    assert report_module.ratio_of_means(np.array([1.0, 2.0]), np.array([0.0, 0.0])) == math.inf
    assert report_module.ratio_of_means(np.array([0.0]), np.array([0.0])) is None
    assert report_module._json_ready({"ratio": math.inf, "list": [math.nan, 1.5]}) == {
        "ratio": None,
        "list": [None, 1.5],
    }


def test_goal_rule(report_module):
    def comparison(unique_ratio, epsilon_ratio, p_lower):
        return {
            "unique_force_closure": {"ratio": unique_ratio},
            "average_epsilon": {"ratio": epsilon_ratio, "welch_p_lower": p_lower},
        }

    assert report_module.meets_goal(comparison(2.0, 1.0, None)) is True
    assert report_module.meets_goal(comparison(1.99, 1.5, 0.9)) is False
    assert report_module.meets_goal(comparison(3.0, 0.9, 0.05)) is True
    assert report_module.meets_goal(comparison(3.0, 0.9, 0.049)) is False
    assert report_module.meets_goal(comparison(3.0, 0.9, None)) is None
    assert report_module.meets_goal(comparison(None, None, None)) is False


# -- input errors ---------------------------------------------------------------------------------
@pytest.fixture
def small_dir(tmp_path) -> Path:
    directory = tmp_path / "small"
    write_reproduce_dir(directory, repetitions=2)
    return directory


def _edit_line(directory: Path, number: int, edit) -> None:
    """Replace line ``number`` (1-based) of runs.jsonl by edit(parsed record) (a dict or a raw string)."""
    path = directory / "runs.jsonl"
    lines = path.read_text().splitlines()
    replacement = edit(json.loads(lines[number - 1]))
    lines[number - 1] = replacement if isinstance(replacement, str) else json.dumps(replacement)
    path.write_text("\n".join(lines) + "\n")


def _set(field, value):
    def edit(run):
        run[field] = value
        return run

    return edit


def _delete(field):
    def edit(run):
        del run[field]
        return run

    return edit


def _run_error(report_module, capsys, directory: Path) -> str:
    assert report_module.main([str(directory)]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    assert captured.err.endswith("\n") and captured.err.count("\n") == 1
    assert not (directory / "report.md").exists()
    return captured.err.removeprefix("reproduce_report: ").rstrip("\n")


RUN_LINE_ERRORS = [
    (
        17,
        lambda run: '{"variant": "paper", oops}',
        "runs.jsonl line 17: not JSON: Expecting property name enclosed in double quotes: line 1 column 22 (char 21)",
    ),
    (4, lambda run: "[1, 2]", "runs.jsonl line 4: not a JSON object"),
    (3, _delete("unique_force_closure"), "runs.jsonl line 3: field 'unique_force_closure' missing"),
    (
        3,
        _set("unique_force_closure", "12"),
        "runs.jsonl line 3: field 'unique_force_closure' must be an integer, got string",
    ),
    (5, _set("points", 400.0), "runs.jsonl line 5: field 'points' must be an integer, got number"),
    (6, _set("repetition", True), "runs.jsonl line 6: field 'repetition' must be an integer, got boolean"),
    (7, _set("seconds", None), "runs.jsonl line 7: field 'seconds' must be a finite number, got null"),
    (
        8,
        lambda run: json.dumps(run).replace('"average_epsilon": ', '"average_epsilon": NaN, "x": '),
        "runs.jsonl line 8: field 'average_epsilon' must be a finite number, got NaN",
    ),
    (
        9,
        _set("unique_by_generation", [0, 1.5, 2]),
        "runs.jsonl line 9: field 'unique_by_generation' element 1 must be an integer, got number",
    ),
    (
        10,
        _set("best_by_generation", "none"),
        "runs.jsonl line 10: field 'best_by_generation' must be an array of finite numbers, got string",
    ),
    (11, _set("method", 3), "runs.jsonl line 11: field 'method' must be a string, got integer"),
]


@pytest.mark.parametrize(
    "number, edit, message", RUN_LINE_ERRORS, ids=[m.split(": ", 1)[1] for _, _, m in RUN_LINE_ERRORS]
)
def test_bad_run_line(report_module, capsys, small_dir, number, edit, message):
    _edit_line(small_dir, number, edit)
    assert _run_error(report_module, capsys, small_dir) == message


def test_repeated_run(report_module, capsys, small_dir):
    path = small_dir / "runs.jsonl"
    lines = path.read_text().splitlines()
    path.write_text("\n".join([*lines, "", lines[1]]) + "\n")  # a blank line is skipped
    run = json.loads(lines[1])
    assert _run_error(report_module, capsys, small_dir) == (
        f"runs.jsonl line {len(lines) + 2}: repeats the run on line 2 (variant '{run['variant']}', object "
        f"'{run['object']}', points {run['points']}, method '{run['method']}', repetition {run['repetition']})"
    )


def test_missing_directory(report_module, capsys, tmp_path):
    assert _run_error(report_module, capsys, tmp_path / "nowhere") == f"{tmp_path / 'nowhere'}: no such directory"


@pytest.mark.parametrize("name", ["meta.json", "runs.jsonl"])
def test_missing_file(report_module, capsys, small_dir, name):
    (small_dir / name).unlink()
    assert _run_error(report_module, capsys, small_dir) == f"{small_dir / name}: no such file"


def test_no_paper_runs(report_module, capsys, small_dir):
    path = small_dir / "runs.jsonl"
    kept = [line for line in path.read_text().splitlines() if json.loads(line)["variant"] != "paper"]
    path.write_text("\n".join(kept) + "\n")
    assert _run_error(report_module, capsys, small_dir) == "no runs of variant 'paper'"


def test_empty_runs(report_module, capsys, small_dir):
    (small_dir / "runs.jsonl").write_text("")
    assert _run_error(report_module, capsys, small_dir) == "no runs of variant 'paper'"


META_ERRORS = [
    (
        lambda meta: {**meta, "format": "graspga.reproduce/2"},
        "meta.json: unknown format 'graspga.reproduce/2' (expected 'graspga.reproduce/1')",
    ),
    (lambda meta: {key: value for key, value in meta.items() if key != "format"}, "meta.json: field 'format' missing"),
    (lambda meta: {**meta, "repetitions": "100"}, "meta.json: field 'repetitions' must be an integer, got string"),
    (
        lambda meta: {**meta, "variants": {"paper": 1}},
        "meta.json: description of variant 'paper' must be a string, got integer",
    ),
    (
        lambda meta: "{not json",
        "meta.json: not JSON: Expecting property name enclosed in double quotes: " "line 1 column 2 (char 1)",
    ),
]


@pytest.mark.parametrize("edit, message", META_ERRORS, ids=[m for _, m in META_ERRORS])
def test_bad_meta(report_module, capsys, small_dir, edit, message):
    path = small_dir / "meta.json"
    replacement = edit(json.loads(path.read_text()))
    path.write_text(replacement if isinstance(replacement, str) else json.dumps(replacement))
    assert _run_error(report_module, capsys, small_dir) == message


def test_error_from_the_command_line(small_dir):
    _edit_line(small_dir, 3, _delete("unique_force_closure"))
    done = subprocess.run([PYTHON, str(SCRIPT), str(small_dir)], capture_output=True, text=True, timeout=30)
    assert done.returncode == 2
    assert done.stderr == "reproduce_report: runs.jsonl line 3: field 'unique_force_closure' missing\n"
    assert done.stdout == ""
