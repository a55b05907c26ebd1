// The flow_matcher node: on a synthetic pair with a known shift (every track must land on it),
// on a pair where a thin bright frame moves against a flat sky (the case it is for), on the
// EuRoC stereo pair against the calibrated epipolar geometry, and on bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "dfg/testing.hpp"
#include "euroc.hpp"
#include "flow_matcher.hpp"

using dfg::flow_matcher::FlowMatcher;
using dfg::msg::KeyImage;
using dfg::msg::Matches;
using dfg::testing::NodeRunner;

namespace {

euroc::Camera camera(int w, int h) {
  euroc::Camera c;
  c.K = cv::Matx33d(400, 0, w / 2.0, 0, 400, h / 2.0, 0, 0, 1);
  c.width = w;
  c.height = h;
  return c;
}

std::shared_ptr<const KeyImage> key(const cv::Mat& gray, dfg::Nanos stamp) {
  return euroc::key_image(gray, camera(gray.cols, gray.rows), cv::Matx44d::eye(), stamp,
                          static_cast<std::uint64_t>(stamp));
}

/// Smooth random texture: blurred noise, so that every window has gradient in two directions.
cv::Mat texture(int w, int h, int seed) {
  cv::Mat n(h, w, CV_8U);
  cv::theRNG().state = static_cast<std::uint64_t>(seed);
  cv::randu(n, 0, 256);
  cv::GaussianBlur(n, n, cv::Size(0, 0), 2.0);
  cv::normalize(n, n, 20, 235, cv::NORM_MINMAX);
  return n;
}

cv::Mat shifted(const cv::Mat& m, double dx, double dy) {
  cv::Mat out;
  const cv::Matx23d A(1, 0, dx, 0, 1, dy);
  cv::warpAffine(m, out, A, m.size(), cv::INTER_LINEAR, cv::BORDER_REFLECT);
  return out;
}

std::shared_ptr<const Matches> pair(NodeRunner& r, const cv::Mat& a, const cv::Mat& b) {
  r.clear_outputs();
  r.push("key_image", key(a, 1000));
  r.push("key_image", key(b, 2000));
  r.step();
  return r.last<Matches>("matches");
}

}  // namespace

TEST(FlowMatcher, TracksOfAKnownShiftLandOnIt) {
  const cv::Mat a = texture(640, 360, 1);
  const double dx = 23.4, dy = -11.7;  // within the pyramid's reach, not a whole pixel
  auto r = NodeRunner::of<FlowMatcher>({});
  auto m = pair(r, a, shifted(a, dx, dy));
  ASSERT_TRUE(m);
  EXPECT_EQ(m->stamp, 2000);
  ASSERT_TRUE(m->first && m->second && m->first->key_image && m->second->key_image);
  EXPECT_EQ(m->first->key_image->stamp, 1000);
  EXPECT_EQ(m->second->key_image->stamp, 2000);
  EXPECT_EQ(m->first->descriptor_size, 0);
  ASSERT_GT(m->matches.size(), 500u);
  int off = 0, inner = 0;
  for (const auto& x : m->matches) {
    ASSERT_EQ(x.first, x.second);
    const auto& p = m->first->keypoints.at(static_cast<std::size_t>(x.first));
    const auto& q = m->second->keypoints.at(static_cast<std::size_t>(x.second));
    EXPECT_LE(x.distance, 1.0f);  // the forward-backward error kept
    // away from the borders, where the shifted image shows reflected content instead
    if (p.x < 50 || p.y < 50 || p.x > a.cols - 50 || p.y > a.rows - 50) continue;
    ++inner;
    off += std::hypot(q.x - p.x - dx, q.y - p.y - dy) > 0.2;
  }
  EXPECT_GT(inner, 400);
  EXPECT_LE(off, inner / 100) << "tracks off the shift by > 0.2 px";
  EXPECT_EQ(r.counter("tracks"), static_cast<std::int64_t>(m->matches.size()));
}

TEST(FlowMatcher, FollowsAThinFrameAgainstAFlatSky) {
  // A wiry frame: 3 px bright beams on a flat grey sky, crossing; the second view moves it
  // 15 px left and 6 px down (parallax of a near frame against a sky at infinity: the sky does
  // not move, and has nothing to track).
  auto frame = [](double ox, double oy) {
    cv::Mat m(360, 640, CV_8U, cv::Scalar(150));
    for (int i = 0; i < 4; ++i) {
      const double x = 200 + 80 * i + ox;
      cv::line(m, cv::Point2d(x, 60 + oy), cv::Point2d(x, 300 + oy), cv::Scalar(40), 3,
               cv::LINE_AA);
    }
    for (int j = 0; j < 3; ++j) {
      const double y = 80 + 100 * j + oy;
      cv::line(m, cv::Point2d(180 + ox, y), cv::Point2d(460 + ox, y), cv::Scalar(40), 3,
               cv::LINE_AA);
    }
    cv::line(m, cv::Point2d(200 + ox, 80 + oy), cv::Point2d(440 + ox, 280 + oy), cv::Scalar(40), 3,
             cv::LINE_AA);
    return m;
  };
  auto r = NodeRunner::of<FlowMatcher>({});
  auto m = pair(r, frame(0, 0), frame(-15, 6));
  ASSERT_TRUE(m);
  ASSERT_GE(m->matches.size(), 12u) << "beam crossings are corners and must be tracked";
  for (const auto& x : m->matches) {
    const auto& p = m->first->keypoints.at(static_cast<std::size_t>(x.first));
    const auto& q = m->second->keypoints.at(static_cast<std::size_t>(x.second));
    EXPECT_NEAR(q.x - p.x, -15.0, 0.5) << p.x << "," << p.y;
    EXPECT_NEAR(q.y - p.y, 6.0, 0.5) << p.x << "," << p.y;
  }
}

