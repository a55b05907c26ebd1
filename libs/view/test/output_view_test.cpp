// The dfg messages as the ROS 2 messages Foxglove displays: each conversion read back field by
// field as the message definition in its schema says (the JPEG decoded, the map's cells
// counted), and bad input refused with a reason rather than sent.
#include "dfg_view/output_view.hpp"

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <cmath>
#include <opencv2/imgcodecs.hpp>

#include "cdr_reader.hpp"
#include "dfg_map_io/octree_bytes.hpp"
#include "dfg_msg/control.hpp"
#include "dfg_msg/image.hpp"
#include "dfg_msg/map.hpp"
#include "dfg_msg/pose.hpp"
#include "dfg_msg/scalar.hpp"
#include "dfg_msg/vision.hpp"

namespace dfg::view {
namespace {

using test::CdrReader;

struct Sent {
  std::size_t channel;
  std::vector<std::uint8_t> bytes;
};

std::vector<Sent> convert(OutputView& v, const Message& m, bool want = true) {
  std::vector<Sent> out;
  v.convert(
      m, [&](std::size_t) { return want; },
      [&](std::size_t k, std::vector<std::uint8_t> b) {
        out.push_back({k, std::move(b)});
      });
  return out;
}

void expect_header(CdrReader& r, Nanos stamp, const std::string& frame) {
  EXPECT_EQ(r.get<std::int32_t>(), stamp / 1'000'000'000);
  EXPECT_EQ(r.get<std::uint32_t>(), static_cast<std::uint32_t>(stamp % 1'000'000'000));
  EXPECT_EQ(r.str(), frame);
}

// A PointCloud2 up to its data: header, one row of `width` points of FLOAT32 fields `names`
// packed in that order (point_step 4 per field).
void expect_cloud_layout(CdrReader& r, Nanos stamp, std::uint32_t width,
                         const std::vector<std::string>& names) {
  expect_header(r, stamp, "world");
  EXPECT_EQ(r.get<std::uint32_t>(), 1u);  // height
  EXPECT_EQ(r.get<std::uint32_t>(), width);
  ASSERT_EQ(r.get<std::uint32_t>(), names.size());  // fields
  std::uint32_t offset = 0;
  for (const auto& name : names) {
    EXPECT_EQ(r.str(), name);
    EXPECT_EQ(r.get<std::uint32_t>(), offset);
    offset += 4;
    EXPECT_EQ(r.get<std::uint8_t>(), 7);  // FLOAT32
    EXPECT_EQ(r.get<std::uint32_t>(), 1u);
  }
  EXPECT_EQ(r.get<std::uint8_t>(), 0);                // is_bigendian
  EXPECT_EQ(r.get<std::uint32_t>(), offset);          // point_step
  EXPECT_EQ(r.get<std::uint32_t>(), offset * width);  // row_step
}

msg::Image gradient(int w, int h, msg::Image::Encoding e) {
  msg::Image img;
  img.width = w;
  img.height = h;
  img.encoding = e;
  img.step = w * msg::Image::channels(e);
  img.data.resize(static_cast<std::size_t>(img.step) * static_cast<std::size_t>(h));
  for (std::size_t k = 0; k < img.data.size(); ++k)
    img.data[k] = static_cast<std::uint8_t>(k % 251);
  img.frame_id = "camera";
  return img;
}

TEST(OutputView, ImageBecomesAJpegOfItsSize) {
  const ViewOptions o;
  auto v = make_output_view("dfg.msg.Image", "source", "image", o);
  ASSERT_TRUE(v);
  ASSERT_EQ(v->channels().size(), 1u);
  EXPECT_EQ(v->channels()[0].topic, "/source/image");
  EXPECT_EQ(v->channels()[0].schema->name, "sensor_msgs/msg/CompressedImage");
  for (auto e : {msg::Image::Encoding::kBgr8, msg::Image::Encoding::kGray8}) {
    msg::Image img = gradient(64, 48, e);
    img.stamp = 3'500'000'000;
    auto sent = convert(*v, img);
    ASSERT_EQ(sent.size(), 1u);
    CdrReader r(sent[0].bytes);
    expect_header(r, img.stamp, "camera");
    EXPECT_EQ(r.str(), "jpeg");
    auto jpeg = r.bytes();
    EXPECT_TRUE(r.at_end());
    cv::Mat back = cv::imdecode(jpeg, cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(back.empty());
    EXPECT_EQ(back.cols, 64);
    EXPECT_EQ(back.rows, 48);
  }
}

TEST(OutputView, NothingIsConvertedForAChannelNobodyWants) {
  auto v = make_output_view("dfg.msg.Image", "source", "image", {});
  msg::Image img = gradient(8, 8, msg::Image::Encoding::kGray8);
  EXPECT_TRUE(convert(*v, img, false).empty());
}

TEST(OutputView, AnImageThatDoesNotFitItsDataIsRefused) {
  auto v = make_output_view("dfg.msg.Image", "source", "image", {});
  msg::Image img = gradient(8, 8, msg::Image::Encoding::kBgr8);
  img.data.resize(10);
  EXPECT_THROW(convert(*v, img), std::runtime_error);
}

TEST(OutputView, CloudIsPointCloud2WithXyz) {
  auto v = make_output_view("dfg.msg.PointCloud", "triangulator", "points", {});
  ASSERT_TRUE(v);
  msg::PointCloud c;
  c.stamp = 1;
  c.points = {{1, 2, 3}, {4, 5, 6}};
  auto sent = convert(*v, c);
  ASSERT_EQ(sent.size(), 1u);
  CdrReader r(sent[0].bytes);
  expect_cloud_layout(r, 1, 2, {"x", "y", "z"});
  auto data = r.bytes();
  ASSERT_EQ(data.size(), 24u);
  float f[6];
  std::memcpy(f, data.data(), 24);
  EXPECT_EQ(f[3], 4.f);
  EXPECT_EQ(r.get<std::uint8_t>(), 1);  // is_dense
  EXPECT_TRUE(r.at_end());
}

TEST(OutputView, ACloudWithRangeSigmasCarriesThemAsAFourthField) {
  auto v = make_output_view("dfg.msg.PointCloud", "depth", "cloud", {});
  ASSERT_TRUE(v);
  msg::PointCloud c;
  c.stamp = 1;
  c.points = {{1, 2, 3}, {4, 5, 6}};
  c.origins = {{0, 0, 0}};
  c.origin_index = {0, 0};
  c.range_sigmas = {0.01f, 0.25f};
  auto sent = convert(*v, c);
  ASSERT_EQ(sent.size(), 1u);
  CdrReader r(sent[0].bytes);
  expect_cloud_layout(r, 1, 2, {"x", "y", "z", "range_sigma"});
  auto data = r.bytes();
  ASSERT_EQ(data.size(), 32u);
  float f[8];
  std::memcpy(f, data.data(), 32);
  EXPECT_EQ(f[3], 0.01f);
  EXPECT_EQ(f[4], 4.f);
  EXPECT_EQ(f[7], 0.25f);
}

TEST(OutputView, MapSendsOneCentrePerOccupiedCell) {
  octomap::OcTree tree(0.1);
  tree.updateNode(octomap::point3d(1.05f, 0.05f, 0.05f), true);
  tree.updateNode(octomap::point3d(1.05f, 0.25f, 0.05f), true);
  tree.updateNode(octomap::point3d(0.55f, 0.05f, 0.05f), false);  // free: not sent
  msg::OccupancyMap m;
  m.data = map_io::tree_to_bytes(tree);
  auto v = make_output_view("dfg.msg.OccupancyMap", "map", "map", {});
  ASSERT_TRUE(v);
  auto sent = convert(*v, m);
  ASSERT_EQ(sent.size(), 1u);
  CdrReader r(sent[0].bytes);
  expect_header(r, 0, "world");
  r.get<std::uint32_t>();
  EXPECT_EQ(r.get<std::uint32_t>(), 2u);  // two occupied cells
  // Bytes that are not a tree are refused, not sent.
  m.data = {1, 2, 3};
  EXPECT_THROW(convert(*v, m), std::runtime_error);
}

TEST(OutputView, PoseFeedsPoseTransformAndPath) {
  ViewOptions o;
  o.path_step = 0.5;
  o.path_period = 0;
  auto v = make_output_view("dfg.msg.Pose", "pose", "pose", o);
  ASSERT_TRUE(v);
  ASSERT_EQ(v->channels().size(), 3u);
  EXPECT_EQ(v->channels()[1].topic, "/tf");
  EXPECT_EQ(v->channels()[2].topic, "/pose/pose/path");
  msg::Pose p;
  // 90 degrees about z: x -> y.
  p.T.R = {0, -1, 0, 1, 0, 0, 0, 0, 1};
  std::vector<Sent> sent;
  for (int k = 0; k < 5; ++k) {
    p.stamp = k * 100'000'000;
    p.T.t = {0.3 * k, 0, 1};
    sent = convert(*v, p);
  }
  ASSERT_EQ(sent.size(), 3u);
  {
    CdrReader r(sent[1].bytes);  // TFMessage
    ASSERT_EQ(r.get<std::uint32_t>(), 1u);
    expect_header(r, 400'000'000, "world");
    EXPECT_EQ(r.str(), "pose/pose");
    EXPECT_NEAR(r.get<double>(), 1.2, 1e-12);
    r.get<double>();
    EXPECT_EQ(r.get<double>(), 1.0);
    EXPECT_NEAR(r.get<double>(), 0, 1e-12);               // qx
    EXPECT_NEAR(r.get<double>(), 0, 1e-12);               // qy
    EXPECT_NEAR(r.get<double>(), std::sqrt(0.5), 1e-12);  // qz
    EXPECT_NEAR(r.get<double>(), std::sqrt(0.5), 1e-12);  // qw
    EXPECT_TRUE(r.at_end());
  }
  {
    CdrReader r(sent[2].bytes);  // Path: x = 0, 0.6, 1.2 (every 0.5 m)
    expect_header(r, 400'000'000, "world");
    EXPECT_EQ(r.get<std::uint32_t>(), 3u);
  }
}

TEST(OutputView, ControllerStateIsALogLineWithItsLevel) {
  auto v = make_output_view("dfg.msg.ControllerState", "controller", "state", {});
  ASSERT_TRUE(v);
  msg::ControllerState s;
  s.level = msg::ControllerState::Level::kAlert;
  s.state = "hover_failsafe";
  s.reason = "map lost";
  auto sent = convert(*v, s);
  ASSERT_EQ(sent.size(), 1u);
  CdrReader r(sent[0].bytes);
  r.get<std::int32_t>();
  r.get<std::uint32_t>();
  EXPECT_EQ(r.get<std::uint8_t>(), 40);  // ERROR
  EXPECT_EQ(r.str(), "controller");
  EXPECT_EQ(r.str(), "hover_failsafe: map lost");
}

TEST(OutputView, MatchesAreDrawnOnTheLaterKeyImage) {
  auto key = [](int index) {
    auto k = std::make_shared<msg::KeyImage>();
    k->index = static_cast<std::uint64_t>(index);
    k->image = gradient(80, 60, msg::Image::Encoding::kGray8);
    return k;
  };
  auto f1 = std::make_shared<msg::Features>();
  f1->key_image = key(1);
  f1->keypoints = {{10, 10, 1, 0, 0, 0}};
  auto f2 = std::make_shared<msg::Features>();
  f2->key_image = key(2);
  f2->keypoints = {{20, 12, 1, 0, 0, 0}};
  msg::Matches m;
  m.first = f1;
  m.second = f2;
  m.matches = {{0, 0, 1.f}, {5, 0, 1.f}};  // the second names no keypoint: skipped
  auto v = make_output_view("dfg.msg.Matches", "matcher", "matches", {});
  ASSERT_TRUE(v);
  auto sent = convert(*v, m);
  ASSERT_EQ(sent.size(), 1u);
  CdrReader r(sent[0].bytes);
  expect_header(r, 0, "camera");
  EXPECT_EQ(r.str(), "jpeg");
  cv::Mat back = cv::imdecode(r.bytes(), cv::IMREAD_COLOR);
  ASSERT_EQ(back.cols, 80);
  // The gray image gained colour where the match was drawn.
  const cv::Vec3b px = back.at<cv::Vec3b>(11, 15);
  EXPECT_GT(std::abs(int(px[1]) - int(px[2])), 40);
  m.second = nullptr;
  EXPECT_THROW(convert(*v, m), std::runtime_error);
}

TEST(OutputView, TheCheckIsItsVolumeAndItsNearestHit) {
  auto v = make_output_view("dfg.msg.MapQueryResult", "controller", "check", {});
  ASSERT_TRUE(v);
  EXPECT_EQ(v->channels()[0].schema->name, "visualization_msgs/msg/MarkerArray");
  msg::MapQueryResult q;
  q.volume.origin = {1, 0, 0};
  q.volume.direction = {0, 0, 1};  // looking along W's z
  q.volume.width_axis = {1, 0, 0};
  q.volume.length = 2;
  q.volume.radius = 0.35;
  q.volume.corridor = true;
  q.occupied = 3;
  q.nearest_distance = 1.5;
  auto sent = convert(*v, q);
  ASSERT_EQ(sent.size(), 1u);
  CdrReader r(sent[0].bytes);
  ASSERT_EQ(r.get<std::uint32_t>(), 2u);  // the volume and the hit
  auto marker = [&](std::int32_t id, std::int32_t type, msg::Vec3 at, msg::Vec3 scale) {
    expect_header(r, 0, "world");
    EXPECT_EQ(r.str(), "controller/check");
    EXPECT_EQ(r.get<std::int32_t>(), id);
    EXPECT_EQ(r.get<std::int32_t>(), type);
    EXPECT_EQ(r.get<std::int32_t>(), 0);  // ADD
    for (double c : {at.x, at.y, at.z}) EXPECT_NEAR(r.get<double>(), c, 1e-12);
    double q4[4];
    for (double& c : q4) c = r.get<double>();
    if (type == 3) {  // the cylinder's z axis along the direction: the identity here
      EXPECT_NEAR(q4[3], 1.0, 1e-12);
    }
    for (double c : {scale.x, scale.y, scale.z}) EXPECT_NEAR(r.get<double>(), c, 1e-12);
    const float red = r.get<float>();
    EXPECT_FLOAT_EQ(red, 1.f);  // blocked: red
    r.get<float>();
    r.get<float>();
    r.get<float>();
    r.get<std::int32_t>();
    r.get<std::uint32_t>();
    r.get<std::uint8_t>();
    EXPECT_EQ(r.get<std::uint32_t>(), 0u);
    EXPECT_EQ(r.get<std::uint32_t>(), 0u);
    EXPECT_EQ(r.str(), "");
    EXPECT_EQ(r.str(), "");
    r.get<std::uint8_t>();
  };
  marker(0, 3, {1, 0, 1}, {0.7, 0.7, 2});
  marker(1, 2, {1, 0, 1.5}, {0.15, 0.15, 0.15});
  EXPECT_TRUE(r.at_end());
  // A check without a volume (no pose yet) takes the markers away.
  q.volume.length = 0;
  sent = convert(*v, q);
  CdrReader d(sent[0].bytes);
  ASSERT_EQ(d.get<std::uint32_t>(), 2u);
  expect_header(d, 0, "world");
  d.str();
  d.get<std::int32_t>();
  d.get<std::int32_t>();
  EXPECT_EQ(d.get<std::int32_t>(), 2);  // DELETE
}

TEST(OutputView, TypesWithoutAViewHaveNone) {
  EXPECT_FALSE(make_output_view("dfg.msg.Imu", "source", "imu", {}));
  EXPECT_FALSE(make_output_view("dfg.msg.Trigger", "c", "t", {}));
}

}  // namespace
}  // namespace dfg::view
