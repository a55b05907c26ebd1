#include "depth_filter.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <system_error>
#include <thread>
#include <utility>
#include <vector>

#include <spdlog/logger.h>
#include <Eigen/Dense>
#include <opencv2/imgproc.hpp>

#include "dfg_geometry/pose_msg.hpp"

namespace dfg::depth_filter {

namespace {

bool to_pose(const msg::Pose& p, CameraPose& out) {
  return geometry::pose_from_msg(p, out.R, out.c);
}

/// X_cur = R X_ref + t for two camera poses in W.
RelativePose relative(const CameraPose& cur, const CameraPose& ref) {
  RelativePose T;
  T.R = cur.R.transpose() * ref.R;
  T.t = cur.R.transpose() * (ref.c - cur.c);
  return T;
}

const char* status_counter(SearchResult::Status s) {
  switch (s) {
    case SearchResult::Status::kFound:
      return "search_found";
    case SearchResult::Status::kBehind:
      return "search_behind";
    case SearchResult::Status::kOutOfView:
      return "search_out_of_view";
    case SearchResult::Status::kEdgeParallel:
      return "search_edge_parallel";
    case SearchResult::Status::kWarpDegenerate:
      return "search_warp_degenerate";
    case SearchResult::Status::kNoMatch:
      return "search_no_match";
    case SearchResult::Status::kAmbiguous:
      return "search_ambiguous";
  }
  return "search_no_match";
}

}  // namespace

void DepthFilter::declare(Contract& c) {
  c.doc(
      "Multi-frame semi-dense depth filter (SVO / REMODE, Vogiatzis & Hernandez 2011): seeds at "
      "strong gradients of reference frames, inverse-range Gaussian x Beta per seed, updated by "
      "an epipolar ZNCC search in every later frame; publishes converged points");
  c.input<msg::KeyImage>("frame",
                         "undistorted frames with their camera poses in W (e.g. a key_image_gate "
                         "with a tiny min_baseline: every frame that moved)")
      .default_queue(4);
  c.output<msg::PointCloud>(
      "cloud", "newly converged points in W and the reference camera centre each was seen from");
  c.param<int>("max_seeds", 3000, "seeds per reference frame at most (the strongest gradients)")
      .range(1, 1000000);
  c.param<int>("seed_cell", 4, "one seed candidate (the strongest gradient) per cell of NxN px")
      .range(1, 64);
  c.param<double>("min_gradient", 12.0, "grey levels per pixel a seed's gradient must exceed")
      .range(0.0, 1000.0);
  c.param<double>("min_patch_std", 3.0, "grey-level standard deviation of a seed's 7x7 patch")
      .range(0.0, 255.0);
  c.param<double>("min_range", 0.5, "nearest range searched (m); the outlier model's width")
      .range(0.01, 100.0);
  c.param<double>("max_range", 20.0, "farthest range searched (m)").range(0.1, 10000.0);
  c.param<double>("initial_range", 3.0, "prior mean range of a new seed (m)").range(0.01, 10000.0);
  c.param<double>("reference_spacing", 0.1,
                  "a frame this far (m) from the newest reference becomes a reference")
      .range(0.0, 100.0);
  c.param<int>("reference_max_frames", 10, "or after this many frames since the newest one")
      .range(1, 100000);
  c.param<int>("max_references", 4, "reference frames whose seeds are updated; older expire")
      .range(1, 64);
  c.param<int>("fill_frames", 0,
               "every this many frames without a reference, a fill reference seeds the cells "
               "where no seed of the others matched (what came into view); 0: none")
      .range(0, 100000);
  c.param<int>(
       "fill_max_seeds", 3000,
       "seeds per fill reference at most; a fill with fewer than a tenth of this is not made")
      .range(1, 1000000);
  c.param<int>("max_fill_references", 4, "fill references kept; older expire").range(1, 64);
  c.param<double>("fill_shed_after_s", 0.0,
                  "a frame older than this when it arrives (capture to now) updates no fill "
                  "reference and makes none: a filter that has fallen behind the camera drops "
                  "its optional work first; 0: never")
      .range(0.0, 10.0);
  c.param<int>("min_observations", 10, "measurements a seed needs before it is published")
      .range(1, 1000);
  c.param<double>("max_relative_sigma", 0.02,
                  "a seed is converged when sigma(rho) / rho is below (about sigma_d / d)")
      .range(1e-6, 10.0);
  c.param<double>("min_inlier_probability", 0.7, "and its inlier probability a / (a + b) above")
      .range(0.0, 1.0);
  c.param<double>("drop_inlier_probability", 0.2,
                  "a seed whose inlier probability falls below "
                  "is dropped as an outlier")
      .range(0.0, 1.0);
  c.param<double>("min_baseline", 0.005,
                  "a frame nearer (m) to a reference does not update its seeds (no parallax)")
      .range(0.0, 100.0);
  c.param<double>("min_update_spacing", 0.0,
                  "a frame nearer (m) to the last frame that updated a reference does not "
                  "update it again: measurements from one viewpoint are not independent "
                  "(the same aliasing on repeated texture); 0: every frame")
      .range(0.0, 100.0);
  c.param<double>("max_frame_motion", 0.5,
                  "camera motion (m) between consecutive frames above which the pose is taken "
                  "for a jump: every seed is dropped")
      .range(1e-3, 1000.0);
  c.param<double>("min_frame_std", 2.0, "a frame with less grey-level contrast is blank: skipped")
      .range(0.0, 255.0);
  c.param<double>("min_frame_mean", 10.0, "a frame darker on average is skipped").range(0.0, 255.0);
  c.param<double>("search_sigmas", 3.0, "the search interval is mu +- this many sigma")
      .range(0.5, 10.0);
  c.param<double>("min_zncc", 0.85, "best patch correlation needed for a match").range(-1.0, 1.0);
  c.param<double>("ambiguity_margin", 0.1,
                  "a second peak (> 2 px away) within this of the best: ambiguous, no update")
      .range(0.0, 2.0);
  c.param<double>("min_edge_cos", 0.3,
                  "|cos| between the seed's gradient and the epipolar line below: no update")
      .range(0.0, 1.0);
  c.param<int>("max_search_steps", 200, "candidates per epipolar search at most").range(3, 100000);
  c.param<int>("threads", 0,
               "threads that update a reference's seeds (0: one per core, at most 8); the "
               "cloud and the counters are the same for any number")
      .range(0, 64);
  for (const char* name : {"frames",
                           "dropped_bad_image",
                           "dropped_bad_pose",
                           "dropped_out_of_order",
                           "dropped_blank_frame",
                           "dropped_dark_frame",
                           "skipped_identical_pose",
                           "skipped_no_translation",
                           "skipped_same_view",
                           "pose_jumps",
                           "references_created",
                           "fill_references_created",
                           "fills_shed",
                           "reference_no_texture",
                           "seeds_created",
                           "seeds_capped",
                           "seeds_diverged",
                           "seeds_outlier",
                           "seeds_expired",
                           "seeds_reset",
                           "points_published",
                           "search_found",
                           "search_behind",
                           "search_out_of_view",
                           "search_edge_parallel",
                           "search_warp_degenerate",
                           "search_no_match",
                           "search_ambiguous",
                           "search_candidates"})
    c.counter(name);
}

DepthFilter::DepthFilter(const Params& p) {
  p_.max_seeds = p.get<int>("max_seeds");
  p_.seed_cell = p.get<int>("seed_cell");
  p_.min_gradient = p.get<double>("min_gradient");
  p_.min_patch_std = p.get<double>("min_patch_std");
  p_.min_range = p.get<double>("min_range");
  p_.max_range = p.get<double>("max_range");
  p_.initial_range = p.get<double>("initial_range");
  p_.reference_spacing = p.get<double>("reference_spacing");
  p_.reference_max_frames = p.get<int>("reference_max_frames");
  p_.max_references = p.get<int>("max_references");
  p_.fill_frames = p.get<int>("fill_frames");
  p_.fill_max_seeds = p.get<int>("fill_max_seeds");
  p_.max_fill_references = p.get<int>("max_fill_references");
  p_.fill_shed_after = from_seconds(p.get<double>("fill_shed_after_s"));
  p_.min_observations = p.get<int>("min_observations");
  p_.max_relative_sigma = p.get<double>("max_relative_sigma");
  p_.min_inlier_probability = p.get<double>("min_inlier_probability");
  p_.drop_inlier_probability = p.get<double>("drop_inlier_probability");
  p_.min_baseline = p.get<double>("min_baseline");
  p_.min_update_spacing = p.get<double>("min_update_spacing");
  p_.max_frame_motion = p.get<double>("max_frame_motion");
  p_.min_frame_std = p.get<double>("min_frame_std");
  p_.min_frame_mean = p.get<double>("min_frame_mean");
  p_.search_sigmas = p.get<double>("search_sigmas");
  p_.search.min_zncc = p.get<double>("min_zncc");
  p_.search.ambiguity_margin = p.get<double>("ambiguity_margin");
  p_.search.min_edge_cos = p.get<double>("min_edge_cos");
  p_.search.max_steps = p.get<int>("max_search_steps");
  if (!(p_.min_range < p_.max_range))
    throw ValueError("depth_filter: min_range must be below max_range");
  const int t = p.get<int>("threads");
  threads_ = t > 0 ? t : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  threads_ = std::min(threads_, kMaxThreads);
}

void DepthFilter::process(Context& ctx) {
  auto frame = ctx.input<msg::KeyImage>("frame");
  if (!frame) return;
  msg::PointCloud out;
  out.stamp = frame->stamp;
  // Only clouds with points: the map counts and logs an empty one as a drop.
  if (on_frame(ctx, *frame, out) && !out.points.empty()) ctx.publish("cloud", std::move(out));
}

std::size_t DepthFilter::seed_count() const {
  std::size_t n = 0;
  for (const auto& r : refs_) n += r.seeds.size();
  return n;
}

void DepthFilter::reset(Context& ctx) {
  const auto n = static_cast<std::int64_t>(seed_count());
  if (n > 0) ctx.count("seeds_reset", n);
  refs_.clear();
}

bool DepthFilter::on_frame(Context& ctx, const msg::KeyImage& frame, msg::PointCloud& out) {
  const msg::Image& img = frame.image;
  ctx.count("frames");
  if (!img.consistent() || img.encoding == msg::Image::Encoding::kDepth32F ||
      !geometry::undistorted_camera_usable(img) || img.width < 2 * kPatchSide ||
      img.height < 2 * kPatchSide) {
    ctx.count("dropped_bad_image");
    ctx.log().warn("frame at {}: corrupt image, depth encoding or unusable camera: skipped",
                   frame.stamp);
    return false;
  }
  CameraPose pose;
  if (!to_pose(frame.pose, pose)) {
    ctx.count("dropped_bad_pose");
    ctx.log().warn("frame at {}: pose holds NaN/Inf or no rotation: skipped", frame.stamp);
    return false;
  }
  if (last_stamp_ && frame.stamp <= *last_stamp_) {
    ctx.count("dropped_out_of_order");
    return false;
  }
  last_stamp_ = frame.stamp;
  // The frame as floats (grey), without a copy of the message's buffer beyond this one.
  const int cv_type = img.encoding == msg::Image::Encoding::kBgr8 ? CV_8UC3 : CV_8UC1;
  const cv::Mat src(img.height, img.width, cv_type, const_cast<std::uint8_t*>(img.data.data()),
                    static_cast<std::size_t>(img.step));
  if (cv_type == CV_8UC3) {
    cv::Mat g;
    cv::cvtColor(src, g, cv::COLOR_BGR2GRAY);
    g.convertTo(gray_, CV_32F);
  } else {
    src.convertTo(gray_, CV_32F);
  }
  cv::Scalar mean, stddev;
  cv::meanStdDev(gray_, mean, stddev);
  // Blank or dark frames would correlate with nothing and count as misses against every seed
  // (driving good seeds out as outliers): they are skipped, not measured.
  if (stddev[0] < p_.min_frame_std) {
    ctx.count("dropped_blank_frame");
    return false;
  }
  if (mean[0] < p_.min_frame_mean) {
    ctx.count("dropped_dark_frame");
    return false;
  }
  if (last_pose_) {
    if (pose.R == last_pose_->R && pose.c == last_pose_->c) {
      // A stalled pose source: the frame carries no new geometry, and made a reference it
      // would bring seeds whose later searches all run at a false baseline.
      ctx.count("skipped_identical_pose");
      return false;
    }
    if ((pose.c - last_pose_->c).norm() > p_.max_frame_motion) {
      // Seeds of earlier references were measured in a frame the pose no longer agrees with.
      ctx.count("pose_jumps");
      ctx.log().warn("frame at {}: the camera moved {:.2f} m since the last frame: seeds reset",
                     frame.stamp, (pose.c - last_pose_->c).norm());
      reset(ctx);
    }
  }
  last_pose_ = pose;

  Pinhole cam;
  cam.fx = img.camera.fx, cam.fy = img.camera.fy, cam.cx = img.camera.cx, cam.cy = img.camera.cy;
  cam.width = img.width, cam.height = img.height;
  GrayView view{gray_.ptr<float>(), gray_.cols, gray_.rows, static_cast<int>(gray_.step1())};

  if (p_.fill_frames > 0) {
    cover_cols_ = (cam.width + kCoverCell - 1) / kCoverCell;
    cover_rows_ = (cam.height + kCoverCell - 1) / kCoverCell;
    covered_.assign(static_cast<std::size_t>(cover_cols_) * static_cast<std::size_t>(cover_rows_),
                    0);
  }
  // Behind the camera (a live run on a slower machine): the fills are what can wait. Under the
  // deterministic clock a frame arrives after the modelled latencies of the nodes before it
  // (a few milliseconds in the shipped graphs), so a bound of a camera period never sheds there.
  // The frame's stamp is its capture on the camera's clock: across machines, only with clocks
  // that agree.
  const bool shed =
      p_.fill_frames > 0 && p_.fill_shed_after > 0 && ctx.now() - frame.stamp > p_.fill_shed_after;
  if (shed) ctx.count("fills_shed");
  bool any_baseline = refs_.empty();
  std::int64_t same_view = 0;
  for (auto& ref : refs_) {
    ++ref.frames_since;
    if (shed && ref.fill) continue;
    bool skip = (pose.c - ref.pose.c).norm() < p_.min_baseline;
    if (!skip) {
      any_baseline = true;
      // A hovering camera sees a static scene from one viewpoint frame after frame: the same
      // match (right or aliased on repeated texture) again, which the filter would take for
      // independent evidence and converge on.
      if (ref.last_update_c && (pose.c - *ref.last_update_c).norm() < p_.min_update_spacing) {
        ++same_view;
        skip = true;
      }
    }
    if (skip) {
      // Not searched in this frame: its seeds cover what they cover, as far as anyone knows.
      if (p_.fill_frames > 0)
        for (const Seed& s : ref.seeds) cover(ref, s, pose, cam);
      continue;
    }
    ref.last_update_c = pose.c;
    update_reference(ctx, ref, cam, view, pose, out);
  }
  if (!any_baseline) ctx.count("skipped_no_translation");
  if (same_view) ctx.count("skipped_same_view", same_view);

  // The newest regular reference (refs_ is in the order they were made).
  const Reference* newest = nullptr;
  for (const Reference& r : refs_)
    if (!r.fill) newest = &r;
  const bool need_ref = !newest || (pose.c - newest->pose.c).norm() > p_.reference_spacing ||
                        newest->frames_since >= p_.reference_max_frames;
  if (need_ref) {
    make_reference(ctx, frame.stamp, pose, cam, view, false);
  } else if (p_.fill_frames > 0 && !shed && refs_.back().frames_since >= p_.fill_frames) {
    // Whatever no regular reference's seed matched in this frame (an obstacle that came into
    // view, what a turn reveals) would otherwise wait for the next regular reference, which a
    // camera that moves back and forth near the newest one makes only every
    // reference_max_frames.
    make_reference(ctx, frame.stamp, pose, cam, view, true);
  }
  // Expiry, the oldest first, each kind against its own bound.
  int regulars = 0, fills = 0;
  for (const Reference& r : refs_) (r.fill ? fills : regulars) += 1;
  for (auto it = refs_.begin(); it != refs_.end();) {
    int& n = it->fill ? fills : regulars;
    const int cap = it->fill ? p_.max_fill_references : p_.max_references;
    if (n > cap) {
      if (!it->seeds.empty())
        ctx.count("seeds_expired", static_cast<std::int64_t>(it->seeds.size()));
      it = refs_.erase(it);
      --n;
    } else {
      ++it;
    }
  }
  return true;
}

void DepthFilter::cover(const Reference& ref, const Seed& s, const CameraPose& cur,
                        const Pinhole& cam) {
  // Only regular references cover: what came into view is seeded again by every fill until a
  // regular reference holds it, and seeds from several views converge on it sooner (the
  // emerging obstacle of docs/evaluation.md's experiment 3: 1.25 s median against 1.55 s when
  // fills covered too).
  if (ref.fill || !(s.state.mu > 0)) return;
  const Eigen::Vector3d X = ref.pose.R * (s.f / s.state.mu) + ref.pose.c;
  const Eigen::Vector3d Xc = cur.R.transpose() * (X - cur.c);
  if (!(Xc.z() > 1e-6)) return;
  const Eigen::Vector2d px = cam.project(Xc);
  if (!(px.x() >= 0 && px.y() >= 0 && px.x() < cam.width && px.y() < cam.height)) return;
  covered_[cover_index(static_cast<int>(px.x()), static_cast<int>(px.y()))] = 1;
}

namespace {

// What one seed's update came to; the serial pass after the parallel one acts on it in seed
// order, so the cloud and the seeds left are the same for any number of threads.
enum class Outcome : std::uint8_t { kKeep, kDiverged, kOutlier, kPublished };

// Counts of one block of seeds, summed after the parallel pass.
struct Tally {
  std::int64_t by_status[7] = {0, 0, 0, 0, 0, 0, 0};
  std::int64_t candidates = 0;
};

}  // namespace

void DepthFilter::update_reference(Context& ctx, Reference& ref, const Pinhole& cam,
                                   const GrayView& img, const CameraPose& cur,
                                   msg::PointCloud& out) {
  const RelativePose T = relative(cur, ref.pose);
  const double rho_min = 1.0 / p_.max_range, rho_max = 1.0 / p_.min_range;
  const std::size_t n = ref.seeds.size();
  outcome_.assign(n, 0);
  status_.assign(n, static_cast<std::uint8_t>(SearchResult::Status::kNoMatch));

  // Each seed's search and update reads the frame and writes only its own seed: blocks of
  // seeds run on the node's threads.
  auto update_seeds = [&](std::size_t begin, std::size_t end, Tally& tally) {
    for (std::size_t i = begin; i < end; ++i) {
      Seed& s = ref.seeds[i];
      SearchRequest req;
      req.f_ref = s.f;
      req.px_ref = s.px;
      req.grad_dir = s.grad_dir;
      req.rho_mu = std::clamp(s.state.mu, rho_min, rho_max);
      const double span = p_.search_sigmas * s.state.sigma();
      req.rho_lo = std::max(rho_min, s.state.mu - span);
      req.rho_hi = std::min(rho_max, s.state.mu + span);
      req.patch = &s.patch;
      Outcome o = Outcome::kKeep;
      if (!(req.rho_lo < req.rho_hi)) {
        o = Outcome::kDiverged;  // the interval left [1/max_range, 1/min_range]
      } else {
        const SearchResult r = search_epipolar(cam, img, T, req, p_.search);
        status_[i] = static_cast<std::uint8_t>(r.status);
        ++tally.by_status[static_cast<int>(r.status)];
        tally.candidates += r.candidates;
        if (r.status == SearchResult::Status::kFound) {
          if (!update(s.state, r.rho, r.tau2)) o = Outcome::kDiverged;
        } else if (r.status == SearchResult::Status::kNoMatch) {
          record_miss(s.state);
        }
      }
      if (o == Outcome::kKeep) {
        const double pi = s.state.inlier_probability();
        if (pi < p_.drop_inlier_probability)
          o = Outcome::kOutlier;
        else if (!(s.state.mu > 0.5 * rho_min && s.state.mu < 2.0 * rho_max))
          o = Outcome::kDiverged;
        else if (s.state.observations >= p_.min_observations &&
                 s.state.relative_sigma() < p_.max_relative_sigma && pi > p_.min_inlier_probability)
          o = Outcome::kPublished;  // converged: the point goes out, the seed's work is done
      }
      outcome_[i] = static_cast<std::uint8_t>(o);
    }
  };
  Tally total;
  const int workers = n >= kMinSeedsPerThread * 2 ? threads_ : 1;
  if (workers <= 1) {
    update_seeds(0, n, total);
  } else {
    std::vector<Tally> tallies(static_cast<std::size_t>(workers));
    std::vector<std::thread> helpers;
    helpers.reserve(static_cast<std::size_t>(workers - 1));
    const std::size_t block =
        (n + static_cast<std::size_t>(workers) - 1) / static_cast<std::size_t>(workers);
    int started = 1;
    try {
      for (int k = 1; k < workers; ++k, ++started) {
        const std::size_t b = block * static_cast<std::size_t>(k), e = std::min(n, b + block);
        helpers.emplace_back(update_seeds, b, e, std::ref(tallies[static_cast<std::size_t>(k)]));
      }
    } catch (const std::system_error&) {
      // fewer threads than asked: this one takes the blocks that got none
    }
    update_seeds(0, std::min(n, block), tallies[0]);
    for (int k = started; k < workers; ++k) {
      const std::size_t b = block * static_cast<std::size_t>(k);
      if (b < n) update_seeds(b, std::min(n, b + block), tallies[static_cast<std::size_t>(k)]);
    }
    for (auto& h : helpers) h.join();
    for (const Tally& t : tallies) {
      for (int k = 0; k < 7; ++k) total.by_status[k] += t.by_status[k];
      total.candidates += t.candidates;
    }
  }

  // In seed order: the converged points into the cloud, the others kept or dropped.
  std::int64_t diverged = 0, outliers = 0, published = 0;
  std::size_t keep = 0;
  for (std::size_t i = 0; i < n; ++i) {
    Seed& s = ref.seeds[i];
    switch (static_cast<Outcome>(outcome_[i])) {
      case Outcome::kDiverged:
        ++diverged;
        continue;
      case Outcome::kOutlier:
        ++outliers;
        continue;
      case Outcome::kPublished: {
        if (p_.fill_frames > 0) cover(ref, s, cur, cam);
        const Eigen::Vector3d X = ref.pose.R * (s.f / s.state.mu) + ref.pose.c;
        out.points.push_back(
            {static_cast<float>(X.x()), static_cast<float>(X.y()), static_cast<float>(X.z())});
        // One origin per reference (the points of a reference come one after the other), each
        // point naming its own: the map casts its one ray from there.
        const msg::Vec3 o{ref.pose.c.x(), ref.pose.c.y(), ref.pose.c.z()};
        if (out.origins.empty() || out.origins.back().x != o.x || out.origins.back().y != o.y ||
            out.origins.back().z != o.z)
          out.origins.push_back(o);
        out.origin_index.push_back(static_cast<std::uint32_t>(out.origins.size() - 1));
        // range d = 1 / rho, so sigma_d = sigma_rho / rho^2 to first order
        out.range_sigmas.push_back(static_cast<float>(s.state.sigma() / (s.state.mu * s.state.mu)));
        ++published;
        continue;
      }
      case Outcome::kKeep:
        break;
    }
    if (p_.fill_frames > 0) {
      // A seed that matched, or was not searched for a reason other than a change of what the
      // camera sees there, covers its cell; one that found no match (something in front of
      // it now, or never a good seed) does not.
      const auto st = static_cast<SearchResult::Status>(status_[i]);
      if (st != SearchResult::Status::kNoMatch && st != SearchResult::Status::kOutOfView &&
          st != SearchResult::Status::kBehind)
        cover(ref, s, cur, cam);
    }
    if (keep != i) ref.seeds[keep] = std::move(s);
    ++keep;
  }
  ref.seeds.resize(keep);
  for (int k = 0; k < 7; ++k)
    if (total.by_status[k] > 0)
      ctx.count(status_counter(static_cast<SearchResult::Status>(k)), total.by_status[k]);
  if (total.candidates) ctx.count("search_candidates", total.candidates);
  if (diverged) ctx.count("seeds_diverged", diverged);
  if (outliers) ctx.count("seeds_outlier", outliers);
  if (published) ctx.count("points_published", published);
}

void DepthFilter::make_reference(Context& ctx, Nanos stamp, const CameraPose& pose,
                                 const Pinhole& cam, const GrayView& img, bool fill) {
  struct Candidate {
    float mag;
    int u, v;
    float gx, gy;
  };
  std::vector<Candidate> cands;
  const int border = kPatchHalf + 1;
  const int cell = p_.seed_cell;
  const float min_mag2 = static_cast<float>(p_.min_gradient * p_.min_gradient);
  // One candidate per cell: seeds spread over every edge instead of piling up on the strongest.
  for (int y0 = border; y0 < img.height - border; y0 += cell)
    for (int x0 = border; x0 < img.width - border; x0 += cell) {
      if (fill && covered_[cover_index(x0 + cell / 2, y0 + cell / 2)]) continue;
      Candidate best{0, -1, -1, 0, 0};
      for (int y = y0; y < std::min(y0 + cell, img.height - border); ++y)
        for (int x = x0; x < std::min(x0 + cell, img.width - border); ++x) {
          const float gx = 0.5f * (img.at(x + 1, y) - img.at(x - 1, y));
          const float gy = 0.5f * (img.at(x, y + 1) - img.at(x, y - 1));
          const float m2 = gx * gx + gy * gy;
          if (m2 > best.mag) best = {m2, x, y, gx, gy};
        }
      if (best.u >= 0 && best.mag >= min_mag2 && best.mag > 0) cands.push_back(best);
    }
  if (fill && cands.size() < static_cast<std::size_t>(std::max(1, p_.fill_max_seeds / 10)))
    return;  // little new in view: not worth a reference
  const auto cap = static_cast<std::size_t>(fill ? p_.fill_max_seeds : p_.max_seeds);
  if (cands.size() > cap) {
    std::nth_element(cands.begin(), cands.begin() + static_cast<std::ptrdiff_t>(cap), cands.end(),
                     [](const Candidate& a, const Candidate& b) { return a.mag > b.mag; });
    ctx.count("seeds_capped", static_cast<std::int64_t>(cands.size() - cap));
    cands.resize(cap);
  }
  Reference ref;
  ref.fill = fill;
  ref.stamp = stamp;
  ref.pose = pose;
  ref.seeds.reserve(cands.size());
  const double rho_range = 1.0 / p_.min_range;
  const double mu0 = 1.0 / p_.initial_range;
  for (const auto& c : cands) {
    Seed s;
    if (!extract_patch(img, c.u, c.v, static_cast<float>(p_.min_patch_std), s.patch)) continue;
    s.px = {c.u, c.v};
    s.f = cam.bearing(c.u, c.v);
    s.grad_dir = Eigen::Vector2d(c.gx, c.gy).normalized();
    s.state = SeedState::prior(mu0, rho_range);
    ref.seeds.push_back(s);
  }
  ctx.count(fill ? "fill_references_created" : "references_created");
  if (ref.seeds.empty()) {
    ctx.count("reference_no_texture");
    return;  // nothing to track; the next frame tries again
  }
  ctx.count("seeds_created", static_cast<std::int64_t>(ref.seeds.size()));
  refs_.push_back(std::move(ref));
}

}  // namespace dfg::depth_filter

DFG_NODE(dfg::depth_filter::DepthFilter, "depth_filter")
