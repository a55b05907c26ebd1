// dfg-calibrate on chessboard views rendered with known intrinsics and distortion: the board in
// 24 random poses, each pixel traced back through the distortion model (cv::undistortPoints)
// onto the board plane (the plane's homography), rendered at twice the resolution and averaged
// down (anti-aliasing, as a lens and sensor do). The tool must recover fx, fy, cx, cy.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <regex>
#include <sstream>
#include <string>

#include "chessboard_calibration.hpp"
#include "dfg_drivers/camera_calibration.hpp"

namespace fs = std::filesystem;

namespace {

constexpr int kW = 640, kH = 360;
const cv::Matx33d kK(560.0, 0, 325.5, 0, 557.0, 182.0, 0, 0, 1);
const std::vector<double> kD = {-0.22, 0.08, 0.001, -0.0005, 0.0};
constexpr int kCols = 9, kRows = 6;  // inner corners
constexpr double kSquare = 0.03;     // m
constexpr int kPps = 40;             // texture pixels per square

/// 10x7 squares, a white margin of one square, the first inner corner at 2 squares from the
/// texture's edge.
cv::Mat board_texture() {
  cv::Mat t((kRows + 1 + 2) * kPps, (kCols + 1 + 2) * kPps, CV_8UC1, cv::Scalar(255));
  for (int r = 0; r < kRows + 1; ++r)
    for (int c = 0; c < kCols + 1; ++c)
      if ((r + c) % 2 == 0) t(cv::Rect((c + 1) * kPps, (r + 1) * kPps, kPps, kPps)).setTo(20);
  return t;
}

/// Normalized image coordinates of every pixel of the supersampled image (the same for every
/// pose: computed once).
const std::vector<cv::Point2f>& pixel_rays(int s) {
  static const std::vector<cv::Point2f> rays = [s] {
    const cv::Matx33d K2(kK(0, 0) * s, 0, kK(0, 2) * s + 0.5 * (s - 1), 0, kK(1, 1) * s,
                         kK(1, 2) * s + 0.5 * (s - 1), 0, 0, 1);
    std::vector<cv::Point2f> px;
    px.reserve(kW * kH * s * s);
    for (int v = 0; v < kH * s; ++v)
      for (int u = 0; u < kW * s; ++u) px.emplace_back(float(u), float(v));
    std::vector<cv::Point2f> norm;
    cv::undistortPoints(
        px, norm, K2, kD, cv::noArray(), cv::noArray(),
        cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 20, 1e-9));
    return norm;
  }();
  return rays;
}

cv::Mat render(const cv::Mat& tex, const cv::Vec3d& rvec, const cv::Vec3d& tvec) {
  const int s = 2;  // supersampling
  const std::vector<cv::Point2f>& norm = pixel_rays(s);
  cv::Matx33d R;
  cv::Rodrigues(rvec, R);
  const cv::Matx33d H(R(0, 0), R(0, 1), tvec[0], R(1, 0), R(1, 1), tvec[1], R(2, 0), R(2, 1),
                      tvec[2]);
  const cv::Matx33d Hi = H.inv();
  cv::Mat mx(kH * s, kW * s, CV_32FC1), my(kH * s, kW * s, CV_32FC1);
  for (int i = 0; i < kW * kH * s * s; ++i) {
    const cv::Vec3d b = Hi * cv::Vec3d(norm[i].x, norm[i].y, 1.0);
    const double X = b[0] / b[2], Y = b[1] / b[2];
    mx.at<float>(i / (kW * s), i % (kW * s)) = float((X / kSquare + 2) * kPps - 0.5);
    my.at<float>(i / (kW * s), i % (kW * s)) = float((Y / kSquare + 2) * kPps - 0.5);
  }
  cv::Mat big, out;
  cv::remap(tex, big, mx, my, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(110));
  cv::resize(big, out, cv::Size(kW, kH), 0, 0, cv::INTER_AREA);
  cv::Mat bgr;
  cv::cvtColor(out, bgr, cv::COLOR_GRAY2BGR);
  return bgr;
}

