// Dataset readers: one parser for EuRoC's sensor.yaml (what the node, the tests and the
// evaluation tools read), TUM trajectories, and exact stamps.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "dfg_datasets/euroc.hpp"
#include "dfg_datasets/recording.hpp"
#include "dfg_datasets/tum.hpp"
#include "temp_files.hpp"

using namespace dfg::datasets;

namespace {

using dfg::test_support::data_dir;
using dfg::test_support::write_temp;

const char* kSensor = R"(%YAML:1.0
sensor_type: camera
T_BS:
  cols: 4
  rows: 4
  data: [0.0, -1.0, 0.0, 0.5,
         1.0, 0.0, 0.0, -0.25,
         0.0, 0.0, 1.0, 0.125,
         0.0, 0.0, 0.0, 1.0]
resolution: [752, 480]
camera_model: pinhole
intrinsics: [458.654, 457.296, 367.215, 248.375] #fu, fv, cu, cv
distortion_model: radial-tangential
distortion_coefficients: [-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05]
)";

std::string error_of(const std::string& text) {
  const std::string path = write_temp("bad_sensor.yaml", text);
  try {
    read_euroc_sensor(path);
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind(path, 0), 0u) << "the message names the file first: " << m;
    return m;
  }
  return "";
}

}  // namespace

TEST(EurocSensor, ReadsIntrinsicsDistortionAndExtrinsics) {
  const EurocSensor s = read_euroc_sensor(write_temp("sensor.yaml", kSensor));
  EXPECT_EQ(s.camera.width, 752);
  EXPECT_EQ(s.camera.height, 480);
  EXPECT_DOUBLE_EQ(s.camera.fx, 458.654);
  EXPECT_DOUBLE_EQ(s.camera.fy, 457.296);
  EXPECT_DOUBLE_EQ(s.camera.cx, 367.215);
  EXPECT_DOUBLE_EQ(s.camera.cy, 248.375);
  EXPECT_DOUBLE_EQ(s.camera.k1, -0.28340811);
  EXPECT_DOUBLE_EQ(s.camera.p2, 1.76187114e-05);
  EXPECT_DOUBLE_EQ(s.T_BS.R(0, 1), -1.0);
  EXPECT_DOUBLE_EQ(s.T_BS.R(1, 0), 1.0);
  EXPECT_DOUBLE_EQ(s.T_BS.t.x, 0.5);
  EXPECT_DOUBLE_EQ(s.T_BS.t.y, -0.25);
  EXPECT_DOUBLE_EQ(s.T_BS.t.z, 0.125);
}

TEST(EurocSensor, MalformedFilesAreClearErrors) {
  std::string t = kSensor;
  EXPECT_NE(error_of(t.replace(t.find("intrinsics: [458.654, "), 22, "intrinsics: ["))
                .find("'intrinsics' must be a list of 4 numbers"),
            std::string::npos);
  t = kSensor;
  EXPECT_NE(error_of(t.replace(t.find("radial-tangential"), 17, "equidistant"))
                .find("distortion_model 'equidistant' is not supported"),
            std::string::npos);
  EXPECT_NE(error_of("T_BS: {data: [1, 2]\nresolution: [").find(":"), std::string::npos);
  EXPECT_NE(error_of("sensor_type: camera\n").find("'resolution'"), std::string::npos);
  try {
    read_euroc_sensor("/nonexistent/sensor.yaml");
    FAIL() << "a missing file must throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/sensor.yaml: cannot read"),
              std::string::npos);
  }
}

TEST(EurocSensor, TheRealExcerptsCalibration) {
  const std::string f = data_dir() + "/euroc_v1_01_easy_micro/mav0/cam0/sensor.yaml";
  if (!std::filesystem::exists(f)) GTEST_SKIP() << "EuRoC excerpt not found at " << f;
  const EurocSensor s = read_euroc_sensor(f);
  EXPECT_EQ(s.camera.width, 752);
  EXPECT_DOUBLE_EQ(s.camera.fx, 458.654);
  // the published rotation is rounded: orthonormal to about 1e-6
  const auto& R = s.T_BS.R;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double d = 0;
      for (int k = 0; k < 3; ++k) d += R(k, i) * R(k, j);
      EXPECT_NEAR(d, i == j ? 1.0 : 0.0, 1e-5);
    }
}

