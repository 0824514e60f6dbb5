"""rosidl's rules for turning .msg, .srv and .action files into DDS structs, and a reader of the
IDL subset in idl/, so that the two can be compared field by field without ROS 2 installed.

The rules, from ROS 2 Jazzy's sources (docs/ros2.md lists them):
- rosidl_adapter/msg/__init__.py, MSG_TYPE_TO_IDL: bool -> boolean, byte -> octet,
  char -> uint8, float32 -> float, float64 -> double, intN/uintN and string as they are.
- rosidl_adapter: `T[N]` is an array, `T[]` a sequence, `T[<=N]` a bounded sequence,
  `string<=N` a bounded string; a type without a package is the file's own package's message;
  a line `TYPE NAME=VALUE` is a constant (no member).
- rosidl_parser/definition.py, class Action: an action X gives X_Goal, X_Result, X_Feedback,
  X_SendGoal_Request {goal_id, goal}, X_SendGoal_Response {boolean accepted, Time stamp},
  X_GetResult_Request {goal_id}, X_GetResult_Response {int8 status, result} and
  X_FeedbackMessage {goal_id, feedback}; goal_id is unique_identifier_msgs/UUID.
- rmw_fastrtps (TypeSupport::_create_type_name): the DDS type of pkg/sub/Name is
  pkg::sub::dds_::Name_.
"""

import re
from dataclasses import dataclass
from pathlib import Path
from typing import Dict, List, Optional, Tuple

MSG_TYPE_TO_IDL = {
    "bool": "boolean",
    "byte": "octet",
    "char": "uint8",
    "int8": "int8",
    "uint8": "uint8",
    "int16": "int16",
    "uint16": "uint16",
    "int32": "int32",
    "uint32": "uint32",
    "int64": "int64",
    "uint64": "uint64",
    "float32": "float",
    "float64": "double",
    "string": "string",
    "wstring": "wstring",
}

# Types with the same CDR encoding: octet and uint8 are both one unsigned byte.
WIRE_EQUAL = {"octet": "uint8"}


@dataclass(frozen=True)
class FieldType:
    """A member's type as CDR sees it: a primitive or a struct's DDS name, with its shape."""

    base: str  # "double", "string", or a DDS struct name such as "pkg::msg::dds_::Name_"
    string_bound: Optional[int] = None
    array: Optional[int] = None  # fixed length
    sequence: bool = False
    sequence_bound: Optional[int] = None

    def __str__(self) -> str:
        text = self.base + (f"<{self.string_bound}>" if self.string_bound else "")
        if self.sequence:
            bound = f", {self.sequence_bound}" if self.sequence_bound else ""
            text = f"sequence<{text}{bound}>"
        if self.array is not None:
            text += f"[{self.array}]"
        return text


Struct = List[Tuple[str, FieldType]]


def dds_name(package: str, subfolder: str, name: str) -> str:
    return f"{package}::{subfolder}::dds_::{name}_"


def _ros_field_type(text: str, package: str) -> FieldType:
    match = re.fullmatch(r"([A-Za-z0-9_/]+)(<=(\d+))?(\[(<=)?(\d*)\])?", text)
    if not match:
        raise ValueError(f"not a rosidl field type: '{text}'")
    base, _, string_bound, array_part, bounded, size = match.groups()
    if base in MSG_TYPE_TO_IDL:
        base = WIRE_EQUAL.get(MSG_TYPE_TO_IDL[base], MSG_TYPE_TO_IDL[base])
    else:
        parts = base.split("/")
        if len(parts) == 1:
            parts = [package, "msg", parts[0]]
        elif len(parts) == 2:
            parts = [parts[0], "msg", parts[1]]
        base = dds_name(*parts)
    kwargs = {"string_bound": int(string_bound) if string_bound else None}
    if array_part is not None:
        if size and not bounded:
            kwargs["array"] = int(size)
        else:
            kwargs["sequence"] = True
            kwargs["sequence_bound"] = int(size) if size else None
    return FieldType(base, **kwargs)


