"""The request fields, from the one table in C++ (``core/request/plan_parameters.h``).

Every front end of graspga names, defaults and checks the parameters of a planning request from
this table: the ``graspga`` CLI's flags, the Python API's keyword options, the recorder's
columns, the HTTP API (``GET /api/schema``) and the viewer's run form.
"""

from __future__ import annotations

import argparse
import functools
import json
from typing import Any, Iterable, Mapping

from . import _native


@functools.lru_cache(maxsize=None)
def _fields() -> tuple[dict[str, Any], ...]:
    return tuple(_native.schema())


def schema() -> list[dict[str, Any]]:
    """Every request field, in order (a fresh copy): name, flag, wire, type (integer, real,
    choice, text, tuples), default, min, max, min_open, max_open, choices, unit, help, aliases,
    arity, max_items, syntax (tuples: numbers per tuple, most tuples, one tuple's flag text;
    text: most characters), offline, service, sampling."""
    return [dict(field) for field in _fields()]


def field(name: str) -> dict[str, Any]:
    """The field of that name or alias. :raises KeyError:"""
    for entry in _fields():
        if name == entry["name"] or name in entry["aliases"]:
            return entry
    raise KeyError(name)


def wire_fields() -> list[dict[str, Any]]:
    """The fields a goal carries, which every run records."""
    return [entry for entry in _fields() if entry["wire"]]


def service_fields() -> list[dict[str, Any]]:
    """The fields taken when planning on a server (``graspga plan``, the HTTP API)."""
    return [entry for entry in _fields() if entry["service"]]


def check(name: str, value: Any) -> Any:
    """The value checked as every front end checks it. :raises ValueError: "NAME: ..." """
    return _native.check_field(name, value)


def record_group(entry: Mapping[str, Any]) -> str:
    """The run record's object that holds a wire field ("search", "contact_model", "hand",
    "frame"): the group of its wire path."""
    return entry["wire"].split(".")[0]


def record_parameters(record: Mapping[str, Any]) -> dict[str, Any]:
    """The wire fields of a ``graspga.run/1`` record, by name (absent ones left out)."""
    values = {}
    for entry in wire_fields():
        group = record.get(record_group(entry)) or {}
        if entry["name"] in group:
            values[entry["name"]] = group[entry["name"]]
    return values


#: The characters a text field takes (core/request/plan_parameters.cc checks them; its message names them too).
TEXT_ALPHABET = "A-Z a-z 0-9 _ / . -"


def parse_text(name: str, text: str) -> Any:
    """A value from text, as a flag takes it, except that a tuples field takes every tuple at
    once, separated by ``;`` ("0,0,-1,0.1;1,2,3,4"), as a manifest cell or a form gives them.
    :raises ValueError: "NAME: ..." """
    entry = field(name)
    if entry["type"] != "tuples":
        return _native.parse_field(name, text)
    tuples = []
    for part in text.split(";"):
        if part.strip():
            tuples += _native.parse_field(name, part.strip())
    return _native.check_field(name, tuples)


def value_text(entry: Mapping[str, Any], value: Any) -> str:
    """A value as a person reads it: tuples as ``NX,NY,NZ,D;...`` (``none`` when there is none)."""
    if entry["type"] == "tuples":
        return ";".join(",".join(_number(float(x)) for x in item) for item in value) or "none"
    return _number(value)


def command_line(options: Mapping[str, Any]) -> list[str]:
    """The arguments that give ``options`` (request fields by name or alias) to the command line
    of graspga-offline, graspga-request or ``graspga plan``: a tuples field as one flag per
    tuple (none for an empty list). A value that starts with ``-`` is joined to its flag
    (``--approach=-1,0,0,30``), or argparse would take it for an option."""
    args = []
    for name, value in options.items():
        entry = field(name)
        items = [[item] for item in value] if entry["type"] == "tuples" else [value]
        for item in items:
            text = repr(item) if isinstance(item, float) else value_text(entry, item)
            args += [f"{entry['flag']}={text}"] if text.startswith("-") else [entry["flag"], text]
    return args


def range_text(entry: Mapping[str, Any]) -> str:
    if entry["type"] == "choice":
        return ", ".join(entry["choices"])
    if entry["type"] == "tuples":
        most = f"at most {entry['max_items']}" if entry["max_items"] else "any number"
        return f"{most} of {entry['syntax']}"
    if entry["type"] == "text":
        return f"1 to {entry['max_items']} characters, each {TEXT_ALPHABET}"
    low = "(" if entry["min_open"] else "["
    high = ")" if entry["max_open"] else "]"
    return f"{low}{_number(entry['min'])}, {_number(entry['max'])}{high}"


