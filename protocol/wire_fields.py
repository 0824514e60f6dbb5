#!/usr/bin/env python3
"""The request parameters of the wire contract, read from the IDL.

Run by the build: ``wire_fields.py IDL OUT.h`` writes a C++ header with one accessor per member of
the goal's parameter groups (``contact_model.*`` and ``search.*`` of PlanGrasps_Goal_), so that the
protocol library reads and writes every request field by its wire path without a hand-written
copy of the IDL. The schema drift test imports :func:`parameter_members` to compare the IDL with
the request-field table.
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

GOAL_STRUCT = "PlanGrasps_Goal_"
PARAMETER_GROUPS = ("contact_model", "search", "hand", "frame")

#: IDL scalar types a request field may have, with their C++ types.
CPP_TYPES = {
    "boolean": "bool",
    "int8": "std::int8_t",
    "uint8": "std::uint8_t",
    "int16": "std::int16_t",
    "uint16": "std::uint16_t",
    "int32": "std::int32_t",
    "uint32": "std::uint32_t",
    "int64": "std::int64_t",
    "uint64": "std::uint64_t",
    "float": "float",
    "double": "double",
    "string": "std::string",
}

#: A sequence of reals holds a tuples field, flat: the protocol groups it by the field's arity.
_REAL_SEQUENCE = re.compile(r"^sequence<double(?:,\s*\d+)?>$")

_COMMENT = re.compile(r"//[^\n]*|/\*.*?\*/", re.S)
_STRUCT = re.compile(r"struct\s+(\w+)\s*\{(.*?)\}\s*;", re.S)
_MEMBER = re.compile(r"^\s*(?:@\w+(?:\([^)]*\))?\s+)*([\w:<>, ]+?)\s+(\w+)\s*(\[[^\]]*\])?\s*$")


def structs(idl_text: str) -> dict[str, list[tuple[str, str]]]:
    """Every struct of the IDL by its unqualified name: its (type, member) pairs in order."""
    text = _COMMENT.sub("", idl_text)
    found = {}
    for name, body in _STRUCT.findall(text):
        members = []
        for statement in body.split(";"):
            if not statement.strip():
                continue
            match = _MEMBER.match(statement)
            if match is None:
                raise ValueError(f"struct {name}: cannot read member '{statement.strip()}'")
            type_name, member, array = match.groups()
            members.append((type_name.strip() + (array or ""), member))
        found[name] = members
    return found


def parameter_members(idl_text: str) -> list[tuple[str, str]]:
    """The goal's request parameters as (wire path "group.member", IDL type) pairs."""
    all_structs = structs(idl_text)
    goal = dict((member, type_name) for type_name, member in all_structs[GOAL_STRUCT])
    members = []
    for group in PARAMETER_GROUPS:
        struct_name = goal[group].split("::")[-1]
        for type_name, member in all_structs[struct_name]:
            if type_name not in CPP_TYPES and not _REAL_SEQUENCE.match(type_name):
                raise ValueError(
                    f"{group}.{member}: IDL type '{type_name}' cannot be a request "
                    f"field (use one of {', '.join(CPP_TYPES)} or sequence<double>)"
                )
            members.append((f"{group}.{member}", type_name))
    return members


def header(members: list[tuple[str, str]], source: str) -> str:
    rows = []
    for path, type_name in members:
        group, member = path.split(".")
        cpp = CPP_TYPES.get(type_name, "std::vector<double>")
        if _REAL_SEQUENCE.match(type_name):  # all the numbers as one flat tuple
            get = f"FieldValue(RealTuples{{g.{group}().{member}()}})"
            set_ = (
                f"const auto& t = std::get<RealTuples>(v); "
                f"g.{group}().{member}(t.empty() ? std::vector<double>{{}} : t.front())"
            )
        elif type_name == "string":
            get = f"FieldValue(g.{group}().{member}())"
            set_ = f"g.{group}().{member}(std::get<std::string>(v))"
        elif type_name in ("float", "double"):
            get = f"FieldValue(static_cast<double>(g.{group}().{member}()))"
            set_ = f"g.{group}().{member}(static_cast<{cpp}>(std::get<double>(v)))"
        elif type_name == "uint64":  # above int64's range: a real, which no integer field takes
            get = (
                f"g.{group}().{member}() > std::uint64_t(INT64_MAX) ? "
                f"FieldValue(static_cast<double>(g.{group}().{member}())) : "
                f"FieldValue(static_cast<std::int64_t>(g.{group}().{member}()))"
            )
            set_ = f"g.{group}().{member}(static_cast<{cpp}>(std::get<std::int64_t>(v)))"
        else:
            get = f"FieldValue(static_cast<std::int64_t>(g.{group}().{member}()))"
            set_ = f"g.{group}().{member}(static_cast<{cpp}>(std::get<std::int64_t>(v)))"
        rows.append(
            f'    {{"{path}", "{type_name}",\n'
            f"     [](const Goal& g) {{ return {get}; }},\n"
            f"     [](Goal& g, const FieldValue& v) {{ {set_}; }}}},"
        )
    return f"""// Generated from {source} by protocol/wire_fields.py at build time: do not edit.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/request/plan_parameters.h"
#include "graspga.h"

namespace graspga::dds::generated {{

using Goal = ::graspga_interfaces::action::dds_::{GOAL_STRUCT};

/// One request parameter of the goal: its wire path, IDL type and accessors.
struct WireMember {{
  const char* path;
  const char* idl_type;
  FieldValue (*get)(const Goal&);
  void (*set)(Goal&, const FieldValue&);
}};

inline const std::array<WireMember, {len(members)}> kWireMembers = {{{{
{chr(10).join(rows)}
}}}};

}}  // namespace graspga::dds::generated
"""


def main(argv: list[str]) -> int:
    if len(argv) != 3:
        print("usage: wire_fields.py IDL OUT.h", file=sys.stderr)
        return 2
    idl = Path(argv[1])
    try:
        members = parameter_members(idl.read_text())
    except (OSError, KeyError, ValueError) as error:
        print(f"wire_fields.py: {idl}: {error}", file=sys.stderr)
        return 1
    text = header(members, "idl/" + idl.name)
    Path(argv[2]).write_text(text)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
