#pragma once
// H.264 (Annex-B byte stream) to OpenCV images, for drones that stream video over a lossy link
// (the Tello on UDP 11111, the AR.Drone 2.0's PaVE stream once its headers are stripped).
//
// Built on FFmpeg's libavcodec: the H.264 parser (av_parser_parse2) cuts the byte stream into
// access units whatever the chunking (UDP datagrams split NAL units anywhere), the decoder
// (avcodec_send_packet / avcodec_receive_frame) decodes them, libswscale converts to BGR. FFmpeg's
// headers stay out of this header (pimpl), so users of the class need only OpenCV.
//
// Corrupt input (lost or damaged datagrams) never throws: what the decoder rejects, and frames it
// had to conceal, are counted in decode_errors() and not returned.
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>

#include <opencv2/core.hpp>

namespace dfg::drivers {

class H264Decoder {
 public:
  // gray: frames come out CV_8UC1 (full-range luma), else CV_8UC3 BGR.
  // resync_on_key_frame: after a decode error, the frames that follow predict from a damaged
  // picture (smeared blocks, invented texture that SIFT would match); they are skipped (counted
  // in frames_skipped()) until the next key frame (IDR or recovery point). False: every frame the
  // decoder does not flag itself is returned (for streams with intra refresh and no key frames).
  // Throws std::runtime_error if this FFmpeg has no H.264 decoder.
  explicit H264Decoder(bool gray, bool resync_on_key_frame = true);
  ~H264Decoder();
  H264Decoder(const H264Decoder&) = delete;
  H264Decoder& operator=(const H264Decoder&) = delete;

  // Annex-B bytes in any chunking. `stamp` (any int64, e.g. ns) travels with the bytes: a frame
  // gets the stamp of the chunk its first byte came in (FFmpeg's parser keeps the association).
  void feed(const std::uint8_t* data, std::size_t size) { feed(data, size, kNoStamp); }
  void feed(const std::uint8_t* data, std::size_t size, std::int64_t stamp);

  // Decoded frames in order; false when none is waiting. The parser emits an access unit when
  // the next one starts, so a frame is available one frame after its bytes (or after flush()).
  bool next_frame(cv::Mat& out);
  bool next_frame(cv::Mat& out, std::int64_t& stamp);

  // End of stream: decodes what the parser and decoder still hold. Feeding may go on afterwards
  // (a new stream, e.g. after the drone restarts its encoder).
  void flush();

  // Packets the decoder rejected, frames it had to conceal (damaged or missing slices, missing
  // references) and frames that could not be converted. None of them is returned.
  std::uint64_t decode_errors() const;
  std::uint64_t frames_decoded() const;  // frames returned (or waiting) so far
  std::uint64_t frames_skipped() const;  // frames after an error, before the next key frame

  static constexpr std::int64_t kNoStamp = std::numeric_limits<std::int64_t>::min();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace dfg::drivers
