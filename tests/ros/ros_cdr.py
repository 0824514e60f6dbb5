"""A CDR reader driven by ROS 2 message definitions: the structs rosidl_rules makes of .msg files
(here ROS 2's own, idl/ros/upstream), so that samples are decoded by ROS 2's definition of their
type and not by graspga's IDL.

Plain CDR (XCDR1) as rmw_fastrtps and rmw_cyclonedds write @final types: a 4-byte encapsulation
header (0x00 0x01: little-endian CDR), then each member in order, each primitive aligned to its
size (counted from the end of the header), a string as a uint32 length with its NUL, a sequence
as a uint32 count and its elements, an array as its elements.
"""

from __future__ import annotations

import struct
from pathlib import Path
from typing import Any, Dict

from rosidl_rules import FieldType, Struct, structs_of_package

UPSTREAM = Path(__file__).resolve().parents[2] / "idl" / "ros" / "upstream"

# struct format and size of each primitive.
PRIMITIVES = {
    "boolean": ("?", 1),
    "octet": ("B", 1),
    "uint8": ("B", 1),
    "int8": ("b", 1),
    "int16": ("h", 2),
    "uint16": ("H", 2),
    "int32": ("i", 4),
    "uint32": ("I", 4),
    "int64": ("q", 8),
    "uint64": ("Q", 8),
    "float": ("f", 4),
    "double": ("d", 8),
}


def upstream_structs() -> Dict[str, Struct]:
    """Every struct of ROS 2's .msg files in idl/ros/upstream, by DDS name."""
    structs: Dict[str, Struct] = {}
    for package in sorted(p for p in UPSTREAM.iterdir() if p.is_dir()):
        structs.update(structs_of_package(package))
    return structs


class CdrReader:
    def __init__(self, data: bytes, structs: Dict[str, Struct]):
        if len(data) < 4 or data[:2] != b"\x00\x01":
            raise ValueError(f"not little-endian plain CDR: encapsulation {data[:4].hex()}")
        self.data = data
        self.position = 4
        self.structs = structs

    def _align(self, size: int) -> None:
        offset = self.position - 4
        self.position += (-offset) % size

    def _primitive(self, name: str) -> Any:
        fmt, size = PRIMITIVES[name]
        self._align(size)
        if self.position + size > len(self.data):
            raise ValueError(f"sample ends inside a {name} at byte {self.position}")
        (value,) = struct.unpack_from("<" + fmt, self.data, self.position)
        self.position += size
        return value

    def _count(self) -> int:
        count = self._primitive("uint32")
        if count > len(self.data):
            raise ValueError(f"a length of {count} in a sample of {len(self.data)} bytes")
        return count

    def _string(self) -> str:
        length = self._count()
        raw = self.data[self.position : self.position + length]
        self.position += length
        if length == 0 or raw[-1:] != b"\x00":
            raise ValueError("a string without its NUL")
        return raw[:-1].decode("utf-8")

    def _one(self, base: str) -> Any:
        if base == "string":
            return self._string()
        if base in PRIMITIVES:
            return self._primitive(base)
        return self.read(base)

    def _field(self, field: FieldType) -> Any:
        if field.sequence:
            return [self._one(field.base) for _ in range(self._count())]
        if field.array is not None:
            return [self._one(field.base) for _ in range(field.array)]
        return self._one(field.base)

    def read(self, name: str) -> Dict[str, Any]:
        """The struct `name` (a DDS name, pkg::msg::dds_::Name_) at the current position."""
        if name not in self.structs:
            raise ValueError(f"no ROS 2 definition of {name}")
        return {member: self._field(field) for member, field in self.structs[name]}


def decode(data: bytes, name: str, structs: Dict[str, Struct] | None = None) -> Dict[str, Any]:
    """A whole sample of type `name`; every byte but CDR's final padding must be used."""
    reader = CdrReader(data, structs if structs is not None else upstream_structs())
    value = reader.read(name)
    if len(data) - reader.position >= 4:
        raise ValueError(f"{len(data) - reader.position} bytes left after {name}")
    return value
