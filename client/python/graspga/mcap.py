"""A recorded run as an MCAP file (https://mcap.dev, format version 0) with ROS 2 message
encoding: the viz topics the server publishes live (docs/ros2.md, "RViz2 and Foxglove"), so that
Foxglove and Lichtblick open the run and replay it generation by generation.

The messages and their ``ros2msg`` schemas come from the C++ ``viz`` library, the one the server
publishes with (``graspga._native.recorded_run_messages``); this module writes only the
container. Debian packages no MCAP library for Python, so this is a small writer of the
specification's records (header, schemas, channels, chunks of messages with their message
indexes, and a summary with statistics and chunk indexes); the tests read its files back with
npm's ``@mcap/core`` and decode every topic with Foxglove's own ROS 2 message parser.
"""

from __future__ import annotations

import json
import struct
import zlib
from datetime import datetime, timezone
from typing import Any, Iterable, Mapping, Sequence

import numpy as np

MAGIC = b"\x89MCAP0\r\n"
PROFILE = "ros2"
LIBRARY = "graspga"

#: Messages a chunk holds at most this many bytes of (uncompressed) before a new one starts.
CHUNK_BYTES = 1 << 20

# Record opcodes of the MCAP specification.
OP_HEADER, OP_FOOTER, OP_SCHEMA, OP_CHANNEL, OP_MESSAGE = 0x01, 0x02, 0x03, 0x04, 0x05
OP_CHUNK, OP_MESSAGE_INDEX, OP_CHUNK_INDEX, OP_STATISTICS = 0x06, 0x07, 0x08, 0x0B
OP_SUMMARY_OFFSET, OP_DATA_END = 0x0E, 0x0F


def _string(text: str) -> bytes:
    data = text.encode("utf-8")
    return struct.pack("<I", len(data)) + data


def _record(opcode: int, content: bytes) -> bytes:
    return struct.pack("<BQ", opcode, len(content)) + content


def _schema(schema_id: int, name: str, text: str) -> bytes:
    data = text.encode("utf-8")
    return _record(
        OP_SCHEMA,
        struct.pack("<H", schema_id) + _string(name) + _string("ros2msg") + struct.pack("<I", len(data)) + data,
    )


def _channel(channel_id: int, schema_id: int, topic: str) -> bytes:
    metadata = struct.pack("<I", 0)  # an empty map
    return _record(OP_CHANNEL, struct.pack("<HH", channel_id, schema_id) + _string(topic) + _string("cdr") + metadata)


def _message(channel_id: int, sequence: int, log_time: int, data: bytes) -> bytes:
    return _record(OP_MESSAGE, struct.pack("<HIQQ", channel_id, sequence, log_time, log_time) + data)


class _Chunk:
    """The messages of one chunk, with each channel's (log time, offset) index."""

    def __init__(self) -> None:
        self.records = bytearray()
        self.start = self.end = None
        self.index: dict[int, list[tuple[int, int]]] = {}

    def add(self, channel_id: int, sequence: int, log_time: int, data: bytes) -> None:
        self.index.setdefault(channel_id, []).append((log_time, len(self.records)))
        self.records += _message(channel_id, sequence, log_time, data)
        self.start = log_time if self.start is None else min(self.start, log_time)
        self.end = log_time if self.end is None else max(self.end, log_time)


