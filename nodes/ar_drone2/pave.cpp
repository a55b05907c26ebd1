#include "pave.hpp"

#include <algorithm>
#include <cstring>

namespace dfg::ar_drone2 {

namespace {
constexpr std::uint8_t kSig[4] = {'P', 'a', 'V', 'E'};
std::uint32_t u32(const std::uint8_t* p) {
  return std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16 |
         std::uint32_t(p[3]) << 24;
}
std::uint16_t u16(const std::uint8_t* p) { return std::uint16_t(p[0] | p[1] << 8); }
void put16(std::vector<std::uint8_t>& b, std::size_t at, std::uint16_t v) {
  b[at] = std::uint8_t(v);
  b[at + 1] = std::uint8_t(v >> 8);
}
void put32(std::vector<std::uint8_t>& b, std::size_t at, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) b[at + i] = std::uint8_t(v >> (8 * i));
}
}  // namespace

std::vector<std::uint8_t> pave_header(const PaveHeader& h) {
  std::vector<std::uint8_t> b(kPaveMinHeader, 0);
  std::memcpy(b.data(), kSig, 4);
  b[4] = h.version;
  b[5] = h.codec;
  put16(b, 6, static_cast<std::uint16_t>(kPaveMinHeader));
  put32(b, 8, h.payload_size);
  put16(b, 12, h.encoded_width);
  put16(b, 14, h.encoded_height);
  put16(b, 16, h.display_width);
  put16(b, 18, h.display_height);
  put32(b, 20, h.frame_number);
  put32(b, 24, h.timestamp_ms);
  b[28] = 1;  // total_chuncks
  b[29] = 0;  // chunck_index
  b[30] = h.frame_type;
  // control 31, stream byte position 32..39, stream_id 40, total_slices 42, slice_index 43,
  // header1_size 44 (SPS), header2_size 45 (PPS), reserved 46, advertised_size 48, reserved 52
  b[42] = 1;
  return b;
}

void PaveDepacketizer::feed(const std::uint8_t* data, std::size_t size) {
  if (start_ > 0 && start_ >= buf_.size() / 2) {  // compact now and then, not per byte
    buf_.erase(buf_.begin(), buf_.begin() + static_cast<std::ptrdiff_t>(start_));
    start_ = 0;
  }
  buf_.insert(buf_.end(), data, data + size);
}

void PaveDepacketizer::skip(std::size_t n) {
  start_ += n;
  skipped_ += n;
}

bool PaveDepacketizer::next(PaveFrame& out) {
  for (;;) {
    const std::size_t avail = buf_.size() - start_;
    const std::uint8_t* p = buf_.data() + start_;
    if (avail < 4) return false;
    if (std::memcmp(p, kSig, 4) != 0) {
      // garbage: jump to the next signature (or keep the last 3 bytes, a signature may be split)
      const std::uint8_t* end = p + avail;
      const std::uint8_t* s = std::search(p + 1, end, kSig, kSig + 4);
      std::size_t n = s == end ? avail - 3 : static_cast<std::size_t>(s - p);
      if (!in_garbage_) ++resyncs_;
      in_garbage_ = true;
      skip(n);
      continue;
    }
    if (avail < kPaveMinHeader) return false;
    PaveHeader h;
    h.version = p[4];
    h.codec = p[5];
    h.header_size = u16(p + 6);
    h.payload_size = u32(p + 8);
    h.encoded_width = u16(p + 12);
    h.encoded_height = u16(p + 14);
    h.display_width = u16(p + 16);
    h.display_height = u16(p + 18);
    h.frame_number = u32(p + 20);
    h.timestamp_ms = u32(p + 24);
    h.frame_type = p[30];
    if (h.header_size < kPaveMinHeader || h.header_size > 1024 || h.payload_size == 0 ||
        h.payload_size > max_payload_) {
      ++bad_headers_;  // a "PaVE" inside payload bytes, or a damaged header: look further
      if (!in_garbage_) ++resyncs_;
      in_garbage_ = true;
      skip(1);
      continue;
    }
    const std::size_t total = std::size_t(h.header_size) + h.payload_size;
    if (avail < total) return false;
    out.header = h;
    out.payload.assign(p + h.header_size, p + total);
    start_ += total;
    in_garbage_ = false;
    ++frames_;
    return true;
  }
}

}  // namespace dfg::ar_drone2
