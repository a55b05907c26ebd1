#include "map_quality.hpp"

#include <octomap/OcTree.h>
#include <spdlog/logger.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "dfg_map_io/octree_bytes.hpp"

namespace dfg::map_quality {

namespace {

// -1 unknown, 0 free, 1 occupied
int state(const octomap::OcTree& t, const octomap::point3d& p) {
  const octomap::OcTreeNode* n = t.search(p);
  if (!n) return -1;
  return t.isNodeOccupied(n) ? 1 : 0;
}

bool occupied_near(const octomap::OcTree& t, const octomap::point3d& p, double r) {
  for (int dx = -1; dx <= 1; ++dx)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dz = -1; dz <= 1; ++dz)
        if (state(t, p + octomap::point3d(static_cast<float>(dx * r), static_cast<float>(dy * r),
                                          static_cast<float>(dz * r))) == 1)
          return true;
  return false;
}

}  // namespace

namespace {
Eigen::Matrix3d rotation(const msg::Pose& p) {
  return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(p.T.R.data());
}
Eigen::Vector3d centre(const msg::Pose& p) { return {p.T.t.x, p.T.t.y, p.T.t.z}; }
Eigen::Vector3d vec(const octomap::point3d& p) { return {p.x(), p.y(), p.z()}; }
octomap::point3d point(const Eigen::Vector3d& v) {
  return {static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z())};
}
}  // namespace

FrameError FrameError::between(const msg::Pose& est, const msg::Pose& truth) {
  // x_true = R_t R_e^T (x_est - c_e) + c_t
  FrameError e;
  e.R = rotation(truth) * rotation(est).transpose();
  e.t = centre(truth) - e.R * centre(est);
  return e;
}

octomap::point3d FrameError::apply(const octomap::point3d& p) const {
  return point(R * vec(p) + t);
}

octomap::point3d FrameError::inverse(const octomap::point3d& p) const {
  return point(R.transpose() * (vec(p) - t));
}

void MapQuality::declare(Contract& c) {
  c.doc(
      "Evaluation: the map against an OctoMap of the simulator's true depth images at the true "
      "poses (recall of truly occupied cells, share of map-occupied cells that are truly free)");
  c.input<msg::OccupancyMap>("map", "the maps to score (map/map)").default_queue(16);
  c.input<msg::Image>("depth", "true depth images (drone_source/depth, publish_depth: true)")
      .default_queue(8);
  c.input<msg::Pose>("truth", "true camera poses (drone_source/ground_truth)").default_queue(256);
  c.input<msg::Pose>("estimate",
                     "the pipeline's camera poses (its `pose` output): with frame: drone, each "
                     "map is moved onto the truth by the pose's error at its stamp")
      .default_queue(256)
      .make_optional();
  // Paired by stamp here, not by an exact-stamp sync group: the truth also comes at every IMU
  // stamp (170 Hz), which a group would count as thousands of unmatched drops.
  c.param<double>("resolution", 0.1, "cell edge (m): the map's").range(0.01, 10.0);
  c.param<double>("max_range", 5.0, "true depth beyond this is not inserted (m): the map's max ray")
      .range(0.1, 100.0);
  c.param<double>("ground_y", 1e9,
                  "W y (down) of the ground plane: its cells (within one cell) are not obstacles "
                  "and are left out of both shares; 1e9: no ground")
      .range(-1e9, 1e9);
  c.param<int>("stride", 8, "every stride-th pixel of a depth image in x and y").range(1, 64);
  c.param<int>("every", 5, "every n-th depth image is inserted").range(1, 1000);
  c.param<int>("score_every", 5,
               "every n-th map is scored (scoring walks every cell of the volume)")
      .range(1, 1000);
  c.param<std::string>("frame", "world",
                       "world: the map and the truth cell by cell (the drift since the start "
                       "counts); drone: the map moved onto the truth by the pose's error at "
                       "its stamp (as the controller, asking along the estimated pose, sees it)")
      .one_of({"world", "drone"});
  c.param<std::string>(
      "file", "",
      "CSV, one row per map: stamp_s, truth_occupied, recalled, recalled_tolerant, "
      "map_occupied, truly_free, truly_free_tolerant, unobserved");
  // The counters it raises with ctx.count (the README explains them): declared, so that a
  // test may read one that was not raised (yet) as 0, and a misspelt one fails.
  for (const char* name : {"depth_inserted", "dropped_bad_depth", "dropped_depth_without_truth",
                           "scored_maps", "unscored_maps"})
    c.counter(name);
}

