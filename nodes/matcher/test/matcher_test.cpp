// The matcher node on real EuRoC SIFT/ORB descriptors (against the calibrated stereo geometry
// and against cv::BFMatcher), on hand-made descriptors with known answers, and on bad input.
#include <gtest/gtest.h>

#include <cstdlib>

#include <algorithm>
#include <opencv2/imgcodecs.hpp>
#include <set>

#include "dfg/plugin.hpp"
#include "dfg/testing.hpp"
#include "euroc.hpp"
#include "matcher.hpp"

using dfg::matcher::Matcher;
using dfg::msg::Features;
using dfg::msg::Matches;
using dfg::testing::NodeRunner;
using MatchSet = std::set<std::pair<int, int>>;

namespace {

const char* kStamp = "1403715273262142976";

struct StereoPair {
  euroc::Camera c0, c1;
  std::shared_ptr<const dfg::msg::KeyImage> k0, k1;
};

StereoPair stereo_pair() {
  StereoPair s;
  s.c0 = euroc::load_camera(0);
  s.c1 = euroc::load_camera(1);
  const cv::Mat r0 = cv::imread(euroc::cam_image(0, kStamp), cv::IMREAD_GRAYSCALE);
  const cv::Mat r1 = cv::imread(euroc::cam_image(1, kStamp), cv::IMREAD_GRAYSCALE);
  s.k0 = euroc::key_image(euroc::undistort(r0, s.c0), s.c0, cv::Matx44d::eye(), 1000, 0);
  s.k1 = euroc::key_image(euroc::undistort(r1, s.c1), s.c1, euroc::T_c0_c1(s.c0, s.c1), 1001, 1);
  return s;
}

std::shared_ptr<const Matches> run_pair(NodeRunner& r, const Features& a, const Features& b) {
  r.clear_outputs();
  r.push("features", a);
  r.push("features", b);
  r.step();
  return r.last<Matches>("matches");
}

MatchSet as_set(const std::vector<dfg::msg::Match>& m) {
  MatchSet s;
  for (const auto& x : m) s.insert({x.first, x.second});
  return s;
}

/// Reference written here with cv::BFMatcher directly: knn (k = 2) both ways, ratio, mutual.
MatchSet reference(const Features& a, const Features& b, float ratio) {
  const bool bin = a.descriptor_type == Features::DescriptorType::kBinary;
  const int type = bin ? CV_8U : CV_32F;
  const cv::Mat A(static_cast<int>(a.keypoints.size()), a.descriptor_size, type,
                  bin ? static_cast<void*>(const_cast<std::uint8_t*>(a.descriptors_u8.data()))
                      : static_cast<void*>(const_cast<float*>(a.descriptors_f32.data())));
  const cv::Mat B(static_cast<int>(b.keypoints.size()), b.descriptor_size, type,
                  bin ? static_cast<void*>(const_cast<std::uint8_t*>(b.descriptors_u8.data()))
                      : static_cast<void*>(const_cast<float*>(b.descriptors_f32.data())));
  cv::BFMatcher bf(bin ? cv::NORM_HAMMING : cv::NORM_L2);
  std::vector<std::vector<cv::DMatch>> ab, ba;
  bf.knnMatch(A, B, ab, 2);
  bf.knnMatch(B, A, ba, 2);
  std::map<int, int> back;
  for (const auto& m : ba)
    if (m.size() == 2 && m[0].distance < ratio * m[1].distance) back[m[0].queryIdx] = m[0].trainIdx;
  MatchSet s;
  for (const auto& m : ab) {
    if (m.size() < 2 || !(m[0].distance < ratio * m[1].distance)) continue;
    auto it = back.find(m[0].trainIdx);
    if (it != back.end() && it->second == m[0].queryIdx) s.insert({m[0].queryIdx, m[0].trainIdx});
  }
  return s;
}

Features one_d(const std::vector<float>& xs, dfg::Nanos stamp) {
  Features f;
  f.stamp = stamp;
  f.descriptor_size = 4;
  for (float x : xs) {
    f.keypoints.push_back({x, 0, 1, 0, 1, 0});
    f.descriptors_f32.insert(f.descriptors_f32.end(), {x, 1.f, 2.f, 3.f});
  }
  return f;
}

}  // namespace

