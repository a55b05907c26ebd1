#include "map_check.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace dfg::controller {

namespace {
constexpr double kRadToDeg = 180.0 / M_PI;

CheckResult failsafe(CheckResult r, std::string cause, std::string reason) {
  r.verdict = Verdict::kFailsafe;
  r.cause = std::move(cause);
  r.reason = std::move(reason);
  return r;
}

bool is_rate(double v) { return std::isfinite(v) && v >= 0.0 && v <= 1.0; }
}  // namespace

msg::MapQuery MapCheck::request(Nanos stamp, double alpha, double beta, double range) const {
  msg::MapQuery q;
  q.stamp = stamp;
  q.alpha = alpha;
  q.beta = beta;
  q.d_crit = std::max(s_.d_crit, range);
  q.width = s_.width;
  q.height = s_.height;
  q.unknown_is_unsafe = s_.unknown_is_unsafe;
  q.mode = s_.mode;
  q.radius = s_.radius;
  q.unknown_from = s_.unknown_from;
  q.min_cells = s_.min_cells;
  return q;
}

// Corridor mode: one occupied cell the map is sure enough of blocks the direction.
CheckResult MapCheck::judge_corridor(CheckResult r, const msg::MapQueryResult& rep,
                                     const std::string& dir, double reach) const {
  if (rep.cells <= 0) {
    r.verdict = Verdict::kUnsafe;
    r.cause = "not_evaluated";
    r.reason = fmt::format("the corridor towards {} could not be evaluated", dir);
    return r;
  }
  // observations 0: the map did not say how sure it is (its binary form): the cell blocks
  if (rep.occupied >= s_.min_cells &&
      (rep.nearest_observations == 0 || rep.nearest_observations >= s_.min_observations)) {
    r.verdict = Verdict::kUnsafe;
    r.cause = "obstacle";
    r.reason = fmt::format(
        "obstacle in the corridor towards {}: nearest occupied cell {:.2f} m ahead (p {:.2f}, "
        "{} hits; 0: not known), {} of {} cells occupied, {} of them within {:.2f} m",
        dir, rep.nearest_distance, rep.nearest_probability, rep.nearest_observations, rep.occupied,
        rep.cells, s_.min_cells, rep.block_distance);
    return r;
  }
  if (s_.unknown_is_unsafe && rep.unknown_rate >= s_.unknown_rate_max) {
    r.verdict = Verdict::kUnsafe;
    r.cause = "unknown";
    r.reason = fmt::format(
        "unexplored corridor towards {}: {:.2f} of its cells unknown (>= {:.2f}), free to {:.2f} m",
        dir, rep.unknown_rate, s_.unknown_rate_max, rep.free_distance);
    return r;
  }
  r.verdict = Verdict::kSafe;
  r.reason = fmt::format(
      "free towards {}: corridor of {:.2f} m radius clear to {:.2f} m ({} cells, unknown {:.2f})",
      dir, s_.radius, reach, rep.cells, rep.unknown_rate);
  return r;
}

CheckResult MapCheck::check(Context& ctx, double alpha, double beta, double range) {
  const Nanos now = ctx.now();
  CheckResult r;
  r.alpha = alpha;
  r.beta = beta;
  const std::string dir =
      fmt::format("alpha {:.0f} deg, beta {:.0f} deg", alpha * kRadToDeg, beta * kRadToDeg);
  ctx.count("queries");
  auto res = ctx.call<msg::MapQueryResult>("map", request(now, alpha, beta, range), s_.timeout);
  auto fail = [&](const char* cause, std::string reason) {
    ctx.count(std::string("failsafe_") + cause);
    return failsafe(r, cause, std::move(reason));
  };
  switch (res.status) {
    case CallStatus::kOk:
      break;
    case CallStatus::kTimeout:
      return fail("timeout", fmt::format("map query ({}) got no reply within {:.0f} ms", dir,
                                         to_seconds(s_.timeout) * 1e3));
    case CallStatus::kUnavailable:
      return fail("unavailable", fmt::format("map query service unavailable: {}", res.error));
    case CallStatus::kServerError:
      return fail("server_error", fmt::format("map query failed in the server: {}", res.error));
  }
  if (!res.reply) return fail("bad_reply", "map query returned no reply object");
  const msg::MapQueryResult& rep = *res.reply;
  // What this decision is based on, for logs and evaluations (the age of the map at each check)
  ctx.publish("check", rep);
  if (rep.query_stamp != now)
    return fail("bad_reply",
                fmt::format("reply belongs to another query (stamp {} ns, asked {} ns)",
                            rep.query_stamp, now));
  if (!is_rate(rep.hit_rate) || (s_.unknown_is_unsafe && !is_rate(rep.unknown_rate)))
    return fail("bad_reply", fmt::format("reply has an invalid rate (hit {}, unknown {})",
                                         rep.hit_rate, rep.unknown_rate));
  if (!rep.map_empty && rep.map_stamp > newest_capture_) {
    newest_capture_ = rep.map_stamp;
    new_capture_ = rep.map_stamp;
  }
  r.hit_rate = rep.hit_rate;
  r.unknown_rate = rep.unknown_rate;
  r.median_distance = rep.median_distance;
  // corridor: the obstacle is as far as the min_cells-th nearest occupied cell, the count that
  // blocks; a lone nearer cell (one phantom point) does not set the stopping distance
  r.distance = s_.mode == msg::MapQuery::Mode::kCorridor ? rep.block_distance : rep.median_distance;

  if (rep.map_empty) {
    if (!emptied_)
      return fail("map_lost",
                  "the map lost its clouds without a reset (its server restarted?): what lies "
                  "ahead is unknown until it holds clouds again");
    if (!empty_since_) empty_since_ = now;
    const Nanos empty_for = now - *empty_since_;
    if (empty_for > s_.max_empty)
      return fail("map_empty", fmt::format("map has been empty for {:.2f} s (limit {:.2f} s)",
                                           to_seconds(empty_for), to_seconds(s_.max_empty)));
  } else {
    empty_since_.reset();
    emptied_ = false;
    if (rep.map_age > s_.max_map_age || rep.map_age < 0)
      return fail("map_age", fmt::format("map is {:.2f} s old (limit {:.2f} s)",
                                         to_seconds(rep.map_age), to_seconds(s_.max_map_age)));
  }

  if (s_.mode == msg::MapQuery::Mode::kCorridor)
    return judge_corridor(r, rep, dir, std::max(s_.d_crit, range));
  if (rep.hit_rate >= s_.hr_max) {
    r.verdict = Verdict::kUnsafe;
    r.cause = "obstacle";
    r.reason = fmt::format("obstacle towards {}: HR {:.2f} >= {:.2f}, median distance {:.2f} m",
                           dir, rep.hit_rate, s_.hr_max, rep.median_distance);
    return r;
  }
  if (s_.unknown_is_unsafe && rep.unknown_rate >= s_.unknown_rate_max) {
    r.verdict = Verdict::kUnsafe;
    r.cause = "unknown";
    r.reason = fmt::format("unexplored space towards {}: unknown rate {:.2f} >= {:.2f}", dir,
                           rep.unknown_rate, s_.unknown_rate_max);
    return r;
  }
  r.verdict = Verdict::kSafe;
  r.reason = fmt::format("free towards {}: HR {:.2f} < {:.2f}", dir, rep.hit_rate, s_.hr_max);
  return r;
}

}  // namespace dfg::controller
