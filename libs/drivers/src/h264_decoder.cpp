#include "dfg_drivers/h264_decoder.hpp"

#include <deque>
#include <stdexcept>
#include <string>
#include <utility>

#include <opencv2/core.hpp>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavutil/frame.h>
#include <libavutil/pixdesc.h>
#include <libswscale/swscale.h>
}

namespace dfg::drivers {
namespace {

struct CodecContextDeleter {
  void operator()(AVCodecContext* c) const { avcodec_free_context(&c); }
};
struct ParserDeleter {
  void operator()(AVCodecParserContext* p) const { av_parser_close(p); }
};
struct PacketDeleter {
  void operator()(AVPacket* p) const { av_packet_free(&p); }
};
struct FrameDeleter {
  void operator()(AVFrame* f) const { av_frame_free(&f); }
};
struct SwsDeleter {
  void operator()(SwsContext* s) const { sws_freeContext(s); }
};

// 8-bit formats whose first plane is the luma, full size: gray output copies it (no swscale pass).
bool luma_plane_first(AVPixelFormat f) {
  switch (f) {
    case AV_PIX_FMT_YUV420P:
    case AV_PIX_FMT_YUVJ420P:
    case AV_PIX_FMT_YUV422P:
    case AV_PIX_FMT_YUVJ422P:
    case AV_PIX_FMT_YUV444P:
    case AV_PIX_FMT_YUVJ444P:
    case AV_PIX_FMT_NV12:
    case AV_PIX_FMT_GRAY8:
      return true;
    default:
      return false;
  }
}

bool full_range(const AVFrame& f) {
  const auto fmt = static_cast<AVPixelFormat>(f.format);
  return f.color_range == AVCOL_RANGE_JPEG || fmt == AV_PIX_FMT_YUVJ420P ||
         fmt == AV_PIX_FMT_YUVJ422P || fmt == AV_PIX_FMT_YUVJ444P;
}

// The deprecated yuvj formats make swscale warn; the range is passed explicitly instead.
AVPixelFormat without_j(AVPixelFormat f) {
  switch (f) {
    case AV_PIX_FMT_YUVJ420P:
      return AV_PIX_FMT_YUV420P;
    case AV_PIX_FMT_YUVJ422P:
      return AV_PIX_FMT_YUV422P;
    case AV_PIX_FMT_YUVJ444P:
      return AV_PIX_FMT_YUV444P;
    default:
      return f;
  }
}

int sws_colorspace(const AVFrame& f) {
  switch (f.colorspace) {
    case AVCOL_SPC_BT709:
      return SWS_CS_ITU709;
    case AVCOL_SPC_FCC:
      return SWS_CS_FCC;
    case AVCOL_SPC_SMPTE240M:
      return SWS_CS_SMPTE240M;
    case AVCOL_SPC_BT2020_NCL:
    case AVCOL_SPC_BT2020_CL:
      return SWS_CS_BT2020;
    default:
      return SWS_CS_ITU601;  // what encoders assume for SD/HD camera streams without a VUI colour
  }
}

}  // namespace

struct H264Decoder::Impl {
  bool gray = false;
  bool resync_on_key_frame = true;
  bool waiting_for_key_frame = false;
  std::unique_ptr<AVCodecContext, CodecContextDeleter> codec;
  std::unique_ptr<AVCodecParserContext, ParserDeleter> parser;
  std::unique_ptr<AVPacket, PacketDeleter> packet{av_packet_alloc()};
  std::unique_ptr<AVFrame, FrameDeleter> frame{av_frame_alloc()};
  std::unique_ptr<SwsContext, SwsDeleter> sws;
  std::deque<std::pair<cv::Mat, std::int64_t>> ready;
  std::uint64_t errors = 0;
  std::uint64_t decoded = 0;
  std::uint64_t skipped = 0;

  void open() {
    const AVCodec* h264 = avcodec_find_decoder(AV_CODEC_ID_H264);
    if (h264 == nullptr) throw std::runtime_error("H264Decoder: this FFmpeg has no H.264 decoder");
    codec.reset(avcodec_alloc_context3(h264));
    parser.reset(av_parser_init(AV_CODEC_ID_H264));
    if (!codec || !parser || !packet || !frame)
      throw std::runtime_error("H264Decoder: out of memory");
    // One thread and low delay: a frame leaves the decoder as soon as it is complete (frame
    // threading would hold back one frame per thread; a 960x720 frame decodes in a few ms).
    codec->thread_count = 1;
    codec->flags |= AV_CODEC_FLAG_LOW_DELAY;
    if (avcodec_open2(codec.get(), h264, nullptr) < 0) {
      throw std::runtime_error("H264Decoder: avcodec_open2 failed");
    }
  }

  void parse(const std::uint8_t* data, int size, std::int64_t stamp) {
    // size 0 flushes the parser: it returns the access unit it holds.
    const std::int64_t pts = stamp == kNoStamp ? AV_NOPTS_VALUE : stamp;
    do {
      std::uint8_t* out = nullptr;
      int out_size = 0;
      const int used = av_parser_parse2(parser.get(), codec.get(), &out, &out_size, data, size, pts,
                                        AV_NOPTS_VALUE, 0);
      if (used < 0) {  // the H.264 parser never fails; counted, not trusted
        ++errors;
        return;
      }
      data += used;
      size -= used;
      if (out_size > 0) {
        packet->data = out;
        packet->size = out_size;
        packet->pts = parser->pts;
        packet->dts = parser->dts;
        decode(packet.get());
        packet->data = nullptr;
        packet->size = 0;
      }
      if (used == 0 && out_size == 0) break;  // nothing consumed, nothing produced
    } while (size > 0);
  }