MapQuality::MapQuality(const Params& p)
    : max_range_(p.get<double>("max_range")),
      ground_y_(p.get<double>("ground_y")),
      stride_(p.get<int>("stride")),
      every_(p.get<int>("every")),
      score_every_(p.get<int>("score_every")),
      drone_frame_(p.get<std::string>("frame") == "drone"),
      path_(p.get<std::string>("file")),
      truth_(std::make_unique<octomap::OcTree>(p.get<double>("resolution"))) {}

MapQuality::~MapQuality() {
  if (file_) std::fclose(file_);
}

void MapQuality::start(Context&) {
  if (path_.empty()) return;
  file_ = std::fopen(path_.c_str(), "w");
  if (!file_) throw std::runtime_error("cannot write '" + path_ + "': " + std::strerror(errno));
  std::fprintf(file_,
               "stamp_s,truth_occupied,recalled,recalled_tolerant,map_occupied,truly_free,"
               "truly_free_tolerant,unobserved\n");
}

void MapQuality::insert_truth(const msg::Image& d, const msg::Pose& pose) {
  const auto& cam = d.camera;
  // Pixel -> normalized ray: the simulator renders through the distortion, so undistort.
  std::vector<cv::Point2f> px;
  std::vector<float> z;
  for (int v = stride_ / 2; v < d.height; v += stride_) {
    const auto* row =
        reinterpret_cast<const float*>(d.data.data() + static_cast<std::size_t>(v) * d.step);
    for (int u = stride_ / 2; u < d.width; u += stride_) {
      px.emplace_back(static_cast<float>(u), static_cast<float>(v));
      z.push_back(row[u]);
    }
  }
  std::vector<cv::Point2f> n;
  const cv::Matx33d K(cam.fx, 0, cam.cx, 0, cam.fy, cam.cy, 0, 0, 1);
  const cv::Vec<double, 5> dist(cam.k1, cam.k2, cam.p1, cam.p2, cam.k3);
  cv::undistortPoints(px, n, K, dist);
  const auto& R = pose.T.R;
  const auto& t = pose.T.t;
  const double tw[3] = {t.x, t.y, t.z};
  const octomap::point3d origin(static_cast<float>(t.x), static_cast<float>(t.y),
                                static_cast<float>(t.z));
  octomap::Pointcloud hits;
  for (std::size_t i = 0; i < n.size(); ++i) {
    // nothing hit: the ray is free up to max_range (the sky, or beyond the scene)
    const double zi = z[i] > 0 && std::isfinite(z[i]) ? z[i] : 1e3;
    const double c[3] = {n[i].x * zi, n[i].y * zi, zi};
    double w[3];
    for (std::size_t r = 0; r < 3; ++r)
      w[r] = R[3 * r] * c[0] + R[3 * r + 1] * c[1] + R[3 * r + 2] * c[2] + tw[r];
    hits.push_back(static_cast<float>(w[0]), static_cast<float>(w[1]), static_cast<float>(w[2]));
  }
  // maxrange: endpoints beyond it are not occupied, the ray is free up to it
  truth_->insertPointCloud(hits, origin, max_range_, /*lazy_eval=*/false, /*discretize=*/true);
}

bool MapQuality::error_at(Nanos stamp, FrameError& e, std::string& why) const {
  auto est = estimates_.upper_bound(stamp);
  if (est == estimates_.begin()) {
    why = estimates_.empty() ? "no estimated pose (frame: drone needs the `estimate` input)"
                             : "no estimated pose at or before the map's stamp";
    return false;
  }
  --est;
  const auto truth = truths_.find(est->first);
  if (truth == truths_.end()) {
    why = "no true pose at the estimate's stamp";
    return false;
  }
  e = FrameError::between(*est->second, *truth->second);
  // a NaN in either pose would reach OctoMap's key arithmetic (a float-to-int cast of NaN)
  if (!e.R.allFinite() || !e.t.allFinite()) {
    why = "the estimated or the true pose at the map's stamp is not finite";
    return false;
  }
  return true;
}

