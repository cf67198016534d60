// Reads an MCAP file with @mcap/core twice: streamed with every CRC checked, and through its
// summary and indexes. Prints one JSON object for test_replay_e2e to compare with the recording.
// CommonJS, so that NODE_PATH (the build's npm folder) finds the package.
const { McapIndexedReader, McapStreamReader } = require("@mcap/core");
const { readFileSync } = require("node:fs");

async function main() {

const bytes = new Uint8Array(readFileSync(process.argv[2]));

const stream = new McapStreamReader({ validateCrcs: true });
stream.append(bytes);
let streamed = 0;
for (let record; (record = stream.nextRecord()); ) {
  if (record.type === "Message") streamed += 1;
}
if (!stream.done()) throw new Error("the stream reader did not reach the end of the file");

const readable = {
  size: async () => BigInt(bytes.byteLength),
  read: async (offset, length) => bytes.subarray(Number(offset), Number(offset + length)),
};
const reader = await McapIndexedReader.Initialize({ readable });
const counts = {};
const logTimes = [];
for await (const m of reader.readMessages()) {
  const topic = reader.channelsById.get(m.channelId).topic;
  counts[topic] = (counts[topic] ?? 0) + 1;
  logTimes.push(m.logTime.toString());
}
const schema = [...reader.schemasById.values()][0];
const channel = [...reader.channelsById.values()][0];
const metadata = {};
for await (const m of reader.readMetadata({ name: "sunfleet.recording" })) {
  for (const [k, v] of m.metadata) metadata[k] = v;
}
if (streamed !== logTimes.length) throw new Error(`streamed ${streamed} messages, indexed ${logTimes.length}`);
console.log(JSON.stringify({
  profile: reader.header.profile,
  messages: Number(reader.statistics.messageCount),
  chunks: reader.chunkIndexes.length,
  counts,
  schema_encoding: schema.encoding,
  message_encoding: channel.messageEncoding,
  log_times: logTimes,
  metadata,
}));
}

main().catch((e) => {
  console.error(e);
  process.exit(1);
});
