// What the view's tests read from a decoded message, shared by the live client (view_client.js)
// and the recording reader (view_mcap.js); check.js then checks either summary.
'use strict';

// Width and height from a JPEG's start-of-frame marker.
function jpegSize(data) {
  if (data[0] !== 0xff || data[1] !== 0xd8) return null;
  let i = 2;
  while (i + 9 < data.length) {
    if (data[i] !== 0xff) return null;
    const marker = data[i + 1];
    const len = (data[i + 2] << 8) | data[i + 3];
    if (marker >= 0xc0 && marker <= 0xc3)
      return {height: (data[i + 5] << 8) | data[i + 6], width: (data[i + 7] << 8) | data[i + 8]};
    i += 2 + len;
  }
  return null;
}

function note(topics, topic, schemaName, msg) {
  const t = (topics[topic] ??= {schema: schemaName, messages: 0});
  t.messages++;
  switch (schemaName) {
    case 'sensor_msgs/msg/CompressedImage': {
      t.format = msg.format;
      const size = jpegSize(msg.data);
      if (size)
        Object.assign(t, size);
      else
        t.bad_jpeg = (t.bad_jpeg ?? 0) + 1;
      break;
    }
    case 'sensor_msgs/msg/PointCloud2':
      t.max_points = Math.max(t.max_points ?? 0, msg.width * msg.height);
      t.fields = msg.fields.map((f) => f.name).join(',');
      t.frame = msg.header.frame_id;
      if (msg.data.length !== msg.width * msg.height * msg.point_step) t.bad_size = true;
      break;
    case 'tf2_msgs/msg/TFMessage':
      t.frames ??= {};
      for (const tr of msg.transforms) t.frames[tr.child_frame_id] = tr.header.frame_id;
      break;
    case 'geometry_msgs/msg/PoseStamped':
      t.frame = msg.header.frame_id;
      t.last = msg.pose.position;
      break;
    case 'nav_msgs/msg/Path':
      t.max_poses = Math.max(t.max_poses ?? 0, msg.poses.length);
      break;
    case 'rcl_interfaces/msg/Log':
      t.last = `${msg.level} ${msg.name}: ${msg.msg}`;
      break;
    case 'dfg_msgs/msg/Metrics':
      t.nodes = msg.nodes.map((n) => n.id);
      break;
    default:
      t.last = msg;
  }
}

module.exports = {
  jpegSize,
  note
};
