// Reads an MCAP file with Foxglove's own libraries (@mcap/core, @foxglove/omgidl-parser,
// @foxglove/omgidl-serialization) and compares every message with the values the writer
// recorded (a JSON file).   node interop_test.js FILE.mcap EXPECTED.json
"use strict";
const fs = require("fs");
const { McapIndexedReader, McapStreamReader } = require("@mcap/core");
const { MessageReader } = require("@foxglove/omgidl-serialization");
const omgidlParser = require("@foxglove/omgidl-parser");
const fzstd = require("fzstd");

const [file, expectedFile] = process.argv.slice(2);
const bytes = new Uint8Array(fs.readFileSync(file));
const expected = JSON.parse(fs.readFileSync(expectedFile, "utf8"));
let failures = 0;
function check(cond, what) {
  if (!cond) {
    failures++;
    console.error("FAIL: " + what);
  }
}
const near = (a, b) => Math.abs(Number(a) - Number(b)) < 1e-9 * Math.max(1, Math.abs(Number(b)));
const decompressHandlers = { zstd: (buf, size) => fzstd.decompress(buf, new Uint8Array(Number(size))) };

function checkFields(topic, m, e) {
  const w = `${topic} seq ${e.seq}`;
  check(BigInt(m.header.stamp) === BigInt(e.stamp), `${w}: header.stamp ${m.header.stamp} != ${e.stamp}`);
  check(BigInt(m.header.seq) === BigInt(e.seq), `${w}: header.seq`);
  if (topic === "src/scalar") check(near(m.value, e.value), `${w}: value ${m.value} != ${e.value}`);
  if (topic === "src/image") {
    check(m.width === e.width && m.height === e.height && m.step === e.step, `${w}: size`);
    check(m.encoding === e.encoding, `${w}: encoding`);
    check(m.frame_id === e.frame_id, `${w}: frame_id ${m.frame_id}`);
    check(m.data.length === e.data_size, `${w}: data length ${m.data.length}`);
    let sum = 0;
    for (const b of m.data) sum += b;
    check(sum === e.data_sum, `${w}: data sum ${sum} != ${e.data_sum}`);
    check(near(m.camera.fx, e.fx) && near(m.camera.k1, e.k1), `${w}: camera`);
  }
  if (topic === "src/pose") {
    check(e.R.every((v, i) => near(m.T.R[i], v)), `${w}: R ${Array.from(m.T.R)}`);
    check(e.t.every((v, i) => near(m.T.t[i], v)), `${w}: t ${Array.from(m.T.t)}`);
    check(m.has_covariance === e.has_covariance, `${w}: has_covariance`);
    check(near(m.covariance[0], e.cov0) && near(m.covariance[35], e.cov35) && m.covariance.length === 36, `${w}: covariance`);
    check(m.frame_id === e.frame_id, `${w}: frame_id`);
  }
  if (topic === "src/cmd") {
    for (const k of ["vx", "vy", "vz", "yaw_rate"]) check(near(m[k], e[k]), `${w}: ${k} ${m[k]} != ${e[k]}`);
    check(m.hover === e.hover, `${w}: hover`);
    check(m.action === e.action, `${w}: action`);
  }
  if (topic === "src/cloud") {
    check(m.points.length === e.points.length, `${w}: ${m.points.length} points`);
    e.points.forEach((p, i) => check(near(m.points[i].x, p[0]) && near(m.points[i].y, p[1]) && near(m.points[i].z, p[2]), `${w}: point ${i}`));
    check(m.origins.length === e.origins.length && e.origins.every((o, i) => near(m.origins[i].z, o[2])), `${w}: origins`);
    check(m.origin_index.length === e.origin_index.length && e.origin_index.every((k, i) => m.origin_index[i] === k), `${w}: origin_index`);
    check(m.range_sigmas.length === e.range_sigmas.length && e.range_sigmas.every((s, i) => near(m.range_sigmas[i], s)), `${w}: range_sigmas`);
  }
  if (topic === "src/imu") {
    check(["x", "y", "z"].every((k, i) => near(m.gyro[k], e.gyro[i])), `${w}: gyro`);
    check(["x", "y", "z"].every((k, i) => near(m.accel[k], e.accel[i])), `${w}: accel`);
  }
}

async function main() {
  const readable = {
    size: async () => BigInt(bytes.length),
    read: async (offset, length) => bytes.subarray(Number(offset), Number(offset + length)),
  };
  const reader = await McapIndexedReader.Initialize({ readable, decompressHandlers });
  const topics = new Map();
  for (const [id, ch] of reader.channelsById) topics.set(id, ch);
  check(topics.size === Object.keys(expected).length, `channels: ${topics.size}`);
  const decoders = new Map();
  for (const [id, ch] of topics) {
    const e = expected[ch.topic];
    check(e !== undefined, `unexpected channel ${ch.topic}`);
    if (!e) continue;
    const schema = reader.schemasById.get(ch.schemaId);
    check(schema.encoding === "omgidl" && ch.messageEncoding === "cdr", `${ch.topic}: encodings`);
    check(schema.name === e.schema, `${ch.topic}: schema name ${schema.name}`);
    const count = reader.statistics.channelMessageCounts.get(id);
    check(Number(count) === e.messages.length, `${ch.topic}: statistics count ${count}`);
    const parse = omgidlParser.parseIDL || omgidlParser.parseIdl;
    const defs = parse(new TextDecoder().decode(schema.data));
    decoders.set(id, new MessageReader(schema.name, defs));
  }
  const seen = {};
  for await (const msg of reader.readMessages()) {
    const ch = topics.get(msg.channelId);
    const m = decoders.get(msg.channelId).readMessage(msg.data);
    const list = expected[ch.topic].messages;
    const i = (seen[ch.topic] = (seen[ch.topic] || 0) + 1) - 1;
    check(BigInt(msg.publishTime) === BigInt(list[i].stamp), `${ch.topic}: publish_time`);
    checkFields(ch.topic, m, list[i]);
  }
  for (const t of Object.keys(expected)) check(seen[t] === expected[t].messages.length, `${t}: read ${seen[t]} messages`);

  // The streaming reader checks every CRC and record on the way.
  const stream = new McapStreamReader({ validateCrcs: true, decompressHandlers });
  stream.append(bytes);
  let records = 0, messages = 0, footer = false;
  for (let r; (r = stream.nextRecord()); ) {
    records++;
    if (r.type === "Message") messages++;
    if (r.type === "Footer") footer = true;
  }
  check(stream.done(), "stream reader: not done at the end of the file");
  check(footer, "stream reader: no footer");
  const total = Object.values(expected).reduce((n, e) => n + e.messages.length, 0);
  check(messages === total, `stream reader: ${messages} messages, expected ${total}`);
  console.log(`${file}: ${topics.size} channels, ${messages} messages, ${records} records read by @mcap/core; ` +
              `${failures === 0 ? "all fields match" : failures + " failures"}`);
  process.exit(failures === 0 ? 0 : 1);
}
main().catch((e) => {
  console.error("FAIL: " + (e.stack || e));
  process.exit(1);
});
