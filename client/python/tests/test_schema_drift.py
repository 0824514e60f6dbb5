"""The request-field table against every copy that must agree with it: the IDL, the recorder's
columns and docs/run-schema.md (the viewer's form is checked against GET /api/schema by
web/test/e2e.test.mjs). Each failure names the field."""

from __future__ import annotations

import importlib.util
import re
import sqlite3
from pathlib import Path

import graspga
from graspga import fields

REPO = Path(__file__).resolve().parents[3]


def _idl_members() -> dict[str, str]:
    spec = importlib.util.spec_from_file_location("wire_fields", REPO / "protocol" / "wire_fields.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return dict(module.parameter_members((REPO / "idl" / "graspga.idl").read_text()))


def test_every_idl_parameter_is_a_table_field_and_back():
    members = _idl_members()
    table = {entry["wire"]: entry["name"] for entry in fields.wire_fields()}
    for path, idl_type in members.items():
        assert path in table, f"idl/graspga.idl has {path} ({idl_type}), which the request-field table lacks"
    for path, name in table.items():
        assert path in members, f"request field {name} travels as {path}, which idl/graspga.idl lacks"


def test_the_recorder_has_a_column_per_wire_field(tmp_path):
    with graspga.Recorder(tmp_path / "runs.sqlite"):
        pass
    db = sqlite3.connect(tmp_path / "runs.sqlite")
    columns = {row[1] for row in db.execute("PRAGMA table_info(runs)")}
    db.close()
    for entry in fields.wire_fields():
        assert entry["name"] in columns, f"the recorder's runs table has no column for {entry['name']}"


def test_docs_list_every_field_as_the_table_does():
    text = (REPO / "docs" / "run-schema.md").read_text()
    documented = {}
    for line in text.splitlines():
        match = re.match(r"\| `(\w+)`", line)
        if match and line.count("|") == 9:
            documented[match.group(1)] = line
    expected = {entry["name"]: line for entry, line in zip(fields.schema(), fields.markdown_table().splitlines()[2:])}
    for name, line in expected.items():
        assert name in documented, f"docs/run-schema.md does not list request field {name} (graspga schema --markdown)"
        assert documented[name] == line, (
            f"docs/run-schema.md's row of {name} differs from the table:\n"
            f"  docs:  {documented[name]}\n  table: {line}"
        )
    for name in documented:
        assert name in expected, f"docs/run-schema.md lists {name}, which the request-field table lacks"


def test_records_hold_every_wire_field_under_its_group():
    torus = graspga.load_object("torus", 100)
    record = graspga.plan_offline(torus.positions, torus.normals, population=4, generations=1).record
    for entry in fields.wire_fields():
        group = fields.record_group(entry)
        assert entry["name"] in record[group], f"the run record has no {group}.{entry['name']}"
