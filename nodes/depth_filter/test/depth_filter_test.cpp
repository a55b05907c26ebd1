// The depth filter through the harness. Accuracy: frames rendered by the simulator's ray caster
// at true poses, each published point compared with the true depth of its reference pixel.
// Bad input: blank, dark, corrupt frames, NaN and identical poses, rotation in place, a pose
// jump: each counted, no points, no crash.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "depth_filter.hpp"
#include "dfg/plugin.hpp"
#include "dfg/testing.hpp"
#include "epipolar_search.hpp"
#include "sim_frames.hpp"

using dfg::from_seconds;
using dfg::Nanos;
using dfg::depth_filter::DepthFilter;
using dfg::msg::KeyImage;
using dfg::msg::PointCloud;
using dfg::testing::NodeRunner;
using namespace dfg::depth_filter::testing;
namespace sim = dfg::sim;

namespace {

Nanos frame_time(int k) { return from_seconds(0.1) * (k + 1); }

std::size_t total_points(const NodeRunner& r) {
  std::size_t n = 0;
  for (const auto& c : r.outputs<PointCloud>("cloud")) n += c->points.size();
  return n;
}

/// Every published point against the truth: its z-depth in the reference camera it was seen
/// from (found by its origin) against the rendered depth at the pixel it projects to there.
struct Accuracy {
  std::size_t points = 0, in_range = 0, in_front = 0;
  /// Of in_front: at sky pixels; within 1 px, within 3 px (the patch's half side) of a surface
  /// no more than 0.5 m behind the point (on an occluding contour: see below).
  std::size_t in_front_sky = 0, in_front_edge = 0, in_front_patch = 0;
  double median_rel = NAN;
  /// Of in_range: the relative error within 3 of the point's own relative range sigma (the
  /// published uncertainty means what it says when most are).
  std::size_t within_3_sigma = 0;
};

Accuracy evaluate(const NodeRunner& r, const std::map<std::array<double, 3>, Rendered>& refs) {
  Accuracy a;
  std::vector<double> rel;
  const auto cam = sim_camera();
  for (const auto& c : r.outputs<PointCloud>("cloud")) {
    EXPECT_EQ(c->inconsistency(), nullptr);
    EXPECT_EQ(c->origin_index.size(), c->points.size()) << "one origin named per point";
    EXPECT_EQ(c->range_sigmas.size(), c->points.size()) << "one range sigma per point";
    if (c->inconsistency() || c->origin_index.size() != c->points.size() ||
        c->range_sigmas.size() != c->points.size())
      continue;
    for (std::size_t i = 0; i < c->points.size(); ++i) {
      const auto& o = c->origins[c->origin_index[i]];
      const auto it = refs.find({o.x, o.y, o.z});
      EXPECT_NE(it, refs.end()) << "a point's origin is the centre of a rendered frame";
      if (it == refs.end()) continue;
      const auto& T = it->second.frame.pose.T;
      const Eigen::Matrix3d R =
          Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(T.R.data());
      const Eigen::Vector3d X(c->points[i].x, c->points[i].y, c->points[i].z);
      const Eigen::Vector3d Xc = R.transpose() * (X - Eigen::Vector3d(T.t.x, T.t.y, T.t.z));
      ++a.points;
      const int u = static_cast<int>(std::lround(cam.fx * Xc.x() / Xc.z() + cam.cx));
      const int v = static_cast<int>(std::lround(cam.fy * Xc.y() / Xc.z() + cam.cy));
      if (u < 0 || v < 0 || u >= cam.width || v >= cam.height || Xc.z() <= 0) {
        ++a.in_front;  // not even in its own view: a point that is not there
        continue;
      }
      double truth = it->second.depth_at(u, v);
      if (truth <= 0) truth = INFINITY;  // sky: every point there is in front of the surface
      if (truth - Xc.z() > 0.5) {
        ++a.in_front;
        if (std::isinf(truth)) ++a.in_front_sky;
        const auto nearest_within = [&](int k) {
          double nearest = INFINITY;
          for (int dv = -k; dv <= k; ++dv)
            for (int du = -k; du <= k; ++du) {
              const int uu = std::clamp(u + du, 0, cam.width - 1),
                        vv = std::clamp(v + dv, 0, cam.height - 1);
              const double z = it->second.depth_at(uu, vv);
              if (z > 0) nearest = std::min(nearest, z);
            }
          return nearest;
        };
        const double nearest = nearest_within(1);
        if (nearest - Xc.z() <= 0.5) ++a.in_front_edge;
        if (nearest_within(dfg::depth_filter::kPatchHalf) - Xc.z() <= 0.5) ++a.in_front_patch;
        if (std::getenv("DFG_DF_DUMP"))
          std::printf("front: u %d v %d z %.3f truth %.3f nearest %.3f nearest3 %.3f\n", u, v,
                      Xc.z(), truth, nearest, nearest_within(3));
      }
      if (truth >= 1.0 && truth <= 5.0) {
        ++a.in_range;
        rel.push_back(std::abs(Xc.z() - truth) / truth);
        // |dz| / z = |dd| / d along the bearing: the range sigma relative to the range
        const double rel_sigma = c->range_sigmas[i] / (X - Eigen::Vector3d(o.x, o.y, o.z)).norm();
        if (rel.back() <= 3.0 * rel_sigma) ++a.within_3_sigma;
      }
    }
  }
  if (!rel.empty()) {
    std::nth_element(rel.begin(), rel.begin() + static_cast<std::ptrdiff_t>(rel.size() / 2),
                     rel.end());
    a.median_rel = rel[rel.size() / 2];
  }
  return a;
}

/// Flies `frames` frames of a trajectory through the filter; returns the accuracy.
template <class Trajectory>
Accuracy fly(NodeRunner& r, SimCamera& sim_cam, int frames, Trajectory pose_of) {
  std::map<std::array<double, 3>, Rendered> rendered;
  for (int k = 0; k < frames; ++k) {
    Rendered f = sim_cam.render(pose_of(k), frame_time(k), static_cast<std::uint64_t>(k + 1));
    r.push("frame", f.frame);
    r.step();
    const auto& t = f.frame.pose.T.t;
    rendered.emplace(std::array<double, 3>{t.x, t.y, t.z}, std::move(f));
  }
  return evaluate(r, rendered);
}

void report(const char* what, const Accuracy& a, const NodeRunner& r) {
  std::printf(
      "[%s] points %zu, at 1-5 m %zu (error within 3 sigma %zu), median rel. error %.4f, "
      ">0.5 m in front %zu (%.3f %%); "
      "(sky %zu, within 1 px of a nearer surface %zu, within 3 px %zu); "
      "seeds created %lld, diverged %lld, outliers %lld, expired %lld\n",
      what, a.points, a.in_range, a.within_3_sigma, a.median_rel, a.in_front,
      a.points ? 100.0 * static_cast<double>(a.in_front) / static_cast<double>(a.points) : 0.0,
      a.in_front_sky, a.in_front_edge, a.in_front_patch,
      static_cast<long long>(r.counter("seeds_created")),
      static_cast<long long>(r.counter("seeds_diverged")),
      static_cast<long long>(r.counter("seeds_outlier")),
      static_cast<long long>(r.counter("seeds_expired")));
}

// The baseline motion of the main graph (up and down, about +-0.2 m) with some sideways sway
// and a slow forward drift, 10 fps.
sim::Rigid wobble(int k) {
  const double t = 0.1 * k;
  return camera_at(
      {0.05 * t, 0.12 * std::sin(2 * M_PI * t / 3.1), 1.0 + 0.15 * std::sin(2 * M_PI * t / 2.3)});
}

}  // namespace

