// An MCAP file of a graspga run (graspga export --format mcap, docs/ros2.md) read as Foxglove
// reads it: @mcap/core's indexed reader over its summary (statistics, chunk indexes), its
// ros2msg schemas parsed and its CDR payloads decoded by Foxglove's own ROS 2 message libraries.
// No DOM: the viewer and the tests (node) share it.
import { McapIndexedReader, McapStreamReader } from '@mcap/core';
import { parse } from '@foxglove/rosmsg';
import { MessageReader } from '@foxglove/rosmsg2-serialization';

/** @mcap/core's readable over bytes in memory. */
function bytesReadable(bytes) {
  return {
    size: async () => BigInt(bytes.byteLength),
    read: async (offset, length) => bytes.subarray(Number(offset), Number(offset + length)),
  };
}

/** Every record of the file in order, CRCs checked (chunk contents and the data section): throws
 * on a damaged or truncated file. Returns how many records of each opcode name there were. */
export function checkRecords(bytes) {
  const reader = new McapStreamReader({ validateCrcs: true });
  reader.append(bytes);
  const counts = {};
  for (let record; (record = reader.nextRecord());) counts[record.type] = (counts[record.type] ?? 0) + 1;
  if (!reader.done()) throw new Error('MCAP: the file ends inside a record or before its footer');
  return counts;
}

/** The file: its profile, schemas and channels by id, statistics, and every message in log-time
 * order as { topic, type, logTime (ns, BigInt), message (decoded) }. Throws naming the problem. */
export async function readMcap(bytes) {
  const reader = await McapIndexedReader.Initialize({ readable: bytesReadable(bytes) });
  const decoders = new Map();
  for (const [id, schema] of reader.schemasById) {
    if (schema.encoding !== 'ros2msg') throw new Error(`MCAP: schema ${schema.name} is ${schema.encoding}, not ros2msg`);
    const text = new TextDecoder().decode(schema.data);
    decoders.set(id, new MessageReader(parse(text, { ros2: true })));
  }
  const messages = [];
  for await (const record of reader.readMessages()) {
    const channel = reader.channelsById.get(record.channelId);
    if (channel.messageEncoding !== 'cdr') throw new Error(`MCAP: ${channel.topic} is ${channel.messageEncoding}, not cdr`);
    const schema = reader.schemasById.get(channel.schemaId);
    messages.push({
      topic: channel.topic, type: schema.name, logTime: record.logTime,
      message: decoders.get(channel.schemaId).readMessage(record.data),
    });
  }
  return {
    profile: reader.header.profile, schemas: reader.schemasById, channels: reader.channelsById,
    statistics: reader.statistics, messages,
  };
}

/** The points of a decoded sensor_msgs/PointCloud2 with fields x y z (float32, any offsets and
 * point step; little-endian), as a flat Float32Array of x y z. */
export function cloudPositions(cloud) {
  const offset = (name) => {
    const field = cloud.fields.find((f) => f.name === name);
    if (!field || field.datatype !== 7) throw new Error(`PointCloud2: no float32 field '${name}'`);
    return field.offset;
  };
  if (cloud.is_bigendian) throw new Error('PointCloud2: big-endian data is not read here');
  const [ox, oy, oz] = ['x', 'y', 'z'].map(offset);
  const count = cloud.width * cloud.height;
  const view = new DataView(cloud.data.buffer, cloud.data.byteOffset, cloud.data.byteLength);
  const out = new Float32Array(3 * count);
  for (let i = 0; i < count; i += 1) {
    const base = i * cloud.point_step;
    out[3 * i] = view.getFloat32(base + ox, true);
    out[3 * i + 1] = view.getFloat32(base + oy, true);
    out[3 * i + 2] = view.getFloat32(base + oz, true);
  }
  return out;
}