def write_mcap(messages: Iterable[tuple[str, str, int, bytes]], schemas: Mapping[str, str]) -> bytes:
    """An MCAP file of ``messages`` ((topic, type, log_time_ns, cdr) in log-time order), with
    ``schemas[type]`` the ros2msg text of each type. One channel a topic, one schema a type."""
    out = bytearray(MAGIC)
    out += _record(OP_HEADER, _string(PROFILE) + _string(LIBRARY))
    schema_ids: dict[str, int] = {}
    channel_ids: dict[str, int] = {}
    definitions = bytearray()  # schemas and channels, written before the chunk that uses them
    counts: dict[int, int] = {}
    chunks: list[tuple[_Chunk, int, int, dict[int, int], int]] = []
    chunk = _Chunk()
    schema_records: list[bytes] = []
    channel_records: list[bytes] = []

    def flush() -> None:
        nonlocal chunk
        if not chunk.records:
            return
        out.extend(definitions)
        definitions.clear()
        records = bytes(chunk.records)
        content = struct.pack("<QQQI", chunk.start, chunk.end, len(records), zlib.crc32(records))
        content += _string("") + struct.pack("<Q", len(records)) + records
        start = len(out)
        out.extend(_record(OP_CHUNK, content))
        length = len(out) - start
        index_start = len(out)
        offsets = {}
        for channel_id in sorted(chunk.index):
            offsets[channel_id] = len(out)
            entries = b"".join(struct.pack("<QQ", t, o) for t, o in chunk.index[channel_id])
            out.extend(_record(OP_MESSAGE_INDEX, struct.pack("<HI", channel_id, len(entries)) + entries))
        chunks.append((chunk, start, length, offsets, len(out) - index_start))
        chunk = _Chunk()

    first = last = None
    for topic, type_name, log_time, data in messages:
        if type_name not in schema_ids:
            schema_ids[type_name] = len(schema_ids) + 1
            record = _schema(schema_ids[type_name], type_name, schemas[type_name])
            schema_records.append(record)
            definitions.extend(record)
        if topic not in channel_ids:
            channel_ids[topic] = len(channel_ids)
            record = _channel(channel_ids[topic], schema_ids[type_name], topic)
            channel_records.append(record)
            definitions.extend(record)
        channel_id = channel_ids[topic]
        chunk.add(channel_id, counts.get(channel_id, 0), log_time, bytes(data))
        counts[channel_id] = counts.get(channel_id, 0) + 1
        first = log_time if first is None else min(first, log_time)
        last = log_time if last is None else max(last, log_time)
        if len(chunk.records) >= CHUNK_BYTES:
            flush()
    flush()
    out.extend(definitions)  # a file without messages still lists its schemas and channels
    out.extend(_record(OP_DATA_END, struct.pack("<I", zlib.crc32(bytes(out)))))

    summary_start = len(out)
    groups: list[tuple[int, int, int]] = []

    def group(opcode: int, records: Sequence[bytes]) -> None:
        if records:
            start = len(out)
            for record in records:
                out.extend(record)
            groups.append((opcode, start, len(out) - start))

    group(OP_SCHEMA, schema_records)
    group(OP_CHANNEL, channel_records)
    channel_counts = b"".join(struct.pack("<HQ", c, n) for c, n in sorted(counts.items()))
    statistics = struct.pack(
        "<QHIIIIQQ", sum(counts.values()), len(schema_ids), len(channel_ids), 0, 0, len(chunks), first or 0, last or 0
    )
    group(OP_STATISTICS, [_record(OP_STATISTICS, statistics + struct.pack("<I", len(channel_counts)) + channel_counts)])
    indexes = []
    for chunk_, start, length, offsets, index_length in chunks:
        offset_map = b"".join(struct.pack("<HQ", c, o) for c, o in sorted(offsets.items()))
        records_length = len(chunk_.records)
        indexes.append(
            _record(
                OP_CHUNK_INDEX,
                struct.pack("<QQQQ", chunk_.start, chunk_.end, start, length)
                + struct.pack("<I", len(offset_map))
                + offset_map
                + struct.pack("<Q", index_length)
                + _string("")
                + struct.pack("<QQ", records_length, records_length),
            )
        )
    group(OP_CHUNK_INDEX, indexes)
    summary_offset_start = len(out)
    for opcode, start, length in groups:
        out.extend(_record(OP_SUMMARY_OFFSET, struct.pack("<BQQ", opcode, start, length)))
    footer_head = struct.pack("<BQ", OP_FOOTER, 20) + struct.pack("<QQ", summary_start, summary_offset_start)
    summary_crc = zlib.crc32(bytes(out[summary_start:]) + footer_head)
    out.extend(footer_head + struct.pack("<I", summary_crc))
    out.extend(MAGIC)
    return bytes(out)


def start_time_ns(record: Mapping[str, Any]) -> int:
    """The run's start as nanoseconds since the Unix epoch: its ``created_at`` (ISO 8601; UTC
    when it names no zone), else 0."""
    text = record.get("created_at")
    if not text:
        return 0
    moment = datetime.fromisoformat(str(text).replace("Z", "+00:00"))
    if moment.tzinfo is None:
        moment = moment.replace(tzinfo=timezone.utc)
    return int(moment.timestamp()) * 1_000_000_000 + moment.microsecond * 1000


def goal_label(record: Mapping[str, Any]) -> str:
    """The name of the run's markers' namespace: its goal id, else ``run-<id>``."""
    return record.get("goal_id") or f"run-{record.get('id', 0)}"


def to_mcap(record: Mapping[str, Any], positions: np.ndarray, normals: np.ndarray | None) -> bytes:
    """The recorded run (its graspga.run/1 record and its points) as MCAP bytes.
    :raises ValueError: naming what in the record the viz messages cannot be made of."""
    from . import _native

    messages = _native.recorded_run_messages(
        json.dumps(record), np.ascontiguousarray(positions, dtype=np.float64),
        None if normals is None else np.ascontiguousarray(normals, dtype=np.float64),
        goal_label(record), start_time_ns(record),
    )  # fmt: skip
    schemas = {name: _native.ros2msg_schema(name) for name in _native.viz_types()}
    return write_mcap(messages, schemas)
