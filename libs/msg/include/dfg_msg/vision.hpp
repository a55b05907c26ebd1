#pragma once
// Messages of the vision chain (thesis chapter 4): key images, features, matches, the refined
// relative pose and the triangulated point cloud.
#include <cmath>
#include <cstdint>
#include <memory>
#include <string_view>
#include <vector>

#include "dfg/message.hpp"
#include "dfg_msg/geometry.hpp"
#include "dfg_msg/image.hpp"
#include "dfg_msg/pose.hpp"

namespace dfg::msg {

/// A key image (thesis 4.1): the undistorted frame (its camera model has no distortion), the
/// camera pose at its stamp, and its running index.
struct KeyImage : Message {
  static constexpr std::string_view kTypeName = "dfg.msg.KeyImage";
  std::uint64_t index = 0;
  Image image;
  Pose pose;
};

struct Keypoint {
  float x = 0, y = 0;  ///< pixel position in the undistorted key image
  float size = 0, angle = 0, response = 0;
  std::int32_t octave = 0;
};

/// Keypoints and descriptors of one key image: row i of the descriptor matrix belongs to
/// keypoint i. Float descriptors (SIFT) use `descriptors_f32`, binary ones (ORB, AKAZE)
/// `descriptors_u8`.
struct Features : Message {
  static constexpr std::string_view kTypeName = "dfg.msg.Features";
  enum class DescriptorType : std::uint8_t { kFloat32 = 0, kBinary = 1 };
  DescriptorType descriptor_type = DescriptorType::kFloat32;
  std::int32_t descriptor_size = 0;  ///< floats per row (kFloat32) or bytes per row (kBinary)
  std::vector<Keypoint> keypoints;
  std::vector<float> descriptors_f32;
  std::vector<std::uint8_t> descriptors_u8;
  std::shared_ptr<const KeyImage> key_image;
};

struct Match {
  std::int32_t first = 0;   ///< keypoint index in the earlier key image
  std::int32_t second = 0;  ///< keypoint index in the later key image
  float distance = 0;
};

/// Matches between two consecutive key images (thesis 4.2.1).
struct Matches : Message {
  static constexpr std::string_view kTypeName = "dfg.msg.Matches";
  std::vector<Match> matches;
  std::shared_ptr<const Features> first, second;
};

/// The refined pose of the second camera (thesis 4.2.2): P2' from the essential matrix, with
/// the translation scaled to the prior's baseline. When refinement fails the prior is passed on
/// with refined = false.
struct RelativePose : Message {
  static constexpr std::string_view kTypeName = "dfg.msg.RelativePose";
  Pose first;         ///< camera pose of the earlier key image (the prior, unchanged)
  Pose second;        ///< refined pose of the later key image (or the prior when !refined)
  Pose second_prior;  ///< the IMU prior of the later key image
  bool refined = false;
  std::int32_t inliers = 0;
  std::vector<std::uint8_t> inlier_mask;  ///< per entry of matches->matches
  std::shared_ptr<const Matches> matches;
};

/// 3D points in the world frame and the camera centres they were seen from (thesis 4.2.3, 5.1).
///
/// Two ways to say which centre saw which point: with `origin_index` empty every point was seen
/// from every centre (the triangulator's two views: the map casts a ray from each); otherwise
/// `origin_index[i]` names the one centre point i was seen from (the depth filter: a point is
/// measured in the reference frame its seed was born in; the map casts one ray). `range_sigmas`,
/// when not empty, holds per point the standard deviation (m) of its distance along that ray.
struct PointCloud : Message {
  static constexpr std::string_view kTypeName = "dfg.msg.PointCloud";
  std::vector<Point3f> points;
  std::vector<Vec3> origins;
  std::vector<std::uint32_t> origin_index;  ///< empty, or one per point: an index into origins
  std::vector<float> range_sigmas;          ///< empty (not known), or one per point (m)
  std::string frame_id = "world";

  /// Why the per-point fields disagree with the points, or nullptr when they agree: sizes (0 or
  /// one per point), indices within `origins`, sigmas finite and not negative. Kept here so that
  /// the codec and every consumer apply the same rule.
  const char* inconsistency() const {
    if (!origin_index.empty() && origin_index.size() != points.size())
      return "origin_index has not one entry per point";
    for (const std::uint32_t k : origin_index)
      if (k >= origins.size()) return "an origin_index is beyond the origins";
    if (!range_sigmas.empty() && range_sigmas.size() != points.size())
      return "range_sigmas has not one entry per point";
    for (const float s : range_sigmas)
      if (!std::isfinite(s) || s < 0.0f) return "a range sigma is negative or not finite";
    return nullptr;
  }
};

/// A triangle mesh in the world frame (ball pivoting, thesis 4.2.3).
struct Mesh : Message {
  static constexpr std::string_view kTypeName = "dfg.msg.Mesh";
  std::vector<Point3f> vertices;
  std::vector<std::int32_t> triangles;  ///< 3 vertex indices per face
  std::vector<Vec3> origins;
};

}  // namespace dfg::msg
