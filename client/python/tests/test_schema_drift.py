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


#: The IDL types that can carry each type of request field (protocol/wire_fields.py); a tuples
#: field travels flat, its tuples one after another.
IDL_TYPES = {
    "integer": re.compile(r"^u?int(8|16|32|64)$"),
    "real": re.compile(r"^(double|float)$"),
    "choice": re.compile(r"^string$"),
    "text": re.compile(r"^string$"),
    "tuples": re.compile(r"^sequence<double(, *(?P<bound>\d+))?>$"),
}


def test_every_field_type_is_known_and_travels_as_its_idl_type():
    members = _idl_members()
    for entry in fields.schema():
        assert entry["type"] in IDL_TYPES, f"request field {entry['name']} has type {entry['type']}, unknown here"
        if not entry["wire"]:
            continue
        idl_type = members[entry["wire"]]
        match = IDL_TYPES[entry["type"]].match(idl_type)
        assert match, f"request field {entry['name']} ({entry['type']}) travels as {idl_type}"
        if entry["type"] == "tuples":
            assert entry["arity"] > 0 and entry["syntax"].count(",") == entry["arity"] - 1, entry["name"]
            if match.group("bound"):
                assert int(match.group("bound")) == entry["arity"] * entry["max_items"], (
                    f"{entry['wire']} holds {match.group('bound')} numbers, but {entry['name']} takes "
                    f"{entry['max_items']} tuples of {entry['arity']}"
                )


def test_the_idl_groups_are_the_records_groups():
    groups = {path.split(".")[0] for path in _idl_members()}
    assert groups == {"contact_model", "search", "hand", "frame"}
    assert groups == {fields.record_group(entry) for entry in fields.wire_fields()}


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


def test_the_recorder_gives_back_records_shaped_as_cpp_writes_them(tmp_path):
    """Every group and member of a plan_offline record, tuples and text included, read back."""
    torus = graspga.load_object("torus", 200)
    record = graspga.plan_offline(
        torus.positions,
        torus.normals,
        population=10,
        generations=2,
        fingers=5,
        exclude_box=[[-9, -9, 0.2, 9, 9, 9], [5, 5, 5, 6, 6, 6]],
        approach=[[0, 0, 1, 170]],
        frame_id="torus/base_link",
    ).record
    with graspga.Recorder(tmp_path / "runs.sqlite") as recorder:
        recorded = recorder.run_record(graspga.recorder.import_record(recorder, record, torus.positions, torus.normals))
    for group in {fields.record_group(entry) for entry in fields.wire_fields()}:
        assert recorded[group] == record[group], group
    assert recorded["hand"]["exclude_box"] == [[-9.0, -9.0, 0.2, 9.0, 9.0, 9.0], [5.0, 5.0, 5.0, 6.0, 6.0, 6.0]]
    assert recorded["grasps"] == record["grasps"] and recorded["generations"] == record["generations"]
