#pragma once
// Values for the node fuzzers, drawn from libFuzzer's FuzzedDataProvider: numbers biased
// towards the ones that break arithmetic (NaN, infinities, huge, tiny, zero, negative zero),
// and stamps that may repeat, go back in time or jump to the ends of int64.
#include <fuzzer/FuzzedDataProvider.h>

#include <cstdint>
#include <limits>

#include "dfg/time.hpp"

namespace dfg::fuzz {

inline double number(FuzzedDataProvider& in) {
  switch (in.ConsumeIntegralInRange<int>(0, 11)) {
    case 0:
      return std::numeric_limits<double>::quiet_NaN();
    case 1:
      return std::numeric_limits<double>::infinity();
    case 2:
      return -std::numeric_limits<double>::infinity();
    case 3:
      return std::numeric_limits<double>::max();
    case 4:
      return std::numeric_limits<double>::lowest();
    case 5:
      return std::numeric_limits<double>::denorm_min();
    case 6:
      return -0.0;
    case 7:
      return in.ConsumeFloatingPoint<double>();  // anything representable
    default:
      return in.ConsumeFloatingPointInRange<double>(-10.0, 10.0);  // plausible values
  }
}

/// The next stamp after `last`: usually a little later, sometimes equal, earlier, or extreme.
inline Nanos stamp(FuzzedDataProvider& in, Nanos last) {
  switch (in.ConsumeIntegralInRange<int>(0, 7)) {
    case 0:
      return last;
    case 1:
      return in.ConsumeIntegral<Nanos>();
    case 2:
      return std::numeric_limits<Nanos>::max();
    case 3:
      return std::numeric_limits<Nanos>::min();
    case 4: {
      const Nanos back = in.ConsumeIntegralInRange<Nanos>(0, 1'000'000'000);
      return last < std::numeric_limits<Nanos>::min() + back ? last : last - back;
    }
    default: {
      const Nanos dt = in.ConsumeIntegralInRange<Nanos>(1, 200'000'000);
      return last > std::numeric_limits<Nanos>::max() - dt ? last : last + dt;
    }
  }
}

}  // namespace dfg::fuzz
