#pragma once
// Messages: plain value types that travel between nodes.
//
// Every message type derives from dfg::Message (stamp and sequence number) and names itself
// with a stable, dotted type name:
//
//   struct Scalar : dfg::Message {
//     static constexpr std::string_view kTypeName = "dfg.msg.Scalar";
//     double value = 0;
//   };
//
// In-process a message travels as std::shared_ptr<const T>: it is never copied and never
// mutated after it was published. The type name, not the C++ type, is what graph validation
// and the DDS transport compare, so it must stay stable across versions.
#include <cstdint>
#include <memory>
#include <string_view>
#include <type_traits>

#include "dfg/time.hpp"

namespace dfg {

struct Message {
  Nanos stamp = 0;        ///< time of the measurement (ns); processing never overwrites it
  std::uint64_t seq = 0;  ///< per output port, assigned at publish (1, 2, ...)
};

template <class T>
constexpr std::string_view type_name() {
  static_assert(std::is_base_of_v<Message, T>, "dfg messages derive from dfg::Message");
  return T::kTypeName;
}

using MessagePtr = std::shared_ptr<const Message>;

}  // namespace dfg
