#pragma once
// Reads back what dfg::view::CdrWriter wrote, for the tests: the same alignment rules, written
// independently from the CDR specification, bounds-checked (a read past the end fails the test).
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace dfg::view::test {

class CdrReader {
 public:
  explicit CdrReader(const std::vector<std::uint8_t>& b) : b_(b) {
    EXPECT_GE(b.size(), 4u);
    EXPECT_EQ(b[0], 0x00);
    EXPECT_EQ(b[1], 0x01);  // CDR_LE
  }
  template <class T>
  T get() {
    align(sizeof(T));
    T v{};
    if (at_ + sizeof(T) > b_.size()) {
      ADD_FAILURE() << "read past the end at " << at_;
      return v;
    }
    std::memcpy(&v, b_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return v;
  }
  std::string str() {
    const auto n = get<std::uint32_t>();
    if (n == 0 || at_ + n > b_.size()) {
      ADD_FAILURE() << "bad string length " << n;
      return {};
    }
    std::string s(reinterpret_cast<const char*>(b_.data() + at_), n - 1);
    EXPECT_EQ(b_[at_ + n - 1], 0) << "string not NUL-terminated";
    at_ += n;
    return s;
  }
  std::vector<std::uint8_t> bytes() {
    const auto n = get<std::uint32_t>();
    if (at_ + n > b_.size()) {
      ADD_FAILURE() << "bad byte count " << n;
      return {};
    }
    std::vector<std::uint8_t> v(b_.begin() + static_cast<std::ptrdiff_t>(at_),
                                b_.begin() + static_cast<std::ptrdiff_t>(at_ + n));
    at_ += n;
    return v;
  }
  bool at_end() const { return at_ == b_.size(); }
  std::size_t offset() const { return at_; }

 private:
  void align(std::size_t n) {
    while ((at_ - 4) % n) ++at_;
  }
  const std::vector<std::uint8_t>& b_;
  std::size_t at_ = 4;
};

}  // namespace dfg::view::test