TEST(Matcher, StereoMatchesAgreeWithTheCalibratedEpipolarGeometry) {
  if (!euroc::available()) GTEST_SKIP() << "EuRoC data not found under " << euroc::root();
  const StereoPair s = stereo_pair();
  // fundamental matrix of the undistorted pair from the calibration: x1 = R x0 + t
  const cv::Matx44d T10 = euroc::T_c0_c1(s.c0, s.c1).inv();
  const cv::Matx33d R(T10(0, 0), T10(0, 1), T10(0, 2), T10(1, 0), T10(1, 1), T10(1, 2), T10(2, 0),
                      T10(2, 1), T10(2, 2));
  const cv::Vec3d t(T10(0, 3), T10(1, 3), T10(2, 3));
  const cv::Matx33d tx(0, -t[2], t[1], t[2], 0, -t[0], -t[1], t[0], 0);
  const cv::Matx33d F = s.c1.K.inv().t() * tx * R * s.c0.K.inv();
  for (int n : {1000, 2000}) {
    for (const char* backend : {"eigen", "opencv"}) {
      SCOPED_TRACE(std::string(backend) + " " + std::to_string(n));
      auto r = NodeRunner::of<Matcher>({{"backend", backend}});
      const Features f0 = euroc::features(s.k0, n), f1 = euroc::features(s.k1, n);
      auto m = run_pair(r, f0, f1);
      ASSERT_TRUE(m);
      EXPECT_EQ(m->stamp, 1001);
      EXPECT_EQ(m->first->stamp, 1000);
      EXPECT_EQ(m->second->stamp, 1001);
      int good = 0;
      for (const auto& x : m->matches) {
        const auto& p = f0.keypoints[static_cast<std::size_t>(x.first)];
        const auto& q = f1.keypoints[static_cast<std::size_t>(x.second)];
        const cv::Vec3d a(p.x, p.y, 1), b(q.x, q.y, 1);
        const cv::Vec3d l1 = F * a, l0 = F.t() * b;  // epipolar lines in image 1 and image 0
        const double d1 = std::abs(b.dot(l1)) / std::hypot(l1[0], l1[1]);
        const double d0 = std::abs(a.dot(l0)) / std::hypot(l0[0], l0[1]);
        good += d1 < 2.0 && d0 < 2.0;
      }
      const double frac = static_cast<double>(good) / static_cast<double>(m->matches.size());
      std::printf("%s, %d features: %zu matches, %.1f%% within 2 px of their epipolar lines\n",
                  backend, n, m->matches.size(), 100 * frac);
      EXPECT_GT(m->matches.size(), 150u);
      EXPECT_GE(frac, 0.95);
    }
  }
}

TEST(Matcher, EigenGivesTheSameMatchesAsBFMatcherOnRealSift) {
  if (!euroc::available()) GTEST_SKIP() << "EuRoC data not found under " << euroc::root();
  const StereoPair s = stereo_pair();
  auto lcd = [](int i, dfg::Nanos stamp) {
    const cv::Mat raw = cv::imread(
        euroc::root() + "/lcd_frames/left_img_" + std::to_string(i) + ".png", cv::IMREAD_GRAYSCALE);
    const auto c = euroc::load_camera(0);
    return euroc::key_image(euroc::undistort(raw, c), c, cv::Matx44d::eye(), stamp, 0);
  };
  const std::vector<std::pair<std::shared_ptr<const dfg::msg::KeyImage>,
                              std::shared_ptr<const dfg::msg::KeyImage>>>
      pairs{{s.k0, s.k1}, {lcd(1, 1000), lcd(0, 1001)}, {lcd(3, 1000), lcd(2, 1001)}};
  std::size_t total = 0;
  for (const auto& [ka, kb] : pairs) {
    for (int n : {1000, 2500}) {
      const Features fa = euroc::features(ka, n), fb = euroc::features(kb, n);
      const MatchSet want = reference(fa, fb, 0.7f);
      for (const char* backend : {"eigen", "opencv"}) {
        auto r = NodeRunner::of<Matcher>({{"backend", backend}});
        auto m = run_pair(r, fa, fb);
        ASSERT_TRUE(m);
        EXPECT_EQ(as_set(m->matches), want) << backend << " " << n;
        for (const auto& x : m->matches) {  // the distance is the L2 distance of the pair
          const float* a = &fa.descriptors_f32[static_cast<std::size_t>(x.first) * 128];
          const float* b = &fb.descriptors_f32[static_cast<std::size_t>(x.second) * 128];
          double d = 0;
          for (int k = 0; k < 128; ++k) d += (a[k] - b[k]) * (a[k] - b[k]);
          ASSERT_NEAR(x.distance, std::sqrt(d), 1e-3 * std::sqrt(d) + 1e-3);
        }
      }
      total += want.size();
    }
  }
  EXPECT_GT(total, 1000u);
}

