// A Foxglove WebSocket client made of Foxglove's own libraries (@foxglove/ws-protocol for the
// protocol, @foxglove/rosmsg to parse each channel's ros2msg schema, @foxglove/rosmsg2-
// serialization to decode its CDR messages), as Foxglove and Lichtblick read a server.
//
//   node view_client.js URL SECONDS SUMMARY.json [--no-read]
//
// Subscribes to every advertised channel, decodes every message with the channel's schema and
// writes a summary per topic (messages, decode errors and what the checks below need). With
// --no-read it connects, subscribes and then never reads the socket (a stalled client).
'use strict';
const fs = require('fs');
const WebSocket = require('ws');
const {FoxgloveClient} = require('@foxglove/ws-protocol');
const {parse} = require('@foxglove/rosmsg');
const {MessageReader} = require('@foxglove/rosmsg2-serialization');
const {note} = require('./view_common');

const [url, seconds, summaryPath, flag] = process.argv.slice(2);
const noRead = flag === '--no-read';
const ws = new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
const client = new FoxgloveClient({ws});
const channels = new Map();  // channel id -> {topic, schemaName, reader}
const bySub = new Map();     // subscription id -> channel id
const topics = {};
let serverInfo = null;
let times = 0;
const statuses = [];

client.on('serverInfo', (info) => (serverInfo = info));
client.on('status', (s) => statuses.push(s));
client.on('time', () => times++);
client.on('advertise', (list) => {
  for (const ch of list) {
    let reader = null;
    let error = null;
    try {
      if (ch.encoding !== 'cdr' || ch.schemaEncoding !== 'ros2msg')
        throw new Error(`encoding ${ch.encoding}/${ch.schemaEncoding}`);
      reader = new MessageReader(parse(ch.schema, {ros2: true}));
    } catch (e) {
      error = String(e);
    }
    channels.set(ch.id, {topic: ch.topic, schemaName: ch.schemaName, reader});
    topics[ch.topic] = {
      schema: ch.schemaName,
      messages: 0,
      ...(error ? {schema_error: error} : {})
    };
    bySub.set(client.subscribe(ch.id), ch.id);
  }
  if (noRead) setTimeout(() => ws._socket && ws._socket.pause(), 100);
});
client.on('message', ({subscriptionId, data}) => {
  const ch = channels.get(bySub.get(subscriptionId));
  if (!ch) return;
  try {
    note(topics, ch.topic, ch.schemaName, ch.reader.readMessage(data));
  } catch (e) {
    const t = topics[ch.topic];
    t.decode_errors = (t.decode_errors ?? 0) + 1;
    t.decode_error = String(e);
  }
});
client.on('error', (e) => statuses.push({level: 2, message: `client error: ${e.message ?? e}`}));

setTimeout(() => {
  fs.writeFileSync(summaryPath, JSON.stringify({serverInfo, times, statuses, topics}, null, 1));
  try {
    client.close();
  } catch (e) {
  }
  process.exit(0);
}, Number(seconds) * 1000);
