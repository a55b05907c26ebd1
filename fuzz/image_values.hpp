#pragma once
// Images for the node fuzzers: any width, height, step, encoding byte and buffer size (most of
// them small and close to consistent, so that the checks let some through and the image code
// behind them runs too), and camera models with any numbers.
#include <fuzzer/FuzzedDataProvider.h>

#include <cstdint>

#include "dfg_msg/image.hpp"
#include "fuzz_values.hpp"

namespace dfg::fuzz {

inline std::int32_t side(FuzzedDataProvider& in) {
  switch (in.ConsumeIntegralInRange<int>(0, 7)) {
    case 0:
      return in.ConsumeIntegral<std::int32_t>();  // anything, negative and huge included
    case 1:
      return 0;
    default:
      return in.ConsumeIntegralInRange<std::int32_t>(1, 96);
  }
}

inline msg::Image image(FuzzedDataProvider& in) {
  msg::Image m;
  m.width = side(in);
  m.height = side(in);
  m.encoding = static_cast<msg::Image::Encoding>(in.ConsumeIntegralInRange<std::uint8_t>(0, 3));
  const std::int64_t row = static_cast<std::int64_t>(m.width) * msg::Image::channels(m.encoding);
  switch (in.ConsumeIntegralInRange<int>(0, 3)) {
    case 0:
      m.step = in.ConsumeIntegral<std::int32_t>();
      break;
    case 1:
      m.step = static_cast<std::int32_t>(row + in.ConsumeIntegralInRange<int>(0, 16));
      break;
    default:
      m.step = static_cast<std::int32_t>(row);
      break;
  }
  // The buffer: as large as the header says (when that is small), or some other size.
  const std::int64_t want = static_cast<std::int64_t>(m.step) * m.height;
  std::size_t bytes;
  if (want > 0 && want <= (1 << 20) && in.ConsumeIntegralInRange<int>(0, 3) != 0)
    bytes = static_cast<std::size_t>(want) - (in.ConsumeIntegralInRange<int>(0, 7) == 0 ? 1 : 0);
  else
    bytes = in.ConsumeIntegralInRange<std::size_t>(0, 4096);
  m.data.resize(bytes);
  // Pixels: a pattern from a few bytes (the content matters less than the geometry), with
  // exact zeros (the black border) where the pattern byte is 0.
  const std::uint8_t a = in.ConsumeIntegral<std::uint8_t>(), b = in.ConsumeIntegral<std::uint8_t>();
  for (std::size_t i = 0; i < bytes; ++i)
    m.data[i] = static_cast<std::uint8_t>(a * (i % 7) + b * ((i / 13) % 5) + (i * i) % 11);
  msg::CameraModel& c = m.camera;
  if (in.ConsumeBool()) {  // a plausible camera for the image
    c.width = in.ConsumeBool() ? 0 : m.width;
    c.height = c.width == 0 ? 0 : m.height;
    c.fx = in.ConsumeFloatingPointInRange<double>(1.0, 1000.0);
    c.fy = in.ConsumeFloatingPointInRange<double>(1.0, 1000.0);
    c.cx = in.ConsumeFloatingPointInRange<double>(-10.0, 110.0);
    c.cy = in.ConsumeFloatingPointInRange<double>(-10.0, 110.0);
    c.k1 = in.ConsumeFloatingPointInRange<double>(-1.0, 1.0);
    c.k2 = in.ConsumeFloatingPointInRange<double>(-1.0, 1.0);
    c.p1 = in.ConsumeFloatingPointInRange<double>(-0.1, 0.1);
    c.p2 = in.ConsumeFloatingPointInRange<double>(-0.1, 0.1);
    c.k3 = in.ConsumeFloatingPointInRange<double>(-1.0, 1.0);
  } else {
    c.width = side(in);
    c.height = side(in);
    for (double* v : {&c.fx, &c.fy, &c.cx, &c.cy, &c.k1, &c.k2, &c.p1, &c.p2, &c.k3})
      *v = number(in);
  }
  return m;
}

}  // namespace dfg::fuzz
