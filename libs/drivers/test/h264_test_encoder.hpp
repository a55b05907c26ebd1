#pragma once
// Test support: frames the decoder can be checked against. Synthetic BGR frames with texture
// (what SIFT sees) are encoded by libavcodec's libx264 into Annex-B access units, one vector per
// frame, as a camera's encoder emits them.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libswscale/swscale.h>
}

namespace dfg::drivers::testing {

// Frame i of a textured scene moving right by 3 px per frame: luma detail at an 8 px scale (what
// SIFT sees) and colour that changes slowly, as in camera images (4:2:0 keeps colour at half
// resolution, so colour detail as fine as the luma's would cap any decoder's PSNR near 29 dB).
inline cv::Mat synthetic_frame(int i, int width = 320, int height = 240) {
  const cv::Size full(width + 600, height);
  cv::RNG rng(7);
  cv::Mat luma(full.height / 8, full.width / 8, CV_8UC1);
  rng.fill(luma, cv::RNG::UNIFORM, 0, 256);
  cv::Mat tint(full.height / 64 + 2, full.width / 64 + 2, CV_16SC3);
  rng.fill(tint, cv::RNG::UNIFORM, -40, 40);
  cv::resize(luma, luma, full, 0, 0, cv::INTER_CUBIC);
  cv::resize(tint, tint, full, 0, 0, cv::INTER_LINEAR);
  cv::Mat bgr;
  cv::cvtColor(luma, bgr, cv::COLOR_GRAY2BGR);
  bgr.convertTo(bgr, CV_16SC3);
  bgr += tint;
  bgr.convertTo(bgr, CV_8UC3);  // saturating
  return bgr(cv::Rect(3 * i, 0, width, height)).clone();
}

inline double psnr(const cv::Mat& a, const cv::Mat& b) { return cv::PSNR(a, b); }

struct EncodedStream {
  std::vector<std::vector<std::uint8_t>> access_units;  // one per frame, in decode order
  std::vector<cv::Mat> frames;                          // the BGR originals
};

// Empty if this FFmpeg has no libx264 (the tests then skip with the reason).
inline std::optional<EncodedStream> encode_h264(int count, int gop, int width = 320,
                                                int height = 240) {
  const AVCodec* x264 = avcodec_find_encoder_by_name("libx264");
  if (x264 == nullptr) return std::nullopt;
  AVCodecContext* c = avcodec_alloc_context3(x264);
  c->width = width;
  c->height = height;
  c->pix_fmt = AV_PIX_FMT_YUV420P;
  c->time_base = AVRational{1, 30};
  c->framerate = AVRational{30, 1};
  c->gop_size = gop;
  c->max_b_frames = 0;
  AVDictionary* opts = nullptr;
  av_dict_set(&opts, "preset", "ultrafast", 0);
  av_dict_set(&opts, "tune", "zerolatency", 0);
  av_dict_set(&opts, "crf", "18", 0);
  if (avcodec_open2(c, x264, &opts) < 0) {
    av_dict_free(&opts);
    avcodec_free_context(&c);
    return std::nullopt;
  }
  av_dict_free(&opts);
  SwsContext* sws = sws_getContext(width, height, AV_PIX_FMT_BGR24, width, height,
                                   AV_PIX_FMT_YUV420P, SWS_BILINEAR, nullptr, nullptr, nullptr);
  AVFrame* f = av_frame_alloc();
  f->format = c->pix_fmt;
  f->width = width;
  f->height = height;
  av_frame_get_buffer(f, 0);
  AVPacket* pkt = av_packet_alloc();
  EncodedStream s;
  auto drain = [&] {
    while (avcodec_receive_packet(c, pkt) == 0) {
      s.access_units.emplace_back(pkt->data, pkt->data + pkt->size);
      av_packet_unref(pkt);
    }
  };
  for (int i = 0; i < count; ++i) {
    cv::Mat bgr = synthetic_frame(i, width, height);
    av_frame_make_writable(f);
    const std::uint8_t* src[1] = {bgr.data};
    const int stride[1] = {static_cast<int>(bgr.step[0])};
    sws_scale(sws, src, stride, 0, height, f->data, f->linesize);
    f->pts = i;
    avcodec_send_frame(c, f);
    drain();
    s.frames.push_back(bgr);
  }
  avcodec_send_frame(c, nullptr);
  drain();
  av_packet_free(&pkt);
  av_frame_free(&f);
  sws_freeContext(sws);
  avcodec_free_context(&c);
  return s;
}

}  // namespace dfg::drivers::testing