TEST(DepthFilter, PylonsAtTruePosesAreAccurate) {
  SimCamera sim_cam(pylons_scene());
  auto r = NodeRunner::of<DepthFilter>();
  const Accuracy a = fly(r, sim_cam, 60, wobble);
  report("pylons", a, r);
  ASSERT_GT(a.in_range, 300u) << "converged points at 1-5 m";
  EXPECT_LE(a.median_rel, 0.03);
  // The published range sigma means what it says: 98.6 % of the errors within 3 sigma.
  EXPECT_GE(static_cast<double>(a.within_3_sigma), 0.95 * static_cast<double>(a.in_range));
  // Points on an occluding contour: the seed's pixel centre may just miss the pylon while its
  // patch (and so its match) is on it; such a point lies within a pixel (5 mm at 2 m) of the
  // pylon's surface, no false obstacle. The target (at most 0.5 % in front) holds against the
  // nearest surface within one pixel; the strict per-pixel count is held to the share measured
  // when the test was written (2.4 %), so that it cannot grow unseen.
  EXPECT_LE(static_cast<double>(a.in_front - a.in_front_edge),
            0.005 * static_cast<double>(a.points));
  EXPECT_LE(static_cast<double>(a.in_front), 0.03 * static_cast<double>(a.points));
}

