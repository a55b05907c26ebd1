// The calibration file: OpenCV's calibration sample format in and out, clear errors otherwise.
#include "dfg_drivers/camera_calibration.hpp"

#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>
#include <unistd.h>

namespace dfg::drivers {
namespace {

class CameraCalibrationFile : public ::testing::Test {
 protected:
  void SetUp() override {
    char dir[] = "/tmp/dfg_calib_XXXXXX";
    ASSERT_NE(mkdtemp(dir), nullptr);
    dir_ = dir;
  }
  void TearDown() override {
    for (const auto& f : files_) std::remove(f.c_str());
    rmdir(dir_.c_str());
  }
  std::string file(const std::string& name, const std::string& text) {
    const std::string path = dir_ + "/" + name;
    std::ofstream(path) << text;
    files_.push_back(path);
    return path;
  }
  std::string path(const std::string& name) {
    files_.push_back(dir_ + "/" + name);
    return files_.back();
  }
  // The error read_camera_calibration throws for `text`, or "" if it reads.
  std::string error_of(const std::string& text) {
    try {
      read_camera_calibration(file("bad.yaml", text));
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "";
  }
  std::string dir_;
  std::vector<std::string> files_;
};

// Written by OpenCV 4's samples/cpp/calibration.cpp (keys it adds that the reader ignores kept).
constexpr const char* kOpenCvSample = R"(%YAML:1.0
---
calibration_time: "Sat 12 Dec 2026 10:00:00 UTC"
nr_of_frames: 25
image_width: 960
image_height: 720
board_width: 9
board_height: 6
square_size: 2.5e-02
flags: 0
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 9.2185e+02, 0., 4.8012e+02, 0., 9.1966e+02, 3.6557e+02, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 5
   cols: 1
   dt: d
   data: [ -1.5e-02, 2.1e-01, 1.0e-03, -2.0e-03, -6.3e-01 ]
avg_reprojection_error: 3.2e-01
per_view_reprojection_errors: !!opencv-matrix
   rows: 2
   cols: 1
   dt: f
   data: [ 0.3, 0.34 ]
)";

TEST_F(CameraCalibrationFile, ReadsOpenCvsCalibrationSampleOutput) {
  const CameraCalibration c = read_camera_calibration(file("tello.yaml", kOpenCvSample));
  EXPECT_EQ(c.width, 960);
  EXPECT_EQ(c.height, 720);
  EXPECT_DOUBLE_EQ(c.K(0, 0), 921.85);
  EXPECT_DOUBLE_EQ(c.K(1, 1), 919.66);
  EXPECT_DOUBLE_EQ(c.K(0, 2), 480.12);
  EXPECT_DOUBLE_EQ(c.K(1, 2), 365.57);
  EXPECT_DOUBLE_EQ(c.K(2, 2), 1.0);
  ASSERT_EQ(c.distortion.size(), 5u);
  EXPECT_DOUBLE_EQ(c.distortion[0], -0.015);
  EXPECT_DOUBLE_EQ(c.distortion[4], -0.63);
  EXPECT_DOUBLE_EQ(c.reprojection_error, 0.32);
}

TEST_F(CameraCalibrationFile, WriteThenReadGivesTheSameCalibration) {
  CameraCalibration c;
  c.width = 640;
  c.height = 480;
  c.K = cv::Matx33d(500.5, 0.25, 321.0, 0, 501.5, 239.0, 0, 0, 1);
  c.distortion = {0.1, -0.2, 0.001, 0.002, 0.05, 0.0, 0.0, 0.01};
  c.reprojection_error = 0.21;
  const std::string p = path("out.yaml");
  write_camera_calibration(p, c);
  const CameraCalibration r = read_camera_calibration(p);
  EXPECT_EQ(r.width, c.width);
  EXPECT_EQ(r.height, c.height);
  for (int i = 0; i < 9; ++i) EXPECT_DOUBLE_EQ(r.K.val[i], c.K.val[i]);
  EXPECT_EQ(r.distortion, c.distortion);
  EXPECT_DOUBLE_EQ(r.reprojection_error, c.reprojection_error);
}

TEST_F(CameraCalibrationFile, NoDistortionIsWrittenAsFiveZeros) {
  CameraCalibration c;
  c.width = 1280;
  c.height = 720;
  c.K = cv::Matx33d(900, 0, 640, 0, 900, 360, 0, 0, 1);
  const std::string p = path("pinhole.yaml");
  write_camera_calibration(p, c);
  EXPECT_EQ(read_camera_calibration(p).distortion, std::vector<double>(5, 0.0));
}

TEST_F(CameraCalibrationFile, ReprojectionErrorIsOptional) {
  std::string text = kOpenCvSample;
  text.erase(text.find("avg_reprojection_error"),
             std::string("avg_reprojection_error: 3.2e-01\n").size());
  EXPECT_DOUBLE_EQ(read_camera_calibration(file("noerr.yaml", text)).reprojection_error, -1.0);
}

TEST_F(CameraCalibrationFile, MissingFileNamesThePath) {
  try {
    read_camera_calibration(dir_ + "/nope.yaml");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(dir_ + "/nope.yaml: cannot open the file"),
              std::string::npos)
        << e.what();
  }
}

TEST_F(CameraCalibrationFile, ARelativePathIsTheGraphFoldersAndAMissingOneListsWhereItLooked) {
  file("cal.yaml", kOpenCvSample);
  const NodeEnv graph(dir_, "", nullptr);
  EXPECT_DOUBLE_EQ(read_camera_calibration("cal.yaml", graph).reprojection_error, 0.32);
  try {
    read_camera_calibration("missing.yaml", graph);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("camera calibration 'missing.yaml' not found; looked at:"), std::string::npos)
        << m;
    EXPECT_NE(m.find("\n  " + dir_ + "/missing.yaml"), std::string::npos) << m;
    EXPECT_NE(m.find("\n  missing.yaml"), std::string::npos) << m;  // the working directory's
  }
  // an absolute path as it is; a file that is there but broken still says what is wrong
  EXPECT_DOUBLE_EQ(read_camera_calibration(dir_ + "/cal.yaml", NodeEnv()).reprojection_error, 0.32);
  file("broken.yaml", "%YAML:1.0\nimage_width: 640\n");
  EXPECT_THROW(read_camera_calibration("broken.yaml", graph), std::runtime_error);
}