bool MapQuality::score(const msg::OccupancyMap& m, Score& s, std::string& error,
                       const FrameError* fe) const {
  s = Score{};
  const double r = truth_->getResolution();
  std::unique_ptr<octomap::OcTree> read;
  if (!m.data.empty()) {
    try {
      read = map_io::tree_from_bytes(m.data);
    } catch (const map_io::BadTreeBytes& e) {
      error = e.what();
      return false;
    }
    if (std::abs(read->getResolution() - r) > 1e-9) {
      error = "map resolution " + std::to_string(read->getResolution()) + " m, the truth's " +
              std::to_string(r) + " m";
      return false;
    }
  }
  if (!read) read = std::make_unique<octomap::OcTree>(r);  // no bytes: an empty map
  const octomap::OcTree& map = *read;
  const octomap::point3d lo(static_cast<float>(m.voi_center.x - m.voi_size.x / 2),
                            static_cast<float>(m.voi_center.y - m.voi_size.y / 2),
                            static_cast<float>(m.voi_center.z - m.voi_size.z / 2));
  const octomap::point3d hi(static_cast<float>(m.voi_center.x + m.voi_size.x / 2),
                            static_cast<float>(m.voi_center.y + m.voi_size.y / 2),
                            static_cast<float>(m.voi_center.z + m.voi_size.z / 2));
  if (!(m.voi_size.x > 0)) {
    error = "the map has no volume of interest yet";
    return false;
  }
  // Leaves are expanded to the finest level so that every count is in cells of `r`. The truth's
  // cells are walked over the map's volume as it lies in the true frame, moved by the pose's
  // error: the axis-aligned box around its eight corners (a degree of heading error makes it a
  // few cells larger; with no error it is the volume itself, and the score the world frame's).
  octomap::point3d tlo = lo, thi = hi;
  if (fe) {
    for (int i = 0; i < 8; ++i) {
      const octomap::point3d c = fe->apply(octomap::point3d(
          (i & 1) ? hi.x() : lo.x(), (i & 2) ? hi.y() : lo.y(), (i & 4) ? hi.z() : lo.z()));
      if (i == 0) tlo = thi = c;
      for (unsigned a = 0; a < 3; ++a) {
        tlo(a) = std::min(tlo(a), c(a));
        thi(a) = std::max(thi(a), c(a));
      }
    }
  }
  auto each_cell = [&](const octomap::OcTree& t, const octomap::point3d& blo,
                       const octomap::point3d& bhi, auto&& f) {
    for (auto it = t.begin_leafs_bbx(blo, bhi), end = t.end_leafs_bbx(); it != end; ++it) {
      if (!t.isNodeOccupied(*it)) continue;
      const int n = 1 << (t.getTreeDepth() - it.getDepth());  // cells per edge
      const double size = it.getSize();
      const octomap::point3d c0 =
          it.getCoordinate() - octomap::point3d(static_cast<float>(size / 2 - r / 2),
                                                static_cast<float>(size / 2 - r / 2),
                                                static_cast<float>(size / 2 - r / 2));
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
          for (int k = 0; k < n; ++k)
            f(c0 + octomap::point3d(static_cast<float>(i * r), static_cast<float>(j * r),
                                    static_cast<float>(k * r)));
    }
  };
  // (the ground plane is the true one: a map cell is tested where it lies in the true frame)
  auto ground = [&](const octomap::point3d& p) { return std::abs(p.y() - ground_y_) <= r; };
  each_cell(*truth_, tlo, thi, [&](const octomap::point3d& p) {
    if (ground(p)) return;
    const octomap::point3d q = fe ? fe->inverse(p) : p;  // where the map has it
    ++s.truth_occupied;
    if (state(map, q) == 1) ++s.recalled;
    if (occupied_near(map, q, r)) ++s.recalled_tolerant;
  });
  each_cell(map, lo, hi, [&](const octomap::point3d& p) {
    const octomap::point3d q = fe ? fe->apply(p) : p;  // where it is in the true frame
    if (ground(q)) return;
    ++s.map_occupied;
    const int st = state(*truth_, q);
    if (st < 0) ++s.unobserved;
    if (st == 0) {
      ++s.truly_free;
      if (!occupied_near(*truth_, q, r)) ++s.truly_free_tolerant;
    }
  });
  return true;
}