// The seeds' updates on several threads give the same clouds, byte for byte, and the same
// counters as on one (the outcomes are applied in seed order after the parallel pass).
TEST(DepthFilter, AnyNumberOfThreadsGivesTheSameClouds) {
  SimCamera sim_cam(pylons_scene());
  std::vector<Rendered> frames;
  for (int k = 0; k < 30; ++k)
    frames.push_back(sim_cam.render(wobble(k), frame_time(k), static_cast<std::uint64_t>(k + 1)));
  auto run = [&](int threads, int fill_frames) {
    auto r = NodeRunner::of<DepthFilter>({{"threads", threads}, {"fill_frames", fill_frames}});
    for (const auto& f : frames) {
      r.push("frame", f.frame);
      r.step();
    }
    return r;
  };
  // without and with fill references (their coverage is gathered in the serial pass)
  for (int fill_frames : {0, 2}) {
    auto one = run(1, fill_frames);
    const auto clouds = one.outputs<PointCloud>("cloud");
    ASSERT_GT(total_points(one), 100u);
    if (fill_frames) {
      EXPECT_GT(one.counter("fill_references_created"), 0) << "the case is exercised";
    }
    for (int threads : {2, 3, 8}) {
      auto many = run(threads, fill_frames);
      const auto other = many.outputs<PointCloud>("cloud");
      ASSERT_EQ(other.size(), clouds.size()) << threads << " threads";
      for (std::size_t i = 0; i < clouds.size(); ++i) {
        EXPECT_EQ(other[i]->points, clouds[i]->points) << threads << " threads, cloud " << i;
        EXPECT_EQ(other[i]->origins, clouds[i]->origins) << threads << " threads, cloud " << i;
        EXPECT_EQ(other[i]->origin_index, clouds[i]->origin_index) << threads << " threads";
        EXPECT_EQ(other[i]->range_sigmas, clouds[i]->range_sigmas) << threads << " threads";
      }
      for (const char* c : {"search_found", "search_candidates", "seeds_diverged", "seeds_outlier",
                            "points_published", "search_no_match", "search_ambiguous",
                            "fill_references_created", "seeds_created"})
        EXPECT_EQ(many.counter(c), one.counter(c)) << c << ", " << threads << " threads";
    }
  }
}

// The assisted-flight scenes of thesis 6.6 (experiment 5): one obstacle 5 m ahead of the start
// on a meadow before a hedge. The camera starts 2.5 m closer (the obstacle at about 2.5 m) and
// sways as in the main graph.
struct SceneCase {
  const char* name;
  const char* file;                 ///< in graphs/scenes
  double min_x, max_x, half_width;  ///< the obstacle's box in S (x ahead, |y| below half_width)
  std::size_t min_on_obstacle;
  double max_strict, max_one_px;  ///< shares in front measured per pixel and within 1 px
};

class SceneAccuracy : public ::testing::TestWithParam<SceneCase> {};

