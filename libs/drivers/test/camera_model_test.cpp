// Calibration to the pipeline's camera model, and frames to image messages.
#include "dfg_drivers/camera_model.hpp"

#include <stdexcept>

#include <gtest/gtest.h>

#include "dfg_drivers/image_message.hpp"

namespace dfg::drivers {
namespace {

CameraCalibration tello_like() {
  CameraCalibration c;
  c.width = 960;
  c.height = 720;
  c.K = cv::Matx33d(920.0, 0, 480.5, 0, 918.0, 360.5, 0, 0, 1);
  c.distortion = {-0.02, 0.2, 0.001, -0.002, -0.6};
  return c;
}

// Pixel of a camera-frame point through the model (pinhole; distortion is checked separately).
cv::Point2d pinhole(const msg::CameraModel& m, double x, double y, double z) {
  return {m.fx * x / z + m.cx, m.fy * y / z + m.cy};
}

TEST(CameraModel, SameSizeIsTheCalibration) {
  const auto m = camera_model(tello_like(), 960, 720);
  EXPECT_EQ(m.width, 960);
  EXPECT_EQ(m.height, 720);
  EXPECT_DOUBLE_EQ(m.fx, 920.0);
  EXPECT_DOUBLE_EQ(m.fy, 918.0);
  EXPECT_DOUBLE_EQ(m.cx, 480.5);
  EXPECT_DOUBLE_EQ(m.cy, 360.5);
  EXPECT_DOUBLE_EQ(m.k1, -0.02);
  EXPECT_DOUBLE_EQ(m.k2, 0.2);
  EXPECT_DOUBLE_EQ(m.p1, 0.001);
  EXPECT_DOUBLE_EQ(m.p2, -0.002);
  EXPECT_DOUBLE_EQ(m.k3, -0.6);
}

TEST(CameraModel, HalfResolutionSeesAPointWhereTheFullOneDoesScaled) {
  const auto full = camera_model(tello_like(), 960, 720);
  const auto half = camera_model(tello_like(), 480, 360);
  for (const cv::Point3d p : {cv::Point3d(0.3, -0.2, 2.0), cv::Point3d(-1.0, 0.7, 3.0)}) {
    const cv::Point2d a = pinhole(full, p.x, p.y, p.z);
    const cv::Point2d b = pinhole(half, p.x, p.y, p.z);
    // pixel i of the half image covers pixels 2i and 2i+1 of the full one: centre 2i + 0.5
    EXPECT_NEAR(b.x, (a.x + 0.5) / 2 - 0.5, 1e-9);
    EXPECT_NEAR(b.y, (a.y + 0.5) / 2 - 0.5, 1e-9);
  }
  EXPECT_DOUBLE_EQ(half.k1, full.k1);  // normalized coordinates: unchanged
}

TEST(CameraModel, FourCoefficientsLeaveK3Zero) {
  auto c = tello_like();
  c.distortion = {0.1, 0.01, 0.0, 0.0};
  EXPECT_EQ(camera_model(c, 960, 720).k3, 0.0);
  c.distortion.clear();
  EXPECT_FALSE(camera_model(c, 960, 720).distorted());
}

TEST(CameraModel, WhatTheModelCannotCarryIsRefused) {
  EXPECT_THROW(camera_model(tello_like(), 1280, 720), std::runtime_error);  // 16:9 crop of 4:3
  EXPECT_THROW(camera_model(tello_like(), 0, 720), std::runtime_error);
  auto skew = tello_like();
  skew.K(0, 1) = 0.5;
  EXPECT_THROW(camera_model(skew, 960, 720), std::runtime_error);
  auto rational = tello_like();
  rational.distortion = {-0.02, 0.2, 0.001, -0.002, -0.6, 0.1, 0.0, 0.0};
  try {
    camera_model(rational, 960, 720);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("coefficient 6 of 8"), std::string::npos) << e.what();
  }
  rational.distortion = {-0.02, 0.2, 0.001, -0.002, -0.6, 0.0, 0.0, 0.0};  // zeros are fine
  EXPECT_DOUBLE_EQ(camera_model(rational, 960, 720).k3, -0.6);
}

TEST(ImageMessage, PacksRowsAndSetsTheEncoding) {
  cv::Mat big(10, 20, CV_8UC3);
  for (int r = 0; r < big.rows; ++r)
    for (int c = 0; c < big.cols; ++c) big.at<cv::Vec3b>(r, c) = cv::Vec3b(r, c, r + c);
  const cv::Mat roi = big(cv::Rect(5, 2, 7, 4));  // not continuous
  msg::CameraModel cam;
  cam.fx = 1;
  const msg::Image m = image_message(roi, 42, cam, "tello_camera");
  EXPECT_EQ(m.stamp, 42);
  EXPECT_EQ(m.frame_id, "tello_camera");
  EXPECT_EQ(m.width, 7);
  EXPECT_EQ(m.height, 4);
  EXPECT_EQ(m.step, 21);
  EXPECT_EQ(m.encoding, msg::Image::Encoding::kBgr8);
  EXPECT_TRUE(m.consistent());
  EXPECT_EQ(m.camera.fx, 1.0);
  EXPECT_EQ(m.data[3 * 21 + 3 * 6 + 2], 3 + 2 + 5 + 6);  // row 3, col 6 of the ROI, channel 2
  cv::Mat gray(3, 3, CV_8UC1, cv::Scalar(9));
  EXPECT_EQ(image_message(gray, 0, cam).encoding, msg::Image::Encoding::kGray8);
  EXPECT_THROW(image_message(cv::Mat(), 0, cam), std::invalid_argument);
  EXPECT_THROW(image_message(cv::Mat(2, 2, CV_32FC1), 0, cam), std::invalid_argument);
}

}  // namespace
}  // namespace dfg::drivers
