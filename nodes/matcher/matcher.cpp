#include "matcher.hpp"

#include <spdlog/logger.h>

#include <algorithm>
#include <vector>

#include "opencv_match.hpp"

namespace dfg::matcher {
namespace {

bool consistent(const msg::Features& f) {
  if (f.descriptor_size <= 0) return false;
  const std::size_t want = f.keypoints.size() * static_cast<std::size_t>(f.descriptor_size);
  return f.descriptor_type == msg::Features::DescriptorType::kBinary
             ? f.descriptors_u8.size() == want
             : f.descriptors_f32.size() == want;
}

// Keeps the `max_matches` matches of smallest distance (all when max_matches <= 0 or fewer),
// ordered by `first`.
void keep_best(std::vector<msg::Match>& m, int max_matches) {
  if (max_matches <= 0 || static_cast<int>(m.size()) <= max_matches) return;
  std::nth_element(
      m.begin(), m.begin() + max_matches, m.end(),
      [](const msg::Match& x, const msg::Match& y) { return x.distance < y.distance; });
  m.resize(static_cast<std::size_t>(max_matches));
  std::sort(m.begin(), m.end(),
            [](const msg::Match& x, const msg::Match& y) { return x.first < y.first; });
}

}  // namespace

void Matcher::declare(Contract& c) {
  c.doc(
      "Matches each key image's features with the previous key image's: ratio test + back-matching "
      "(thesis 4.2.1)");
  c.input<msg::Features>("features", "features of consecutive key images, in stamp order");
  c.output<msg::Matches>(
      "matches",
      "matches previous -> current (first = previous); stamp = the current features' stamp");
  c.param<double>("ratio", 0.7, "Lowe ratio: nearest < ratio * second nearest (thesis: 0.7)")
      .range(0.01, 1.0);
  c.param<bool>("mutual", true, "back-matching: keep a match only if found in both directions");
  c.param("backend", "eigen",
          "eigen: one GEMM distance matrix (fast); opencv: cv::BFMatcher knn both ways")
      .one_of({"eigen", "opencv"});
  c.param<int>("max_matches", 0, "keep at most this many matches, smallest distance first (0: all)")
      .at_least(0);
  // The counters it raises with ctx.count (the README explains them): declared, so that a
  // test may read one that was not raised (yet) as 0, and a misspelt one fails.
  for (const char* name : {"dropped_inconsistent", "dropped_no_features", "dropped_out_of_order",
                           "empty_matches", "reset_descriptor_change"})
    c.counter(name);
}

Matcher::Matcher(const Params& p)
    : settings_{p.get<float>("ratio"), p.get<bool>("mutual")},
      use_opencv_(p.get<std::string>("backend") == "opencv"),
      max_matches_(p.get<int>("max_matches")) {}

std::vector<msg::Match> Matcher::match(const msg::Features& first, const msg::Features& second) {
  const int na = static_cast<int>(first.keypoints.size()),
            nb = static_cast<int>(second.keypoints.size());
  const int dim = first.descriptor_size;
  const bool binary = first.descriptor_type == msg::Features::DescriptorType::kBinary;
  std::vector<msg::Match> m;
  if (use_opencv_) {
    m = binary ? match_opencv(first.descriptors_u8.data(), na, second.descriptors_u8.data(), nb,
                              dim, true, settings_)
               : match_opencv(first.descriptors_f32.data(), na, second.descriptors_f32.data(), nb,
                              dim, false, settings_);
  } else if (binary) {
    m = hamming_.match(first.descriptors_u8.data(), na, second.descriptors_u8.data(), nb, dim,
                       settings_);
  } else {
    m = l2_.match(first.descriptors_f32.data(), na, second.descriptors_f32.data(), nb, dim,
                  settings_);
  }
  keep_best(m, max_matches_);
  return m;
}

void Matcher::process(Context& ctx) {
  auto f = ctx.input<msg::Features>("features");
  if (!f) return;
  if (!consistent(*f)) {
    ctx.count("dropped_inconsistent");
    ctx.log().warn(
        "features at stamp {}: {} keypoints but {} float / {} byte descriptor values of size {}; "
        "dropped",
        f->stamp, f->keypoints.size(), f->descriptors_f32.size(), f->descriptors_u8.size(),
        f->descriptor_size);
    return;
  }
  if (f->keypoints.empty()) {
    ctx.count("dropped_no_features");
    ctx.log().warn(
        "features at stamp {}: none; dropped (the previous key image stays the reference)",
        f->stamp);
    return;
  }
  if (previous_ && f->stamp <= previous_->stamp) {
    ctx.count("dropped_out_of_order");
    ctx.log().warn("features at stamp {} not after the previous ({}); dropped", f->stamp,
                   previous_->stamp);
    return;
  }
  if (!previous_) {
    previous_ = f;  // the first key image: nothing to match yet
    return;
  }
  if (f->descriptor_type != previous_->descriptor_type ||
      f->descriptor_size != previous_->descriptor_size) {
    ctx.count("reset_descriptor_change");
    ctx.log().warn(
        "features at stamp {}: descriptor kind changed (size {} -> {}); starting over from this "
        "key image",
        f->stamp, previous_->descriptor_size, f->descriptor_size);
    previous_ = f;
    return;
  }
  msg::Matches out;
  out.stamp = f->stamp;
  out.first = previous_;
  out.second = f;
  out.matches = match(*previous_, *f);
  if (out.matches.empty()) {
    ctx.count("empty_matches");
    ctx.log().warn("no matches between key images at {} and {} ({} and {} features)",
                   previous_->stamp, f->stamp, previous_->keypoints.size(), f->keypoints.size());
  }
  previous_ = f;
  ctx.publish("matches", std::move(out));
}

}  // namespace dfg::matcher

DFG_NODE(dfg::matcher::Matcher, "matcher")
