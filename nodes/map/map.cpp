#include "map.hpp"

#include <spdlog/logger.h>

#include <cmath>
#include <fstream>

#include "dfg_map_io/octree_bytes.hpp"

namespace dfg::map {
namespace {

bool finite(const msg::Vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}
double probability(double log_odds) { return 1.0 / (1.0 + std::exp(-log_odds)); }
bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

void Map::declare(Contract& c) {
  c.doc(
      "Occupancy map (thesis 5.1, OctoMap): crop to the volume of interest around the drone, "
      "then insert every point as one ray from each camera centre that saw it; publishes the "
      "serialized tree");
  c.input<msg::PointCloud>("cloud",
                           "semi-dense points in W and the camera centres that saw them (all of "
                           "them, or one per point by origin_index)");
  c.input<msg::Pose>("pose",
                     "the drone's camera pose in W; the latest one centres the volume of interest");
  c.input<msg::Trigger>("reset", "clears the map (every cell unknown)").make_optional();
  c.input<msg::Trigger>(
       "save",
       "writes the map to save_path (or to the trigger's reason when it names a .bt/.ot file)")
      .make_optional();
  c.output<msg::OccupancyMap>(
      "map", "the map after each insert (and after a reset): an OctoMap .bt stream");
  c.sync(Sync::kLatest, {"cloud", "pose"});
  c.param<double>("resolution", 0.1, "edge of a leaf cell (m)").range(0.01, 10.0);
  c.param<std::vector<double>>(
       "voi_size", std::vector<double>{5.0, 5.0, 5.0},
       "edges x, y, z (m, in W) of the volume of interest kept around the drone")
      .range(0.1, 1000.0);
  c.param<double>("max_range", 5.0, "rays longer than this are cut and mark no end point (m)")
      .range(0.1, 100.0);
  c.param<double>("l_occ", 0.4, "log-odds added to the cell holding a point").range(0.001, 10.0);
  c.param<double>("l_free", -0.4, "log-odds added to the other cells along a ray")
      .range(-10.0, -0.001);
  c.param<double>("l_min", -1.4, "clamping: lowest log-odds of a cell").range(-20.0, -0.001);
  c.param<double>("l_max", 1.4, "clamping: highest log-odds of a cell").range(0.001, 20.0);
  c.param<double>("occupancy_threshold", 0.5,
                  "probability from which a cell counts as occupied (thesis: below 0.5 is free)")
      .range(0.01, 0.99);
  c.param<std::string>("insert_method", "grid",
                       "same map three ways: grid (cells deduplicated in a dense grid, one-descent "
                       "updates; fastest), batch (octomap computeUpdate + lazy updates + one inner "
                       "update), insert_point_cloud (octomap's insertPointCloud per camera centre)")
      .one_of({"grid", "batch", "insert_point_cloud"});
  c.param<double>("max_range_sigma", 0.0,
                  "points whose range sigma (m, when the cloud carries one) exceeds this are "
                  "left out, counted; 0: every point goes in")
      .range(0.0, 100.0);
  c.param<bool>("publish_map", true, "publish the map after each insert");
  c.param<std::string>("encoding", "bt",
                       "the published map's bytes: bt (maximum-likelihood tree, 2 bits a node) "
                       "or ot (full tree, every node's log-odds, 5 bytes a node: the query "
                       "server then reports how sure the map is of a cell)")
      .one_of({"bt", "ot"});
  c.param<std::string>(
      "save_path", "",
      "file (.bt: max-likelihood, .ot: with probabilities) written on 'save' and at "
      "shutdown ('' for none)");
  // The counters it raises with ctx.count (the README explains them): declared, so that a
  // test may read one that was not raised (yet) as 0, and a misspelt one fails.
  for (const char* name :
       {"dropped_bad_origins", "dropped_bad_pose", "dropped_empty", "dropped_far_from_pose",
        "dropped_inconsistent", "dropped_nan_points", "dropped_no_origins", "dropped_orphan_points",
        "dropped_out_of_extent_points", "resets", "save_failed", "saved",
        "skipped_uncertain_points", "voi_from_cloud"})
    c.counter(name);
}

Map::Map(const Params& p)
    : resolution_(p.get<double>("resolution")),
      max_range_(p.get<double>("max_range")),
      l_occ_(p.get<double>("l_occ")),
      l_free_(p.get<double>("l_free")),
      l_min_(p.get<double>("l_min")),
      l_max_(p.get<double>("l_max")),
      occupancy_threshold_(p.get<double>("occupancy_threshold")),
      max_range_sigma_(p.get<double>("max_range_sigma")),
      method_(p.get<std::string>("insert_method") == "grid"    ? InsertMethod::kGrid
              : p.get<std::string>("insert_method") == "batch" ? InsertMethod::kBatch
                                                               : InsertMethod::kInsertPointCloud),
      publish_map_(p.get<bool>("publish_map")),
      full_tree_(p.get<std::string>("encoding") == "ot"),
      save_path_(p.get<std::string>("save_path")) {
  const auto voi = p.get<std::vector<double>>("voi_size");
  if (voi.size() != 3)
    throw ValueError("parameter 'voi_size': expected 3 edges (x, y, z), got " +
                     std::to_string(voi.size()));
  for (int a = 0; a < 3; ++a) voi_size_[a] = voi[a];
  tree_ = make_tree();
}

std::unique_ptr<LocalOcTree> Map::make_tree() const {
  auto t = std::make_unique<LocalOcTree>(resolution_);
  // octomap takes the sensor model as probabilities: logodds(p_hit) = l_occ, logodds(p_miss) =
  // l_free
  t->setProbHit(probability(l_occ_));
  t->setProbMiss(probability(l_free_));
  t->setClampingThresMin(probability(l_min_));
  t->setClampingThresMax(probability(l_max_));
  t->setOccupancyThres(occupancy_threshold_);
  return t;
}

void Map::process(Context& ctx) {
  const auto trigger = ctx.trigger();
  if (trigger == "cloud") {
    auto cloud = ctx.input<msg::PointCloud>("cloud");
    auto pose = ctx.input<msg::Pose>("pose");
    if (cloud) integrate(ctx, *cloud, pose.get());
  } else if (trigger == "reset") {
    auto t = ctx.input<msg::Trigger>("reset");
    tree_->clear();
    clouds_ = 0;
    map_stamp_ = t ? t->stamp : ctx.now();
    ctx.count("resets");
    ctx.log().info("map cleared ({})", t && !t->reason.empty() ? t->reason : "reset");
    publish(ctx, map_stamp_);
  } else if (trigger == "save") {
    auto t = ctx.input<msg::Trigger>("save");
    std::string path = save_path_;
    if (t && (ends_with(t->reason, ".bt") || ends_with(t->reason, ".ot"))) path = t->reason;
    if (path.empty()) {
      ctx.count("save_failed");
      ctx.log().warn(
          "save requested but no save_path is set and the trigger names no .bt/.ot file");
      return;
    }
    save(ctx, path);
  }
}

void Map::integrate(Context& ctx, const msg::PointCloud& cloud, const msg::Pose* pose) {
  const double stamp_s = to_seconds(cloud.stamp);
  if (pose) {
    if (finite(pose->T.t)) {
      last_position_ = pose->T.t;
    } else {
      ctx.count("dropped_bad_pose");
      ctx.log().warn("pose at {:.3f} s is not finite; the volume of interest stays where it was",
                     to_seconds(pose->stamp));
    }
  }
  if (cloud.points.empty()) {
    ctx.count("dropped_empty");
    ctx.log().warn("cloud at {:.3f} s is empty", stamp_s);
    return;
  }
  // octomap's keys reach +-32768 cells from the origin of W; rays outside would only warn
  const double extent = 0.999 * tree_->getResolution() * 32768.0;
  auto in_extent = [extent](double x, double y, double z) {
    return std::abs(x) < extent && std::abs(y) < extent && std::abs(z) < extent;
  };
  if (const char* why = cloud.inconsistency()) {
    ctx.count("dropped_inconsistent");
    ctx.log().warn("cloud at {:.3f} s: {}: not inserted", stamp_s, why);
    return;
  }
  // The usable centres, each with its points: each point under the one centre its origin_index
  // names (the depth filter), or, without origin_index (the triangulator's two views), all of
  // them stored once under the first and cast from every centre.
  std::vector<LocalOcTree::RayBundle> bundles;
  std::vector<int> bundle_of(cloud.origins.size(), -1);  // origin -> bundle, -1: unusable
  msg::Vec3 mean{0, 0, 0};
  std::int64_t bad_origins = 0;
  for (std::size_t k = 0; k < cloud.origins.size(); ++k) {
    const auto& o = cloud.origins[k];
    if (!finite(o) || !in_extent(o.x, o.y, o.z)) {
      ++bad_origins;
      continue;
    }
    bundle_of[k] = static_cast<int>(bundles.size());
    bundles.push_back({octomap::point3d(static_cast<float>(o.x), static_cast<float>(o.y),
                                        static_cast<float>(o.z)),
                       {}});
    mean.x += o.x;
    mean.y += o.y;
    mean.z += o.z;
  }
  if (bad_origins > 0) ctx.count("dropped_bad_origins", bad_origins);
  if (bundles.empty()) {
    ctx.count("dropped_no_origins");
    ctx.log().warn(
        "cloud at {:.3f} s has no usable camera centre (non-finite or beyond the map's "
        "+-{:.0f} m): no ray to insert",
        stamp_s, extent);
    return;
  }
  const bool per_point = !cloud.origin_index.empty();
  const bool sigmas = !cloud.range_sigmas.empty();
  std::int64_t bad = 0, beyond = 0, orphans = 0, uncertain = 0;
  std::size_t inserted = 0;
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    const auto& p = cloud.points[i];
    if (!(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z))) {
      ++bad;
    } else if (!in_extent(p.x, p.y, p.z)) {
      ++beyond;
    } else if (sigmas && max_range_sigma_ > 0 && cloud.range_sigmas[i] > max_range_sigma_) {
      ++uncertain;
    } else if (!per_point) {
      bundles[0].points.push_back(p.x, p.y, p.z);  // cast from every centre, stored once
      ++inserted;
    } else if (const int b = bundle_of[cloud.origin_index[i]]; b < 0) {
      ++orphans;  // its one centre was unusable: no ray to cast
    } else {
      bundles[static_cast<std::size_t>(b)].points.push_back(p.x, p.y, p.z);
      ++inserted;
    }
  }
  if (bad > 0) {
    ctx.count("dropped_nan_points", bad);
    ctx.log().warn("cloud at {:.3f} s: left out {} non-finite points of {}", stamp_s, bad,
                   cloud.points.size());
  }
  if (beyond > 0) {
    ctx.count("dropped_out_of_extent_points", beyond);
    ctx.log().warn("cloud at {:.3f} s: left out {} points beyond the map's +-{:.0f} m", stamp_s,
                   beyond, extent);
  }
  if (orphans > 0) ctx.count("dropped_orphan_points", orphans);
  if (uncertain > 0) ctx.count("skipped_uncertain_points", uncertain);
  if (inserted == 0) {
    ctx.count("dropped_empty");
    ctx.log().warn("cloud at {:.3f} s has no usable point", stamp_s);
    return;
  }