def parse_ros_fields(text: str, package: str) -> Struct:
    """Members of one .msg section, in order; comments and constants are not members."""
    fields = []
    for raw in text.splitlines():
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        type_text, rest = line.split(None, 1)
        rest = rest.strip()
        if "=" in rest.split()[0] or re.match(r"^[A-Z0-9_]+\s*=", rest):
            continue  # a constant
        name = rest.split()[0]
        fields.append((name, _ros_field_type(type_text, package)))
    return fields


def _sections(text: str, count: int, path: str) -> List[str]:
    sections = re.split(r"^---\s*$", text, flags=re.MULTILINE)
    if len(sections) != count:
        raise ValueError(f"{path}: {len(sections)} sections separated by '---', expected {count}")
    return sections


def structs_of_interface(package: str, subfolder: str, name: str, text: str) -> Dict[str, Struct]:
    """The DDS structs rosidl makes of one .msg, .srv or .action file."""
    uuid = FieldType(dds_name("unique_identifier_msgs", "msg", "UUID"))
    time = FieldType(dds_name("builtin_interfaces", "msg", "Time"))
    where = f"{package}/{subfolder}/{name}"
    if subfolder == "msg":
        return {dds_name(package, "msg", name): parse_ros_fields(text, package)}
    if subfolder == "srv":
        request, response = _sections(text, 2, where)
        return {
            dds_name(package, "srv", name + "_Request"): parse_ros_fields(request, package),
            dds_name(package, "srv", name + "_Response"): parse_ros_fields(response, package),
        }
    if subfolder != "action":
        raise ValueError(f"{where}: not msg, srv or action")
    goal, result, feedback = _sections(text, 3, where)

    def named(suffix: str) -> str:
        return dds_name(package, "action", name + suffix)

    return {
        named("_Goal"): parse_ros_fields(goal, package),
        named("_Result"): parse_ros_fields(result, package),
        named("_Feedback"): parse_ros_fields(feedback, package),
        named("_SendGoal_Request"): [("goal_id", uuid), ("goal", FieldType(named("_Goal")))],
        named("_SendGoal_Response"): [("accepted", FieldType("boolean")), ("stamp", time)],
        named("_GetResult_Request"): [("goal_id", uuid)],
        named("_GetResult_Response"): [
            ("status", FieldType("int8")),
            ("result", FieldType(named("_Result"))),
        ],
        named("_FeedbackMessage"): [
            ("goal_id", uuid),
            ("feedback", FieldType(named("_Feedback"))),
        ],
    }


def structs_of_package(root: Path) -> Dict[str, Struct]:
    """Every DDS struct of a ROS 2 interface package directory (msg/, srv/, action/)."""
    package = root.name
    structs: Dict[str, Struct] = {}
    for subfolder, suffix in (("msg", ".msg"), ("srv", ".srv"), ("action", ".action")):
        for path in sorted((root / subfolder).glob("*" + suffix)):
            structs.update(structs_of_interface(package, subfolder, path.stem, path.read_text()))
    return structs


# --- the IDL subset of idl/*.idl ---------------------------------------------------------

_TOKEN = re.compile(r"::|[A-Za-z_][A-Za-z0-9_]*|\d+|[{}<>;,\[\]@()]")


def _idl_tokens(text: str) -> List[str]:
    text = re.sub(r"/\*.*?\*/", " ", text, flags=re.DOTALL)
    text = re.sub(r"//[^\n]*", " ", text)
    text = re.sub(r"^\s*#[^\n]*", " ", text, flags=re.MULTILINE)
    return _TOKEN.findall(text)


@dataclass
class IdlStruct:
    fields: Struct
    keys: List[str]