TEST_P(SceneAccuracy, ConvergedPointsAreAccurate) {
  const SceneCase& c = GetParam();
  const std::string path = std::string(DFG_SOURCE_DIR) + "/graphs/scenes/" + c.file;
  std::string text;
  {
    std::FILE* f = std::fopen(path.c_str(), "rb");
    ASSERT_NE(f, nullptr) << path;
    char buf[4096];
    for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) text.append(buf, n);
    std::fclose(f);
  }
  SimCamera sim_cam(text);
  auto r = NodeRunner::of<DepthFilter>();
  const Accuracy a = fly(r, sim_cam, 60, [](int k) {
    sim::Rigid T = wobble(k);
    T.t.x += 2.5;
    return T;
  });
  std::size_t on_obstacle = 0;
  for (const auto& cl : r.outputs<PointCloud>("cloud"))
    for (const auto& p : cl->points)
      on_obstacle += p.x >= c.min_x && p.x <= c.max_x && std::abs(p.y) <= c.half_width;
  report(c.name, a, r);
  std::printf("[%s] points on the obstacle %zu\n", c.name, on_obstacle);
  ASSERT_GT(a.in_range, 100u);
  EXPECT_LE(a.median_rel, 0.03);
  // The published range sigma is an honest one: at 3 sigma a Gaussian holds 99.7 %; measured
  // 88-99.7 % on these scenes (the wiry frame and the person least), held at 85 %.
  EXPECT_GE(static_cast<double>(a.within_3_sigma), 0.85 * static_cast<double>(a.in_range));
  // Thin beams and silhouettes before a far background: a seed up to the patch's half side
  // (3 px, 1.3 cm at 2.5 m) beside the contour still matches the obstacle's texture in its patch
  // (the edge fattening of every patch matcher); the target holds against the nearest surface
  // within those 3 px. The strict per-pixel and the 1 px shares are printed and held to
  // the value measured when the test was written (max_strict), so that they cannot grow unseen.
  EXPECT_LE(static_cast<double>(a.in_front - a.in_front_patch),
            0.005 * static_cast<double>(a.points));
  EXPECT_LE(static_cast<double>(a.in_front - a.in_front_edge),
            c.max_one_px * static_cast<double>(a.points));
  EXPECT_LE(static_cast<double>(a.in_front), c.max_strict * static_cast<double>(a.points));
  EXPECT_GE(on_obstacle, c.min_on_obstacle);
}

INSTANTIATE_TEST_SUITE_P(
    Assisted, SceneAccuracy,
    ::testing::Values(
        SceneCase{"textured_pylon", "assisted_textured_pylon.yaml", 4.9, 5.7, 0.4, 50, 0.05, 0.005},
        SceneCase{"weak_pylon", "assisted_weak_pylon.yaml", 4.9, 5.7, 0.4, 20, 0.2, 0.005},
        SceneCase{"person", "assisted_person.yaml", 4.7, 5.6, 0.5, 20, 0.27, 0.005},
        SceneCase{"wiry_frame", "assisted_wiry_frame.yaml", 4.9, 6.3, 0.7, 10, 0.43, 0.02}),
    [](const ::testing::TestParamInfo<SceneCase>& i) { return std::string(i.param.name); });

TEST(DepthFilter, ThinPoleInFrontOfAWall) {
  // a pole of 5 cm diameter 3 m ahead of a printed wall 7 m ahead; the camera sways sideways
  SimCamera sim_cam(R"(
drone: {position: [0, 0, 1]}
objects:
  - {name: wall, type: wall, position: [7, 0, -10], yaw_deg: 90, size: [40, 40],
     texture: {kind: rich}}
  - {name: pole, type: cylinder, position: [3, 0, -1], radius: 0.025, height: 5,
     texture: {kind: noise, color: [60, 60, 60], contrast: 0.2, scale: 0.1}}
)");
  auto r = NodeRunner::of<DepthFilter>();
  fly(r, sim_cam, 40, [](int k) {
    const double t = 0.1 * k;
    return camera_at(
        {0.0, 0.2 * std::sin(2 * M_PI * t / 2.0), 1.0 + 0.05 * std::sin(2 * M_PI * t / 1.7)});
  });
  std::size_t on_pole = 0, total = 0;
  for (const auto& c : r.outputs<PointCloud>("cloud"))
    for (const auto& p : c->points) {
      ++total;
      // the pole's axis is x = 3, y = 0 in S (= W here)
      if (std::hypot(p.x - 3.0, p.y) < 0.15) ++on_pole;
    }
  std::printf("[pole] points %zu, within 0.15 m of the pole's axis %zu\n", total, on_pole);
  EXPECT_GE(on_pole, 10u) << "a 5 cm pole 3 m ahead is two edges against the wall";
}

