// dfg-calibrate: a camera's intrinsics and distortion from a chessboard video or image folder,
// written as the calibration file the drone nodes read (`calibration` parameter).
//
//   dfg-calibrate chessboard.h264 -o graphs/calibration/ardrone2_front.yaml --board 9x6 --square
//   0.025
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <string>
#include <vector>

#include "chessboard_calibration.hpp"

namespace fs = std::filesystem;
using dfg::calibrate::View;

namespace {

bool parse_size(const std::string& s, cv::Size& out) {
  int w = 0, h = 0;
  char x = 0, rest = 0;
  if (std::sscanf(s.c_str(), "%d%c%d%c", &w, &x, &h, &rest) != 3 || (x != 'x' && x != 'X'))
    return false;
  if (w < 2 || h < 2 || w > 100 || h > 100) return false;
  out = cv::Size(w, h);
  return true;
}

/// Frames of a folder of images (sorted by name) or of a video file, one at a time.
class FrameSource {
 public:
  explicit FrameSource(const std::string& input) {
    if (fs::is_directory(input)) {
      for (const auto& e : fs::directory_iterator(input)) {
        std::string ext = e.path().extension().string();
        std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
        if (ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".bmp" || ext == ".tif" ||
            ext == ".tiff" || ext == ".pgm" || ext == ".ppm")
          files_.push_back(e.path().string());
      }
      std::sort(files_.begin(), files_.end());
      folder_ = true;
      ok_ = !files_.empty();
      if (!ok_) error_ = "no image files (png, jpg, bmp, tif, pgm, ppm) in folder '" + input + "'";
    } else if (!fs::exists(input)) {
      error_ = "no such file or folder: '" + input + "'";
    } else {
      // FFmpeg's backend reads raw H.264 (the drone recordings) and every common container;
      // letting OpenCV probe its other backends (GStreamer, ...) adds nothing here.
      ok_ = cap_.open(input, cv::CAP_FFMPEG);
      if (!ok_) error_ = "cannot open '" + input + "' as a video (cv::VideoCapture, FFmpeg)";
    }
  }
  bool ok() const { return ok_; }
  bool folder() const { return folder_; }
  const std::string& error() const { return error_; }
  bool next(cv::Mat& frame, std::string& name) {
    if (folder_) {
      while (next_file_ < files_.size()) {
        name = files_[next_file_++];
        frame = cv::imread(name, cv::IMREAD_COLOR);
        if (!frame.empty()) return true;
        std::fprintf(stderr, "dfg-calibrate: '%s' is no readable image: skipped\n", name.c_str());
      }
      return false;
    }
    name = "frame " + std::to_string(frame_++);
    return cap_.read(frame) && !frame.empty();
  }

 private:
  bool ok_ = false, folder_ = false;
  std::string error_;
  std::vector<std::string> files_;
  std::size_t next_file_ = 0;
  cv::VideoCapture cap_;
  int frame_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "dfg-calibrate: camera intrinsics and distortion from a chessboard video or image folder "
      "(OpenCV findChessboardCorners + cornerSubPix + calibrateCamera); writes the calibration "
      "file the drone nodes read and prints the RMS reprojection error"};
  std::string input, output = "camera_calibration.yaml", board_text = "9x6";
  double square = 0.025;
  int step = 0, max_views = 40, min_views = 10;
  bool fix_k3 = false;
  app.add_option(
         "input", input,
         "video file (anything cv::VideoCapture opens: .h264, .mp4, .avi) or folder of images")
      ->required();
  app.add_option("-o,--output", output, "calibration file to write (YAML)")->capture_default_str();
  app.add_option("-b,--board", board_text,
                 "inner corners per row x per column (a board of 10x7 squares has 9x6)")
      ->capture_default_str();
  app.add_option("-s,--square", square, "side of one square (m)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--step", step, "examine every n-th frame (0: 1 for a folder, 3 for a video)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--max-views", max_views, "views used at most, spread over the input")
      ->check(CLI::Range(3, 10000))
      ->capture_default_str();
  app.add_option("--min-views", min_views, "fewer views with the whole board: refuse")
      ->check(CLI::Range(3, 10000))
      ->capture_default_str();
  app.add_flag("--fix-k3", fix_k3, "keep k3 at 0 (narrow lens or few views)");
  CLI11_PARSE(app, argc, argv);

  dfg::calibrate::BoardSpec board;
  if (!parse_size(board_text, board.inner_corners)) {
    std::fprintf(stderr, "dfg-calibrate: --board '%s' is not WxH with 2..100 corners each\n",
                 board_text.c_str());
    return 1;
  }
  board.square_size = square;
  FrameSource src(input);
  if (!src.ok()) {
    std::fprintf(stderr, "dfg-calibrate: %s\n", src.error().c_str());
    return 1;
  }
  if (step == 0) step = src.folder() ? 1 : 3;

  std::vector<View> views;
  cv::Size size;
  int read = 0, examined = 0;
  cv::Mat frame;
  std::string name;
  while (src.next(frame, name)) {
    const int index = read++;
    if (size.empty()) size = frame.size();
    if (frame.size() != size) {
      std::fprintf(stderr, "dfg-calibrate: %s is %dx%d, the first frame %dx%d: all must match\n",
                   name.c_str(), frame.cols, frame.rows, size.width, size.height);
      return 1;
    }
    if (index % step != 0) continue;
    ++examined;
    View v;
    v.frame = index;
    if (dfg::calibrate::find_corners(frame, board, v.corners)) views.push_back(std::move(v));
  }
  std::printf(
      "read %d frames (%dx%d) from %s; the %dx%d board was found whole in %zu of the %d "
      "examined\n",
      read, size.width, size.height, input.c_str(), board.inner_corners.width,
      board.inner_corners.height, views.size(), examined);
  if (static_cast<int>(views.size()) < min_views) {
    std::fprintf(stderr,
                 "dfg-calibrate: too few usable views: %zu with the whole board, at least %d "
                 "needed. Check --board (inner corners: squares per row minus one x per column "
                 "minus one), light and focus, and film the board in many positions: all over "
                 "the image, near the corners, tilted up to 45 degrees, held still a moment.\n",
                 views.size(), min_views);
    return 2;
  }
  const auto used = dfg::calibrate::spread(views, max_views);
  const auto r = dfg::calibrate::calibrate(used, size, board, fix_k3);
  const auto& c = r.calibration;
  std::printf("views used: %d\n", r.views_used);
  std::printf("RMS reprojection error: %.4f px (worst view: frame %d, %.4f px)\n",
              c.reprojection_error, r.worst_view_frame, r.worst_view_error);
  std::printf("fx %.3f fy %.3f cx %.3f cy %.3f\n", c.K(0, 0), c.K(1, 1), c.K(0, 2), c.K(1, 2));
  std::printf("distortion (k1 k2 p1 p2 k3):");
  for (double d : c.distortion) std::printf(" %.6f", d);
  std::printf("\n");
  try {
    dfg::drivers::write_camera_calibration(output, c);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dfg-calibrate: %s\n", e.what());
    return 1;
  }
  std::printf("written: %s\n", output.c_str());
  if (c.reprojection_error > 1.0)
    std::fprintf(stderr,
                 "dfg-calibrate: warning: an RMS error above 1 px means blurred or misdetected "
                 "views; film the board more slowly or with more light\n");
  return 0;
}