def parse_idl(text: str) -> Dict[str, IdlStruct]:
    """Structs of an IDL file by their full scoped name, with their @key members."""
    tokens = _idl_tokens(text)
    position = 0
    structs: Dict[str, IdlStruct] = {}

    def take(expected: Optional[str] = None) -> str:
        nonlocal position
        token = tokens[position]
        if expected is not None and token != expected:
            raise ValueError(f"IDL: expected '{expected}', found '{token}' (token {position})")
        position += 1
        return token

    def scoped_name() -> str:
        name = take()
        while tokens[position] == "::":
            take("::")
            name += "::" + take()
        return name

    def type_spec() -> FieldType:
        if tokens[position] == "sequence":
            take("sequence")
            take("<")
            element = type_spec()
            bound = None
            if tokens[position] == ",":
                take(",")
                bound = int(take())
            take(">")
            return FieldType(element.base, element.string_bound, sequence=True,
                             sequence_bound=bound)  # fmt: skip
        name = scoped_name()
        if name in ("unsigned", "long", "short"):  # classic IDL integers
            words = [name]
            while tokens[position] in ("long", "short"):
                words.append(take())
            unsigned = words[0] == "unsigned"
            bits = {"short": 16, "long": 32, "long long": 64}[" ".join(words[unsigned:])]
            name = ("uint" if unsigned else "int") + str(bits)
        string_bound = None
        if name == "string" and tokens[position] == "<":
            take("<")
            string_bound = int(take())
            take(">")
        return FieldType(WIRE_EQUAL.get(name, name), string_bound)

    def block(scope: List[str]) -> None:
        nonlocal position
        while position < len(tokens) and tokens[position] != "}":
            while tokens[position] == "@":
                take("@")
                take()
            keyword = take()
            if keyword == "module":
                name = take()
                take("{")
                block(scope + [name])
                take("}")
                take(";")
            elif keyword == "struct":
                name = take()
                take("{")
                fields: Struct = []
                keys: List[str] = []
                while tokens[position] != "}":
                    key = False
                    while tokens[position] == "@":
                        take("@")
                        key |= take() == "key"
                    field_type = type_spec()
                    member = take()
                    if tokens[position] == "[":
                        take("[")
                        field_type = FieldType(
                            field_type.base,
                            field_type.string_bound,
                            array=int(take()),
                            sequence=field_type.sequence,
                            sequence_bound=field_type.sequence_bound,
                        )
                        take("]")
                    take(";")
                    fields.append((member, field_type))
                    if key:
                        keys.append(member)
                take("}")
                take(";")
                structs["::".join(scope + [name])] = IdlStruct(fields, keys)
            else:
                raise ValueError(f"IDL: unexpected '{keyword}' in {'::'.join(scope)}")

    block([])
    return structs


def parse_idl_directory(directory: Path) -> Dict[str, IdlStruct]:
    structs: Dict[str, IdlStruct] = {}
    for path in sorted(directory.glob("*.idl")):
        structs.update(parse_idl(path.read_text()))
    return structs


def differences(ros: Dict[str, Struct], idl: Dict[str, IdlStruct]) -> List[str]:
    """Every way the ROS structs differ from the IDL's, one message each (empty: identical)."""
    problems = []
    for name, fields in ros.items():
        if name not in idl:
            problems.append(f"{name}: in the ROS 2 package, not in idl/")
            continue
        theirs = idl[name].fields
        if idl[name].keys:
            problems.append(f"{name}: keyed in idl/ ({', '.join(idl[name].keys)}); ROS 2 is not")
        for index in range(max(len(fields), len(theirs))):
            mine = fields[index] if index < len(fields) else None
            other = theirs[index] if index < len(theirs) else None
            if mine is None:
                problems.append(f"{name}: member {index} '{other[0]}' is only in idl/")
            elif other is None:
                problems.append(f"{name}: member {index} '{mine[0]}' is only in the ROS 2 package")
            elif mine[0] != other[0]:
                problems.append(f"{name}: member {index} is '{mine[0]}' in ROS 2, '{other[0]}' in idl/")
            elif mine[1] != other[1]:
                problems.append(f"{name}.{mine[0]}: {mine[1]} in ROS 2, {other[1]} in idl/ (not the same CDR)")
    return problems
