#include "query_server.hpp"

#include <spdlog/fmt/fmt.h>
#include <spdlog/logger.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "corridor.hpp"
#include "dfg_map_io/octree_bytes.hpp"
#include "ray_caster.hpp"

namespace dfg::query_server {
namespace {

bool finite(const msg::Transform& T) {
  for (double v : T.R)
    if (!std::isfinite(v)) return false;
  return std::isfinite(T.t.x) && std::isfinite(T.t.y) && std::isfinite(T.t.z);
}

/// The checked volume's position and axes, for the reply (its size is the caller's).
msg::MapQueryResult::Volume volume_of(const CheckRectangle& c, double length) {
  msg::MapQueryResult::Volume v;
  v.origin = {c.centre[0], c.centre[1], c.centre[2]};
  v.direction = {c.direction[0], c.direction[1], c.direction[2]};
  v.width_axis = {c.width_axis[0], c.width_axis[1], c.width_axis[2]};
  v.length = length;
  return v;
}

}  // namespace

void QueryServer::declare(Contract& c) {
  c.doc(
      "Map queries (thesis 5.1): casts rays from a rectangle through the drone, turned by alpha "
      "and beta, and replies the hit rate and median hit distance (optionally unknown space too)");
  c.input<msg::OccupancyMap>("map", "the occupancy map (deserialized once per message)")
      .default_queue(1, QueuePolicy::kDropOldest);
  c.input<msg::Pose>("pose", "the drone's camera pose in W: the rectangle goes through it");
  c.service<msg::MapQuery, msg::MapQueryResult>(
      "collision_check", &QueryServer::check,
      "hit rate HR and median distance of the rays from the turned rectangle, or (mode corridor) "
      "the occupied and unknown cells the body sweeps; rays == 0 and cells == 0 mark a query "
      "that could not be evaluated (then hit_rate = unknown_rate = 1)");
  c.param<double>("spacing", 0.0,
                  "ray spacing on the rectangle (m); 0: the map's resolution (thesis)")
      .range(0.0, 10.0);
  c.param<std::string>(
       "rectangle_frame", "camera",
       "camera: alpha/beta turn from the camera axes; level: from the camera's heading "
       "with W's -y as up (ignores the drone's pitch and roll)")
      .one_of({"camera", "level"});
  c.param<double>("map_l_occ", 0.4,
                  "the map node's l_occ: with a full-tree map (map encoding: ot) a cell's log-odds "
                  "over it is the hits behind it (nearest_observations)")
      .range(0.001, 10.0);
  c.param<int>("max_rays", 100000, "queries needing more rays are refused (fail-safe reply)")
      .range(1, 1e7);
  // The counters it raises with ctx.count (the README explains them): declared, so that a
  // test may read one that was not raised (yet) as 0, and a misspelt one fails.
  for (const char* name :
       {"dropped_bad_map", "dropped_bad_pose", "failsafe_bad_request", "failsafe_no_pose",
        "failsafe_out_of_extent", "pose_outside_map", "queries"})
    c.counter(name);
}

QueryServer::QueryServer(const Params& p)
    : spacing_(p.get<double>("spacing")),
      frame_(p.get<std::string>("rectangle_frame") == "level" ? RectangleFrame::kLevel
                                                              : RectangleFrame::kCamera),
      max_rays_(p.get<std::int64_t>("max_rays")),
      map_l_occ_(p.get<double>("map_l_occ")) {}

void QueryServer::process(Context& ctx) {
  if (ctx.trigger() == "map") {
    if (auto m = ctx.input<msg::OccupancyMap>("map")) load_map(ctx, *m);
  } else if (ctx.trigger() == "pose") {
    auto p = ctx.input<msg::Pose>("pose");
    if (!p) return;
    if (!finite(p->T)) {
      ctx.count("dropped_bad_pose");
      ctx.log().warn("pose at {:.3f} s is not finite: ignored", to_seconds(p->stamp));
      return;
    }
    pose_ = p->T;
  }
}

void QueryServer::load_map(Context& ctx, const msg::OccupancyMap& map) {
  if (map.data.empty()) {  // an empty (e.g. just reset) map
    tree_->clear();
    tree_->setResolution(map.resolution > 0 ? map.resolution : tree_->getResolution());
  } else {
    try {
      tree_ = map_io::tree_from_bytes(map.data);
      log_odds_ = map_io::has_log_odds(map.data);
      // a .ot file has no sensor model: the map's hit log-odds, for counting hits
      if (log_odds_) tree_->setProbHit(1.0 / (1.0 + std::exp(-map_l_occ_)));
    } catch (const map_io::BadTreeBytes& e) {
      ctx.count("dropped_bad_map");
      ctx.log().warn("map at {:.3f} s refused: {}; the previous map stays", to_seconds(map.stamp),
                     e.what());
      return;
    }
  }
  have_map_ = true;
  map_stamp_ = map.stamp;
  voi_center_ = map.voi_center;
  voi_size_ = map.voi_size;
}

msg::MapQueryResult QueryServer::fail_safe(Context& ctx, msg::MapQueryResult r, const char* counter,
                                           const std::string& why) {
  r.rays = r.hits = r.unknown = 0;
  r.hit_rate = 1.0;
  r.unknown_rate = 1.0;
  r.median_distance = 0;
  ctx.count(counter);
  ctx.log().warn("collision check at {:.3f} s not evaluated: {}", to_seconds(r.query_stamp), why);
  return r;
}

// The corridor: the cells the body sweeps towards the direction (corridor.hpp).
msg::MapQueryResult QueryServer::check_corridor_mode(Context& ctx, const msg::MapQuery& q,
                                                     msg::MapQueryResult r) {
  if (!pose_) return fail_safe(ctx, r, "failsafe_no_pose", "no pose yet");
  const double spacing = tree_->getResolution();
  const CheckRectangle look =
      check_rectangle(*pose_, q.alpha, q.beta, spacing, spacing, spacing, frame_);
  r.volume = volume_of(look, q.d_crit);
  r.volume.radius = q.radius;
  r.volume.corridor = true;
  octomap::OcTreeKey probe;
  if (!tree_->coordToKeyChecked(look.centre[0], look.centre[1], look.centre[2], probe))
    return fail_safe(ctx, r, "failsafe_out_of_extent",
                     fmt::format("drone at ({:.0f}, {:.0f}, {:.0f}) m is beyond the map's extent",
                                 look.centre[0], look.centre[1], look.centre[2]));
  const double box = corridor_box_cells(*tree_, look.centre, look.direction, q.d_crit, q.radius);
  if (box > static_cast<double>(max_rays_))
    return fail_safe(ctx, r, "failsafe_bad_request",
                     fmt::format("a corridor of {} m x {} m visits {:.0f} cells, max_rays is {}",
                                 q.d_crit, q.radius, box, max_rays_));
  CorridorResult c;
  if (r.map_empty) {
    // nothing observed: every cell unknown, known free nowhere
    c = check_corridor(octomap::OcTree(tree_->getResolution()), look.centre, look.direction,
                       q.d_crit, q.radius, false, q.unknown_from, q.min_cells);
  } else {
    // a binary (.bt, maximum-likelihood) map says nothing of how sure it is of a cell; a full
    // tree (.ot) does
    c = check_corridor(*tree_, look.centre, look.direction, q.d_crit, q.radius, log_odds_,
                       q.unknown_from, q.min_cells);
  }
  r.cells = c.cells;
  r.occupied = c.occupied;
  r.unknown = c.unknown;
  r.nearest_distance = c.nearest_distance;
  r.nearest_probability = c.nearest_probability;
  r.nearest_observations = c.nearest_observations;
  r.free_distance = c.free_distance;
  r.block_distance = c.block_distance;
  r.hit_rate = c.cells ? static_cast<double>(c.occupied) / c.cells : 0.0;
  // of the cells from unknown_from on; none there (a corridor shorter than it): nothing unknown
  r.unknown_rate =
      c.cells ? (c.far_cells ? static_cast<double>(c.unknown) / c.far_cells : 0.0) : 1.0;
  r.median_distance = c.nearest_distance;
  ctx.count("queries");
  return r;
}

msg::MapQueryResult QueryServer::check(Context& ctx, const msg::MapQuery& q) {
  msg::MapQueryResult r;
  r.stamp = q.stamp;
  r.query_stamp = q.stamp;
  r.map_stamp = have_map_ ? map_stamp_ : 0;
  r.map_age = q.stamp - r.map_stamp;
  r.map_empty = !have_map_ || tree_->size() == 0;

  const double spacing = spacing_ > 0 ? spacing_ : tree_->getResolution();
  const bool corridor = q.mode == msg::MapQuery::Mode::kCorridor;
  if (q.mode != msg::MapQuery::Mode::kRectangle && !corridor)
    return fail_safe(ctx, r, "failsafe_bad_request",
                     fmt::format("unknown mode {}", static_cast<int>(q.mode)));
  const bool numbers_ok =
      std::isfinite(q.alpha) && std::isfinite(q.beta) && std::isfinite(q.d_crit) && q.d_crit > 0 &&
      std::isfinite(q.unknown_from) && q.unknown_from >= 0 &&
      (corridor ? std::isfinite(q.radius) && q.radius > 0
                : std::isfinite(q.width) && std::isfinite(q.height) && q.width > 0 && q.height > 0);
  if (!numbers_ok)
    return fail_safe(ctx, r, "failsafe_bad_request",
                     corridor ? "alpha, beta, d_crit, radius must be finite, the last two > 0, "
                                "unknown_from >= 0"
                              : "alpha, beta, d_crit, width, height must be finite, the last "
                                "three > 0, unknown_from >= 0");
  if (corridor) return check_corridor_mode(ctx, q, r);
  const double rays =
      std::max(1.0, std::round(q.width / spacing)) * std::max(1.0, std::round(q.height / spacing));
  if (rays > static_cast<double>(max_rays_))
    return fail_safe(ctx, r, "failsafe_bad_request",
                     fmt::format("{:.0f} rays for {} x {} m, max_rays is {}", rays, q.width,
                                 q.height, max_rays_));
  if (!pose_) return fail_safe(ctx, r, "failsafe_no_pose", "no pose yet");

  const CheckRectangle rect =
      check_rectangle(*pose_, q.alpha, q.beta, q.width, q.height, spacing, frame_);
  r.volume = volume_of(rect, q.d_crit);
  r.volume.width = q.width;
  r.volume.height = q.height;
  octomap::OcTreeKey probe;
  if (!tree_->coordToKeyChecked(rect.centre[0], rect.centre[1], rect.centre[2], probe))
    return fail_safe(ctx, r, "failsafe_out_of_extent",
                     fmt::format("drone at ({:.0f}, {:.0f}, {:.0f}) m is beyond the map's extent",
                                 rect.centre[0], rect.centre[1], rect.centre[2]));

  // a drone far from the mapped volume sees only unknown space (HR 0): say so once
  const bool outside = have_map_ && voi_size_.x > 0 &&
                       (std::abs(rect.centre[0] - voi_center_.x) > voi_size_.x / 2 ||
                        std::abs(rect.centre[1] - voi_center_.y) > voi_size_.y / 2 ||
                        std::abs(rect.centre[2] - voi_center_.z) > voi_size_.z / 2);
  if (outside) {
    ctx.count("pose_outside_map");
    if (!outside_map_)
      ctx.log().warn(
          "drone at ({:.2f}, {:.2f}, {:.2f}) is outside the mapped volume around ({:.2f}, "
          "{:.2f}, {:.2f}): its rays see unknown space",
          rect.centre[0], rect.centre[1], rect.centre[2], voi_center_.x, voi_center_.y,
          voi_center_.z);
  }
  outside_map_ = outside;

  std::vector<double> hit_distances;
  hit_distances.reserve(rect.starts.size());
  for (const Vec& start : rect.starts) {
    RayResult ray;
    if (r.map_empty) {
      ray.unknown = true;
    } else if (tree_->coordToKeyChecked(start[0], start[1], start[2], probe)) {
      ray = cast_ray(*tree_, start, rect.direction, q.d_crit, q.unknown_from);
    } else {
      ray.unknown = true;  // a start beyond the extent (the drone at its very edge)
    }
    if (ray.hit) hit_distances.push_back(ray.hit_distance);
    if (q.unknown_is_unsafe && ray.unknown) ++r.unknown;
  }
  r.rays = static_cast<std::int32_t>(rect.starts.size());
  r.hits = static_cast<std::int32_t>(hit_distances.size());
  r.hit_rate = static_cast<double>(r.hits) / r.rays;
  r.unknown_rate = static_cast<double>(r.unknown) / r.rays;
  if (!hit_distances.empty()) {
    const std::size_t n = hit_distances.size(), mid = n / 2;
    std::nth_element(hit_distances.begin(), hit_distances.begin() + mid, hit_distances.end());
    double median = hit_distances[mid];
    if (n % 2 == 0)
      median =
          0.5 * (median + *std::max_element(hit_distances.begin(), hit_distances.begin() + mid));
    r.median_distance = median;
  }
  ctx.count("queries");
  return r;
}

}  // namespace dfg::query_server

DFG_NODE(dfg::query_server::QueryServer, "query_server")