  void decode(const AVPacket* pkt) {
    const int sent = avcodec_send_packet(codec.get(), pkt);
    if (sent < 0 && sent != AVERROR(EAGAIN) && sent != AVERROR_EOF) error();
    receive();
  }

  void error() {
    ++errors;
    if (resync_on_key_frame) waiting_for_key_frame = true;
  }

  void receive() {
    for (;;) {
      const int got = avcodec_receive_frame(codec.get(), frame.get());
      if (got == AVERROR(EAGAIN) || got == AVERROR_EOF) return;
      if (got < 0) {
        error();
        return;
      }
      // Concealed (damaged or missing slices) or known-corrupt frames would put invented texture
      // in front of SIFT: counted and dropped.
      if (frame->decode_error_flags != 0 || (frame->flags & AV_FRAME_FLAG_CORRUPT) != 0) {
        error();
      } else if (waiting_for_key_frame && frame->key_frame == 0) {
        ++skipped;
      } else {
        waiting_for_key_frame = false;
        convert(*frame);
      }
      av_frame_unref(frame.get());
    }
  }

  void convert(const AVFrame& f) {
    const auto fmt = static_cast<AVPixelFormat>(f.format);
    const std::int64_t stamp = f.pts == AV_NOPTS_VALUE ? kNoStamp : f.pts;
    if (f.width <= 0 || f.height <= 0) {
      ++errors;
      return;
    }
    cv::Mat out;
    if (gray && luma_plane_first(fmt)) {
      const cv::Mat y(f.height, f.width, CV_8UC1, f.data[0],
                      static_cast<std::size_t>(f.linesize[0]));
      if (full_range(f) || fmt == AV_PIX_FMT_GRAY8) {
        y.copyTo(out);
      } else {
        // Limited ("TV") range luma 16..235 to 0..255, as cv::cvtColor(BGR2GRAY) of the BGR image
        // would give: the gray and BGR outputs agree.
        y.convertTo(out, CV_8U, 255.0 / 219.0, -16.0 * 255.0 / 219.0);
      }
    } else {
      const AVPixelFormat src = without_j(fmt);
      const AVPixelFormat dst = gray ? AV_PIX_FMT_GRAY8 : AV_PIX_FMT_BGR24;
      sws.reset(sws_getCachedContext(sws.release(), f.width, f.height, src, f.width, f.height, dst,
                                     SWS_BILINEAR, nullptr, nullptr, nullptr));
      if (!sws) {
        ++errors;
        return;
      }
      const int* coefficients = sws_getCoefficients(sws_colorspace(f));
      sws_setColorspaceDetails(sws.get(), coefficients, full_range(f) ? 1 : 0, coefficients, 1, 0,
                               1 << 16, 1 << 16);
      out.create(f.height, f.width, gray ? CV_8UC1 : CV_8UC3);
      std::uint8_t* dst_data[4] = {out.data, nullptr, nullptr, nullptr};
      int dst_stride[4] = {static_cast<int>(out.step[0]), 0, 0, 0};
      if (sws_scale(sws.get(), f.data, f.linesize, 0, f.height, dst_data, dst_stride) != f.height) {
        ++errors;
        return;
      }
    }
    ready.emplace_back(std::move(out), stamp);
    ++decoded;
  }
};

H264Decoder::H264Decoder(bool gray, bool resync_on_key_frame) : impl_(std::make_unique<Impl>()) {
  impl_->gray = gray;
  impl_->resync_on_key_frame = resync_on_key_frame;
  impl_->open();
}

H264Decoder::~H264Decoder() = default;

void H264Decoder::feed(const std::uint8_t* data, std::size_t size, std::int64_t stamp) {
  // The parser takes int sizes; datagrams are far below, but a caller may pass a whole file.
  constexpr std::size_t kChunk = 1 << 20;
  while (size > 0) {
    const std::size_t n = size < kChunk ? size : kChunk;
    impl_->parse(data, static_cast<int>(n), stamp);
    data += n;
    size -= n;
  }
}

bool H264Decoder::next_frame(cv::Mat& out) {
  std::int64_t stamp = kNoStamp;
  return next_frame(out, stamp);
}

bool H264Decoder::next_frame(cv::Mat& out, std::int64_t& stamp) {
  if (impl_->ready.empty()) return false;
  out = std::move(impl_->ready.front().first);
  stamp = impl_->ready.front().second;
  impl_->ready.pop_front();
  return true;
}

void H264Decoder::flush() {
  impl_->parse(nullptr, 0, kNoStamp);
  impl_->decode(nullptr);  // drain: the decoder returns what it holds, then AVERROR_EOF
  // Start over for a next stream: fresh parser state, decoder out of draining mode.
  avcodec_flush_buffers(impl_->codec.get());
  impl_->parser.reset(av_parser_init(AV_CODEC_ID_H264));
  if (!impl_->parser) throw std::runtime_error("H264Decoder: out of memory");
}

std::uint64_t H264Decoder::decode_errors() const { return impl_->errors; }
std::uint64_t H264Decoder::frames_decoded() const { return impl_->decoded; }
std::uint64_t H264Decoder::frames_skipped() const { return impl_->skipped; }

}  // namespace dfg::drivers