/// `n` poses that show the whole board (with its margin) inside the image, fixed seed.
std::vector<std::pair<cv::Vec3d, cv::Vec3d>> poses(int n) {
  cv::RNG rng(42);
  std::vector<std::pair<cv::Vec3d, cv::Vec3d>> out;
  const std::vector<cv::Point3d> outline = {{-2 * kSquare, -2 * kSquare, 0},
                                            {(kCols + 1) * kSquare, -2 * kSquare, 0},
                                            {-2 * kSquare, (kRows + 1) * kSquare, 0},
                                            {(kCols + 1) * kSquare, (kRows + 1) * kSquare, 0}};
  while (static_cast<int>(out.size()) < n) {
    const double ax = rng.uniform(-0.6, 0.6), ay = rng.uniform(-0.6, 0.6),
                 az = rng.uniform(-0.3, 0.3);
    cv::Matx33d Rx(1, 0, 0, 0, std::cos(ax), -std::sin(ax), 0, std::sin(ax), std::cos(ax));
    cv::Matx33d Ry(std::cos(ay), 0, std::sin(ay), 0, 1, 0, -std::sin(ay), 0, std::cos(ay));
    cv::Matx33d Rz(std::cos(az), -std::sin(az), 0, std::sin(az), std::cos(az), 0, 0, 0, 1);
    const cv::Matx33d R = Rx * Ry * Rz;
    const double z = rng.uniform(0.45, 0.8);
    const cv::Vec3d p =
        z * (kK.inv() * cv::Vec3d(rng.uniform(120.0, 520.0), rng.uniform(90.0, 270.0), 1));
    const cv::Vec3d centre(4 * kSquare, 2.5 * kSquare, 0);
    const cv::Vec3d t = p - R * centre;
    cv::Vec3d rvec;
    cv::Rodrigues(R, rvec);
    std::vector<cv::Point2d> proj;
    cv::projectPoints(outline, rvec, t, kK, kD, proj);
    bool inside = true;
    for (auto& q : proj) inside = inside && q.x > 4 && q.y > 4 && q.x < kW - 5 && q.y < kH - 5;
    if (inside) out.emplace_back(rvec, t);
  }
  return out;
}

struct TempDir {
  fs::path p;
  TempDir() {
    char t[] = "/tmp/dfg_calibrate_XXXXXX";
    p = mkdtemp(t);
  }
  ~TempDir() { fs::remove_all(p); }
};

struct ToolRun {
  int code = -1;
  std::string out, err;
};

ToolRun run_tool(const std::string& args, const fs::path& dir) {
  const std::string cmd = std::string(DFG_CALIBRATE_EXE) + " " + args + " > " +
                          (dir / "stdout.txt").string() + " 2> " + (dir / "stderr.txt").string();
  ToolRun r;
  const int s = std::system(cmd.c_str());
  r.code = WIFEXITED(s) ? WEXITSTATUS(s) : -1;
  auto slurp = [](const fs::path& p) {
    std::ifstream f(p);
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
  };
  r.out = slurp(dir / "stdout.txt");
  r.err = slurp(dir / "stderr.txt");
  return r;
}

double number_after(const std::string& text, const std::string& key) {
  const std::size_t at = text.find(key);
  if (at == std::string::npos) return -1;
  return std::atof(text.c_str() + at + key.size());
}

void write_views(const fs::path& dir, int n) {
  fs::create_directories(dir);
  const cv::Mat tex = board_texture();
  int i = 0;
  for (auto& [r, t] : poses(n)) {
    char name[32];
    std::snprintf(name, sizeof name, "view_%03d.png", i++);
    ASSERT_TRUE(cv::imwrite((dir / name).string(), render(tex, r, t)));
  }
}

void expect_recovered(const fs::path& file, double px_tol, double focal_rel_tol) {
  const auto c = dfg::drivers::read_camera_calibration(file.string());
  EXPECT_EQ(c.width, kW);
  EXPECT_EQ(c.height, kH);
  EXPECT_NEAR(c.K(0, 0), kK(0, 0), focal_rel_tol * kK(0, 0));
  EXPECT_NEAR(c.K(1, 1), kK(1, 1), focal_rel_tol * kK(1, 1));
  EXPECT_NEAR(c.K(0, 2), kK(0, 2), px_tol);
  EXPECT_NEAR(c.K(1, 2), kK(1, 2), px_tol);
  ASSERT_GE(c.distortion.size(), 2u);
  EXPECT_NEAR(c.distortion[0], kD[0], 0.03);
  EXPECT_GT(c.reprojection_error, 0.0);
  EXPECT_LT(c.reprojection_error, 0.5);
  std::printf(
      "recovered fx %.2f fy %.2f cx %.2f cy %.2f k1 %.4f k2 %.4f (true %.1f %.1f %.1f %.1f %.2f "
      "%.2f), RMS %.3f px\n",
      c.K(0, 0), c.K(1, 1), c.K(0, 2), c.K(1, 2), c.distortion[0], c.distortion[1], kK(0, 0),
      kK(1, 1), kK(0, 2), kK(1, 2), kD[0], kD[1], c.reprojection_error);
}

}  // namespace

