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

}  // namespace dfg