TEST(FlowMatcher, StereoTracksAgreeWithTheCalibratedEpipolarGeometry) {
  if (!euroc::available()) GTEST_SKIP() << "EuRoC data not found under " << euroc::root();
  const char* stamp = "1403715273262142976";
  const euroc::Camera c0 = euroc::load_camera(0), c1 = euroc::load_camera(1);
  const cv::Mat u0 =
      euroc::undistort(cv::imread(euroc::cam_image(0, stamp), cv::IMREAD_GRAYSCALE), c0);
  const cv::Mat u1 =
      euroc::undistort(cv::imread(euroc::cam_image(1, stamp), cv::IMREAD_GRAYSCALE), c1);
  // x1 = R x0 + t; F of the undistorted pair (both keep their K)
  const cv::Matx44d T10 = euroc::T_c0_c1(c0, c1).inv();
  const cv::Matx33d R(T10(0, 0), T10(0, 1), T10(0, 2), T10(1, 0), T10(1, 1), T10(1, 2), T10(2, 0),
                      T10(2, 1), T10(2, 2));
  const cv::Vec3d t(T10(0, 3), T10(1, 3), T10(2, 3));
  const cv::Matx33d tx(0, -t[2], t[1], t[2], 0, -t[0], -t[1], t[0], 0);
  const cv::Matx33d F = c1.K.inv().t() * tx * R * c0.K.inv();
  auto r = NodeRunner::of<FlowMatcher>({});
  r.push("key_image", euroc::key_image(u0, c0, cv::Matx44d::eye(), 1000, 0));
  r.push("key_image", euroc::key_image(u1, c1, euroc::T_c0_c1(c0, c1), 1001, 1));
  r.step();
  auto m = r.last<Matches>("matches");
  ASSERT_TRUE(m);
  int good = 0;
  for (const auto& x : m->matches) {
    const auto& p = m->first->keypoints[static_cast<std::size_t>(x.first)];
    const auto& q = m->second->keypoints[static_cast<std::size_t>(x.second)];
    const cv::Vec3d a(p.x, p.y, 1), b(q.x, q.y, 1);
    const cv::Vec3d l1 = F * a, l0 = F.t() * b;
    good += std::abs(b.dot(l1)) / std::hypot(l1[0], l1[1]) < 2.0 &&
            std::abs(a.dot(l0)) / std::hypot(l0[0], l0[1]) < 2.0;
  }
  const double frac = static_cast<double>(good) / static_cast<double>(m->matches.size());
  RecordProperty("tracks", static_cast<int>(m->matches.size()));
  RecordProperty("within_2px_percent", static_cast<int>(std::lround(100 * frac)));
  EXPECT_GT(m->matches.size(), 150u);  // measured: 218, 98% within 2 px
  EXPECT_GE(frac, 0.95);
}

TEST(FlowMatcher, BadInputIsCountedAndTheReferenceKept) {
  const cv::Mat a = texture(320, 180, 2);
  auto r = NodeRunner::of<FlowMatcher>({});
  r.push("key_image", key(a, 1000));
  r.step();
  EXPECT_TRUE(r.outputs<Matches>("matches").empty()) << "the first key image has no partner";
  // corrupt: data shorter than height x step
  auto bad = std::make_shared<KeyImage>(*key(a, 1500));
  bad->image.data.resize(100);
  r.push("key_image", std::shared_ptr<const KeyImage>(bad));
  r.step();
  EXPECT_EQ(r.counter("dropped_bad_image"), 1);
  // out of order
  r.push("key_image", key(a, 900));
  r.step();
  EXPECT_EQ(r.counter("dropped_out_of_order"), 1);
  // a new size starts over; the next pair of that size is tracked
  const cv::Mat b = texture(160, 90, 3);
  r.push("key_image", key(b, 2000));
  r.step();
  EXPECT_EQ(r.counter("reset_size_change"), 1);
  EXPECT_TRUE(r.outputs<Matches>("matches").empty());
  r.push("key_image", key(shifted(b, 2, 1), 3000));
  r.step();
  auto m = r.last<Matches>("matches");
  ASSERT_TRUE(m);
  EXPECT_EQ(m->first->key_image->stamp, 2000);
  EXPECT_GT(m->matches.size(), 50u);
  // flat images: nothing to track into one (corners found, none tracked), no corner in the
  // next pair at all; empty match sets, counted, not a crash
  r.push("key_image", key(cv::Mat(90, 160, CV_8U, cv::Scalar(128)), 4000));
  r.push("key_image", key(cv::Mat(90, 160, CV_8U, cv::Scalar(128)), 5000));
  r.step();
  EXPECT_EQ(r.counter("empty_matches"), 2);
  EXPECT_TRUE(r.last<Matches>("matches")->matches.empty());
}