// A fence of 4 cm bars 12 cm apart 5 m ahead, seen by a camera that steps 7 cm sideways and
// then hovers (1 mm of jitter per frame): every frame then sees the bars from one viewpoint,
// where a bar's neighbour can match as well as the bar itself. Counting each such frame as new
// evidence converges on the alias, points about 3 m in front of the fence (the loose
// thresholds of graphs/pipeline/dense.yaml); with min_update_spacing the hovering frames do
// not update the seeds again, and no such point appears.
TEST(DepthFilter, AHoveringCameraDoesNotConvergeOnRepeatedTexture) {
  std::string scene = R"(
drone: {position: [0, 0, 1]}
objects:
  - {name: hedge, type: wall, position: [20, 0, -10], yaw_deg: 90, size: [40, 40],
     texture: {kind: noise, color: [60, 90, 50], contrast: 0.3, scale: 0.5}}
)";
  for (int i = 0; i < 25; ++i)
    scene += "  - {name: bar_" + std::to_string(i) + ", type: cylinder, position: [5.02, " +
             std::to_string(-1.44 + 0.12 * i) +
             ", 0], radius: 0.02, height: 1.8, texture: {kind: bare, color: [40, 44, 46]}}\n";
  SimCamera sim_cam(scene);
  const auto hover = [](int k) {
    const double jitter = (k % 2 ? 0.001 : -0.001);
    return camera_at({0.0, k == 0 ? 0.0 : 0.07 + jitter, 1.0 + 0.5 * jitter});
  };
  const dfg::Value::Map loose{
      {"min_observations", 5}, {"min_inlier_probability", 0.6}, {"ambiguity_margin", 0.03}};
  auto unguarded = NodeRunner::of<DepthFilter>(loose);
  const Accuracy u = fly(unguarded, sim_cam, 30, hover);
  report("fence, hovering, every frame", u, unguarded);
  dfg::Value::Map spaced = loose;
  spaced["min_update_spacing"] = 0.02;
  auto guarded = NodeRunner::of<DepthFilter>(spaced);
  const Accuracy g = fly(guarded, sim_cam, 30, hover);
  report("fence, hovering, min_update_spacing 0.02", g, guarded);
  EXPECT_GT(u.in_front, 0u) << "the failure this guards against, reproduced";
  EXPECT_GT(guarded.counter("skipped_same_view"), 20);
  EXPECT_EQ(g.in_front, 0u);
}

// The camera of the fill tests: a circle of 0.15 m radius (sideways and up and down) in 1.2 s,
// near its first reference the whole time.
static sim::Rigid circling(int k) {
  const double a = 2 * M_PI * 0.1 * k / 1.2;
  return camera_at({0.0, 0.15 * std::sin(a), 1.0 + 0.15 * std::cos(a)});
}

// A textured box appears 1.2 m ahead, in front of a printed wall, at frame 11, while the camera
// circles (radius 0.15 m) about where it started; with reference_spacing beyond the circle no
// reference is due by distance, the next one only by reference_max_frames (at frame 20), as for
// a camera that moves back and forth near its newest reference. A fill reference every other
// frame seeds the cells where no seed matched (the box) at once; without it the box has no seed
// before frame 20, whose seeds cannot have min_observations (5) by frame 24. Points on the box
// by then, and the bound on the seeds kept.
TEST(DepthFilter, AFillReferenceSeedsWhatComesIntoView) {
  SimCamera sim_cam(R"(
drone: {position: [0, 0, 1]}
objects:
  - {name: wall, type: wall, position: [7, 0, -10], yaw_deg: 90, size: [40, 40],
     texture: {kind: rich}}
  - {name: box, type: box, position: [1.45, 0, 0.4], size: [0.5, 0.6, 1.2],
     texture: {kind: rich, scale: 0.9}, appear_at: 1.05}
)");
  const dfg::Value::Map regular{{"min_observations", 5},
                                {"min_inlier_probability", 0.6},
                                {"reference_spacing", 1.0},
                                {"reference_max_frames", 20}};
  dfg::Value::Map filled = regular;
  filled["fill_frames"] = 2;
  const int frames = 25;  // frames 0 and 20 are references (the 20-frame rule)
  std::size_t on_box[2] = {0, 0};
  std::size_t max_seeds_kept = 0;
  for (int variant = 0; variant < 2; ++variant) {
    auto r = NodeRunner::of<DepthFilter>(variant ? filled : regular);
    for (int k = 0; k < frames; ++k) {
      Rendered f =
          sim_cam.render(circling(k), frame_time(k), static_cast<std::uint64_t>(k + 1), 0.1 * k);
      r.push("frame", f.frame);
      r.step();
      max_seeds_kept = std::max(max_seeds_kept, r.node_as<DepthFilter>().seed_count());
    }
    EXPECT_EQ(r.counter("references_created"), 2) << "frames 0 and 20 only";
    // the box's front face: x = 1.2 m (S = W here), 0.6 m wide, 0.4-1.6 m high
    for (const auto& c : r.outputs<PointCloud>("cloud"))
      for (const auto& p : c->points)
        if (std::abs(p.x - 1.2) < 0.15 && std::abs(p.y) < 0.35 && p.z > 0.3 && p.z < 1.7)
          ++on_box[variant];
    std::printf("[appearing box] fill_frames %d: points on the box %zu, fill references %lld\n",
                variant ? 2 : 0, on_box[variant],
                static_cast<long long>(r.counter("fill_references_created")));
    if (variant) {
      EXPECT_GE(r.counter("fill_references_created"), 1);
    }
  }
  // (a seed of the wall's that the box hid can converge on it by chance: a few)
  EXPECT_LE(on_box[0], 5u) << "without fills no seed on the box has converged by frame 24";
  EXPECT_GE(on_box[1], 50u) << "with them, seeds from frame 12 on converge";
  EXPECT_LE(max_seeds_kept, 4u * 3000u + 4u * 3000u) << "max_references and max_fill_references";
}