def _number(value: Any) -> str:
    """10, 0.9, 1000000000: as the C++ tools print values."""
    if isinstance(value, float) and value.is_integer() and abs(value) < 1e15:
        return str(int(value))
    return str(value)


_METAVARS = {"integer": "N", "real": "X", "text": "TEXT"}


def add_arguments(parser: argparse.ArgumentParser, fields: Iterable[Mapping[str, Any]]) -> None:
    """One option per field (``--name-with-dashes`` and its aliases), parsed and checked by the
    table; the values land under the field's name. A tuples field's flag is repeatable: each
    one gives a tuple. Defaults are left to the table (None)."""
    group = parser.add_argument_group("request fields (graspga schema)")
    for entry in fields:
        flags = [entry["flag"]] + ["--" + alias.replace("_", "-") for alias in entry["aliases"]]
        if entry["type"] == "choice":
            metavar = "|".join(entry["choices"])
        else:
            metavar = entry["syntax"] or _METAVARS[entry["type"]]
        unit = f" {entry['unit']}" if entry["unit"] else ""
        help_text = f"{entry['help']} (default {value_text(entry, entry['default'])}{unit}; {range_text(entry)})"
        group.add_argument(
            *flags,
            dest=entry["name"],
            metavar=metavar,
            type=_parser(entry["name"]),
            default=None,
            help=help_text.replace("%", "%%"),
            **({"action": _AppendTuple} if entry["type"] == "tuples" else {}),
        )


class _AppendTuple(argparse.Action):
    """A tuples field's flag: each occurrence appends its tuple, and the list is checked as a
    whole (at most max_items of them)."""

    def __call__(self, parser, namespace, values, option_string=None):
        tuples = (getattr(namespace, self.dest, None) or []) + list(values)
        try:
            setattr(namespace, self.dest, _native.check_field(self.dest, tuples))
        except ValueError as error:
            raise argparse.ArgumentError(self, str(error).split(": ", 1)[-1]) from None


def _parser(name: str):
    def parse(text: str) -> Any:
        try:
            return _native.parse_field(name, text)
        except ValueError as error:
            detail = str(error).split(": ", 1)[-1]
            raise argparse.ArgumentTypeError(detail) from None

    parse.__name__ = name  # argparse names the type in "invalid NAME value" messages
    return parse


def options_from_args(args: argparse.Namespace, fields: Iterable[Mapping[str, Any]]) -> dict[str, Any]:
    """The fields given on the command line, by name (the others take the table's defaults)."""
    return {
        entry["name"]: getattr(args, entry["name"])
        for entry in fields
        if getattr(args, entry["name"], None) is not None
    }


def with_defaults(options: Mapping[str, Any], fields: Iterable[Mapping[str, Any]]) -> dict[str, Any]:
    """``options`` with every other field's default filled in."""
    return {entry["name"]: options.get(entry["name"], entry["default"]) for entry in fields}


def text_table() -> str:
    """The table for a terminal: name, type, default, range, where, help."""
    rows = [("name", "type", "default", "range or choices", "wire", "help")]
    for entry in _fields():
        unit = f" {entry['unit']}" if entry["unit"] else ""
        rows.append(
            (
                entry["name"],
                entry["type"],
                f"{value_text(entry, entry['default'])}{unit}",
                range_text(entry),
                entry["wire"] or "-",
                entry["help"],
            )
        )
    widths = [max(len(row[i]) for row in rows) for i in range(5)]
    return "\n".join(
        "  ".join(cell.ljust(width) for cell, width in zip(row[:5], widths)) + "  " + row[5] for row in rows
    )


def markdown_table() -> str:
    """The table as docs/run-schema.md lists it ("Request fields")."""
    lines = [
        "| name | wire | type | default | range or choices | unit | taken by | help |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for entry in _fields():
        where = [label for key, label in (("offline", "offline"), ("service", "service")) if entry[key]]
        aliases = "".join(f" (alias `{alias}`)" for alias in entry["aliases"])
        wire = f"`{entry['wire']}`" if entry["wire"] else "-"
        default = "-" if entry["default"] == [] else f"`{value_text(entry, entry['default'])}`"
        lines.append(
            f"| `{entry['name']}`{aliases} | {wire} | "
            f"{entry['type']} | {default} | {range_text(entry)} | {entry['unit'] or '-'} | "
            f"{', '.join(where)} | {entry['help']} |"
        )
    return "\n".join(lines)


def json_text() -> str:
    return json.dumps(schema(), indent=2)
