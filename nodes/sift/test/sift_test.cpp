// The sift node on real EuRoC images, checked against known image geometry (a known shift,
// a colour copy, the black border of undistortion), and fed bad input.
#include <gtest/gtest.h>

#include <cstdlib>
#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "dfg/plugin.hpp"
#include "dfg/testing.hpp"
#include "sift.hpp"

using dfg::msg::Features;
using dfg::msg::Image;
using dfg::msg::KeyImage;
using dfg::sift::Sift;
using dfg::testing::NodeRunner;

namespace {

std::string data_dir() {
  if (const char* d = std::getenv("DFG_DATA")) return d;
  return std::string(DFG_SOURCE_DIR) + "/../shared/data";
}
std::string euroc() { return data_dir() + "/euroc_v1_01_easy_micro"; }
const char* kFrame = "/mav0/cam0/data/1403715273262142976.png";

cv::Mat load_gray() { return cv::imread(euroc() + kFrame, cv::IMREAD_GRAYSCALE); }

#define REQUIRE_DATA(img) \
  if ((img).empty()) GTEST_SKIP() << "EuRoC data not found under " << euroc()

KeyImage key_image(const cv::Mat& m, dfg::Nanos stamp, std::uint64_t index = 0) {
  KeyImage k;
  k.stamp = stamp;
  k.index = index;
  k.image.stamp = stamp;
  k.image.width = m.cols;
  k.image.height = m.rows;
  k.image.encoding = m.channels() == 3 ? Image::Encoding::kBgr8 : Image::Encoding::kGray8;
  k.image.step = static_cast<std::int32_t>(m.cols * m.elemSize());
  k.image.data.resize(static_cast<std::size_t>(k.image.step) * static_cast<std::size_t>(m.rows));
  for (int r = 0; r < m.rows; ++r)
    std::memcpy(
        k.image.data.data() + static_cast<std::size_t>(r) * static_cast<std::size_t>(k.image.step),
        m.ptr(r), static_cast<std::size_t>(k.image.step));
  k.image.camera.width = m.cols;
  k.image.camera.height = m.rows;
  k.image.camera.fx = k.image.camera.fy = 458.0;
  k.image.camera.cx = m.cols / 2.0;
  k.image.camera.cy = m.rows / 2.0;
  return k;
}

std::shared_ptr<const Features> run_one(NodeRunner& r, const cv::Mat& m, dfg::Nanos stamp = 100) {
  r.clear_outputs();
  r.push("key_image", key_image(m, stamp));
  r.step();
  return r.last<Features>("features");
}

cv::Mat descriptor_mat(const Features& f) {
  if (f.descriptor_type == Features::DescriptorType::kBinary)
    return cv::Mat(static_cast<int>(f.keypoints.size()), f.descriptor_size, CV_8U,
                   const_cast<std::uint8_t*>(f.descriptors_u8.data()));
  return cv::Mat(static_cast<int>(f.keypoints.size()), f.descriptor_size, CV_32F,
                 const_cast<float*>(f.descriptors_f32.data()));
}

/// Fraction of ratio-test matches between a and b whose keypoints differ by (dx, dy) within
/// 1 px (ORB: 1 px times its pyramid level's scale 1.2^level, its positions are quantized there).
double shift_agreement(const Features& a, const Features& b, float dx, float dy, bool orb,
                       int* n_matches) {
  const int norm =
      a.descriptor_type == Features::DescriptorType::kBinary ? cv::NORM_HAMMING : cv::NORM_L2;
  cv::BFMatcher bf(norm);
  std::vector<std::vector<cv::DMatch>> knn;
  bf.knnMatch(descriptor_mat(a), descriptor_mat(b), knn, 2);
  int good = 0, n = 0;
  for (const auto& m : knn) {
    if (m.size() < 2 || m[0].distance >= 0.7f * m[1].distance) continue;
    ++n;
    const auto& ka = a.keypoints[static_cast<std::size_t>(m[0].queryIdx)];
    const auto& kb = b.keypoints[static_cast<std::size_t>(m[0].trainIdx)];
    const float tol = orb ? std::pow(1.2f, static_cast<float>(ka.octave)) : 1.0f;
    if (std::hypot(kb.x - ka.x - dx, kb.y - ka.y - dy) < tol) ++good;
  }
  *n_matches = n;
  return n ? static_cast<double>(good) / n : 0.0;
}

}  // namespace