TEST(Matcher, HammingGivesTheSameMatchesAsBFMatcherOnRealOrb) {
  if (!euroc::available()) GTEST_SKIP() << "EuRoC data not found under " << euroc::root();
  const StereoPair s = stereo_pair();
  const Features fa = euroc::features(s.k0, 1000, "orb"), fb = euroc::features(s.k1, 1000, "orb");
  ASSERT_EQ(fa.descriptor_type, Features::DescriptorType::kBinary);
  const MatchSet want = reference(fa, fb, 0.7f);
  EXPECT_GT(want.size(), 100u);
  for (const char* backend : {"eigen", "opencv"}) {
    auto r = NodeRunner::of<Matcher>({{"backend", backend}});
    auto m = run_pair(r, fa, fb);
    ASSERT_TRUE(m);
    EXPECT_EQ(as_set(m->matches), want) << backend;
  }
}

TEST(Matcher, RatioTestAndBackMatchingOnKnownDescriptors) {
  // descriptors differ in their first value only: distances are |x - x'|
  //   a0=0  -> b0=0.1 (0.1 vs 49.9): kept;     a1=51 -> b1=50 / b2=52 (1 vs 1): ambiguous
  //   a2=3  -> b0 (2.9 vs 47): passes, but b0's nearest is a0: not mutual
  //   a3=99 -> b3=100 (1 vs 47), b3 -> a3 (1 vs 48): kept
  //   a4=200, a5=201 -> b4=150 each (50 vs 100, 51 vs 101): pass; b4 -> a4 (50 vs 51): ambiguous
  const Features a = one_d({0, 51, 3, 99, 200, 201}, 1), b = one_d({0.1f, 50, 52, 100, 150}, 2);
  for (const char* backend : {"eigen", "opencv"}) {
    SCOPED_TRACE(backend);
    auto mutual = NodeRunner::of<Matcher>({{"backend", backend}});
    auto m = run_pair(mutual, a, b);
    ASSERT_TRUE(m);
    EXPECT_EQ(as_set(m->matches), (MatchSet{{0, 0}, {3, 3}}));
    auto one_way = NodeRunner::of<Matcher>({{"backend", backend}, {"mutual", false}});
    m = run_pair(one_way, a, b);
    ASSERT_TRUE(m);
    EXPECT_EQ(as_set(m->matches), (MatchSet{{0, 0}, {2, 0}, {3, 3}, {4, 4}, {5, 4}}));
    ASSERT_EQ(m->matches.size(), 5u);
    EXPECT_NEAR(m->matches[1].distance, 2.9f, 1e-5f);
    // ratio 1: b4 -> a4 (50 vs 51) passes now, a1 (an exact tie) and a2 (not mutual) stay out
    auto loose = NodeRunner::of<Matcher>({{"backend", backend}, {"ratio", 1.0}});
    m = run_pair(loose, a, b);
    EXPECT_EQ(as_set(m->matches), (MatchSet{{0, 0}, {3, 3}, {4, 4}}));
  }
}

