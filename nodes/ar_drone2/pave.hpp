#pragma once
// PaVE ("Parrot Video Encapsulation"), the framing of the AR.Drone 2.0's video on TCP 5555
// (AR.Drone SDK 2.0, parrot_video_encapsulation_t in video_encapsulation.h): every encoded frame
// is preceded by a little-endian header that starts with the signature "PaVE" and says its own
// size (64 bytes on the firmware the SDK documents; later firmware sent more, so header_size is
// honoured) and the payload's size. The payload of an H.264 frame is Annex-B (start codes), SPS
// and PPS in front of I-frames.
//
// A TCP stream has no message boundaries: the depacketizer takes bytes in any chunking. Bytes
// that are no header (a stream joined mid-frame, a firmware hiccup) are skipped up to the next
// "PaVE" and counted; a header with impossible sizes counts as garbage too.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace dfg::ar_drone2 {

struct PaveHeader {
  std::uint8_t version = 0;
  std::uint8_t codec = 0;  ///< 4: H.264 (1 VLIB, 2 P264, 3 MPEG-4)
  std::uint16_t header_size = 0;
  std::uint32_t payload_size = 0;
  std::uint16_t encoded_width = 0, encoded_height = 0;  ///< e.g. 640x368 (whole macroblocks)
  std::uint16_t display_width = 0, display_height = 0;  ///< e.g. 640x360
  std::uint32_t frame_number = 0;
  std::uint32_t timestamp_ms = 0;
  std::uint8_t frame_type = 0;  ///< 1 IDR, 2 I, 3 P, 4 headers
};

constexpr std::uint8_t kPaveCodecH264 = 4;
constexpr std::size_t kPaveMinHeader = 64;

struct PaveFrame {
  PaveHeader header;
  std::vector<std::uint8_t> payload;
};

/// Writes a header (64 bytes, the SDK's layout) for `payload_size` bytes; used by the tests and
/// the fake drone.
std::vector<std::uint8_t> pave_header(const PaveHeader& h);

class PaveDepacketizer {
 public:
  /// Largest payload accepted (an H.264 frame of 640x360 is a few tens of KB; 720p I-frames
  /// stay well below 1 MiB); a larger size is a corrupt header.
  explicit PaveDepacketizer(std::size_t max_payload = 2u << 20) : max_payload_(max_payload) {}
  void feed(const std::uint8_t* data, std::size_t size);
  /// The next complete frame; false when none is complete yet.
  bool next(PaveFrame& out);
  /// Forgets partial data (a new connection starts a new stream).
  void reset() {
    buf_.clear();
    start_ = 0;
    in_garbage_ = false;
  }

  std::uint64_t frames() const { return frames_; }
  std::uint64_t skipped_bytes() const { return skipped_; }  ///< garbage before a signature
  std::uint64_t resyncs() const { return resyncs_; }        ///< runs of garbage between frames
  std::uint64_t bad_headers() const { return bad_headers_; }

 private:
  void skip(std::size_t n);
  std::size_t max_payload_;
  std::vector<std::uint8_t> buf_;
  std::size_t start_ = 0;    ///< first unread byte of buf_
  bool in_garbage_ = false;  ///< skipping since the last frame (one resync per run)
  std::uint64_t frames_ = 0, skipped_ = 0, resyncs_ = 0, bad_headers_ = 0;
};

}  // namespace dfg::ar_drone2
