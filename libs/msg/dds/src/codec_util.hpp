#pragma once
// Helpers shared by the codec files: headers, strings, sequences that view C++ vectors, checks.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

#include "dfg/dds/codec.hpp"
#include "dfg_common.h"
#include "dfg_msg/geometry.hpp"

namespace dfg::dds::codec {

/// Limits of what a decoded sample may hold (anything beyond is "oversize").
constexpr std::int64_t kMaxImageSide = 1 << 15;             // pixels
constexpr std::size_t kMaxBytes = std::size_t{1} << 30;     // one buffer
constexpr std::size_t kMaxElements = std::size_t{1} << 27;  // points, keypoints, matches, ...
constexpr std::size_t kMaxString = std::size_t{1} << 20;    // characters

inline void put_header(const Message& m, dfg_msg_Header& h) {
  h.stamp = m.stamp;
  h.seq = m.seq;
}
inline void get_header(const dfg_msg_Header& h, Message& m) {
  m.stamp = h.stamp;
  m.seq = h.seq;
}

/// A C string viewing a std::string (dds_write only reads it).
inline char* cstr(const std::string& s) { return const_cast<char*>(s.c_str()); }
inline std::string str(const char* s, const char* what) {
  if (!s) return {};
  std::size_t n = strnlen(s, kMaxString + 1);
  if (n > kMaxString)
    throw DecodeError("oversize", std::string(what) + ": string longer than 1 MiB");
  return std::string(s, n);
}

/// Points a C sequence at a vector's elements (no copy). The element types must have the same
/// layout (checked by the caller with static_assert).
template <class Seq, class T>
void view(Seq& seq, const std::vector<T>& v) {
  using E = std::remove_pointer_t<decltype(seq._buffer)>;
  static_assert(sizeof(E) == sizeof(T), "C and C++ element sizes differ");
  seq._maximum = seq._length = static_cast<std::uint32_t>(v.size());
  seq._buffer = v.empty() ? nullptr : reinterpret_cast<E*>(const_cast<T*>(v.data()));
  seq._release = false;
}

/// Copies a C sequence into a vector of a layout-identical type.
template <class Seq, class T>
void copy_out(const Seq& seq, std::vector<T>& v, const char* what,
              std::size_t limit = kMaxElements) {
  using E = std::remove_pointer_t<decltype(seq._buffer)>;
  static_assert(sizeof(E) == sizeof(T), "C and C++ element sizes differ");
  if (seq._length > limit)
    throw DecodeError("oversize",
                      std::string(what) + ": " + std::to_string(seq._length) + " elements");
  if (seq._length && !seq._buffer)
    throw DecodeError("inconsistent", std::string(what) + ": no buffer");
  const T* b = reinterpret_cast<const T*>(seq._buffer);
  v.assign(b, b + seq._length);
}

/// A sequence of 0 or 1 nested samples: a null shared_ptr travels as the empty sequence.
template <class Seq>
auto* one_of(Seq& seq, Arena& arena) {
  using E = std::remove_pointer_t<decltype(seq._buffer)>;
  seq._buffer = arena.make<E>();
  seq._maximum = seq._length = 1;
  seq._release = false;
  return seq._buffer;
}

inline void finite(double v, const char* what) {
  if (!std::isfinite(v)) throw DecodeError("nan", std::string(what) + " is not finite");
}
inline void not_nan(double v, const char* what) {
  if (std::isnan(v)) throw DecodeError("nan", std::string(what) + " is NaN");
}
template <std::size_t N>
void finite(const double (&a)[N], const char* what) {
  for (double v : a) finite(v, what);
}
inline void finite(const dfg_msg_Vec3& v, const char* what) {
  finite(v.x, what);
  finite(v.y, what);
  finite(v.z, what);
}
inline unsigned enum_in(std::uint8_t v, unsigned max, const char* what) {
  if (v > max)
    throw DecodeError("bad_enum", std::string(what) + " = " + std::to_string(v) + " (at most " +
                                      std::to_string(max) + ")");
  return v;
}

inline void put(const msg::Vec3& v, dfg_msg_Vec3& c) {
  c.x = v.x;
  c.y = v.y;
  c.z = v.z;
}
inline msg::Vec3 get(const dfg_msg_Vec3& c) { return {c.x, c.y, c.z}; }
inline void put(const msg::Transform& t, dfg_msg_Transform& c) {
  for (int i = 0; i < 9; ++i) c.R[i] = t.R[i];
  c.t[0] = t.t.x;
  c.t[1] = t.t.y;
  c.t[2] = t.t.z;
}
inline msg::Transform get(const dfg_msg_Transform& c, const char* what) {
  finite(c.R, what);
  finite(c.t, what);
  msg::Transform t;
  for (int i = 0; i < 9; ++i) t.R[i] = c.R[i];
  t.t = {c.t[0], c.t[1], c.t[2]};
  return t;
}

std::string stamp_text(const Message& m);

}  // namespace dfg::dds::codec