TEST(Sift, RealImageGivesCappedFeaturesWithTheKeyImageAndItsStamp) {
  const cv::Mat img = load_gray();
  REQUIRE_DATA(img);
  auto r = NodeRunner::of<Sift>({{"max_features", 800}});
  auto in = std::make_shared<const KeyImage>(key_image(img, 1403715273262142976));
  r.push("key_image", in);
  r.step();
  auto f = r.last<Features>("features");
  ASSERT_TRUE(f);
  EXPECT_EQ(f->stamp, 1403715273262142976);
  EXPECT_EQ(f->key_image.get(), in.get());
  EXPECT_EQ(f->descriptor_type, Features::DescriptorType::kFloat32);
  EXPECT_EQ(f->descriptor_size, 128);
  EXPECT_LE(f->keypoints.size(), 800u);
  EXPECT_GE(f->keypoints.size(), 780u);  // this textured room has thousands of DoG extrema
  EXPECT_EQ(f->descriptors_f32.size(), f->keypoints.size() * 128);
  for (const auto& k : f->keypoints) {
    ASSERT_GE(k.x, 0.f);
    ASSERT_LT(k.x, img.cols);
    ASSERT_GE(k.y, 0.f);
    ASSERT_LT(k.y, img.rows);
  }
}

TEST(Sift, KeypointsFollowAKnownShiftOfTheImage) {
  const cv::Mat img = load_gray();
  REQUIRE_DATA(img);
  // two crops of one photograph: a scene point at (x, y) in crop a is at (x - 17, y - 9) in crop b
  const cv::Mat a = img(cv::Rect(40, 30, 640, 360)).clone();
  const cv::Mat b = img(cv::Rect(57, 39, 640, 360)).clone();
  // measured: sift 0.986 of 568, akaze 0.987 of 373, orb 0.913 of 506 (ORB's ratio-test
  // matches are less distinctive; its positions are checked with the level's quantization)
  const std::vector<std::pair<const char*, double>> cases{
      {"sift", 0.97}, {"akaze", 0.97}, {"orb", 0.85}};
  for (const auto& [d, min_agree] : cases) {
    SCOPED_TRACE(d);
    auto r = NodeRunner::of<Sift>({{"descriptor", d}});
    auto fa = run_one(r, a, 1);
    auto fb = run_one(r, b, 2);
    ASSERT_TRUE(fa && fb);
    int n = 0;
    const double agree = shift_agreement(*fa, *fb, -17.f, -9.f, std::string(d) == "orb", &n);
    EXPECT_GT(n, 150);
    EXPECT_GT(agree, min_agree) << n << " matches";
    std::printf("%s: %.3f of %d ratio-test matches follow the shift\n", d, agree, n);
  }
}

TEST(Sift, BinaryDescriptorsHaveTheirSizes) {
  const cv::Mat img = load_gray();
  REQUIRE_DATA(img);
  auto orb = NodeRunner::of<Sift>({{"descriptor", "orb"}, {"max_features", 500}});
  auto fo = run_one(orb, img);
  ASSERT_TRUE(fo);
  EXPECT_EQ(fo->descriptor_type, Features::DescriptorType::kBinary);
  EXPECT_EQ(fo->descriptor_size, 32);
  EXPECT_LE(fo->keypoints.size(), 500u);
  EXPECT_EQ(fo->descriptors_u8.size(), fo->keypoints.size() * 32);
  auto akaze = NodeRunner::of<Sift>({{"descriptor", "akaze"}, {"max_features", 400}});
  auto fa = run_one(akaze, img);
  ASSERT_TRUE(fa);
  EXPECT_EQ(fa->descriptor_size, 61);
  EXPECT_EQ(fa->keypoints.size(), 400u);
  EXPECT_EQ(fa->descriptors_u8.size(), 400u * 61);
}

