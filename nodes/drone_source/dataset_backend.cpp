#include "dataset_backend.hpp"

#include <spdlog/logger.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "dfg_datasets/euroc.hpp"
#include "dfg_datasets/tum.hpp"
#include "dfg_msg/pose.hpp"
#include "dfg_sim/frames.hpp"
#include "paths.hpp"

namespace fs = std::filesystem;

namespace dfg::drone_source {

namespace {
constexpr int kImages = 0, kImu = 1, kTruth = 2;
const char* const kTimer[3] = {"image", "imu", "truth"};
constexpr Nanos kVelocityHalfWindow = 10'000'000;  // 10 ms either side for the derived velocity
}  // namespace

DatasetBackend::DatasetBackend(Recording rec, const NavdataNoise& nav, const RawNoise& raw,
                               const ReplaySettings& s, std::vector<std::string> notes)
    : rec_(std::move(rec)),
      s_(s),
      imu_model_(nav, raw, s.seed * 0x9E3779B97F4A7C15ull + 7),
      notes_(std::move(notes)) {
  have_truth_ = !rec_.truth.empty();
  // W = the first camera frame
  if (have_truth_) {
    std::optional<Rigid> T_RW;
    if (!rec_.images.empty()) T_RW = rec_.truth.at(rec_.images.front().stamp);
    if (!T_RW) {
      T_RW = rec_.truth.at(rec_.truth.begin());
      notes_.push_back(
          "the ground truth does not cover the first image; W = the camera at the first "
          "ground-truth row");
    }
    T_WR_ = T_RW->inverse();
  }
  // streams
  for (std::size_t i = 0; i < rec_.images.size(); ++i)
    stamps_[kImages].push_back(rec_.images[i].stamp), index_[kImages].push_back(i);
  if (s_.raw_imu) {
    for (std::size_t i = 0; i < rec_.imu.size(); ++i)
      stamps_[kImu].push_back(rec_.imu[i].stamp), index_[kImu].push_back(i);
    if (rec_.imu.empty())
      notes_.push_back("imu_kind raw: the recording has no IMU file, no imu output");
  } else if (have_truth_) {
    // navdata derived from the ground truth: at the IMU's stamps where there are any (EuRoC),
    // else at the ground truth's
    if (!rec_.imu.empty()) {
      for (std::size_t i = 0; i < rec_.imu.size(); ++i)
        if (rec_.imu[i].stamp >= rec_.truth.begin() && rec_.imu[i].stamp <= rec_.truth.end())
          stamps_[kImu].push_back(rec_.imu[i].stamp), index_[kImu].push_back(i);
    } else {
      for (std::size_t i = 0; i < rec_.truth.poses.size(); ++i)
        stamps_[kImu].push_back(rec_.truth.poses[i].stamp), index_[kImu].push_back(i);
    }
  } else {
    notes_.push_back(
        "imu_kind navdata is derived from the ground truth, which this recording lacks: no imu "
        "output");
  }
  for (std::size_t i = 0; i < rec_.truth.poses.size(); ++i)
    stamps_[kTruth].push_back(rec_.truth.poses[i].stamp), index_[kTruth].push_back(i);

  if (s_.images_span_only && !rec_.images.empty()) {
    const Nanos a = rec_.images.front().stamp, b = rec_.images.back().stamp;
    for (int k = 1; k < 3; ++k) {
      std::vector<Nanos> st;
      std::vector<std::size_t> ix;
      for (std::size_t i = 0; i < stamps_[k].size(); ++i)
        if (stamps_[k][i] >= a && stamps_[k][i] <= b)
          st.push_back(stamps_[k][i]), ix.push_back(index_[k][i]);
      stamps_[k] = std::move(st);
      index_[k] = std::move(ix);
    }
  }
  first_ = std::numeric_limits<Nanos>::max();
  for (const auto& st : stamps_) {
    if (!st.empty()) first_ = std::min(first_, st.front());
    total_ += st.size();
  }
  if (total_ == 0) first_ = 0;
}

void DatasetBackend::start(Context& ctx) {
  for (const auto& n : notes_) ctx.log().warn("{}", n);
  if (std::size_t bad = rec_.skipped_rows + rec_.truth.skipped; bad > 0) {
    ctx.count("dropped_out_of_order_rows", static_cast<std::int64_t>(bad));
    ctx.log().warn("{} rows with stamps not after the previous row's were skipped", bad);
  }
  if (!rec_.missing.empty()) {
    ctx.count("missing_images", static_cast<std::int64_t>(rec_.missing.size()));
    std::string list;
    for (std::size_t i = 0; i < rec_.missing.size() && i < 8; ++i)
      list += (i ? ", " : "") + fs::path(rec_.missing[i].path).filename().string();
    if (rec_.missing.size() > 8) list += ", ...";
    ctx.log().warn("{} of {} listed images are missing and are skipped: {}", rec_.missing.size(),
                   rec_.missing.size() + rec_.images.size(), list);
  }
  ctx.log().info("replaying {} dataset {}: {} images, {} imu ({}), {} ground-truth poses{}",
                 rec_.format, rec_.folder, stamps_[kImages].size(), stamps_[kImu].size(),
                 s_.raw_imu ? "raw" : "navdata derived from the ground truth",
                 stamps_[kTruth].size(), rec_.truth_file.empty() ? "" : " from " + rec_.truth_file);
  const Nanos now = ctx.now();
  relative_ = s_.clock == ReplaySettings::Clock::kNow ||
              (s_.clock == ReplaySettings::Clock::kAuto && now >= first_);
  speed_ = s_.speed;
  offset_ = now;
  tty_ = s_.progress == ReplaySettings::Progress::kOn ||
         (s_.progress == ReplaySettings::Progress::kAuto && isatty(STDERR_FILENO));
  if (total_ == 0) {
    ctx.log().warn("nothing to replay");
    ctx.at("done", now);
    return;
  }
  for (int k = 0; k < 3; ++k) schedule(ctx, k);
}

void DatasetBackend::schedule(Context& ctx, int k) {
  if (next_[k] >= stamps_[k].size()) return;
  Nanos stamp = stamps_[k][next_[k]];
  Nanos t = relative_ ? offset_ + static_cast<Nanos>(static_cast<double>(stamp - first_) / speed_)
                      : stamp;
  ctx.at(kTimer[k], t);
}

bool DatasetBackend::derive_navdata(Nanos stamp, msg::Imu& out) {
  auto T = rec_.truth.at(stamp);
  if (!T) return false;
  Nanos a = std::max(rec_.truth.begin(), stamp - kVelocityHalfWindow);
  Nanos b = std::min(rec_.truth.end(), stamp + kVelocityHalfWindow);
  if (b <= a) return false;
  Rigid Ta = T_WR_ * *rec_.truth.at(a), Tb = T_WR_ * *rec_.truth.at(b);
  Vec3 v_W = (Tb.t - Ta.t) / to_seconds(b - a);
  const Mat3 R_WC = (T_WR_ * *T).R;
  const Mat3 M = R_QC();
  // Q frame relative to the start's: R_NQ = R_QC R_WC R_QC^T; v_Q = R_QC R_WC^T v_W
  EulerZYX e = euler_zyx(M * R_WC * M.transposed());
  Vec3 v_Q = M * (R_WC.transposed() * v_W);
  out = imu_model_.navdata(to_seconds(stamp - first_), e.roll, e.pitch, e.yaw, v_Q);
  return true;
}

void DatasetBackend::process(Context& ctx) {
  const std::string_view trig = ctx.trigger();
  if (trig == "done") {
    ctx.finish();
    return;
  }
  int k = trig == "image" ? kImages : trig == "imu" ? kImu : trig == "truth" ? kTruth : -1;
  if (k < 0 || next_[k] >= stamps_[k].size()) return;
  const Nanos stamp = stamps_[k][next_[k]];
  const std::size_t idx = index_[k][next_[k]];
  ++next_[k];
  ++done_;

  if (k == kImages) {
    const ImageRecord& r = rec_.images[idx];
    cv::Mat m = cv::imread(r.path, cv::IMREAD_UNCHANGED);
    if (m.empty() || m.depth() != CV_8U) {
      ctx.count("dropped_unreadable_image");
      ctx.log().warn("image {} cannot be read (or is not 8-bit), skipped", r.path);
    } else {
      bool want_gray = s_.encoding == ReplaySettings::Encoding::kGray ||
                       (s_.encoding == ReplaySettings::Encoding::kNative &&
                        rec_.encoding == msg::Image::Encoding::kGray8);
      cv::Mat conv;
      if (want_gray) {
        if (m.channels() == 3)
          cv::cvtColor(m, conv, cv::COLOR_BGR2GRAY);
        else if (m.channels() == 4)
          cv::cvtColor(m, conv, cv::COLOR_BGRA2GRAY);
        else
          conv = m;
      } else {
        if (m.channels() == 1)
          cv::cvtColor(m, conv, cv::COLOR_GRAY2BGR);
        else if (m.channels() == 4)
          cv::cvtColor(m, conv, cv::COLOR_BGRA2BGR);
        else
          conv = m;
      }
      msg::Image img;
      img.stamp = stamp;
      img.frame_id = "camera";
      img.width = conv.cols;
      img.height = conv.rows;
      img.encoding = want_gray ? msg::Image::Encoding::kGray8 : msg::Image::Encoding::kBgr8;
      img.step = conv.cols * conv.channels();
      img.data.resize(static_cast<std::size_t>(img.step) * img.height);
      for (int y = 0; y < conv.rows; ++y)
        std::copy(conv.ptr<std::uint8_t>(y), conv.ptr<std::uint8_t>(y) + img.step,
                  img.data.data() + static_cast<std::size_t>(y) * img.step);
      img.camera = rec_.camera;
      if (img.camera.width != img.width || img.camera.height != img.height) {
        ctx.count("image_size_differs_from_calibration");
        img.camera.width = img.width;
        img.camera.height = img.height;
      }
      ctx.publish("image", std::move(img));
    }
  } else if (k == kImu) {
    msg::Imu m;
    if (s_.raw_imu) {
      const ImuRecord& r = rec_.imu[idx];
      m.kind = msg::Imu::Kind::kRaw;
      m.gyro = to_msg(r.gyro);  // as recorded (the sensor's own noise)
      m.accel = to_msg(r.accel);
      m.imu_to_camera = to_msg(rec_.T_CI);
      m.stamp = stamp;
      ctx.publish("imu", m);
    } else if (derive_navdata(stamp, m)) {
      m.stamp = stamp;
      ctx.publish("imu", m);
    } else {
      ctx.count("navdata_outside_ground_truth");
    }
  } else {
    const StampedPose& sp = rec_.truth.poses[idx];
    msg::Pose p;
    p.stamp = stamp;
    p.T = to_msg(T_WR_ * Rigid{to_matrix(sp.q), sp.p});
    p.frame_id = "world";
    ctx.publish("ground_truth", p);
  }
  schedule(ctx, k);
  progress(ctx);
  finish_if_done(ctx);
}

void DatasetBackend::progress(Context&) {
  if (!tty_ || total_ == 0) return;
  int pct = static_cast<int>(100 * done_ / total_);
  if (pct == last_pct_) return;
  last_pct_ = pct;
  int bars = pct / 4;
  std::fprintf(stderr, "\r[drone_source] replay [%.*s%*s] %3d%% (%zu/%zu)", bars,
               "#########################", 25 - bars, "", pct, done_, total_);
  if (done_ == total_) std::fprintf(stderr, "\n");
  std::fflush(stderr);
}

void DatasetBackend::finish_if_done(Context& ctx) {
  for (int k = 0; k < 3; ++k)
    if (next_[k] < stamps_[k].size()) return;
  ctx.log().info("replay finished: {} events", done_);
  ctx.finish();
}

std::unique_ptr<DatasetBackend> DatasetBackend::from_params(const Params& p,
                                                            const std::string& graph_dir) {
  const std::string path = p.get<std::string>("dataset");
  if (path.empty())
    throw std::runtime_error(
        "drone_source: backend 'dataset' needs the parameter 'dataset' (a folder)");
  std::vector<std::string> bases;
  if (!p.get<std::string>("base_dir").empty()) bases.push_back(p.get<std::string>("base_dir"));
  if (!graph_dir.empty()) bases.push_back(graph_dir);
  bases.push_back(".");
  bases.push_back(data_root());
  std::vector<std::string> tried;
  auto found = resolve_path(path, bases, tried);
  if (!found || !fs::is_directory(*found)) {
    std::string list;
    for (const auto& t : tried) list += "\n  " + t;
    throw std::runtime_error("drone_source: dataset folder '" + path +
                             "' does not exist; looked at:" + list);
  }
  std::string format = p.get<std::string>("dataset_format");
  if (format == "auto") {
    if (fs::is_directory(fs::path(*found) / "mav0"))
      format = "euroc";
    else if (fs::exists(fs::path(*found) / "rgb.txt") || fs::is_directory(fs::path(*found) / "rgb"))
      format = "tum";
    else
      throw std::runtime_error(
          "drone_source: '" + *found +
          "' is neither a EuRoC folder (mav0/) nor a TUM RGB-D folder (rgb.txt or rgb/); "
          "set dataset_format");
  }
  std::vector<std::string> notes;
  Recording rec;
  if (format == "euroc") {
    rec = load_euroc(*found, p.get<std::string>("euroc_camera"),
                     p.get<std::string>("ground_truth_file"), notes);
  } else {
    auto K = p.get<std::vector<double>>("tum_intrinsics");
    auto D = p.get<std::vector<double>>("tum_distortion");
    if (K.empty())
      throw std::runtime_error(
          "drone_source: '" + *found +
          "' is a TUM RGB-D folder, which does not say its camera's intrinsics: set "
          "tum_intrinsics: [fx, fy, cx, cy] (and tum_distortion) for the camera that took it. TUM "
          "publishes freiburg1 [517.3, 516.5, 318.6, 255.3] with distortion [0.2624, -0.9531, "
          "-0.0054, 0.0026, 1.1633], freiburg2 [520.9, 521.0, 325.1, 249.7] with [0.2312, "
          "-0.7849, -0.0033, -0.0001, 0.9172], freiburg3 [535.4, 539.2, 320.1, 247.6] without "
          "distortion (its images are undistorted)");
    if (K.size() != 4)
      throw std::runtime_error("drone_source: tum_intrinsics must be [fx, fy, cx, cy]");
    if (D.size() != 5)
      throw std::runtime_error("drone_source: tum_distortion must be [k1, k2, p1, p2, k3]");
    rec = load_tum(*found, {K[0], K[1], K[2], K[3]}, {D[0], D[1], D[2], D[3], D[4]},
                   p.get<std::string>("ground_truth_file"), notes);
  }

  const NavdataNoise nav = navdata_noise_from(p);
  const RawNoise raw = raw_noise_from(p);

  ReplaySettings s;
  s.raw_imu = p.get<std::string>("imu_kind") == "raw";
  s.images_span_only = p.get<std::string>("replay_span") == "images";
  const std::string clock = p.get<std::string>("replay_clock");
  s.clock = clock == "stamps" ? ReplaySettings::Clock::kStamps
            : clock == "now"  ? ReplaySettings::Clock::kNow
                              : ReplaySettings::Clock::kAuto;
  s.speed = p.get<double>("replay_speed");
  const std::string prog = p.get<std::string>("progress");
  s.progress = prog == "on"    ? ReplaySettings::Progress::kOn
               : prog == "off" ? ReplaySettings::Progress::kOff
                               : ReplaySettings::Progress::kAuto;
  const std::string enc = p.get<std::string>("encoding");
  s.encoding = enc == "gray"  ? ReplaySettings::Encoding::kGray
               : enc == "bgr" ? ReplaySettings::Encoding::kBgr
                              : ReplaySettings::Encoding::kNative;
  s.seed = static_cast<std::uint64_t>(p.get<std::int64_t>("seed"));
  return std::make_unique<DatasetBackend>(std::move(rec), nav, raw, s, std::move(notes));
}

}  // namespace dfg::drone_source
