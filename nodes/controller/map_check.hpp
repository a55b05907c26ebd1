#pragma once
// MapCheck: one collision-check query (thesis 5.1) and its verdict for a reactive controller:
// safe, unsafe (obstacle), or fail-safe (no usable answer: timeout, error, stale or long-empty
// map, malformed reply). A collision-avoidance system fails towards stopping, so everything
// that is not a positive "safe" answer from a fresh map is not safe.
#include <optional>
#include <string>

#include "dfg/context.hpp"
#include "dfg/time.hpp"
#include "dfg_msg/control.hpp"

namespace dfg::controller {

struct QuerySettings {
  double hr_max = 0.1;               ///< safe iff hit_rate < hr_max (thesis table 6.2)
  double d_crit = 2.0;               ///< m
  double width = 1.0, height = 0.5;  ///< m, collision-check rectangle
  msg::MapQuery::Mode mode = msg::MapQuery::Mode::kRectangle;
  double radius = 0.35;                   ///< m, corridor: body radius plus margin
  int min_observations = 1;               ///< corridor: hits an occupied cell needs to block
  int min_cells = 1;                      ///< corridor: occupied cells that block
  bool unknown_is_unsafe = false;         ///< ask the server to count unexplored rays...
  double unknown_rate_max = 0.1;          ///< ...and call it unsafe when unknown_rate >= this
  double unknown_from = 0;                ///< m: unexplored space nearer is not counted
  Nanos timeout = from_millis(50);        ///< call deadline
  Nanos max_map_age = from_seconds(3.0);  ///< older (non-empty) map: fail-safe
  Nanos max_empty = from_seconds(5.0);    ///< map empty longer than this: fail-safe
};

enum class Verdict { kSafe, kUnsafe, kFailsafe };

struct CheckResult {
  Verdict verdict = Verdict::kFailsafe;
  double alpha = 0, beta = 0;  ///< rad, the direction that was checked
  double hit_rate = 0, unknown_rate = 0, median_distance = 0;
  /// m, how far ahead the obstacle is: the corridor's nearest occupied cell, the rectangle's
  /// median hit distance (0 when nothing was hit)
  double distance = 0;
  std::string
      cause;  ///< short code: "" when safe, "obstacle", "unknown", "timeout", "map_age", ...
  std::string reason;  ///< human-readable, names the numbers

  bool safe() const { return verdict == Verdict::kSafe; }
};

class MapCheck {
 public:
  explicit MapCheck(QuerySettings s) : s_(s) {}

  /// The map is known to be empty from time t on (start-up, or the map was reset): it may stay
  /// empty for max_empty. A map that empties by itself after it held clouds (its server
  /// restarted, its data were lost) is a fail-safe at once: it has seen nothing of where the
  /// drone is going, and that is unknown, never free.
  void map_emptied(Nanos t) {
    empty_since_ = t;
    emptied_ = true;
  }

  /// Queries the map in direction (alpha, beta) [rad] and judges the reply. Counts "queries"
  /// and, on a fail-safe, "failsafe_<cause>"; publishes every reply on the output "check".
  /// `range` (m): how far to look, when more than d_crit (a stopping distance longer than it).
  CheckResult check(Context& ctx, double alpha, double beta, double range = 0);

  /// The request check() sends (exposed for the README and tests).
  msg::MapQuery request(Nanos stamp, double alpha, double beta, double range = 0) const;

  const QuerySettings& settings() const { return s_; }

  /// The capture stamp of the newest image in the map, once: after the first valid reply whose
  /// map holds a newer cloud than any reply before (the stamp of a cloud is its image's), then
  /// nothing until a newer one. The controller measures from it to the command that used it.
  std::optional<Nanos> take_new_capture() {
    auto c = new_capture_;
    new_capture_.reset();
    return c;
  }

 private:
  CheckResult judge_corridor(CheckResult r, const msg::MapQueryResult& rep, const std::string& dir,
                             double reach) const;

  QuerySettings s_;
  std::optional<Nanos> empty_since_;  ///< set while the map has only been seen empty
  bool emptied_ = false;      ///< the empty map is expected (start-up, reset): max_empty applies
  Nanos newest_capture_ = 0;  ///< the newest map_stamp a reply had
  std::optional<Nanos> new_capture_;  ///< newer than any before, not yet taken
};

}  // namespace dfg::controller