TEST(Calibrate, RecoversKnownIntrinsicsFromAnImageFolder) {
  TempDir d;
  write_views(d.p / "views", 24);
  const fs::path out = d.p / "cal.yaml";
  const ToolRun r = run_tool(
      (d.p / "views").string() + " -o " + out.string() + " --board 9x6 --square 0.03", d.p);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("found whole in 24 of the 24 examined"), std::string::npos) << r.out;
  EXPECT_EQ(number_after(r.out, "views used: "), 24);
  const double rms = number_after(r.out, "RMS reprojection error: ");
  EXPECT_GT(rms, 0);
  EXPECT_LT(rms, 0.5);  // sub-pixel
  expect_recovered(out, 1.5, 0.005);
}

TEST(Calibrate, RecoversKnownIntrinsicsFromAnH264Video) {
  if (std::system("ffmpeg -hide_banner -loglevel error -version > /dev/null 2>&1") != 0)
    GTEST_SKIP()
        << "the ffmpeg command-line tool is not installed (Debian: apt-get install ffmpeg)";
  if (std::system("ffmpeg -hide_banner -encoders 2>/dev/null | grep -q libx264") != 0)
    GTEST_SKIP() << "this ffmpeg has no libx264 encoder";
  TempDir d;
  write_views(d.p / "views", 24);
  // as the AR.Drone node records it: a raw H.264 (Annex-B) stream, each view held 3 frames
  const fs::path video = d.p / "board.h264";
  const std::string enc = "ffmpeg -hide_banner -loglevel error -y -framerate 10 -i " +
                          (d.p / "views" / "view_%03d.png").string() +
                          " -vf fps=30 -c:v libx264 -pix_fmt yuv420p -qp 20 -f h264 " +
                          video.string();
  ASSERT_EQ(std::system(enc.c_str()), 0) << enc;
  const fs::path out = d.p / "cal.yaml";
  const ToolRun r =
      run_tool(video.string() + " -o " + out.string() + " --square 0.03 --step 3", d.p);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_GE(number_after(r.out, "views used: "), 20);
  expect_recovered(out, 2.0, 0.007);
}

TEST(Calibrate, TooFewViewsAreRefusedWithTheReason) {
  TempDir d;
  write_views(d.p / "views", 4);
  const ToolRun r = run_tool((d.p / "views").string() + " -o " + (d.p / "cal.yaml").string(), d.p);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("too few usable views: 4 with the whole board, at least 10 needed"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(d.p / "cal.yaml"));
  // a wrong board size finds nothing
  write_views(d.p / "many", 12);
  const ToolRun w = run_tool(
      (d.p / "many").string() + " -o " + (d.p / "cal.yaml").string() + " --board 8x6", d.p);
  EXPECT_EQ(w.code, 2);
  EXPECT_NE(w.out.find("found whole in 0 of the 12"), std::string::npos) << w.out;
  const ToolRun missing = run_tool("/nonexistent/video.mp4", d.p);
  EXPECT_EQ(missing.code, 1);
  EXPECT_NE(missing.err.find("no such file or folder: '/nonexistent/video.mp4'"), std::string::npos)
      << missing.err;
  {
    std::ofstream junk(d.p / "junk.mp4");
    junk << "this is no video";
  }
  const ToolRun bad = run_tool((d.p / "junk.mp4").string(), d.p);
  EXPECT_EQ(bad.code, 1);
  EXPECT_NE(bad.err.find("cannot open '" + (d.p / "junk.mp4").string() + "' as a video"),
            std::string::npos)
      << bad.err;
}
