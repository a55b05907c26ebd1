// Checks a summary of view_client.js or view_mcap.js: every schema parsed and every message
// decoded by Foxglove's deserializer; the camera a 640x360 JPEG; clouds and the map with points
// in frame world; the estimated and the true pose as transforms to world; the path, the
// controller's log lines and (live) the metrics. The points come from the pipeline the graph has:
// the thesis chain's matches and triangulated clouds, or (where there is one) the depth filter's
// cloud. With LAYOUT: every topic that the layout's panels show is one of the summary's, but for
// those of the other pipeline (the layout shows both) and, in a recording, the live metrics.
//   node check.js SUMMARY.json live|recording [LAYOUT.json]
'use strict';
const fs = require('fs');
const [file, kind, layoutFile] = process.argv.slice(2);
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
const thesisChain = [
  `/${p}matching.matcher/matches`, `/${p}five_point/relative_pose`, `/${p}triangulator/cloud`,
  `/${p}bpa/dense_cloud`, `/${p}bpa/mesh`
];
const depthFilter = [`/${p}depth/cloud`];
const dense = depthFilter[0] in t;
if (!dense) check((t[`/${p}matching.matcher/matches`] ?? {}).messages > 0, 'matches drawn');
// the depth filter's cloud carries each point's range sigma as a fourth field
const cloudFields = dense ? 'x,y,z,range_sigma' : 'x,y,z';
for (const [c, fields] of [[dense ? depthFilter[0] : `/${p}triangulator/cloud`, cloudFields],
                           [`/${p}map/map`, 'x,y,z']]) {
  const v = t[c] ?? {};
  check(
      v.max_points > 0 && v.frame === 'world' && v.fields === fields,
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
if (layoutFile) {
  const layout = JSON.parse(fs.readFileSync(layoutFile, "utf8"));
  // Lichtblick's panels stop on a recording without it when the layout is the app's default
  // (tools/view/README.md, "Checked in Lichtblick")
  check(typeof layout.playbackConfig?.speed === "number", "the layout has no playbackConfig.speed");
  const shown = [];
  // A plot path's topic: up to the first '.' after its last '/' (topics have dots, fields too).
  const topicOf = (path) => {
    const slash = path.lastIndexOf("/", path.indexOf("{") >= 0 ? path.indexOf("{") : path.length);
    const dot = path.indexOf(".", slash);
    return dot < 0 ? path : path.slice(0, dot);
  };
  for (const [id, cfg] of Object.entries(layout.configById)) {
    if (cfg.imageMode?.imageTopic) shown.push(cfg.imageMode.imageTopic);
    if (cfg.topicToRender) shown.push(cfg.topicToRender);
    for (const t of Object.keys(cfg.topics ?? {})) shown.push(t);
    for (const p of cfg.paths ?? []) shown.push(topicOf(p.value));
    if (cfg.followTf) check(frames[cfg.followTf] === "world", `${id}: followTf ${cfg.followTf} is no frame`);
  }
  check(shown.length > 10, `the layout shows ${shown.length} topics`);
  // the other pipeline's topics, and in a recording the live view's metrics
  const other = (dense ? thesisChain : depthFilter).concat(kind === 'live' ? [] : ['/dfg/metrics']);
  for (const t of shown)
    check(t in s.topics || other.includes(t), `the layout shows ${t}, which the view does not have`);
}
if (failures) process.exit(1);
console.log(`ok: ${Object.keys(t).length} topics`);
