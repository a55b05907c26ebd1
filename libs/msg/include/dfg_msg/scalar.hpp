#pragma once
#include <string_view>

#include "dfg/message.hpp"

namespace dfg::msg {

/// One number with a stamp: the demo nodes' message, and a handy probe in tests.
struct Scalar : Message {
  static constexpr std::string_view kTypeName = "dfg.msg.Scalar";
  double value = 0;
};

}  // namespace dfg::msg