  // Volume of interest: around the drone's latest position, or the cloud's camera centres while
  // no pose has come in.
  msg::Vec3 centre;
  if (last_position_) {
    centre = *last_position_;
  } else {
    const double n = static_cast<double>(bundles.size());
    centre = {mean.x / n, mean.y / n, mean.z / n};
    ctx.count("voi_from_cloud");
  }
  const octomap::point3d lo(static_cast<float>(centre.x - voi_size_[0] / 2),
                            static_cast<float>(centre.y - voi_size_[1] / 2),
                            static_cast<float>(centre.z - voi_size_[2] / 2));
  const octomap::point3d hi(static_cast<float>(centre.x + voi_size_[0] / 2),
                            static_cast<float>(centre.y + voi_size_[1] / 2),
                            static_cast<float>(centre.z + voi_size_[2] / 2));
  bool seen_from_voi = false;
  for (const auto& b : bundles) {
    const auto& o = b.origin;
    seen_from_voi = seen_from_voi || (o.x() >= lo.x() && o.x() <= hi.x() && o.y() >= lo.y() &&
                                      o.y() <= hi.y() && o.z() >= lo.z() && o.z() <= hi.z());
  }
  if (!seen_from_voi) {
    ctx.count("dropped_far_from_pose");
    ctx.log().warn(
        "cloud at {:.3f} s was seen from ({:.2f}, {:.2f}, {:.2f}), outside the volume of "
        "interest around the drone at ({:.2f}, {:.2f}, {:.2f}): not inserted",
        stamp_s, bundles[0].origin.x(), bundles[0].origin.y(), bundles[0].origin.z(), centre.x,
        centre.y, centre.z);
    return;
  }

