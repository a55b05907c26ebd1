// H264Decoder against a real encoder (libx264 through libavcodec): decoded frames match the
// originals whatever the chunking, stamps follow the bytes, and damaged input is counted.
#include "dfg_drivers/h264_decoder.hpp"

#include <algorithm>
#include <cstdint>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "h264_test_encoder.hpp"

namespace dfg::drivers {
namespace {

using testing::encode_h264;
using testing::EncodedStream;

std::vector<std::uint8_t> concat(const EncodedStream& s) {
  std::vector<std::uint8_t> all;
  for (const auto& au : s.access_units) all.insert(all.end(), au.begin(), au.end());
  return all;
}

std::vector<cv::Mat> decode_all(H264Decoder& d, const std::vector<std::uint8_t>& bytes,
                                std::size_t chunk) {
  std::vector<cv::Mat> out;
  cv::Mat m;
  for (std::size_t at = 0; at < bytes.size(); at += chunk) {
    d.feed(bytes.data() + at, std::min(chunk, bytes.size() - at));
    while (d.next_frame(m)) out.push_back(m);
  }
  d.flush();
  while (d.next_frame(m)) out.push_back(m);
  return out;
}

#define ENCODE_OR_SKIP(var, count, gop)                                 \
  auto var##_opt = encode_h264(count, gop);                             \
  if (!var##_opt) GTEST_SKIP() << "this FFmpeg has no libx264 encoder"; \
  const EncodedStream& var = *var##_opt

// 8-bit 4:2:0 at crf 18 keeps textured frames well above 35 dB; a decoder that mixed up frames
// (3 px shift of a texture smoothed over 8 px) or colour channels lands near 20 dB.
constexpr double kMinPsnr = 35.0;

TEST(H264Decoder, DecodesEveryFrameInOrderWhateverTheChunking) {
  ENCODE_OR_SKIP(s, 20, 10);
  const auto bytes = concat(s);
  for (std::size_t chunk : {std::size_t{1}, std::size_t{7}, std::size_t{1460}, bytes.size()}) {
    SCOPED_TRACE("chunk " + std::to_string(chunk));
    H264Decoder d(false);
    const auto frames = decode_all(d, bytes, chunk);
    ASSERT_EQ(frames.size(), s.frames.size());
    EXPECT_EQ(d.decode_errors(), 0u);
    EXPECT_EQ(d.frames_decoded(), s.frames.size());
    for (std::size_t i = 0; i < frames.size(); ++i) {
      ASSERT_EQ(frames[i].type(), CV_8UC3);
      ASSERT_EQ(frames[i].size(), s.frames[i].size());
      EXPECT_GT(testing::psnr(frames[i], s.frames[i]), kMinPsnr) << "frame " << i;
      if (i > 0) {  // the check can fail: the previous original is far off
        EXPECT_LT(testing::psnr(frames[i], s.frames[i - 1]), kMinPsnr - 5) << "frame " << i;
      }
    }
  }
}

TEST(H264Decoder, GrayIsTheFullRangeLumaOfTheOriginal) {
  ENCODE_OR_SKIP(s, 5, 10);
  H264Decoder d(true);
  const auto frames = decode_all(d, concat(s), 1460);
  ASSERT_EQ(frames.size(), s.frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    ASSERT_EQ(frames[i].type(), CV_8UC1);
    cv::Mat gray;
    cv::cvtColor(s.frames[i], gray, cv::COLOR_BGR2GRAY);
    EXPECT_GT(testing::psnr(frames[i], gray), kMinPsnr) << "frame " << i;
    // Limited-range luma (16..235) left unexpanded fails the bound.
    cv::Mat limited;
    frames[i].convertTo(limited, CV_8U, 219.0 / 255.0, 16.0);
    EXPECT_LT(testing::psnr(limited, gray), kMinPsnr) << "frame " << i;
    cv::Scalar mean_diff = cv::mean(frames[i]) - cv::mean(gray);
    EXPECT_LT(std::abs(mean_diff[0]), 1.0) << "frame " << i;
  }
}

TEST(H264Decoder, AFrameCarriesTheStampOfItsFirstChunk) {
  // Like a Tello: each access unit split into 1460-byte datagrams, a stamp per datagram.
  ENCODE_OR_SKIP(s, 12, 6);
  H264Decoder d(true);
  std::vector<std::int64_t> first_stamp;
  std::vector<std::int64_t> got;
  std::int64_t stamp = 1000;
  cv::Mat m;
  std::int64_t t = 0;
  for (const auto& au : s.access_units) {
    first_stamp.push_back(stamp);
    for (std::size_t at = 0; at < au.size(); at += 1460, stamp += 1000) {
      d.feed(au.data() + at, std::min<std::size_t>(1460, au.size() - at), stamp);
      while (d.next_frame(m, t)) got.push_back(t);
    }
  }
  d.flush();
  while (d.next_frame(m, t)) got.push_back(t);
  EXPECT_EQ(got, first_stamp);
}

TEST(H264Decoder, NoInputNoFrame) {
  H264Decoder d(false);
  cv::Mat m;
  EXPECT_FALSE(d.next_frame(m));
  d.flush();
  EXPECT_FALSE(d.next_frame(m));
  EXPECT_EQ(d.decode_errors(), 0u);
}

// Feeds the stream as 1460-byte datagrams, without the second datagram of frame `lose`.
std::vector<cv::Mat> decode_losing(H264Decoder& d, const EncodedStream& s, std::size_t lose) {
  std::vector<cv::Mat> frames;
  cv::Mat m;
  for (std::size_t i = 0; i < s.access_units.size(); ++i) {
    const auto& au = s.access_units[i];
    for (std::size_t at = 0; at < au.size(); at += 1460) {
      if (i == lose && at == 1460) continue;
      d.feed(au.data() + at, std::min<std::size_t>(1460, au.size() - at));
    }
    while (d.next_frame(m)) frames.push_back(m);
  }
  d.flush();
  while (d.next_frame(m)) frames.push_back(m);
  return frames;
}

TEST(H264Decoder, ALostDatagramIsCountedAndFramesResumeAtTheNextKeyFrame) {
  ENCODE_OR_SKIP(s, 30, 10);  // key frames 0, 10, 20
  // Key frame 10 loses its second datagram: a slice cut short, the rest of the frame missing.
  ASSERT_GT(s.access_units[10].size(), 2 * 1460u) << "frame 10 too small to lose a datagram";
  H264Decoder d(false);
  const auto frames = decode_losing(d, s, 10);
  EXPECT_EQ(d.decode_errors(), 1u);   // frame 10, concealed by the decoder and dropped
  EXPECT_EQ(d.frames_skipped(), 9u);  // 11..19 predict from it
  ASSERT_EQ(frames.size(), 20u);      // 0..9 and 20..29
  for (std::size_t k = 0; k < 10; ++k) {
    EXPECT_GT(testing::psnr(frames[k], s.frames[k]), kMinPsnr) << k;
    EXPECT_GT(testing::psnr(frames[10 + k], s.frames[20 + k]), kMinPsnr) << 20 + k;
  }
}

TEST(H264Decoder, WithoutResyncFramesAfterALossAreReturned) {
  ENCODE_OR_SKIP(s, 30, 10);
  H264Decoder d(false, false);
  const auto frames = decode_losing(d, s, 10);
  EXPECT_EQ(d.decode_errors(), 1u);
  EXPECT_EQ(d.frames_skipped(), 0u);
  ASSERT_EQ(frames.size(), 29u);  // all but the concealed one
  // Frame 11 predicts from the damaged frame 10: visibly worse than an intact frame.
  EXPECT_LT(testing::psnr(frames[10], s.frames[11]), kMinPsnr);
  EXPECT_GT(testing::psnr(frames[28], s.frames[29]), kMinPsnr);
}

TEST(H264Decoder, GarbageAndFlippedBytesNeverCrashAndAreCounted) {
  ENCODE_OR_SKIP(s, 20, 10);
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> byte(0, 255);
  H264Decoder d(true);
  cv::Mat m;
  // Random bytes with start codes in them: NAL units of every type with nonsense payloads.
  std::vector<std::uint8_t> garbage(200000);
  for (auto& b : garbage) b = static_cast<std::uint8_t>(byte(rng));
  for (std::size_t at = 0; at + 4 < garbage.size(); at += 997) {
    garbage[at] = garbage[at + 1] = 0;
    garbage[at + 2] = 1;
  }
  d.feed(garbage.data(), garbage.size());
  while (d.next_frame(m)) {
  }
  // The real stream with bytes flipped inside frames 2..9 (headers and frame 0, 1 intact).
  auto damaged = s.access_units;
  for (std::size_t i = 2; i < 10; ++i) {
    for (int k = 0; k < 20; ++k) {
      auto& au = damaged[i];
      au[au.size() / 4 + static_cast<std::size_t>(byte(rng)) * au.size() / 512] ^= 0xFF;
    }
  }
  std::vector<cv::Mat> frames;
  for (const auto& au : damaged) {
    d.feed(au.data(), au.size());
    while (d.next_frame(m)) frames.push_back(m);
  }
  d.flush();
  while (d.next_frame(m)) frames.push_back(m);
  EXPECT_GE(d.decode_errors(), 1u);
  // Frames 10..19 (a clean key frame on) still come out.
  ASSERT_GE(frames.size(), 10u);
  cv::Mat gray;
  cv::cvtColor(s.frames.back(), gray, cv::COLOR_BGR2GRAY);
  EXPECT_GT(testing::psnr(frames.back(), gray), kMinPsnr);
}

TEST(H264Decoder, DecodesASecondStreamAfterFlush) {
  ENCODE_OR_SKIP(s, 5, 10);
  H264Decoder d(false);
  const auto bytes = concat(s);
  EXPECT_EQ(decode_all(d, bytes, 1460).size(), 5u);
  EXPECT_EQ(decode_all(d, bytes, 1460).size(), 5u);
  EXPECT_EQ(d.decode_errors(), 0u);
}

}  // namespace
}  // namespace dfg::drivers