// A frame that arrives late (a live run on a machine slower than the camera) neither updates
// the fill references nor makes one; on time, fills go on. Frames 0-13 arrive 50 ms after their
// capture, 14-24 300 ms after it (fill_shed_after_s 0.1).
TEST(DepthFilter, LateFramesShedTheFillsOnly) {
  SimCamera sim_cam(R"(
drone: {position: [0, 0, 1]}
objects:
  - {name: wall, type: wall, position: [7, 0, -10], yaw_deg: 90, size: [40, 40],
     texture: {kind: rich}}
)");
  auto r = NodeRunner::of<DepthFilter>({{"min_observations", 5},
                                        {"min_inlier_probability", 0.6},
                                        {"reference_spacing", 1.0},
                                        {"reference_max_frames", 20},
                                        {"fill_frames", 2},
                                        {"fill_shed_after_s", 0.1}});
  std::int64_t fills_on_time = 0;
  for (int k = 0; k < 25; ++k) {
    Rendered f =
        sim_cam.render(circling(k), frame_time(k), static_cast<std::uint64_t>(k + 1), 0.1 * k);
    r.advance_to(f.frame.stamp + dfg::from_seconds(k < 14 ? 0.05 : 0.3));
    r.push("frame", f.frame);
    r.step();
    if (k == 13) fills_on_time = r.counter("fill_references_created");
  }
  EXPECT_GE(fills_on_time, 1) << "on time, the wall's uncovered cells get fills";
  EXPECT_EQ(r.counter("fill_references_created"), fills_on_time) << "none from a late frame";
  EXPECT_EQ(r.counter("fills_shed"), 11);
  EXPECT_EQ(r.counter("references_created"), 2) << "regular references are not shed";
}

TEST(DepthFilter, BlankAndDarkFramesGiveNoPointsAndAreCounted) {
  auto r = NodeRunner::of<DepthFilter>();
  for (int k = 0; k < 10; ++k) {
    KeyImage f;
    f.stamp = f.image.stamp = frame_time(k);
    f.image.width = 640, f.image.height = 360, f.image.step = 640;
    f.image.camera = sim_camera();
    // even frames blank (uniform grey), odd frames dark (noise at levels 0-7)
    f.image.data.assign(640 * 360, 128);
    if (k % 2)
      for (std::size_t i = 0; i < f.image.data.size(); ++i)
        f.image.data[i] = static_cast<std::uint8_t>((i * 2654435761u >> 13) & 7);
    f.pose.T.t = {0.02 * k, 0, 0};
    r.push("frame", f);
    r.step();
  }
  EXPECT_EQ(r.counter("dropped_blank_frame"), 5);
  EXPECT_EQ(r.counter("dropped_dark_frame"), 5);
  EXPECT_EQ(r.counter("seeds_created"), 0);
  EXPECT_EQ(total_points(r), 0u);
}

