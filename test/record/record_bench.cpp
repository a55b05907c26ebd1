// Cost of recording one second of a drone's sensor data: 10 camera frames of 640x360 BGR
// plus 170 IMU messages, each CDR-encoded with the DDS codecs and written to an MCAP file
// (chunks, indexes; zstd level 1 or no compression). cpu_share = CPU time per recorded second.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cstdio>
#include <random>

#include "dfg/record/cdr.hpp"
#include "dfg/record/mcap.hpp"
#include "dfg_msg/image.hpp"
#include "dfg_msg/imu.hpp"

using namespace dfg;

static void BM_RecordOneSecond(benchmark::State& state, const char* compression) {
  const std::string path = "/tmp/dfg_bench_record_" + std::to_string(::getpid()) + ".mcap";
  record::McapWriterOptions o;
  o.compression = compression;
  record::McapWriter w(path, o);
  const dds::Codec* ic = dds::find_codec("dfg.msg.Image");
  const dds::Codec* uc = dds::find_codec("dfg.msg.Imu");
  auto si = w.add_schema("dfg::msg::Image", "omgidl", record::idl_schema(*ic));
  auto su = w.add_schema("dfg::msg::Imu", "omgidl", record::idl_schema(*uc));
  auto ci = w.add_channel(si, "source/image", "cdr");
  auto cu = w.add_channel(su, "source/imu", "cdr");
  msg::Image im;
  im.width = 640;
  im.height = 360;
  im.step = 640 * 3;
  im.encoding = msg::Image::Encoding::kBgr8;
  im.data.resize(640 * 360 * 3);
  // a textured frame (rendered scenes compress about like this; pure noise would not compress)
  std::mt19937 rng(3);
  for (std::size_t i = 0; i < im.data.size(); ++i)
    im.data[i] =
        static_cast<std::uint8_t>(((i / 3) % 640) / 5 + ((i / 1920) % 360) / 3 + (rng() % 16));
  msg::Imu imu;
  std::vector<std::uint8_t> buf;
  Nanos t = 0;
  std::uint32_t seq = 0;
  for (auto _ : state) {
    // one second: an IMU message every 1/170 s, a frame every 1/10 s
    for (int k = 0; k < 170; ++k) {
      imu.stamp = t + k * 1'000'000'000LL / 170;
      buf.clear();
      record::to_cdr(*uc, imu, buf);
      w.write(cu, ++seq, imu.stamp, imu.stamp, buf.data(), buf.size());
      if (k % 17 == 0) {
        im.stamp = imu.stamp;
        buf.clear();
        record::to_cdr(*ic, im, buf);
        w.write(ci, seq, im.stamp, im.stamp, buf.data(), buf.size());
      }
    }
    t += 1'000'000'000LL;
  }
  w.close();
  state.counters["MB_per_s_of_data"] =
      static_cast<double>(w.bytes_written()) / 1e6 / static_cast<double>(state.iterations());
  std::remove(path.c_str());
}
BENCHMARK_CAPTURE(BM_RecordOneSecond, zstd, "zstd")->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK_CAPTURE(BM_RecordOneSecond, none, "")->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK_MAIN();
