#pragma once
// EuRoC MAV folders (ASL layout): mav0/<camera>/data.csv + data/*.png + sensor.yaml (intrinsics,
// radial-tangential distortion, T_BS), mav0/imu0/data.csv, and a ground truth: the EuRoC CSV
// (mav0/state_groundtruth_estimate0/data.csv, else the first groundtruth/*.csv, else a TUM-format
// groundtruth/*.txt), world_T_body, turned into camera poses with the camera's T_BS.
#include <string>
#include <vector>

#include "dfg_datasets/recording.hpp"

namespace dfg::datasets {

/// A camera's sensor.yaml: resolution, pinhole intrinsics with radial-tangential distortion, and
/// T_BS (sensor -> body: X_B = R X_S + t). EuRoC publishes T_BS rounded to a few digits, so its
/// rotation is orthonormal only to about 1e-6.
struct EurocSensor {
  msg::CameraModel camera;
  Rigid T_BS;
};
/// Throws std::runtime_error naming the file (and line, for YAML syntax errors) when it cannot be
/// read or a field is missing or malformed.
EurocSensor read_euroc_sensor(const std::string& path);

/// Reads the folder's index (no image is decoded). `camera` is "cam0" or "cam1"; `truth_file`
/// ("" = look for one) is absolute or relative to the folder. Listed images whose files are
/// absent go to Recording::missing. Throws std::runtime_error naming the path on a missing folder
/// or a malformed file.
Recording load_euroc(const std::string& folder, const std::string& camera,
                     const std::string& truth_file, std::vector<std::string>& notes);

}  // namespace dfg::datasets
