#include "dfg_view/cdr_writer.hpp"

#include <cstring>
#include <limits>
#include <stdexcept>

namespace dfg::view {

// The message bytes are the host's: the header says little endian, so the host must be.
static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "CdrWriter writes the host byte order");

CdrWriter::CdrWriter() : buf_{0x00, 0x01, 0x00, 0x00} {}

void CdrWriter::align(std::size_t n) {
  // Alignment counts from the end of the encapsulation header.
  while ((buf_.size() - 4) % n != 0) buf_.push_back(0);
}

void CdrWriter::put(const void* p, std::size_t n) {
  const auto* b = static_cast<const std::uint8_t*>(p);
  buf_.insert(buf_.end(), b, b + n);
}

void CdrWriter::u8(std::uint8_t v) { buf_.push_back(v); }
void CdrWriter::u32(std::uint32_t v) {
  align(4);
  put(&v, 4);
}
void CdrWriter::i32(std::int32_t v) {
  align(4);
  put(&v, 4);
}
void CdrWriter::u64(std::uint64_t v) {
  align(8);
  put(&v, 8);
}
void CdrWriter::i64(std::int64_t v) {
  align(8);
  put(&v, 8);
}
void CdrWriter::f32(float v) {
  align(4);
  put(&v, 4);
}
void CdrWriter::f64(double v) {
  align(8);
  put(&v, 8);
}

void CdrWriter::count(std::size_t n) {
  if (n > std::numeric_limits<std::uint32_t>::max())
    throw std::length_error("CDR sequence longer than 2^32 - 1 elements");
  u32(static_cast<std::uint32_t>(n));
}

void CdrWriter::string(std::string_view s) {
  count(s.size() + 1);
  put(s.data(), s.size());
  buf_.push_back(0);
}

void CdrWriter::bytes(const std::uint8_t* data, std::size_t size) {
  count(size);
  if (size) put(data, size);
}

void CdrWriter::time(Nanos stamp) {
  constexpr Nanos kSecond = 1'000'000'000;
  Nanos sec = stamp >= 0 ? stamp / kSecond : -((-stamp + kSecond - 1) / kSecond);
  i32(static_cast<std::int32_t>(sec));
  u32(static_cast<std::uint32_t>(stamp - sec * kSecond));
}

void CdrWriter::raw(const void* data, std::size_t size, std::size_t alignment) {
  if (alignment > 1) align(alignment);
  if (size) put(data, size);
}

}  // namespace dfg::view
