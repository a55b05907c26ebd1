#pragma once
// A CDR (XCDR1, little endian) writer for the ROS 2 messages that the view sends: primitives
// aligned to their size from the end of the 4-byte encapsulation header, strings as a length
// that counts the terminating NUL, sequences as a 32-bit count then the elements.
//
// Written here rather than reused from the DDS transport: the transport serializes through
// Cyclone's idlc-generated C types, which exist only for the types dfg puts on the wire; the view
// writes ROS 2 types (CompressedImage, TFMessage, Path, Log, ...) that nothing else in dfg
// carries, and a field-by-field writer beside each type's message definition (ros2_types.cpp)
// keeps the bytes and the schema in one place. Foxglove's own deserializer checks both against
// each other in the view's interop test.
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

#include "dfg/time.hpp"

namespace dfg::view {

class CdrWriter {
 public:
  /// Starts a message: the encapsulation header 00 01 00 00 (CDR, little endian).
  CdrWriter();

  void u8(std::uint8_t v);
  void boolean(bool v) { u8(v ? 1 : 0); }
  void u32(std::uint32_t v);
  void i32(std::int32_t v);
  void u64(std::uint64_t v);
  void i64(std::int64_t v);
  void f32(float v);
  void f64(double v);
  void string(std::string_view s);
  /// A sequence's element count (the elements follow).
  void count(std::size_t n);
  /// uint8[]: the count, then the bytes as they are.
  void bytes(const std::uint8_t* data, std::size_t size);
  /// builtin_interfaces/Time: int32 sec, uint32 nanosec (nanosec in [0, 1e9)).
  void time(Nanos stamp);
  /// Raw bytes appended after aligning to `alignment` (a run of fixed-size elements).
  void raw(const void* data, std::size_t size, std::size_t alignment);

  const std::vector<std::uint8_t>& data() const { return buf_; }
  std::vector<std::uint8_t> take() { return std::move(buf_); }

 private:
  void align(std::size_t n);
  void put(const void* p, std::size_t n);
  std::vector<std::uint8_t> buf_;
};

}  // namespace dfg::view