void MapQuality::process(Context& ctx) {
  // Poses first: a map is scored with the error at its stamp, whose poses may come in the same
  // step.
  if (auto p = ctx.input<msg::Pose>("truth")) {
    truths_[p->stamp] = p;
    while (truths_.size() > 512) truths_.erase(truths_.begin());
  }
  if (auto p = ctx.input<msg::Pose>("estimate")) {
    estimates_[p->stamp] = p;
    while (estimates_.size() > 512) estimates_.erase(estimates_.begin());
  }
  if (auto m = ctx.input<msg::OccupancyMap>("map")) {
    if (maps_seen_++ % score_every_ != 0) return;
    Score s;
    std::string error;
    FrameError fe;
    if ((drone_frame_ && !error_at(m->stamp, fe, error)) ||
        !score(*m, s, error, drone_frame_ ? &fe : nullptr)) {
      ctx.count("unscored_maps");
      ctx.log().debug("map at {:.3f} s not scored: {}", to_seconds(m->stamp), error);
      return;
    }
    ++maps_;
    ctx.count("scored_maps");
    sum_.truth_occupied += s.truth_occupied;
    sum_.recalled += s.recalled;
    sum_.recalled_tolerant += s.recalled_tolerant;
    sum_.map_occupied += s.map_occupied;
    sum_.truly_free += s.truly_free;
    sum_.truly_free_tolerant += s.truly_free_tolerant;
    sum_.unobserved += s.unobserved;
    if (file_)
      std::fprintf(file_, "%.6f,%lld,%lld,%lld,%lld,%lld,%lld,%lld\n", to_seconds(ctx.now()),
                   s.truth_occupied, s.recalled, s.recalled_tolerant, s.map_occupied, s.truly_free,
                   s.truly_free_tolerant, s.unobserved);
  }
  if (auto d = ctx.input<msg::Image>("depth")) {
    if (d->encoding != msg::Image::Encoding::kDepth32F || !d->consistent()) {
      ctx.count("dropped_bad_depth");
    } else if (depth_frames_++ % every_ == 0) {
      pending_.push_back(d);
      if (pending_.size() > 8) {  // its truth never came
        pending_.pop_front();
        ctx.count("dropped_depth_without_truth");
      }
    }
  }
  for (auto it = pending_.begin(); it != pending_.end();) {
    auto t = truths_.find((*it)->stamp);
    if (t == truths_.end()) {
      ++it;
      continue;
    }
    insert_truth(**it, *t->second);
    ctx.count("depth_inserted");
    it = pending_.erase(it);
  }
}

void MapQuality::stop(Context& ctx) {
  if (file_) {
    std::fclose(file_);
    file_ = nullptr;
  }
  auto pct = [](long long a, long long b) {
    return b > 0 ? 100.0 * static_cast<double>(a) / static_cast<double>(b) : NAN;
  };
  ctx.log().info(
      "map quality over {} maps: recall {:.1f}% ({:.1f}% within one cell) of {} truly occupied "
      "cells; {:.1f}% of {} map-occupied cells truly free ({:.1f}% with no true surface within "
      "one cell), {:.1f}% unobserved by the truth",
      maps_, pct(sum_.recalled, sum_.truth_occupied),
      pct(sum_.recalled_tolerant, sum_.truth_occupied), sum_.truth_occupied,
      pct(sum_.truly_free, sum_.map_occupied), sum_.map_occupied,
      pct(sum_.truly_free_tolerant, sum_.map_occupied), pct(sum_.unobserved, sum_.map_occupied));
}

}  // namespace dfg::map_quality

DFG_NODE(dfg::map_quality::MapQuality, "map_quality")