TEST(DepthFilter, CorruptImagesAndNaNPosesAreCountedAndSkipped) {
  SimCamera sim_cam(pylons_scene());
  auto r = NodeRunner::of<DepthFilter>();
  for (int k = 0; k < 8; ++k) {
    Rendered f = sim_cam.render(wobble(k), frame_time(k), 1);
    if (k % 2)
      f.frame.pose.T.t.x = NAN;
    else
      f.frame.image.data.resize(100);  // shorter than its size says
    r.push("frame", f.frame);
    r.step();
  }
  EXPECT_EQ(r.counter("dropped_bad_pose"), 4);
  EXPECT_EQ(r.counter("dropped_bad_image"), 4);
  EXPECT_EQ(r.counter("seeds_created"), 0);
  EXPECT_EQ(total_points(r), 0u);
}

TEST(DepthFilter, OldStampsDepthImagesAndDistortedCamerasAreSkipped) {
  SimCamera sim_cam(pylons_scene());
  auto r = NodeRunner::of<DepthFilter>();
  r.push("frame", sim_cam.render(wobble(0), frame_time(5), 1).frame);
  r.step();
  Rendered older = sim_cam.render(wobble(1), frame_time(3), 2);  // older than the first
  r.push("frame", older.frame);
  r.step();
  EXPECT_EQ(r.counter("dropped_out_of_order"), 1);
  Rendered depth = sim_cam.render(wobble(2), frame_time(6), 3);
  depth.frame.image = depth.depth;  // a depth image on the frame port
  depth.frame.image.camera = sim_camera();
  r.push("frame", depth.frame);
  r.step();
  Rendered distorted = sim_cam.render(wobble(3), frame_time(7), 4);
  distorted.frame.image.camera.k1 = -0.25;  // not undistorted: the epipolar lines are curves
  r.push("frame", distorted.frame);
  r.step();
  EXPECT_EQ(r.counter("dropped_bad_image"), 2);
  EXPECT_EQ(r.counter("search_found") + r.counter("search_no_match"), 0)
      << "only the first frame was taken, as a reference";
  EXPECT_EQ(total_points(r), 0u);
}

TEST(DepthFilter, IdenticalPosesGiveNoPoints) {
  SimCamera sim_cam(pylons_scene());
  auto r = NodeRunner::of<DepthFilter>();
  for (int k = 0; k < 15; ++k) {
    // a stalled pose source while the camera really moves
    Rendered f = sim_cam.render(wobble(k), frame_time(k), static_cast<std::uint64_t>(k + 1));
    f.frame.pose.T = sim::to_msg(wobble(0));
    r.push("frame", f.frame);
    r.step();
  }
  EXPECT_EQ(r.counter("skipped_identical_pose"), 14);
  EXPECT_EQ(total_points(r), 0u);
}

TEST(DepthFilter, RotationWithoutTranslationGivesNoPoints) {
  SimCamera sim_cam(pylons_scene());
  auto r = NodeRunner::of<DepthFilter>();
  for (int k = 0; k < 25; ++k) {
    Rendered f = sim_cam.render(camera_at({0, 0, 1}, 0.01 * k), frame_time(k),
                                static_cast<std::uint64_t>(k + 1));
    r.push("frame", f.frame);
    r.step();
  }
  EXPECT_EQ(r.counter("skipped_no_translation"), 24);
  EXPECT_EQ(r.counter("search_found"), 0);
  EXPECT_EQ(total_points(r), 0u);
}

TEST(DepthFilter, APoseJumpResetsTheSeeds) {
  SimCamera sim_cam(pylons_scene());
  auto r = NodeRunner::of<DepthFilter>();
  const int jump_at = 12;
  std::size_t points_before = 0;
  for (int k = 0; k < jump_at + 4; ++k) {
    Rendered f = sim_cam.render(wobble(k), frame_time(k), static_cast<std::uint64_t>(k + 1));
    if (k >= jump_at) f.frame.pose.T.t.y += 1.5;  // the pose estimate jumps sideways
    if (k == jump_at) points_before = total_points(r);
    r.push("frame", f.frame);
    r.step();
  }
  EXPECT_EQ(r.counter("pose_jumps"), 1);
  EXPECT_GT(r.counter("seeds_reset"), 0);
  EXPECT_EQ(total_points(r), points_before)
      << "no seed survives the jump, and new ones need more frames than came after it";
}

