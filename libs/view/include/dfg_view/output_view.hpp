#pragma once
// What the view makes of one node output: the channels it feeds (a topic and a ROS 2 schema
// each) and the conversion of a dfg message into their bytes. One object per output, because
// some conversions keep state (a pose output's path).
//
//   dfg type                 channels (topic = /node/port)
//   Image, KeyImage          /node/port     sensor_msgs/msg/CompressedImage (JPEG; depth in
//                                           metres as gray, 0-10 m)
//   Features                 /node/port     the key image with its keypoints drawn
//   Matches, RelativePose    /node/port     the later key image with each match drawn from its
//                                           keypoint in the earlier one (RelativePose: inliers
//                                           green, outliers red)
//   PointCloud, Mesh         /node/port     sensor_msgs/msg/PointCloud2 (x y z; a mesh's vertices)
//   OccupancyMap             /node/port     sensor_msgs/msg/PointCloud2, one point per occupied
//                                           cell (its centre), frame world
//   Pose                     /node/port     geometry_msgs/msg/PoseStamped
//                            /tf            tf2_msgs/msg/TFMessage world -> "node/port"
//                            /node/port/path  nav_msgs/msg/Path (a pose every path_step metres)
//   ControllerState          /node/port     rcl_interfaces/msg/Log (info / warn / error)
//   VelocityCommand          /node/port     geometry_msgs/msg/Twist
//   Scalar                   /node/port     std_msgs/msg/Float64
//   GroundTruthState         /node/port     dfg_msgs/msg/GroundTruthState
//   MapQueryResult           /node/port     visualization_msgs/msg/MarkerArray: the checked
//                                           volume (box or cylinder, red when blocked) and the
//                                           nearest hit (a sphere)
//
// Other types (Imu, Trigger, ...) have no view; make_output_view returns null.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "dfg/message.hpp"
#include "dfg_view/ros2_types.hpp"

namespace dfg::view {

struct ViewOptions {
  int jpeg_quality = 75;                 ///< 1-100, camera and key images
  double path_step = 0.05;               ///< m: a pose joins the path when it moved this far
  std::size_t path_max_poses = 4000;     ///< the oldest leave the path beyond this
  Nanos path_period = 1'000'000'000;     ///< the path is sent at most this often (it grows)
  std::size_t map_max_points = 200'000;  ///< occupied cells sent per map, at most
  std::string world_frame = "world";
};

struct ChannelSpec {
  std::string topic;
  const Schema* schema = nullptr;
};

class OutputView {
 public:
  using Wanted = std::function<bool(std::size_t channel)>;
  using Emit = std::function<void(std::size_t channel, std::vector<std::uint8_t> bytes)>;

  virtual ~OutputView() = default;
  /// The channels this output feeds; `channel` indices below refer to this list.
  const std::vector<ChannelSpec>& channels() const { return channels_; }
  /// Converts `m` for the channels `wanted` accepts, calling `emit` for each message produced.
  /// Throws std::runtime_error for a message it cannot convert (bad map bytes, an image that
  /// does not fit its size): the caller counts it.
  virtual void convert(const Message& m, const Wanted& wanted, const Emit& emit) = 0;

 protected:
  std::vector<ChannelSpec> channels_;
};

/// The view of node/port of dfg type `type`, or nullptr when the type has none.
std::unique_ptr<OutputView> make_output_view(std::string_view type, const std::string& node,
                                             const std::string& port, const ViewOptions& options);

}  // namespace dfg::view