TEST(Stamps, SecondsParseExactlyToNanoseconds) {
  EXPECT_EQ(parse_seconds("1403715274.30214"), dfg::Nanos{1403715274302140000});
  EXPECT_EQ(parse_seconds("12"), dfg::Nanos{12000000000});
  EXPECT_EQ(parse_seconds("0.000000001"), dfg::Nanos{1});
  EXPECT_FALSE(parse_seconds("12.3.4"));
  EXPECT_FALSE(parse_seconds("abc"));
  EXPECT_FALSE(parse_seconds(""));
}

TEST(TumTrajectory, ReadsPosesAndInterpolates) {
  const std::string f = write_temp("traj.txt",
                                   "# timestamp tx ty tz qx qy qz qw\n"
                                   "1.0 0 0 0 0 0 0 1\n"
                                   "2.0 1 2 3 0 0 0.7071067811865476 0.7071067811865476\n"
                                   "1.5 9 9 9 0 0 0 1\n");  // not after the previous: skipped
  const Trajectory t = read_tum_trajectory(f);
  ASSERT_EQ(t.poses.size(), 2u);
  EXPECT_EQ(t.skipped, 1u);
  auto mid = t.at(dfg::Nanos{1500000000});
  ASSERT_TRUE(mid);
  EXPECT_NEAR(mid->t.x, 0.5, 1e-12);
  EXPECT_NEAR(mid->t.z, 1.5, 1e-12);
  EXPECT_NEAR(mid->R(1, 0), std::sin(M_PI / 4), 1e-9);  // halfway to 90 deg about z
  EXPECT_FALSE(t.at(dfg::Nanos{500000000}));
  EXPECT_FALSE(t.at(dfg::Nanos{2500000000}));
}

TEST(Tum, RgbFolderTakesPngAndJpegAndIntrinsicsAreCheckedAgainstTheImages) {
  const std::filesystem::path dir =
      std::filesystem::path(write_temp("tum_marker", "")).parent_path() / "tum";
  std::filesystem::create_directories(dir / "rgb");
  const cv::Mat img(48, 64, CV_8UC3, cv::Scalar(10, 20, 30));
  cv::imwrite((dir / "rgb" / "100.5.png").string(), img);
  cv::imwrite((dir / "rgb" / "101.25.jpg").string(), img);
  std::ofstream(dir / "rgb" / "notes.txt") << "not an image\n";
  std::vector<std::string> notes;
  // intrinsics of this 64x48 camera: nothing to warn about
  Recording r = load_tum(dir.string(), {60, 60, 31.5, 23.5}, {0, 0, 0, 0, 0}, "", notes);
  ASSERT_EQ(r.images.size(), 2u);
  EXPECT_EQ(r.images[0].stamp, dfg::Nanos{100500000000});
  EXPECT_EQ(r.images[1].stamp, dfg::Nanos{101250000000});
  EXPECT_EQ(r.camera.width, 64);
  EXPECT_EQ(r.camera.height, 48);
  for (const auto& n : notes) EXPECT_EQ(n.find("do not fit"), std::string::npos) << n;
  // TUM's 640x480 intrinsics on these 64x48 images: a warning that says so
  notes.clear();
  r = load_tum(dir.string(), {535.4, 539.2, 320.1, 247.6}, {0, 0, 0, 0, 0}, "", notes);
  bool warned = false;
  for (const auto& n : notes) warned |= n.find("do not fit the 64x48 images") != std::string::npos;
  EXPECT_TRUE(warned) << "notes: " << ::testing::PrintToString(notes);
}

TEST(Tum, IntrinsicsWarningCases) {
  dfg::msg::CameraModel c;
  c.width = 640, c.height = 480, c.fx = c.fy = 535.4, c.cx = 320.1, c.cy = 247.6;
  EXPECT_EQ(intrinsics_warning(c), "") << "TUM freiburg3 on its own images";
  c.fx = c.fy = 585;  // a longer focal length is still a plausible camera: not detectable here
  EXPECT_EQ(intrinsics_warning(c), "");
  c.cx = 160, c.cy = 120;  // intrinsics of a 320x240 camera
  EXPECT_NE(intrinsics_warning(c), "");
  c.cx = 320, c.cy = 240, c.fx = c.fy = 50;  // no drone camera has a 170 deg pinhole
  EXPECT_NE(intrinsics_warning(c), "");
  c.width = 0;
  EXPECT_EQ(intrinsics_warning(c), "") << "unknown image size: nothing to compare";
}