TEST(Sift, ColourAndPaddedRowsGiveTheSameKeypointsAsGray) {
  const cv::Mat img = load_gray();
  REQUIRE_DATA(img);
  auto r = NodeRunner::of<Sift>();
  auto fg = run_one(r, img, 1);
  cv::Mat bgr;
  cv::cvtColor(img, bgr, cv::COLOR_GRAY2BGR);
  auto fc = run_one(r, bgr, 2);
  // rows padded to a larger step than width: the node must honour Image::step
  KeyImage padded = key_image(img, 3);
  padded.image.step = img.cols + 13;
  padded.image.data.assign(
      static_cast<std::size_t>(padded.image.step) * static_cast<std::size_t>(img.rows), 7);
  for (int y = 0; y < img.rows; ++y)
    std::memcpy(padded.image.data.data() +
                    static_cast<std::size_t>(y) * static_cast<std::size_t>(padded.image.step),
                img.ptr(y), static_cast<std::size_t>(img.cols));
  r.clear_outputs();
  r.push("key_image", padded);
  r.step();
  auto fp = r.last<Features>("features");
  ASSERT_TRUE(fg && fc && fp);
  ASSERT_EQ(fg->keypoints.size(), fc->keypoints.size());
  ASSERT_EQ(fg->keypoints.size(), fp->keypoints.size());
  for (std::size_t i = 0; i < fg->keypoints.size(); ++i) {
    EXPECT_EQ(fg->keypoints[i].x, fc->keypoints[i].x);
    EXPECT_EQ(fg->keypoints[i].y, fp->keypoints[i].y);
  }
  EXPECT_EQ(fg->descriptors_f32, fp->descriptors_f32);
}

TEST(Sift, BlackBorderOfUndistortionIsMasked) {
  const cv::Mat raw = load_gray();
  REQUIRE_DATA(raw);
  const cv::Matx33d K(458.654, 0, 367.215, 0, 457.296, 248.375, 0, 0, 1);
  const std::vector<double> D{-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05};
  // keep every source pixel (alpha 1): a black, curved border around the undistorted image
  const cv::Mat K_new = cv::getOptimalNewCameraMatrix(K, D, raw.size(), 1.0);
  cv::Mat und;
  cv::undistort(raw, und, K, D, K_new);
  cv::Mat zero = und == 0, near_zero;
  cv::dilate(zero, near_zero, cv::getStructuringElement(cv::MORPH_RECT, {13, 13}));
  auto near_border = [&](const Features& f) {
    int n = 0;
    for (const auto& k : f.keypoints)
      n += near_zero.at<std::uint8_t>(cvRound(k.y), cvRound(k.x)) != 0;
    return n;
  };
  auto masked = NodeRunner::of<Sift>({{"black_border_margin_px", 6}});
  auto unmasked = NodeRunner::of<Sift>({{"mask_black_border", false}});
  auto fm = run_one(masked, und);
  auto fu = run_one(unmasked, und);
  ASSERT_TRUE(fm && fu);
  EXPECT_GT(near_border(*fu), 10) << "the border edge attracts DoG extrema";
  EXPECT_EQ(near_border(*fm), 0);
  // only the keypoints near the border are lost (no cap is reached on this image)
  EXPECT_GE(fm->keypoints.size() + static_cast<std::size_t>(near_border(*fu)),
            fu->keypoints.size());
}

