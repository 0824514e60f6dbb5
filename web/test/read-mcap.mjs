// node test/read-mcap.mjs FILE.mcap: what @mcap/core and Foxglove's ROS 2 libraries read of an
// MCAP file, as JSON on standard output (the Python tests compare it with the record). Exit 1
// with the reader's message on a file they refuse.
import { readFileSync } from 'node:fs';
import { checkRecords, cloudPositions, readMcap } from '../src/mcap-file.js';

const bytes = new Uint8Array(readFileSync(process.argv[2]));
try {
  const records = checkRecords(bytes);
  const file = await readMcap(bytes);
  const topics = {};
  for (const { topic, type, logTime, message } of file.messages) {
    const entry = topics[topic] ??= { type, count: 0, first: String(logTime), last: null, firstMessage: null, lastMessage: null };
    entry.count += 1;
    entry.last = String(logTime);
    const plain = type === 'sensor_msgs/msg/PointCloud2'
      ? { ...message, data: undefined, positions: Array.from(cloudPositions(message)) }
      : message;
    entry.firstMessage ??= plain;
    entry.lastMessage = plain;
  }
  const statistics = file.statistics && {
    messageCount: Number(file.statistics.messageCount), chunkCount: file.statistics.chunkCount,
    messageStartTime: String(file.statistics.messageStartTime), messageEndTime: String(file.statistics.messageEndTime),
  };
  const schemas = [...file.schemas.values()].map((s) => ({ name: s.name, encoding: s.encoding }));
  const channels = [...file.channels.values()].map((c) => ({ topic: c.topic, messageEncoding: c.messageEncoding }));
  process.stdout.write(JSON.stringify({ profile: file.profile, records, statistics, schemas, channels, topics },
    (key, value) => (typeof value === 'bigint' ? String(value) : value)));
} catch (error) {
  process.stderr.write(`read-mcap: ${error.message}\n`);
  process.exit(1);
}
