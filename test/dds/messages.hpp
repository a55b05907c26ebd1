#pragma once
// Messages of every type, made from a number (so that two processes agree on what sample i must
// hold), and field-by-field comparison. Sample i has empty sequences when i % 3 == 0, small ones
// when i % 3 == 1 and, with `large`, large ones when i % 3 == 2 (a 640x480 colour image, 100k
// points, 2000 SIFT keypoints, ...).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "dfg_msg/control.hpp"
#include "dfg_msg/image.hpp"
#include "dfg_msg/imu.hpp"
#include "dfg_msg/map.hpp"
#include "dfg_msg/pose.hpp"
#include "dfg_msg/scalar.hpp"
#include "dfg_msg/vision.hpp"

// Equality of the message building blocks that do not have one (found by ADL).
namespace dfg::msg {
inline bool operator==(const CameraModel& a, const CameraModel& b) {
  return a.width == b.width && a.height == b.height && a.fx == b.fx && a.fy == b.fy &&
         a.cx == b.cx && a.cy == b.cy && a.k1 == b.k1 && a.k2 == b.k2 && a.p1 == b.p1 &&
         a.p2 == b.p2 && a.k3 == b.k3;
}
inline bool operator==(const Keypoint& a, const Keypoint& b) {
  return a.x == b.x && a.y == b.y && a.size == b.size && a.angle == b.angle &&
         a.response == b.response && a.octave == b.octave;
}
inline bool operator==(const Match& a, const Match& b) {
  return a.first == b.first && a.second == b.second && a.distance == b.distance;
}

}  // namespace dfg::msg

