// Checks a summary of view_client.js or view_mcap.js: every schema parsed and every message
// decoded by Foxglove's deserializer; the camera a 640x360 JPEG; clouds and the map with points
// in frame world; the estimated and the true pose as transforms to world; the path, the
// controller's log lines and (live) the metrics.    node check.js SUMMARY.json [live|recording]
'use strict';
const fs = require('fs');
const [file, kind] = process.argv.slice(2);
const s = JSON.parse(fs.readFileSync(file, 'utf8'));
const t = s.topics;
let failures = 0;
const check = (cond, what) => {
  if (!cond) {
    failures++;
    console.error('FAIL: ' + what);
  }
};
const p = 'pipeline.';
for (const [name, v] of Object.entries(t)) {
  check(!v.schema_error, `${name}: schema does not parse: ${v.schema_error}`);
  check(!v.decode_errors, `${name}: ${v.decode_errors} messages do not decode: ${v.decode_error}`);
  check(!v.bad_jpeg, `${name}: ${v.bad_jpeg} images are not JPEG`);
  check(!v.bad_size, `${name}: cloud data does not match width x point_step`);
}
const cam = t['/source/image'] ?? {};
check(
    cam.messages > 0 && cam.format === 'jpeg', `camera: ${cam.messages} messages (${cam.format})`);
check(cam.width === 640 && cam.height === 360, `camera: ${cam.width}x${cam.height}, not 640x360`);
check((t[`/${p}gate/key_image`] ?? {}).width === 640, 'key images');
check((t[`/${p}matching.matcher/matches`] ?? {}).messages > 0, 'matches drawn');
for (const c of [`/${p}triangulator/cloud`, `/${p}map/map`]) {
  const v = t[c] ?? {};
  check(
      v.max_points > 0 && v.frame === 'world' && v.fields === 'x,y,z',
      `${c}: ${JSON.stringify(v)}`);
}
const frames = (t['/tf'] ?? {}).frames ?? {};
check(
    frames[`${p}pose/pose`] === 'world',
    `estimated pose not a transform to world: ${JSON.stringify(frames)}`);
check(frames['source/ground_truth'] === 'world', 'true pose not a transform to world');
check(((t[`/${p}pose/pose/path`] ?? {}).max_poses ?? 0) > 1, 'no path');
check(((t['/controller/state'] ?? {}).messages ?? 0) > 0, 'no controller log line');
if (kind === 'live') {
  check(s.serverInfo && s.serverInfo.capabilities.includes('time'), 'serverInfo');
  check(s.times > 0, 'no time messages');
  check(((t['/dfg/metrics'] ?? {}).nodes ?? []).includes('controller'), 'metrics');
  check(s.statuses.length === 0, `status messages: ${JSON.stringify(s.statuses)}`);
} else {
  check(s.profile === 'ros2', `profile ${s.profile}`);
}
if (failures) process.exit(1);
console.log(`ok: ${Object.keys(t).length} topics`);
