#include "dfg_view/ros2_types.hpp"

#include <numeric>

#include "dfg_geometry/quat.hpp"
#include "dfg_view/cdr_writer.hpp"

namespace dfg::view::ros2 {

namespace {

// The dependencies' definitions, appended after the type's own text as rosbag2 and Foxglove
// write them.
const char* const kSeparator =
    "================================================================================\n";

std::string with(std::string own, std::initializer_list<const char*> deps) {
  for (const char* d : deps) own += std::string(kSeparator) + d;
  return own;
}

const char* const kTime = "MSG: builtin_interfaces/Time\nint32 sec\nuint32 nanosec\n";
const char* const kHeader =
    "MSG: std_msgs/Header\nbuiltin_interfaces/Time stamp\nstring frame_id\n";
const char* const kPoint = "MSG: geometry_msgs/Point\nfloat64 x\nfloat64 y\nfloat64 z\n";
const char* const kVector3 = "MSG: geometry_msgs/Vector3\nfloat64 x\nfloat64 y\nfloat64 z\n";
const char* const kQuaternion =
    "MSG: geometry_msgs/Quaternion\nfloat64 x\nfloat64 y\nfloat64 z\nfloat64 w\n";
const char* const kPose = "MSG: geometry_msgs/Pose\nPoint position\nQuaternion orientation\n";
const char* const kPoseStamped =
    "MSG: geometry_msgs/PoseStamped\nstd_msgs/Header header\nPose pose\n";
const char* const kTransform =
    "MSG: geometry_msgs/Transform\nVector3 translation\nQuaternion rotation\n";
const char* const kTransformStamped =
    "MSG: geometry_msgs/TransformStamped\nstd_msgs/Header header\nstring child_frame_id\n"
    "Transform transform\n";
const char* const kPointField =
    "MSG: sensor_msgs/PointField\nuint8 INT8    = 1\nuint8 UINT8   = 2\nuint8 INT16   = 3\n"
    "uint8 UINT16  = 4\nuint8 INT32   = 5\nuint8 UINT32  = 6\nuint8 FLOAT32 = 7\n"
    "uint8 FLOAT64 = 8\nstring name\nuint32 offset\nuint8 datatype\nuint32 count\n";
const char* const kNodeMetrics =
    "MSG: dfg_msgs/NodeMetrics\nstring id\nstring type\nint64 callbacks\nint64 errors\n"
    "float64 p50_ms\nfloat64 p99_ms\nfloat64 max_ms\nint64 received\nint64 dropped\n"
    "int64 published\nstring[] counter_names\nint64[] counter_values\n";

// ROS 2 Foxy's Marker (without Humble's texture and mesh-file fields, which the view never
// fills): a client reads the fields this definition names.
const char* const kMarker =
    "MSG: visualization_msgs/Marker\nint32 ARROW=0\nint32 CUBE=1\nint32 SPHERE=2\n"
    "int32 CYLINDER=3\nint32 ADD=0\nint32 DELETE=2\nint32 DELETEALL=3\n"
    "std_msgs/Header header\nstring ns\nint32 id\nint32 type\nint32 action\n"
    "geometry_msgs/Pose pose\ngeometry_msgs/Vector3 scale\nstd_msgs/ColorRGBA color\n"
    "builtin_interfaces/Duration lifetime\nbool frame_locked\ngeometry_msgs/Point[] points\n"
    "std_msgs/ColorRGBA[] colors\nstring text\nstring mesh_resource\n"
    "bool mesh_use_embedded_materials\n";
const char* const kColor = "MSG: std_msgs/ColorRGBA\nfloat32 r\nfloat32 g\nfloat32 b\nfloat32 a\n";
const char* const kDuration = "MSG: builtin_interfaces/Duration\nint32 sec\nuint32 nanosec\n";

void header(CdrWriter& w, Nanos stamp, std::string_view frame) {
  w.time(stamp);
  w.string(frame);
}

void point(CdrWriter& w, const msg::Vec3& p) {
  w.f64(p.x);
  w.f64(p.y);
  w.f64(p.z);
}

void quaternion(CdrWriter& w, const msg::Transform& T) {
  geometry::Mat3 R;
  for (int i = 0; i < 9; ++i) R.m[i] = T.R[static_cast<std::size_t>(i)];
  const geometry::Quat q = geometry::to_quat(R);
  w.f64(q.x);
  w.f64(q.y);
  w.f64(q.z);
  w.f64(q.w);
}

double ms(Nanos n) { return static_cast<double>(n) / 1e6; }

}  // namespace

const Schema& compressed_image_schema() {
  static const Schema s{
      "sensor_msgs/msg/CompressedImage",
      with("std_msgs/Header header\nstring format\nuint8[] data\n", {kHeader, kTime})};
  return s;
}
std::vector<std::uint8_t> compressed_image(Nanos stamp, std::string_view frame,
                                           std::string_view format,
                                           const std::vector<std::uint8_t>& data) {
  CdrWriter w;
  header(w, stamp, frame);
  w.string(format);
  w.bytes(data.data(), data.size());
  return w.take();
}

const Schema& point_cloud2_schema() {
  static const Schema s{
      "sensor_msgs/msg/PointCloud2",
      with("std_msgs/Header header\nuint32 height\nuint32 width\nPointField[] fields\n"
           "bool is_bigendian\nuint32 point_step\nuint32 row_step\nuint8[] data\nbool is_dense\n",
           {kHeader, kTime, kPointField})};
  return s;
}
std::vector<std::uint8_t> point_cloud2(Nanos stamp, std::string_view frame,
                                       const std::vector<std::string>& names, const float* values,
                                       std::size_t n) {
  constexpr std::uint8_t kFloat32 = 7;
  CdrWriter w;
  header(w, stamp, frame);
  w.u32(1);
  w.u32(static_cast<std::uint32_t>(n));
  w.count(names.size());
  for (std::size_t k = 0; k < names.size(); ++k) {
    w.string(names[k]);
    w.u32(static_cast<std::uint32_t>(4 * k));
    w.u8(kFloat32);
    w.u32(1);
  }
  w.boolean(false);
  const auto step = static_cast<std::uint32_t>(4 * names.size());
  w.u32(step);
  w.u32(static_cast<std::uint32_t>(step * n));
  w.count(step * n);
  w.raw(values, step * n, 1);
  w.boolean(true);
  return w.take();
}

const Schema& pose_stamped_schema() {
  static const Schema s{
      "geometry_msgs/msg/PoseStamped",
      with("std_msgs/Header header\nPose pose\n", {kHeader, kTime, kPose, kPoint, kQuaternion})};
  return s;
}
std::vector<std::uint8_t> pose_stamped(Nanos stamp, std::string_view frame,
                                       const msg::Transform& T) {
  CdrWriter w;
  header(w, stamp, frame);
  point(w, T.t);
  quaternion(w, T);
  return w.take();
}

const Schema& tf_message_schema() {
  static const Schema s{
      "tf2_msgs/msg/TFMessage",
      with("geometry_msgs/TransformStamped[] transforms\n",
           {kTransformStamped, kHeader, kTime, kTransform, kVector3, kQuaternion})};
  return s;
}
std::vector<std::uint8_t> tf_message(Nanos stamp, std::string_view parent, std::string_view child,
                                     const msg::Transform& T) {
  CdrWriter w;
  w.count(1);
  header(w, stamp, parent);
  w.string(child);
  point(w, T.t);
  quaternion(w, T);
  return w.take();
}

const Schema& path_schema() {
  static const Schema s{"nav_msgs/msg/Path",
                        with("std_msgs/Header header\ngeometry_msgs/PoseStamped[] poses\n",
                             {kHeader, kTime, kPoseStamped, kPose, kPoint, kQuaternion})};
  return s;
}
std::vector<std::uint8_t> path(Nanos stamp, std::string_view frame,
                               const std::vector<StampedPose>& poses) {
  CdrWriter w;
  header(w, stamp, frame);
  w.count(poses.size());
  for (const auto& p : poses) {
    header(w, p.stamp, frame);
    point(w, p.T.t);
    quaternion(w, p.T);
  }
  return w.take();
}

const Schema& log_schema() {
  static const Schema s{
      "rcl_interfaces/msg/Log",
      with("uint8 DEBUG=10\nuint8 INFO=20\nuint8 WARN=30\nuint8 ERROR=40\nuint8 FATAL=50\n"
           "builtin_interfaces/Time stamp\nuint8 level\nstring name\nstring msg\nstring file\n"
           "string function\nuint32 line\n",
           {kTime})};
  return s;
}
std::vector<std::uint8_t> log(Nanos stamp, LogLevel level, std::string_view name,
                              std::string_view text) {
  CdrWriter w;
  w.time(stamp);
  w.u8(static_cast<std::uint8_t>(level));
  w.string(name);
  w.string(text);
  w.string("");
  w.string("");
  w.u32(0);
  return w.take();
}

const Schema& float64_schema() {
  static const Schema s{"std_msgs/msg/Float64", "float64 data\n"};
  return s;
}
std::vector<std::uint8_t> float64(double value) {
  CdrWriter w;
  w.f64(value);
  return w.take();
}

const Schema& twist_schema() {
  static const Schema s{"geometry_msgs/msg/Twist",
                        with("Vector3 linear\nVector3 angular\n", {kVector3})};
  return s;
}
std::vector<std::uint8_t> twist(const msg::VelocityCommand& cmd) {
  // Q's x front, y left, z up is ROS's base_link convention; a hover is zero velocity.
  CdrWriter w;
  const bool h = cmd.hover;
  w.f64(h ? 0 : cmd.vx);
  w.f64(h ? 0 : cmd.vy);
  w.f64(h ? 0 : cmd.vz);
  w.f64(0);
  w.f64(0);
  w.f64(h ? 0 : cmd.yaw_rate);
  return w.take();
}

const Schema& ground_truth_schema() {
  static const Schema s{
      "dfg_msgs/msg/GroundTruthState",
      with("builtin_interfaces/Time stamp\nbool collided\nstring obstacle\n"
           "float64 nearest_distance\nstring nearest_obstacle\ngeometry_msgs/Point position\n",
           {kTime, kPoint})};
  return s;
}
std::vector<std::uint8_t> ground_truth(const msg::GroundTruthState& s) {
  CdrWriter w;
  w.time(s.stamp);
  w.boolean(s.collided);
  w.string(s.obstacle);
  w.f64(s.nearest_distance);
  w.string(s.nearest_obstacle);
  point(w, s.position_world);
  return w.take();
}

const Schema& metrics_schema() {
  static const Schema s{
      "dfg_msgs/msg/Metrics",
      with("builtin_interfaces/Time stamp\nNodeMetrics[] nodes\n", {kTime, kNodeMetrics})};
  return s;
}
std::vector<std::uint8_t> metrics(Nanos stamp, const std::vector<NodeMetrics>& nodes) {
  CdrWriter w;
  w.time(stamp);
  w.count(nodes.size());
  for (const auto& n : nodes) {
    w.string(n.id);
    w.string(n.type);
    w.i64(n.callbacks);
    w.i64(n.errors);
    w.f64(ms(n.p50));
    w.f64(ms(n.p99));
    w.f64(ms(n.max));
    std::int64_t received = 0, dropped = 0, published = 0;
    for (const auto& p : n.inputs) {
      received += p.received;
      dropped += p.dropped;
    }
    for (const auto& p : n.outputs) published += p.published;
    w.i64(received);
    w.i64(dropped);
    w.i64(published);
    w.count(n.counters.size());
    for (const auto& [name, v] : n.counters) w.string(name);
    w.count(n.counters.size());
    for (const auto& [name, v] : n.counters) w.i64(v);
  }
  return w.take();
}

const Schema& marker_array_schema() {
  static const Schema s{
      "visualization_msgs/msg/MarkerArray",
      with("visualization_msgs/Marker[] markers\n",
           {kMarker, kHeader, kTime, kPose, kPoint, kQuaternion, kVector3, kColor, kDuration})};
  return s;
}
std::vector<std::uint8_t> marker_array(Nanos stamp, std::string_view frame,
                                       const std::vector<Marker>& markers) {
  CdrWriter w;
  w.count(markers.size());
  for (const auto& m : markers) {
    header(w, stamp, frame);
    w.string(m.ns);
    w.i32(m.id);
    w.i32(m.type);
    w.i32(m.action);
    point(w, m.position);
    quaternion(w, m.orientation);
    point(w, m.scale);
    w.f32(m.r);
    w.f32(m.g);
    w.f32(m.b);
    w.f32(m.a);
    w.i32(0);  // lifetime 0: until replaced
    w.u32(0);
    w.boolean(false);
    w.count(0);  // points
    w.count(0);  // colors
    w.string("");
    w.string("");
    w.boolean(false);
  }
  return w.take();
}

}  // namespace dfg::view::ros2