namespace dfg::testmsg {

using namespace dfg::msg;

/// A deterministic value in [-100, 100) from (i, k).
inline double val(std::uint64_t i, std::uint64_t k) {
  std::uint64_t x = i * 0x9E3779B97F4A7C15ull + k * 0xC2B2AE3D27D4EB4Full + 0x165667B19E3779F9ull;
  x ^= x >> 31;
  x *= 0xBF58476D1CE4E5B9ull;
  x ^= x >> 29;
  return static_cast<double>(x % 2000000) / 10000.0 - 100.0;
}
inline std::size_t count(std::uint64_t i, std::size_t small, std::size_t large, bool big) {
  return i % 3 == 0 ? 0 : (i % 3 == 2 && big) ? large : small;
}
inline void head(Message& m, std::uint64_t i) {
  m.stamp = static_cast<Nanos>(i) * 1'000'000 + 17;
  m.seq = i;
}
inline Vec3 vec(std::uint64_t i, std::uint64_t k) {
  return {val(i, k), val(i, k + 1), val(i, k + 2)};
}
inline Transform transform(std::uint64_t i, std::uint64_t k) {
  Transform t;
  double a = val(i, k) / 50;  // a rotation about an axis, so that R is a rotation
  double c = std::cos(a), s = std::sin(a);
  t.R = {c, -s, 0, s, c, 0, 0, 0, 1};
  t.t = vec(i, k + 1);
  return t;
}

inline Scalar make_scalar(std::uint64_t i) {
  Scalar m;
  head(m, i);
  m.value = val(i, 1);
  return m;
}

inline Image make_image(std::uint64_t i, bool big) {
  Image m;
  head(m, i);
  m.frame_id = "camera" + std::to_string(i % 5);
  std::size_t n = count(i, 1, 2, big);
  if (n) {
    m.encoding = n == 1 ? Image::Encoding::kGray8 : Image::Encoding::kBgr8;
    m.width = n == 1 ? 64 : 640;
    m.height = n == 1 ? 36 : 480;
    m.step =
        m.width * Image::channels(m.encoding) + (n == 1 ? 8 : 0);  // padded rows in the small one
    m.data.resize(static_cast<std::size_t>(m.step) * m.height);
    for (std::size_t k = 0; k < m.data.size(); ++k)
      m.data[k] = static_cast<std::uint8_t>((k * 31 + i) & 0xff);
  }
  m.camera = {m.width, m.height, 500 + val(i, 2), 501,    320.5, 240.25,
              -0.1,    0.01,     0.001,           -0.002, 0.0001};
  return m;
}

inline Imu make_imu(std::uint64_t i) {
  Imu m;
  head(m, i);
  m.kind = i % 2 ? Imu::Kind::kRaw : Imu::Kind::kNavdata;
  m.rot_x = val(i, 1) / 100;
  m.rot_y = val(i, 2) / 100;
  m.rot_z = val(i, 3) / 100;
  m.v_x = val(i, 4);
  m.v_y = val(i, 5);
  m.v_z = val(i, 6);
  m.gyro = vec(i, 7);
  m.accel = vec(i, 10);
  m.imu_to_camera = transform(i, 13);
  return m;
}

inline Pose make_pose(std::uint64_t i, std::uint64_t k = 0) {
  Pose m;
  head(m, i);
  m.T = transform(i, 20 + k);
  m.has_covariance = (i + k) % 2 == 1;
  if (m.has_covariance)
    for (std::size_t j = 0; j < 36; ++j) m.covariance[j] = val(i, 100 + j + k);
  m.frame_id = "world";
  return m;
}

inline KeyImage make_key_image(std::uint64_t i, bool big) {
  KeyImage m;
  head(m, i);
  m.index = i * 7;
  m.image = make_image(i, big);
  m.pose = make_pose(i);
  return m;
}

inline Features make_features(std::uint64_t i, bool big, bool with_image = true) {
  Features m;
  head(m, i);
  std::size_t n = count(i, 10, 2000, big);
  m.descriptor_type =
      i % 4 == 1 ? Features::DescriptorType::kBinary : Features::DescriptorType::kFloat32;
  m.descriptor_size = m.descriptor_type == Features::DescriptorType::kFloat32 ? 128 : 32;
  for (std::size_t k = 0; k < n; ++k)
    m.keypoints.push_back({static_cast<float>(val(i, k) + 100),
                           static_cast<float>(val(i, k + 1) + 100), 3.5f,
                           static_cast<float>(val(i, k + 2)), 0.01f * static_cast<float>(k),
                           static_cast<std::int32_t>(k % 5)});
  std::size_t values = n * static_cast<std::size_t>(m.descriptor_size);
  if (m.descriptor_type == Features::DescriptorType::kFloat32) {
    m.descriptors_f32.resize(values);
    for (std::size_t k = 0; k < values; ++k)
      m.descriptors_f32[k] = static_cast<float>((k * 13 + i) % 97) / 97.0f;
  } else {
    m.descriptors_u8.resize(values);
    for (std::size_t k = 0; k < values; ++k)
      m.descriptors_u8[k] = static_cast<std::uint8_t>(k * 7 + i);
  }
  if (with_image && i % 3 != 0) m.key_image = std::make_shared<KeyImage>(make_key_image(i, big));
  return m;
}

inline Matches make_matches(std::uint64_t i, bool big) {
  Matches m;
  head(m, i);
  if (i % 3 != 0) {
    m.first = std::make_shared<Features>(make_features(i + 3, big));  // same size class as i
    m.second = std::make_shared<Features>(make_features(i, big, /*with_image=*/false));
    std::size_t n = std::min(m.first->keypoints.size(), m.second->keypoints.size());
    for (std::size_t k = 0; k < n; k += 2)
      m.matches.push_back({static_cast<std::int32_t>(k), static_cast<std::int32_t>(n - 1 - k),
                           static_cast<float>(k) * 0.5f});
  }
  return m;
}

inline RelativePose make_relative_pose(std::uint64_t i, bool big) {
  RelativePose m;
  head(m, i);
  m.first = make_pose(i, 1);
  m.second = make_pose(i, 2);
  m.second_prior = make_pose(i, 3);
  m.refined = i % 2 == 0;
  if (i % 3 != 0) {
    m.matches = std::make_shared<Matches>(make_matches(i, big));
    for (std::size_t k = 0; k < m.matches->matches.size(); ++k)
      m.inlier_mask.push_back(k % 3 ? 1 : 0);
  }
  m.inliers = static_cast<std::int32_t>(std::count(m.inlier_mask.begin(), m.inlier_mask.end(), 1));
  return m;
}

inline PointCloud make_point_cloud(std::uint64_t i, bool big) {
  PointCloud m;
  head(m, i);
  std::size_t n = count(i, 50, 100000, big);
  for (std::size_t k = 0; k < n; ++k)
    m.points.push_back({static_cast<float>(val(i, 3 * k)), static_cast<float>(val(i, 3 * k + 1)),
                        static_cast<float>(val(i, 3 * k + 2))});
  if (n) m.origins = {vec(i, 1), vec(i, 4)};
  if (n && i % 2) {  // the depth filter's form: one centre per point and its range sigma
    for (std::size_t k = 0; k < n; ++k) {
      m.origin_index.push_back(static_cast<std::uint32_t>(k % 2));
      m.range_sigmas.push_back(static_cast<float>(0.01 * static_cast<double>(k % 7)));
    }
  }
  m.frame_id = "world";
  return m;
}

inline Mesh make_mesh(std::uint64_t i, bool big) {
  Mesh m;
  head(m, i);
  std::size_t n = count(i, 12, 30000, big);
  for (std::size_t k = 0; k < n; ++k)
    m.vertices.push_back({static_cast<float>(k), static_cast<float>(val(i, k)), 1.0f});
  for (std::size_t k = 0; k + 2 < n; k += 3)
    for (std::size_t j = 0; j < 3; ++j) m.triangles.push_back(static_cast<std::int32_t>(k + j));
  if (n) m.origins = {vec(i, 2)};
  return m;
}

inline MapQuery make_map_query(std::uint64_t i) {
  MapQuery m;
  head(m, i);
  m.alpha = val(i, 1) / 100;
  m.beta = val(i, 2) / 100;
  m.d_crit = 2 + val(i, 3) / 100;
  m.width = 1.0;
  m.height = 0.5;
  m.unknown_is_unsafe = i % 2 == 1;
  m.mode = i % 3 == 1 ? MapQuery::Mode::kCorridor : MapQuery::Mode::kRectangle;
  m.radius = 0.3 + val(i, 4) / 1000;
  m.unknown_from = val(i, 5) / 100;
  m.min_cells = static_cast<std::int32_t>(1 + i % 4);
  return m;
}

inline MapQueryResult make_map_query_result(std::uint64_t i) {
  MapQueryResult m;
  head(m, i);
  m.rays = 50;
  m.hits = static_cast<std::int32_t>(i % 51);
  m.unknown = static_cast<std::int32_t>((i * 3) % 51);
  m.hit_rate = m.hits / 50.0;
  m.median_distance = m.hits ? 1.25 + val(i, 1) / 1000 : 0;
  m.unknown_rate = m.unknown / 50.0;
  m.query_stamp = m.stamp - 5;
  m.map_stamp = m.stamp - 1000;
  m.map_age = m.query_stamp - m.map_stamp;
  m.map_empty = i % 7 == 0;
  m.cells = static_cast<std::int32_t>(700 + i % 100);
  m.occupied = static_cast<std::int32_t>(i % 13);
  m.volume.origin = {val(i, 5), -val(i, 6), 0.5};
  m.volume.direction = {0, 0, 1};
  m.volume.width_axis = {1, 0, 0};
  m.volume.length = 2.0;
  m.volume.width = 1.0 + val(i, 7) / 1000;
  m.volume.height = 0.5;
  m.volume.radius = 0.35;
  m.volume.corridor = i % 3 == 1;
  m.nearest_distance = m.occupied ? 0.5 + val(i, 2) / 1000 : 0;
  m.nearest_probability = m.occupied ? 0.7 + (i % 3) * 0.1 : 0;
  m.nearest_observations = static_cast<std::int32_t>(i % 5);
  m.free_distance = 0.4 + val(i, 3) / 1000;
  m.block_distance = m.occupied > 2 ? m.nearest_distance + val(i, 4) / 1000 : 0;
  return m;
}

inline VelocityCommand make_velocity_command(std::uint64_t i) {
  VelocityCommand m;
  head(m, i);
  m.vx = val(i, 1) / 50;
  m.vy = val(i, 2) / 50;
  m.vz = val(i, 3) / 50;
  m.yaw_rate = val(i, 4) / 100;
  m.hover = i % 5 == 0;
  m.action = static_cast<VelocityCommand::Action>(i % 4);
  return m;
}

inline ControllerState make_controller_state(std::uint64_t i) {
  ControllerState m;
  head(m, i);
  m.level = static_cast<ControllerState::Level>(i % 3);
  m.state = i % 3 == 0 ? "" : "evade_left";
  m.reason = std::string(i % 3 == 2 ? 300 : 12, 'r') + std::to_string(i);
  m.hit_rate = val(i, 1) / 200 + 0.5;
  return m;
}

inline Trigger make_trigger(std::uint64_t i) {
  Trigger m;
  head(m, i);
  m.reason = i % 3 == 0 ? "" : "reset " + std::to_string(i);
  return m;
}

inline GroundTruthState make_ground_truth_state(std::uint64_t i) {
  GroundTruthState m;
  head(m, i);
  m.collided = i % 4 == 0;
  m.obstacle = m.collided ? "pylon" + std::to_string(i % 3) : "";
  m.nearest_distance = i % 5 == 0 ? INFINITY : std::abs(val(i, 1));
  m.nearest_obstacle = "pylon" + std::to_string(i % 2);
  m.position_world = vec(i, 3);
  return m;
}

inline OccupancyMap make_occupancy_map(std::uint64_t i, bool big) {
  OccupancyMap m;
  head(m, i);
  m.resolution = 0.1;
  std::size_t n = count(i, 100, 1 << 20, big);
  m.data.resize(n);
  for (std::size_t k = 0; k < n; ++k) m.data[k] = static_cast<std::uint8_t>(k ^ i);
  m.occupied_cells = static_cast<std::int64_t>(i * 3);
  m.free_cells = static_cast<std::int64_t>(i * 11);
  m.voi_center = vec(i, 1);
  m.voi_size = {5, 5, 5};
  m.clouds = i;
  m.frame_id = "world";
  return m;
}

// ---------------------------------------------------------------------------------------------
// Comparison: "" when equal, else the first difference.

#define DFG_SAME(field)                                               \
  do {                                                                \
    if (!(a.field == b.field)) return std::string(#field " differs"); \
  } while (0)

inline bool same_double(double x, double y) { return x == y || (std::isnan(x) && std::isnan(y)); }

inline std::string diff_header(const Message& a, const Message& b) {
  DFG_SAME(stamp);
  DFG_SAME(seq);
  return "";
}
inline std::string diff(const Scalar& a, const Scalar& b) {
  if (auto d = diff_header(a, b); !d.empty()) return d;
  if (!same_double(a.value, b.value)) return "value differs";
  return "";
}
inline std::string diff(const Image& a, const Image& b) {
  if (auto d = diff_header(a, b); !d.empty()) return d;
  DFG_SAME(frame_id);
  DFG_SAME(width);
  DFG_SAME(height);
  DFG_SAME(step);
  DFG_SAME(encoding);
  DFG_SAME(data);
  DFG_SAME(camera);
  return "";
}
inline std::string diff(const Imu& a, const Imu& b) {
  if (auto d = diff_header(a, b); !d.empty()) return d;
  DFG_SAME(kind);
  DFG_SAME(rot_x);
  DFG_SAME(rot_y);
  DFG_SAME(rot_z);
  DFG_SAME(v_x);
  DFG_SAME(v_y);
  DFG_SAME(v_z);
  DFG_SAME(gyro);
  DFG_SAME(accel);
  DFG_SAME(imu_to_camera);
  return "";
}
inline std::string diff(const Pose& a, const Pose& b) {
  if (auto d = diff_header(a, b); !d.empty()) return d;
  DFG_SAME(T);
  DFG_SAME(has_covariance);
  DFG_SAME(covariance);
  DFG_SAME(frame_id);
  return "";
}
inline std::string diff(const KeyImage& a, const KeyImage& b) {
  if (auto d = diff_header(a, b); !d.empty()) return d;
  DFG_SAME(index);
  if (auto d = diff(a.image, b.image); !d.empty()) return "image: " + d;
  if (auto d = diff(a.pose, b.pose); !d.empty()) return "pose: " + d;
  return "";
}
inline std::string diff(const Features& a, const Features& b) {
  if (auto d = diff_header(a, b); !d.empty()) return d;
  DFG_SAME(descriptor_type);
  DFG_SAME(descriptor_size);
  DFG_SAME(keypoints);
  DFG_SAME(descriptors_f32);
  DFG_SAME(descriptors_u8);
  if (!a.key_image != !b.key_image) return "key_image presence differs";
  if (a.key_image)
    if (auto d = diff(*a.key_image, *b.key_image); !d.empty()) return "key_image: " + d;
  return "";
}
inline std::string diff(const Matches& a, const Matches& b) {
  if (auto d = diff_header(a, b); !d.empty()) return d;
  DFG_SAME(matches);
  if (!a.first != !b.first || !a.second != !b.second) return "features presence differs";
  if (a.first)
    if (auto d = diff(*a.first, *b.first); !d.empty()) return "first: " + d;
  if (a.second)
    if (auto d = diff(*a.second, *b.second); !d.empty()) return "second: " + d;
  return "";
}
inline std::string diff(const RelativePose& a, const RelativePose& b) {
  if (auto d = diff_header(a, b); !d.empty()) return d;
  if (auto d = diff(a.first, b.first); !d.empty()) return "first: " + d;
  if (auto d = diff(a.second, b.second); !d.empty()) return "second: " + d;
  if (auto d = diff(a.second_prior, b.second_prior); !d.empty()) return "second_prior: " + d;
  DFG_SAME(refined);
  DFG_SAME(inliers);
  DFG_SAME(inlier_mask);
  if (!a.matches != !b.matches) return "matches presence differs";
  if (a.matches)
    if (auto d = diff(*a.matches, *b.matches); !d.empty()) return "matches: " + d;
  return "";
}
inline std::string diff(const PointCloud& a, const PointCloud& b) {
  if (auto d = diff_header(a, b); !d.empty()) return d;
  DFG_SAME(points);
  DFG_SAME(origins);
  DFG_SAME(origin_index);
  DFG_SAME(range_sigmas);
  DFG_SAME(frame_id);
  return "";
}
inline std::string diff(const Mesh& a, const Mesh& b) {
  if (auto d = diff_header(a, b); !d.empty()) return d;
  DFG_SAME(vertices);
  DFG_SAME(triangles);
  DFG_SAME(origins);
  return "";
}
inline std::string diff(const MapQuery& a, const MapQuery& b) {
  if (auto d = diff_header(a, b); !d.empty()) return d;
  DFG_SAME(alpha);
  DFG_SAME(beta);
  DFG_SAME(d_crit);
  DFG_SAME(width);
  DFG_SAME(height);
  DFG_SAME(unknown_is_unsafe);
  DFG_SAME(mode);
  DFG_SAME(radius);
  DFG_SAME(unknown_from);
  DFG_SAME(min_cells);
  return "";
}
inline std::string diff(const MapQueryResult& a, const MapQueryResult& b) {
  if (auto d = diff_header(a, b); !d.empty()) return d;
  DFG_SAME(hit_rate);
  DFG_SAME(median_distance);
  DFG_SAME(unknown_rate);
  DFG_SAME(rays);
  DFG_SAME(hits);
  DFG_SAME(unknown);
  DFG_SAME(query_stamp);
  DFG_SAME(map_stamp);
  DFG_SAME(map_age);
  DFG_SAME(map_empty);
  DFG_SAME(cells);
  DFG_SAME(occupied);
  DFG_SAME(nearest_distance);
  DFG_SAME(nearest_probability);
  DFG_SAME(volume.origin);
  DFG_SAME(volume.direction);
  DFG_SAME(volume.width_axis);
  DFG_SAME(volume.length);
  DFG_SAME(volume.width);
  DFG_SAME(volume.height);
  DFG_SAME(volume.radius);
  DFG_SAME(volume.corridor);
  DFG_SAME(nearest_observations);
  DFG_SAME(free_distance);
  DFG_SAME(block_distance);
  return "";
}
inline std::string diff(const VelocityCommand& a, const VelocityCommand& b) {
  if (auto d = diff_header(a, b); !d.empty()) return d;
  DFG_SAME(vx);
  DFG_SAME(vy);
  DFG_SAME(vz);
  DFG_SAME(yaw_rate);
  DFG_SAME(hover);
  DFG_SAME(action);
  return "";
}
inline std::string diff(const ControllerState& a, const ControllerState& b) {
  if (auto d = diff_header(a, b); !d.empty()) return d;
  DFG_SAME(level);
  DFG_SAME(state);
  DFG_SAME(reason);
  DFG_SAME(hit_rate);
  return "";
}
inline std::string diff(const Trigger& a, const Trigger& b) {
  if (auto d = diff_header(a, b); !d.empty()) return d;
  DFG_SAME(reason);
  return "";
}
inline std::string diff(const GroundTruthState& a, const GroundTruthState& b) {
  if (auto d = diff_header(a, b); !d.empty()) return d;
  DFG_SAME(collided);
  DFG_SAME(obstacle);
  DFG_SAME(nearest_distance);
  DFG_SAME(nearest_obstacle);
  DFG_SAME(position_world);
  return "";
}
inline std::string diff(const OccupancyMap& a, const OccupancyMap& b) {
  if (auto d = diff_header(a, b); !d.empty()) return d;
  DFG_SAME(resolution);
  DFG_SAME(data);
  DFG_SAME(occupied_cells);
  DFG_SAME(free_cells);
  DFG_SAME(voi_center);
  DFG_SAME(voi_size);
  DFG_SAME(clouds);
  DFG_SAME(frame_id);
  return "";
}
#undef DFG_SAME

/// Calls f.template operator()<T>(name, make) for every message type: make(i, big) -> T.
template <class F>
void for_each_type(F&& f) {
  f.template operator()<Scalar>("scalar", [](std::uint64_t i, bool) { return make_scalar(i); });
  f.template operator()<Image>("image", [](std::uint64_t i, bool b) { return make_image(i, b); });
  f.template operator()<Imu>("imu", [](std::uint64_t i, bool) { return make_imu(i); });
  f.template operator()<Pose>("pose", [](std::uint64_t i, bool) { return make_pose(i); });
  f.template operator()<KeyImage>("key_image",
                                  [](std::uint64_t i, bool b) { return make_key_image(i, b); });
  f.template operator()<Features>("features",
                                  [](std::uint64_t i, bool b) { return make_features(i, b); });
  f.template operator()<Matches>("matches",
                                 [](std::uint64_t i, bool b) { return make_matches(i, b); });
  f.template operator()<RelativePose>(
      "relative_pose", [](std::uint64_t i, bool b) { return make_relative_pose(i, b); });
  f.template operator()<PointCloud>("point_cloud",
                                    [](std::uint64_t i, bool b) { return make_point_cloud(i, b); });
  f.template operator()<Mesh>("mesh", [](std::uint64_t i, bool b) { return make_mesh(i, b); });
  f.template operator()<MapQuery>("map_query",
                                  [](std::uint64_t i, bool) { return make_map_query(i); });
  f.template operator()<MapQueryResult>(
      "map_query_result", [](std::uint64_t i, bool) { return make_map_query_result(i); });
  f.template operator()<VelocityCommand>(
      "velocity_command", [](std::uint64_t i, bool) { return make_velocity_command(i); });
  f.template operator()<ControllerState>(
      "controller_state", [](std::uint64_t i, bool) { return make_controller_state(i); });
  f.template operator()<Trigger>("trigger", [](std::uint64_t i, bool) { return make_trigger(i); });
  f.template operator()<GroundTruthState>(
      "ground_truth_state", [](std::uint64_t i, bool) { return make_ground_truth_state(i); });
  f.template operator()<OccupancyMap>(
      "occupancy_map", [](std::uint64_t i, bool b) { return make_occupancy_map(i, b); });
}

}  // namespace dfg::testmsg
