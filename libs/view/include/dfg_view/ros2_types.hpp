#pragma once
// The ROS 2 messages the view sends, each as its message definition (the schema a Foxglove or
// Lichtblick client parses, encoding "ros2msg": the type's own .msg text, then each type it uses
// after a line of '=' and "MSG: pkg/Type") and a function writing its CDR bytes. The two stand
// side by side in ros2_types.cpp so that a change to one is seen beside the other; the view's
// interop test decodes every type with Foxglove's deserializer from the schema text.
//
// Types Foxglove displays natively: sensor_msgs/msg/CompressedImage (Image panel),
// sensor_msgs/msg/PointCloud2, geometry_msgs/msg/PoseStamped, tf2_msgs/msg/TFMessage and
// nav_msgs/msg/Path (3D panel), rcl_interfaces/msg/Log (Log panel). Numbers for the Plot panel:
// std_msgs/msg/Float64, geometry_msgs/msg/Twist and two dfg_msgs types; the collision check as
// visualization_msgs/msg/MarkerArray.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "dfg/executor.hpp"
#include "dfg/time.hpp"
#include "dfg_msg/control.hpp"
#include "dfg_msg/geometry.hpp"

namespace dfg::view {

struct Schema {
  std::string name;  ///< "sensor_msgs/msg/CompressedImage"
  std::string text;  ///< the ros2msg definition
};

namespace ros2 {

const Schema& compressed_image_schema();
const Schema& point_cloud2_schema();
const Schema& pose_stamped_schema();
const Schema& tf_message_schema();
const Schema& path_schema();
const Schema& log_schema();
const Schema& float64_schema();
const Schema& twist_schema();
const Schema& ground_truth_schema();
const Schema& metrics_schema();
const Schema& marker_array_schema();

/// A pose in a frame: the camera centre and its orientation (row-major rotation).
struct StampedPose {
  Nanos stamp = 0;
  msg::Transform T;
};

/// rcl_interfaces/msg/Log levels.
enum class LogLevel : std::uint8_t { kDebug = 10, kInfo = 20, kWarn = 30, kError = 40 };

std::vector<std::uint8_t> compressed_image(Nanos stamp, std::string_view frame,
                                           std::string_view format,
                                           const std::vector<std::uint8_t>& data);
/// PointCloud2 of `n` points, FLOAT32 fields `names` (x, y, z first) packed in `values`
/// (n * names.size() floats, point by point), height 1, dense.
std::vector<std::uint8_t> point_cloud2(Nanos stamp, std::string_view frame,
                                       const std::vector<std::string>& names, const float* values,
                                       std::size_t n);
std::vector<std::uint8_t> pose_stamped(Nanos stamp, std::string_view frame,
                                       const msg::Transform& T);
/// One transform: `parent` to `child` (the child's pose in the parent frame).
std::vector<std::uint8_t> tf_message(Nanos stamp, std::string_view parent, std::string_view child,
                                     const msg::Transform& T);
std::vector<std::uint8_t> path(Nanos stamp, std::string_view frame,
                               const std::vector<StampedPose>& poses);
std::vector<std::uint8_t> log(Nanos stamp, LogLevel level, std::string_view name,
                              std::string_view text);
std::vector<std::uint8_t> float64(double value);
std::vector<std::uint8_t> twist(const msg::VelocityCommand& cmd);
std::vector<std::uint8_t> ground_truth(const msg::GroundTruthState& s);
std::vector<std::uint8_t> metrics(Nanos stamp, const std::vector<NodeMetrics>& nodes);

/// One visualization_msgs/msg/Marker of a MarkerArray.
struct Marker {
  enum Type : std::int32_t { kCube = 1, kSphere = 2, kCylinder = 3 };
  enum Action : std::int32_t { kAdd = 0, kDelete = 2 };
  std::string ns;
  std::int32_t id = 0, type = kCube, action = kAdd;
  msg::Vec3 position;
  msg::Transform orientation;  ///< only R is used
  msg::Vec3 scale{1, 1, 1};
  float r = 1, g = 1, b = 1, a = 1;
};
std::vector<std::uint8_t> marker_array(Nanos stamp, std::string_view frame,
                                       const std::vector<Marker>& markers);

}  // namespace ros2
}  // namespace dfg::view