TEST(DepthFilter, SeedsPerReferenceAreCapped) {
  SimCamera sim_cam(pylons_scene());
  auto r = NodeRunner::of<DepthFilter>({{"max_seeds", 500}});
  Rendered f = sim_cam.render(wobble(0), frame_time(0), 1);
  r.push("frame", f.frame);
  r.step();
  EXPECT_EQ(r.counter("seeds_created"), 500);
  EXPECT_GT(r.counter("seeds_capped"), 0);
  EXPECT_EQ(r.node_as<DepthFilter>().seed_count(), 500u);
}

TEST(EpipolarSearch, FindsTheTrueDepthOfATexturedWall) {
  // a wall 4 m ahead, camera moved 0.1 m to the right: every matched seed at 4 m
  SimCamera sim_cam(R"(
drone: {position: [0, 0, 1]}
objects:
  - {name: w, type: wall, position: [4, 0, -10], yaw_deg: 90, size: [40, 40], texture: {kind: rich}}
)",
                    0.0);
  Rendered a = sim_cam.render(camera_at({0, 0, 1}), frame_time(0), 1);
  Rendered b = sim_cam.render(camera_at({0, -0.1, 1}), frame_time(1), 2);
  using namespace dfg::depth_filter;
  cv::Mat ga, gb;
  cv::Mat(360, 640, CV_8UC1, a.frame.image.data.data()).convertTo(ga, CV_32F);
  cv::Mat(360, 640, CV_8UC1, b.frame.image.data.data()).convertTo(gb, CV_32F);
  GrayView va{ga.ptr<float>(), 640, 360, 640}, vb{gb.ptr<float>(), 640, 360, 640};
  Pinhole cam;
  cam.fx = cam.fy = 565, cam.cx = 319.5, cam.cy = 179.5, cam.width = 640, cam.height = 360;
  RelativePose T;  // camera b is 0.1 m to the right (x of C) of a
  T.t = {-0.1, 0, 0};
  int found = 0, within = 0;
  for (int v = 40; v < 320; v += 20)
    for (int u = 40; u < 600; u += 20) {
      Patch patch;
      if (!extract_patch(va, u, v, 3.0f, patch)) continue;
      SearchRequest req;
      req.f_ref = cam.bearing(u, v);
      req.px_ref = {u, v};
      req.grad_dir = {1, 0};
      req.rho_mu = 1.0 / 3.0;
      req.rho_lo = 1.0 / 20, req.rho_hi = 2.0;
      req.patch = &patch;
      const SearchResult s = search_epipolar(cam, vb, T, req, SearchParams{});
      if (s.status != SearchResult::Status::kFound) continue;
      ++found;
      const double z = req.f_ref.z() / s.rho;
      within += std::abs(z - 4.0) < 0.1;
      EXPECT_GT(s.tau2, 0);
    }
  EXPECT_GT(found, 100);
  EXPECT_GE(within, found * 95 / 100);
}

// The plugin as the executor loads it: an unresolved symbol (a missing Eigen instantiation once)
// shows here and not in the tests above, which link the node's objects directly.
TEST(Plugin, LoadsThroughTheCatalogAndRuns) {
  const char* dir = std::getenv("DFG_PLUGIN_PATH");
  if (!dir || !*dir) GTEST_SKIP() << "DFG_PLUGIN_PATH not set (ctest sets it)";
  const std::string path = std::string(dir) + "/libdfg_depth_filter.so";
  if (std::FILE* f = std::fopen(path.c_str(), "rb"))
    std::fclose(f);
  else
    GTEST_SKIP() << path << " not built";
  dfg::Catalog catalog;
  ASSERT_TRUE(catalog.load_plugin(path))
      << (catalog.failures().empty() ? "" : catalog.failures()[0].reason);
  const dfg::NodeType* t = catalog.find("depth_filter");
  ASSERT_NE(t, nullptr);
  EXPECT_TRUE(t->contract.self_check().empty());
  auto r = NodeRunner::create(catalog, "depth_filter", {{"max_seeds", 100}});
  SimCamera sim_cam(pylons_scene());
  r.push("frame", sim_cam.render(wobble(0), frame_time(0), 1).frame);
  r.step();
  EXPECT_EQ(r.counter("frames"), 1);
  EXPECT_EQ(r.counter("seeds_created"), 100);
}
