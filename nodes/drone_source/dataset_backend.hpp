#pragma once
// The dataset replay behind drone_source's `backend: dataset`: EuRoC MAV or TUM RGB-D folders,
// replayed with the files' own stamps on ctx.at() timers (one chain per stream: images, IMU,
// ground truth). Under the deterministic clock the timers sit at the recorded stamps (as fast as
// possible); on a wall clock they are offset to start now and run at replay_speed.
#include <memory>
#include <string>
#include <vector>

#include "backend.hpp"
#include "dfg/value.hpp"
#include "dfg_datasets/recording.hpp"
#include "dfg_msg/imu.hpp"
#include "dfg_sim/imu_model.hpp"

namespace dfg::drone_source {

struct ReplaySettings {
  bool raw_imu = false;
  bool images_span_only = false;  ///< replay only [first image, last image]
  enum class Clock { kAuto, kStamps, kNow } clock = Clock::kAuto;
  double speed = 1.0;
  enum class Progress { kAuto, kOn, kOff } progress = Progress::kAuto;
  enum class Encoding { kNative, kGray, kBgr } encoding = Encoding::kNative;
  std::uint64_t seed = 1;
};

class DatasetBackend final : public Backend {
 public:
  DatasetBackend(Recording rec, const NavdataNoise& nav, const RawNoise& raw,
                 const ReplaySettings& s, std::vector<std::string> notes);
  /// From the node's parameters; throws std::runtime_error (naming the path) on a missing folder.
  /// `graph_dir`: the graph file's folder (NodeEnv), where a relative dataset folder is looked up
  /// after `base_dir`.
  static std::unique_ptr<DatasetBackend> from_params(const Params& p, const std::string& graph_dir);

  void start(Context& ctx) override;
  void process(Context& ctx) override;

  const Recording& recording() const { return rec_; }

 private:
  void schedule(Context& ctx, int stream);
  void finish_if_done(Context& ctx);
  void progress(Context& ctx);
  bool derive_navdata(Nanos stamp, msg::Imu& out);

  Recording rec_;
  ReplaySettings s_;
  ImuModel imu_model_;
  std::vector<std::string> notes_;
  Rigid T_WR_;  // recording world -> W (the first camera frame)
  bool have_truth_ = false;
  // streams: 0 images, 1 imu, 2 truth; each a list of stamps (indices into rec_)
  std::vector<Nanos> stamps_[3];
  std::vector<std::size_t> index_[3];
  std::size_t next_[3] = {0, 0, 0};
  Nanos first_ = 0;
  Nanos offset_ = 0;
  double speed_ = 1.0;
  bool relative_ = false;
  std::size_t done_ = 0, total_ = 0;
  int last_pct_ = -1;
  bool tty_ = false;
};

}  // namespace dfg::drone_source
