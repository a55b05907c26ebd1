// Reads a view recording (`dfg run --record F --profile view`) with Foxglove's own libraries
// (@mcap/core, @foxglove/rosmsg, @foxglove/rosmsg2-serialization) as Foxglove and Lichtblick
// open a file, and writes the same summary as view_client.js.
//   node view_mcap.js FILE.mcap SUMMARY.json
'use strict';
const fs = require('fs');
const {McapIndexedReader} = require('@mcap/core');
const {parse} = require('@foxglove/rosmsg');
const {MessageReader} = require('@foxglove/rosmsg2-serialization');
const fzstd = require('fzstd');
const {note} = require('./view_common');

const [file, summaryPath] = process.argv.slice(2);
const bytes = new Uint8Array(fs.readFileSync(file));
const readable = {
  size: async () => BigInt(bytes.length),
  read: async (offset, length) => bytes.subarray(Number(offset), Number(offset + length)),
};
const decompressHandlers = {
  zstd: (buf, size) => fzstd.decompress(buf, new Uint8Array(Number(size)))
};

(async () => {
  const reader = await McapIndexedReader.Initialize({readable, decompressHandlers});
  const topics = {};
  const readers = new Map();
  for (const [id, ch] of reader.channelsById) {
    const schema = reader.schemasById.get(ch.schemaId);
    const t = (topics[ch.topic] = {schema: schema.name, messages: 0});
    try {
      if (ch.messageEncoding !== 'cdr' || schema.encoding !== 'ros2msg')
        throw new Error(`encoding ${ch.messageEncoding}/${schema.encoding}`);
      readers.set(
          id, new MessageReader(parse(new TextDecoder().decode(schema.data), {ros2: true})));
    } catch (e) {
      t.schema_error = String(e);
    }
  }
  for await (const m of reader.readMessages()) {
    const ch = reader.channelsById.get(m.channelId);
    const schema = reader.schemasById.get(ch.schemaId);
    const r = readers.get(m.channelId);
    if (!r) continue;
    try {
      note(topics, ch.topic, schema.name, r.readMessage(m.data));
    } catch (e) {
      topics[ch.topic].decode_errors = (topics[ch.topic].decode_errors ?? 0) + 1;
      topics[ch.topic].decode_error = String(e);
    }
  }
  const profile = reader.header.profile;
  fs.writeFileSync(summaryPath, JSON.stringify({profile, bytes: bytes.length, topics}, null, 1));
})().catch((e) => {
  console.error('FAIL: ' + (e.stack ?? e));
  process.exit(1);
});
