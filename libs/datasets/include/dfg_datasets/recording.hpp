#pragma once
// A recorded dataset as the replay needs it: image files with stamps, IMU samples, and a
// ground-truth trajectory of the camera, with the readers both dataset formats share (CSV rows,
// TUM trajectory files, quaternions and pose interpolation).
#include <optional>
#include <string>
#include <vector>

#include "dfg/time.hpp"
#include "dfg_datasets/geometry.hpp"
#include "dfg_msg/image.hpp"

namespace dfg::datasets {

struct StampedPose {
  Nanos stamp = 0;
  Vec3 p;
  Quat q;
};

/// Poses sorted by stamp; interpolated linearly (position) and by slerp (rotation).
class Trajectory {
 public:
  std::vector<StampedPose> poses;
  std::size_t skipped = 0;  ///< rows dropped because their stamp was not after the previous one
  bool empty() const { return poses.empty(); }
  Nanos begin() const { return poses.front().stamp; }
  Nanos end() const { return poses.back().stamp; }
  /// The pose at t, or nullopt outside [begin, end].
  std::optional<Rigid> at(Nanos t) const;
};

/// EuRoC ground-truth CSV (`#timestamp [ns], p x y z, q w x y z, ...`): world_T_body.
Trajectory read_euroc_groundtruth(const std::string& path);
/// TUM trajectory file (`timestamp[s] tx ty tz qx qy qz qw`).
Trajectory read_tum_trajectory(const std::string& path);

/// Parses "1403715274.30214" (seconds) into nanoseconds without floating-point rounding.
std::optional<Nanos> parse_seconds(const std::string& s);
/// Splits a CSV/whitespace line into trimmed fields.
std::vector<std::string> split_fields(const std::string& line, char sep);

struct ImageRecord {
  Nanos stamp = 0;
  std::string path;
};
struct ImuRecord {
  Nanos stamp = 0;
  Vec3 gyro, accel;  ///< rad/s, m/s^2 in the IMU frame
};

struct Recording {
  std::string format;  ///< "euroc" or "tum"
  std::string folder;
  msg::CameraModel camera;
  msg::Image::Encoding encoding = msg::Image::Encoding::kGray8;
  std::vector<ImageRecord> images;   ///< only those whose files exist
  std::vector<ImageRecord> missing;  ///< listed but absent
  std::vector<ImuRecord> imu;
  Rigid T_CI;                    ///< IMU -> camera: X_C = R X_I + t
  Trajectory truth;              ///< camera poses in the recording's world (T_RC)
  std::size_t skipped_rows = 0;  ///< image/IMU rows dropped: stamp not after the previous one
  std::string truth_file;
};

}  // namespace dfg::datasets