TEST_F(CameraCalibrationFile, MalformedFilesGiveClearErrors) {
  auto replaced = [](std::string text, const std::string& from, const std::string& to) {
    return text.replace(text.find(from), from.size(), to);
  };
  EXPECT_NE(error_of("%YAML:1.0\n---\nimage_width: [1, 2\n").find("not an OpenCV YAML"),
            std::string::npos);
  EXPECT_NE(error_of("%YAML:1.0\n---\nimage_height: 720\n").find("missing key 'image_width'"),
            std::string::npos);
  EXPECT_NE(error_of(replaced(kOpenCvSample, "image_width: 960", "image_width: wide"))
                .find("'image_width' must be an integer"),
            std::string::npos);
  EXPECT_NE(error_of(replaced(kOpenCvSample, "image_height: 720", "image_height: 0"))
                .find("must be positive"),
            std::string::npos);
  EXPECT_NE(
      error_of(replaced(kOpenCvSample, "camera_matrix: !!opencv-matrix", "camera_matrix: 3\nx:"))
          .find("'camera_matrix' is not an OpenCV matrix"),
      std::string::npos);
  EXPECT_NE(error_of(replaced(kOpenCvSample, "rows: 3\n   cols: 3", "rows: 1\n   cols: 9"))
                .find("camera_matrix is 1x9, must be 3x3"),
            std::string::npos);
  EXPECT_NE(
      error_of(replaced(kOpenCvSample, "9.2185e+02, 0.", "-9.2185e+02, 0.")).find("focal lengths"),
      std::string::npos);
  EXPECT_NE(error_of(replaced(kOpenCvSample, "4.8012e+02", "4.8012e+03")).find("principal point"),
            std::string::npos);
  EXPECT_NE(error_of(replaced(replaced(kOpenCvSample, "rows: 5", "rows: 3"),
                              "[ -1.5e-02, 2.1e-01, 1.0e-03, -2.0e-03, -6.3e-01 ]",
                              "[ -1.5e-02, 2.1e-01, 1.0e-03 ]"))
                .find("distortion_coefficients has 3 entries"),
            std::string::npos);
  EXPECT_NE(error_of(replaced(kOpenCvSample, "avg_reprojection_error: 3.2e-01",
                              "avg_reprojection_error: low"))
                .find("avg_reprojection_error must be a number"),
            std::string::npos);
}

TEST_F(CameraCalibrationFile, WritingAnInvalidCalibrationIsRefused) {
  CameraCalibration c;  // size 0x0
  EXPECT_THROW(write_camera_calibration(path("x.yaml"), c), std::runtime_error);
  c.width = 10;
  c.height = 10;
  c.K = cv::Matx33d(5, 0, 5, 0, 5, 5, 0, 0, 1);
  EXPECT_THROW(write_camera_calibration(dir_ + "/no/such/dir/x.yaml", c), std::runtime_error);
}

}  // namespace
}  // namespace dfg::drivers
