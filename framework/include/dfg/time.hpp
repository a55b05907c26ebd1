#pragma once
// Time in dfg: integer nanoseconds everywhere (stamps, clocks, durations).
#include <cmath>
#include <cstdint>

namespace dfg {

using Nanos = std::int64_t;

constexpr Nanos kNanosPerSecond = 1'000'000'000;

constexpr Nanos from_seconds(double s) {
  return static_cast<Nanos>(s * 1e9 + (s >= 0 ? 0.5 : -0.5));
}
constexpr Nanos from_millis(double ms) { return from_seconds(ms * 1e-3); }
constexpr double to_seconds(Nanos ns) { return static_cast<double>(ns) * 1e-9; }

/// `later - earlier`, saturated at the ends of Nanos instead of overflowing: stamps from a bad
/// source may lie anywhere in int64, and their plain difference would be undefined behaviour.
constexpr Nanos elapsed(Nanos earlier, Nanos later) {
  Nanos d = 0;
  if (__builtin_sub_overflow(later, earlier, &d)) return later > earlier ? INT64_MAX : INT64_MIN;
  return d;
}

}  // namespace dfg
