"""The input of bench/reproduce_report.py: a ``graspga-reproduce`` output directory's meta.json
and runs.jsonl, read and validated (every problem is an :class:`InputError` with a one-line
message), and the runs grouped by cell (:class:`Dataset`)."""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Iterable, Sequence

FORMAT = "graspga.reproduce/1"

MAIN_VARIANT = "paper"
BASELINE_METHODS = ("ga", "random")
TABLE1_VARIANT = "table1"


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
