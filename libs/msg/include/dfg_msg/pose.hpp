#pragma once
#include <array>
#include <string>
#include <string_view>

#include "dfg/message.hpp"
#include "dfg_msg/geometry.hpp"

namespace dfg::msg {

/// The camera's pose in the world frame W (see Transform): X_w = T.R * X_c + T.t.
struct Pose : Message {
  static constexpr std::string_view kTypeName = "dfg.msg.Pose";
  Transform T;
  bool has_covariance = false;
  std::array<double, 36> covariance{};  ///< row-major 6x6 over (x y z rx ry rz), if known
  std::string frame_id = "world";
};

}  // namespace dfg::msg