  tree_->crop(lo, hi);  // crop before insert (thesis 5.1)
  voi_center_ = centre;
  cropped_ = true;
  if (per_point) {
    tree_->insert_bundles(bundles, max_range_, method_);
  } else {
    std::vector<octomap::point3d> origins;
    origins.reserve(bundles.size());
    for (const auto& b : bundles) origins.push_back(b.origin);
    tree_->insert_cloud(bundles[0].points, origins, max_range_, method_);
  }
  ++clouds_;
  // The pipeline's share of the drone's wait (the controller's capture_to_command is the rest):
  // from the capture of the cloud's image to its insertion, for a cloud newer than the map.
  if (cloud.stamp > map_stamp_) ctx.observe("capture_to_map", ctx.now() - cloud.stamp);
  map_stamp_ = std::max(map_stamp_, cloud.stamp);
  publish(ctx, map_stamp_);
}

void Map::publish(Context& ctx, Nanos stamp) {
  if (!publish_map_) return;
  msg::OccupancyMap m;
  m.stamp = stamp;
  m.resolution = tree_->getResolution();
  if (tree_->size() > 0) m.data = map_io::tree_to_bytes(*tree_, full_tree_);
  const CellCounts counts = tree_->count_cells();
  m.occupied_cells = counts.occupied;
  m.free_cells = counts.free;
  m.voi_center = voi_center_;
  if (cropped_) m.voi_size = {voi_size_[0], voi_size_[1], voi_size_[2]};
  m.clouds = clouds_;
  ctx.publish("map", std::move(m));
}

bool Map::save(Context& ctx, const std::string& path) {
  bool ok = false;
  if (ends_with(path, ".ot")) {
    ok = tree_->write(path);  // full probabilities
  } else {
    std::ofstream f(path, std::ios::binary);
    ok = f && map_io::write_bt(*tree_, f);
  }
  if (!ok) {
    ctx.count("save_failed");
    ctx.log().warn("could not write the map to '{}'", path);
    return false;
  }
  ctx.count("saved");
  ctx.log().info("map saved to '{}' ({} nodes)", path, tree_->size());
  return true;
}

void Map::stop(Context& ctx) {
  if (!save_path_.empty()) save(ctx, save_path_);
}

}  // namespace dfg::map

DFG_NODE(dfg::map::Map, "map")
