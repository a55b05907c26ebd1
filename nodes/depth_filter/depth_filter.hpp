#pragma once
// depth_filter: a multi-frame, semi-dense, probabilistic depth filter in the family of SVO and
// REMODE (Vogiatzis & Hernandez 2011). Seeds at pixels of strong gradient in reference frames,
// one inverse-range Gaussian x Beta posterior each, updated by an epipolar search in every later
// frame; a seed that converges becomes a published point, one that diverges is dropped.
#include <cstdint>
#include <deque>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "dfg/node.hpp"
#include "dfg_msg/vision.hpp"
#include "epipolar_search.hpp"
#include "seed.hpp"

namespace dfg::depth_filter {

/// A camera pose in W: X_w = R * X_c + c.
struct CameraPose {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
};

struct Seed {
  SeedState state;
  Eigen::Vector3d f;         ///< unit bearing in the reference camera
  Eigen::Vector2d px;        ///< pixel in the reference image
  Eigen::Vector2d grad_dir;  ///< unit gradient direction there
  Patch patch;
};

struct Reference {
  Nanos stamp = 0;
  CameraPose pose;
  std::vector<Seed> seeds;
  int frames_since = 0;  ///< frames that came after it
  /// The camera centre of the last frame that updated its seeds (none yet: empty).
  std::optional<Eigen::Vector3d> last_update_c;
  /// A fill reference: seeded only where no seed of the others matched (param fill_frames).
  bool fill = false;
};

struct FilterParams {
  int max_seeds = 3000;
  int seed_cell = 4;
  double min_gradient = 12.0;
  double min_patch_std = 3.0;
  double min_range = 0.5, max_range = 20.0, initial_range = 3.0;
  double reference_spacing = 0.1;
  int reference_max_frames = 10;
  int max_references = 4;
  int fill_frames = 0;
  int fill_max_seeds = 3000;
  int max_fill_references = 4;
  Nanos fill_shed_after = 0;  ///< fill_shed_after_s; 0: never
  int min_observations = 10;
  double max_relative_sigma = 0.02;
  double min_inlier_probability = 0.7;
  double drop_inlier_probability = 0.2;
  double min_baseline = 0.005;
  double min_update_spacing = 0.0;
  double max_frame_motion = 0.5;
  double min_frame_std = 2.0;
  double min_frame_mean = 10.0;
  double search_sigmas = 3.0;
  SearchParams search;
};

class DepthFilter final : public Node {
 public:
  static void declare(Contract& c);
  explicit DepthFilter(const Params& p);
  void process(Context& ctx) override;

  /// The work for one frame (public for the benchmark): updates every reference's seeds,
  /// appends the converged points to `out`, maybe makes the frame a reference. False when the
  /// frame was skipped (bad or blank image, bad or stalled pose).
  bool on_frame(Context& ctx, const msg::KeyImage& frame, msg::PointCloud& out);
  std::size_t seed_count() const;
  const std::deque<Reference>& references() const { return refs_; }

 private:
  void update_reference(Context& ctx, Reference& ref, const Pinhole& cam, const GrayView& img,
                        const CameraPose& cur, msg::PointCloud& out);
  void make_reference(Context& ctx, Nanos stamp, const CameraPose& pose, const Pinhole& cam,
                      const GrayView& img, bool fill);
  /// Marks the coverage cell the seed's current estimate projects to in the current frame.
  void cover(const Reference& ref, const Seed& s, const CameraPose& cur, const Pinhole& cam);
  void reset(Context& ctx);

  FilterParams p_;
  std::deque<Reference> refs_;
  std::optional<CameraPose> last_pose_;
  std::optional<Nanos> last_stamp_;
  cv::Mat gray_;  ///< the current frame as floats, reused
  /// Threads for a reference's seeds (param `threads`). Why threads of the node's own: the
  /// seeds' searches are most of the main job's time, independent of each other, and the
  /// deterministic executor runs one node at a time.
  int threads_ = 1;
  static constexpr int kMaxThreads = 8;
  /// A reference with fewer seeds per thread than this is updated on one (a thread's start
  /// costs about as much as a few dozen searches).
  static constexpr std::size_t kMinSeedsPerThread = 128;
  std::vector<std::uint8_t> outcome_;  ///< per seed, the update's outcome (scratch, reused)
  std::vector<std::uint8_t> status_;   ///< per seed, its search's status (scratch, reused)
  /// Coverage of the current frame, one flag per kCoverCell x kCoverCell px: a seed of a
  /// regular reference matched there (or could not be searched for a reason that is not a
  /// change of the scene). Fill references seed only the cells left uncovered.
  std::vector<std::uint8_t> covered_;
  int cover_cols_ = 0, cover_rows_ = 0;
  static constexpr int kCoverCell = 16;
  /// The coverage cell of pixel (u, v) of the current frame (inside it).
  std::size_t cover_index(int u, int v) const {
    return static_cast<std::size_t>(v / kCoverCell) * static_cast<std::size_t>(cover_cols_) +
           static_cast<std::size_t>(u / kCoverCell);
  }
};

}  // namespace dfg::depth_filter