TEST(Sift, BadInputIsCountedAndNeverPublished) {
  auto r = NodeRunner::of<Sift>();
  KeyImage empty;
  empty.stamp = 1;
  r.push("key_image", empty);
  KeyImage corrupt = key_image(cv::Mat(360, 640, CV_8U, cv::Scalar(90)), 2);
  corrupt.image.data.resize(1000);  // shorter than step * height
  r.push("key_image", corrupt);
  KeyImage depth = key_image(cv::Mat(360, 640, CV_8U, cv::Scalar(90)), 3);
  depth.image.encoding = Image::Encoding::kDepth32F;
  depth.image.step = 640;  // inconsistent for 4-byte pixels
  r.push("key_image", depth);
  KeyImage depth_ok = key_image(cv::Mat(90, 160, CV_32F, cv::Scalar(2.f)), 4);
  depth_ok.image.encoding = Image::Encoding::kDepth32F;
  r.push("key_image", depth_ok);
  r.push("key_image", key_image(cv::Mat(360, 640, CV_8U, cv::Scalar(90)), 5));  // featureless
  cv::Mat tiny(4, 4, CV_8U);
  cv::randu(tiny, 0, 255);
  r.push("key_image", key_image(tiny, 6));
  r.step();
  EXPECT_TRUE(r.outputs<Features>("features").empty());
  EXPECT_EQ(r.counter("dropped_bad_image"), 3);
  EXPECT_EQ(r.counter("dropped_bad_encoding"), 1);
  EXPECT_EQ(r.counter("dropped_no_features"), 2);
  EXPECT_EQ(r.counter("errors"), 0);
}

// Found by fuzz/sift_fuzzer.cpp: width * channels overflowed int in Image::consistent(), so a
// BGR image 718591188 px wide passed the check (undefined behaviour; in practice a wrapped row
// size) and was wrapped in a cv::Mat larger than its buffer.
TEST(Sift, FuzzHugeWidthOverflowingTheRowSizeIsABadImage) {
  auto r = NodeRunner::of<Sift>();
  KeyImage k;
  k.stamp = 1;
  k.image.encoding = Image::Encoding::kBgr8;
  k.image.width = 718591188;  // * 3 channels > INT_MAX
  k.image.height = 2;
  k.image.step = 16;
  k.image.data.assign(32, 7);
  r.push("key_image", k);
  EXPECT_NO_THROW(r.step());
  EXPECT_EQ(r.counter("dropped_bad_image"), 1);
  EXPECT_TRUE(r.outputs<Features>("features").empty());
}

TEST(Sift, ParametersAreCheckedLikeTheGraphLoader) {
  EXPECT_THROW(NodeRunner::of<Sift>({{"descriptor", "surf"}}), dfg::ValueError);
  EXPECT_THROW(NodeRunner::of<Sift>({{"max_features", 0}}), dfg::ValueError);
}

TEST(Plugin, LoadsThroughTheCatalogWithItsContract) {
  const std::string path = dfg::testing::plugin_file("sift");
  if (path.empty()) GTEST_SKIP() << "plugin not built or DFG_PLUGIN_PATH not set (ctest sets it)";
  dfg::Catalog catalog;
  ASSERT_TRUE(catalog.load_plugin(path))
      << (catalog.failures().empty() ? "" : catalog.failures()[0].reason);
  const dfg::NodeType* t = catalog.find("sift");
  ASSERT_NE(t, nullptr);
  EXPECT_TRUE(t->contract.self_check().empty());
  ASSERT_NE(t->contract.find_input("key_image"), nullptr);
  EXPECT_EQ(t->contract.find_input("key_image")->type, "dfg.msg.KeyImage");
  ASSERT_NE(t->contract.find_output("features"), nullptr);
  EXPECT_EQ(t->contract.find_output("features")->type, "dfg.msg.Features");
  const cv::Mat img = load_gray();
  if (img.empty()) return;
  auto r = NodeRunner::create(catalog, "sift", {{"max_features", 100}});
  auto f = run_one(r, img, 5);
  ASSERT_TRUE(f);
  EXPECT_EQ(f->keypoints.size(), 100u);
  EXPECT_EQ(f->stamp, 5);
}
