// Cost of H264Decoder per frame at the Tello's 960x720 (libx264-encoded textured frames, fed in
// 1460-byte datagrams as the tello node does): what a drone node's poll spends on video. One
// iteration decodes 60 frames (2 key frames); items_per_second is frames per second.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdint>
#include <vector>

#include "dfg_drivers/h264_decoder.hpp"
#include "h264_test_encoder.hpp"

namespace {

const dfg::drivers::testing::EncodedStream& stream() {
  static const auto s = *dfg::drivers::testing::encode_h264(60, 30, 960, 720);
  return s;
}

void decode(benchmark::State& state, bool gray) {
  const auto& s = stream();
  std::size_t frames = 0;
  cv::Mat m;
  for (auto _ : state) {
    dfg::drivers::H264Decoder d(gray);
    for (const auto& au : s.access_units) {
      for (std::size_t at = 0; at < au.size(); at += 1460) {
        d.feed(au.data() + at, std::min<std::size_t>(1460, au.size() - at));
      }
      while (d.next_frame(m)) ++frames;
    }
    d.flush();
    while (d.next_frame(m)) ++frames;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(frames));  // items/s = decoded frames/s
}

void BM_Decode960x720Gray(benchmark::State& state) { decode(state, true); }
void BM_Decode960x720Bgr(benchmark::State& state) { decode(state, false); }
BENCHMARK(BM_Decode960x720Gray)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Decode960x720Bgr)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