TEST(Matcher, MaxMatchesKeepsTheSmallestDistances) {
  const Features a = one_d({0, 10, 20, 30}, 1), b = one_d({0.5f, 10.1f, 20.3f, 30.2f}, 2);
  auto r = NodeRunner::of<Matcher>({{"max_matches", 2}});
  auto m = run_pair(r, a, b);
  ASSERT_TRUE(m);
  EXPECT_EQ(as_set(m->matches), (MatchSet{{1, 1}, {3, 3}}));
}

TEST(Matcher, ConsecutiveKeyImagesAreChained) {
  auto r = NodeRunner::of<Matcher>();
  r.push("features", one_d({0, 10, 20}, 1));
  r.step();
  EXPECT_TRUE(r.outputs<Matches>("matches").empty()) << "the first key image is only stored";
  r.push("features", one_d({0.1f, 10.1f, 20.1f}, 2));
  r.push("features", one_d({0.2f, 10.2f, 20.2f}, 3));
  r.step();
  auto out = r.outputs<Matches>("matches");
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[1]->first->stamp, 2);
  EXPECT_EQ(out[1]->second->stamp, 3);
  EXPECT_EQ(out[1]->stamp, 3);
  EXPECT_EQ(out[1]->matches.size(), 3u);
}

TEST(Matcher, BadInputIsCountedNeverACrash) {
  auto r = NodeRunner::of<Matcher>();
  r.push("features", one_d({0, 10, 20}, 10));
  r.push("features", one_d({0, 10, 20}, 5));  // older than the previous
  Features broken = one_d({0, 10}, 11);
  broken.descriptors_f32.pop_back();  // fewer values than keypoints * size
  r.push("features", broken);
  r.push("features", one_d({}, 12));  // no features
  Features orb;
  orb.stamp = 13;
  orb.descriptor_type = Features::DescriptorType::kBinary;
  orb.descriptor_size = 32;
  orb.keypoints.resize(2);
  orb.descriptors_u8.assign(64, 0x5a);
  r.push("features", orb);  // another descriptor kind: starts over
  Features orb1 = orb;
  orb1.stamp = 14;
  orb1.keypoints.resize(1);
  orb1.descriptors_u8.resize(32);
  r.push("features", orb1);  // a single feature: no second neighbour, no ratio, no match
  r.step();
  EXPECT_EQ(r.counter("dropped_out_of_order"), 1);
  EXPECT_EQ(r.counter("dropped_inconsistent"), 1);
  EXPECT_EQ(r.counter("dropped_no_features"), 1);
  EXPECT_EQ(r.counter("reset_descriptor_change"), 1);
  EXPECT_EQ(r.counter("empty_matches"), 1);
  EXPECT_EQ(r.counter("errors"), 0);
  auto out = r.outputs<Matches>("matches");
  ASSERT_EQ(out.size(), 1u);
  EXPECT_TRUE(out[0]->matches.empty());
  EXPECT_EQ(out[0]->first->stamp, 13);
}

TEST(Plugin, LoadsThroughTheCatalogWithItsContract) {
  const std::string path = dfg::testing::plugin_file("matcher");
  if (path.empty()) GTEST_SKIP() << "plugin not built or DFG_PLUGIN_PATH not set (ctest sets it)";
  dfg::Catalog catalog;
  ASSERT_TRUE(catalog.load_plugin(path))
      << (catalog.failures().empty() ? "" : catalog.failures()[0].reason);
  const dfg::NodeType* t = catalog.find("matcher");
  ASSERT_NE(t, nullptr);
  EXPECT_TRUE(t->contract.self_check().empty());
  ASSERT_NE(t->contract.find_input("features"), nullptr);
  EXPECT_EQ(t->contract.find_input("features")->type, "dfg.msg.Features");
  ASSERT_NE(t->contract.find_output("matches"), nullptr);
  EXPECT_EQ(t->contract.find_output("matches")->type, "dfg.msg.Matches");
  auto r = NodeRunner::create(catalog, "matcher");
  auto m = run_pair(r, one_d({0, 10, 20}, 1), one_d({0.1f, 10.1f, 20.1f}, 2));
  ASSERT_TRUE(m);
  EXPECT_EQ(m->matches.size(), 3u);
}
